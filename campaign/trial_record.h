// One executed trial, as stored (one row per trial) and reported.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "algorithms/grasping/outcome.h"

namespace tb {

struct TrialRecord {
  int64_t campaign_id = 0;
  int trial_index = 0;  // 0..total-1 = layout_index * grasp_count + grasp_index
  int layout_index = 0;
  int grasp_index = 0;
  uint64_t trial_seed = 0;  // seed of this trial's layout randomisation
  std::string scene;        // scene file name (stem) for per-scene tables
  std::string grasp_name;
  std::string grasp_type;
  std::string target;                       // object body meant to be lifted
  std::string layout_json;                  // initial object poses after settling: {"body":[x,y,z,qw,qx,qy,qz],...}
  Eigen::Vector3d grasp_position{0, 0, 0};  // world, m
  Eigen::Vector4d grasp_quat{1, 0, 0, 0};   // world, w x y z
  double opening = 0.0;                     // m

  // Generated hypothesis (campaign/ega_source.h): "" / -1 / 0 for scripted grasps. The EGA type
  // ("EGA1" … "EGA5") is grasp_type.
  std::string filter_mode;              // filter mode the pair was drawn from, e.g. "gr+pl"
  int ega_variant = -1;                 // 0: Π_i is the pair's first primitive, 1: its second
  int pair_rank = -1;                   // k-th pair drawn in this mode for this layout (0-based)
  int pair_index = -1;                  // the pair's index in the mode's generator output
  int prim_i = -1, prim_j = -1;         // the pair's primitives (index in the layout's 3D primitive list)
  Eigen::Vector3d prim_i_pos{0, 0, 0};  // their positions, world, m
  Eigen::Vector3d prim_j_pos{0, 0, 0};
  std::string plan_info;  // JSON describing the layout's plan (GraspSource::LayoutInfo), or ""

  // Robot's verdict and its evidence.
  Outcome outcome = Outcome::kSimError;
  std::string stop_reason;         // why the approach stopped (devices/motion.h MoveStop)
  double width_after_close = 0.0;  // m
  double width_final = 0.0;        // m, at the end of the hold
  double approach_travel = 0.0;    // m travelled in the guarded approach
  double peak_force = 0.0;         // N, largest wrist contact force in the approach

  // Ground truth (scoring only).
  bool gt_lifted = false;
  bool gt_held = false;
  bool gt_success = false;
  double gt_lift = 0.0;  // m, target rise at the end of the hold
  double gt_slip = 0.0;  // m, target motion relative to the TCP during the hold

  // Cost.
  double sim_time = 0.0;   // s simulated
  double wall_time = 0.0;  // s
  int64_t steps = 0;       // mj_step calls
  double step_time = 0.0;  // s spent inside mj_step
  std::string error;       // sim_error / unreachable detail
};

}  // namespace tb
