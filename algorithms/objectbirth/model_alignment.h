// Aligning two accumulated models of one object by their own primitives (docs/objectbirth.md, "Two
// grasps"). The robot's estimate of the transform between two grasps (its TCP poses at the two
// closures) assumes the object did not move in the jaws while they closed; a side grasp of a round
// object breaks that by millimetres. This refines the estimate with point-to-line ICP: each primitive of
// the moving model is paired with the nearest primitive of the reference model within a gate that
// shrinks from `gate` to `final_gate`, if their directions agree within `max_angle_deg`; the closest
// `trim` fraction of the pairs gives a Gauss-Newton step of the residual across the reference
// primitive's direction (so primitives may slide along a shared edge). Model data only: positions and
// directions in the models' own frames, no ground truth.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace tb::objectbirth {

// A model primitive for alignment: its position and unit 3D direction (the sign does not matter).
struct OrientedPoint {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Vector3d d = Eigen::Vector3d::UnitX();
};

struct AlignmentParams {
  double gate = 0.015;        // m: pairing distance of the first iteration
  double final_gate = 0.004;  // m: the gate shrinks by `shrink` per iteration down to this
  double shrink = 0.85;
  double max_angle_deg = 25;  // directions of a pair agree within this
  double trim = 0.8;          // fraction of the pairs, closest first, in each step
  int iterations = 40;
  int min_pairs = 30;  // fewer pairs at the final gate: the estimate is kept
  // The refinement is a correction of the robot's estimate, not a search: larger ones are refused
  // (the estimate is kept) as a wrong local minimum.
  // A prior on the correction: the robot's estimate is good to about prior_turn_deg and prior_shift (1
  // sigma), against a residual of residual_sigma per pair. It keeps the directions the models cannot
  // fix (the turn about a round object's axis) at the robot's value instead of letting them drift with
  // the sampling. 0: no prior.
  double prior_turn_deg = 1.0;
  double prior_shift = 0.01;      // m
  double residual_sigma = 0.001;  // m
  double max_shift = 0.03;        // m
  double max_turn_deg = 10.0;     // degrees
  void ValidateOrThrow() const;   // std::invalid_argument naming the field
};

struct AlignmentResult {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  // reference <- moving; the estimate if not refined
  bool refined = false;
  int pairs = 0;                   // pairs at the final gate (under X)
  double rms_before = 0;           // m: trimmed RMS point-to-line residual at the final gate, under the estimate
  double rms_after = 0;            // m: the same under X
  double shift = 0, turn_deg = 0;  // the correction X · estimate⁻¹
  std::string reason;              // why the estimate was kept ("" when refined)
};

// The transform that brings `moving` (its own frame) onto `reference`, starting from `estimate`
// (reference <- moving). Kept as `estimate` (refined false, with a reason) when too few pairs are found,
// when the correction exceeds max_shift / max_turn_deg, or when it does not lower the mean truncated
// squared residual over all moving primitives at final_gate (an unpaired one counting as final_gate).
AlignmentResult AlignModels(const std::vector<OrientedPoint>& reference, const std::vector<OrientedPoint>& moving,
                            const Eigen::Isometry3d& estimate, const AlignmentParams& params = {});

}  // namespace tb::objectbirth
