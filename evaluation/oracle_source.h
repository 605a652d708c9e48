// The oracle ablation of the grasping reflex (generator "ega_oracle"): the same EGA pipeline as the
// "ega" source, with each perceived 3D primitive's position and direction replaced by ground truth.
// Evaluation only: it is an ExperimenterGraspSource (campaign/grasp_source.h) and reads the simulator;
// the robot's own path ("ega") never links this file.
//
// Per layout: perceive exactly as "ega" does (same primitives, same links, same colours), then, for
// each 3D primitive, at its left image position p (the rendered truth of the robot's camera,
// evaluation/edge_truth.h):
//   X ← the back-projection of p at the true depth of the occluding side of the nearest occluding
//       boundary within 2 px (else the depth at p) — scoring.h TrueDepth;
//   t ← the principal axis of the true positions of the primitive and its linked neighbours up to two
//       links away (≈ 3 cm of contour; at least 3 points), else the 3D direction of the true boundary
//       there (EdgeTruth::Match::direction3d, noisier: it spans ±3 px); signed like t;
// a primitive without a true edge within 6 px or without depth is dropped (it is a false edge).
// Everything downstream — groups, filters, the EGA choice, execution, verdicts — is unchanged, so the
// difference between "ega" and "ega_oracle" on the same layouts is what perception error costs.
// Plan info gets "oracle": {"replaced": n, "dropped": m, "position_shift_mm_median": …,
// "direction_change_deg_median": …}.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "campaign/ega_source.h"

namespace tb {

class OracleEgaGraspSource : public ExperimenterGraspSource {
 public:
  explicit OracleEgaGraspSource(const Scenario& scenario);
  std::string name() const override { return "ega_oracle"; }
  int slots() const override { return inner_.slots(); }
  bool needs_camera() const override { return true; }
  bool needs_simulator() const override { return true; }
  void SetLayout(int layout_index, uint64_t layout_seed) override { inner_.SetLayout(layout_index, layout_seed); }
  // Throws std::runtime_error if the view has no truth camera or world, or the truth render fails.
  std::vector<PlannedGrasp> Plan(Robot& robot, const ExperimenterView& view) override;
  std::string LayoutInfo() const override { return info_; }
  bool WantsExplanation(int slot) const override { return inner_.WantsExplanation(slot); }
  void Explain(int slot, const TrialRecord& record, const cv::Mat& end_left, const std::string& path) override {
    inner_.Explain(slot, record, end_left, path);
  }

 private:
  EgaGraspSource inner_;
  std::string info_;
};

// Registers "ega_oracle" with the grasp-source registry (idempotent).
void RegisterOracleGraspSource();

}  // namespace tb
