// The tactile primitive Πt = (X, n, e, w) ([W], [F] §5): where a tip touched (X), the surface normal
// there (n), an elasticity indicator (e) and a weight indicator (w); with the helpers that compute each
// from what the robot has: the end-effector pose, the tip's pose in the TCP frame, the tip readings and
// the gripper's closing distance. docs/tactile_model.md §Tactile primitive.
//
// Frames (devices/types.h, monogram notation): X_WE = TCP E in world W; X_ET = tip frame T in E;
// X_WT = X_WE·X_ET. The TCP frame E: z approach, y closing line with the left finger at +y.
// Units: m, N, rad; e in N/m; w in N.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "algorithms/haptics/tip_response.h"

namespace tb::haptics {

using Pose = Eigen::Isometry3d;

struct TactilePrimitive {
  Eigen::Vector3d X = Eigen::Vector3d::Zero();  // m, contact point in world
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // unit, outward normal of the touched surface, world
  std::optional<double> e;  // N/m, elasticity indicator: slope of force vs closing distance (larger = stiffer)
  std::optional<double> w;  // N, weight indicator (see WeightIndicator)
  double tilt_rad = 0.0;    // tilt of the surface relative to the pad, as estimated (diagnostic)
  bool normal_from_dead_zone = false;  // n is the pad normal because P was inside the dead zone
};

enum class FingerSide { kLeft, kRight };

// Pose of a pad's tip frame in the TCP frame for a parallel gripper laid out as devices/types.h says:
// the left pad centre at (0, +half_opening, tip_depth) with z_T = −y_E, the right one at
// (0, −half_opening, tip_depth) with z_T = +y_E; x_T = z_E (north = approach) and y_T = z_T × x_T.
Pose StandardTipPose(FingerSide side, double half_opening_m, double tip_depth_m);

// X = X_WE·X_ET·p_T, p_T the contact point on the pad (default the tip origin: the paper's assumption 3).
Eigen::Vector3d ContactPosition(const Pose& X_WE, const Pose& X_ET,
                                const Eigen::Vector3d& p_T = Eigen::Vector3d::Zero());

// Π_t without e and w: contact position and the surface normal from one tip's force estimate.
TactilePrimitive MakeTactilePrimitive(const Pose& X_WE, const Pose& X_ET, const TipForceEstimate& estimate,
                                      const Eigen::Vector3d& p_T = Eigen::Vector3d::Zero());

// Elasticity from a closing run at constant speed ([F] §4.4): samples (closing distance, one tip's force).
struct ForceDistanceSample {
  double closing_m = 0.0;  // m, jaw travel since the start of the closing (increasing)
  double force_n = 0.0;    // N, the tip's force magnitude
};
struct ElasticityEstimate {
  double slope_n_per_m = 0.0;      // N/m, least-squares slope of force vs closing after contact
  double contact_closing_m = 0.0;  // m, closing distance where the fitted line crosses 0 N (first contact)
  int n_used = 0;
  bool valid = false;  // at least 2 samples at or above the threshold with distinct distances
};
// Uses the samples with force ≥ contact_threshold_n up to the force maximum (the gripper stops there).
ElasticityEstimate EstimateElasticity(const std::vector<ForceDistanceSample>& samples,
                                      double contact_threshold_n = 0.3);

// Weight ([F] §4.5): gravity loads the contacts tangentially, so each tip's quadrant difference along the
// vertical carries the weight. Per tip: D_T = (n − s)·x_T + (e − w)·y_T (N), in world D = R_WT·D_T;
// indicator = σ·mean over tips of D·ĝ (ĝ = unit gravity). σ makes a hanging load read ≥ 0 for either
// sense. A linear transfer (MicroNav) gives D·ĝ = 2α·(tangential force along ĝ), so Σ_tips D·ĝ/(2α) ≈ m·g.
struct TipObservation {
  Quad quadrant_force_n{0.0, 0.0, 0.0, 0.0};  // N, per quadrant
  Pose X_WT = Pose::Identity();
};
struct WeightEstimate {
  double indicator_n = 0.0;         // the paper's quantity: mean vertical quadrant difference, N
  double tangential_force_n = 0.0;  // Σ over tips of the vertical shear estimate D·ĝ·σ/(2α), N
  bool valid = false;               // at least one tip and finite numbers
};
WeightEstimate WeightIndicator(const TipResponseModel& model, const std::vector<TipObservation>& tips,
                               const Eigen::Vector3d& gravity_W);

}  // namespace tb::haptics
