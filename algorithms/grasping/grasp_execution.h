// Executes one grasp through the device layer only, and judges it with the robot's own signals
// (finger width, fingertip touch, wrist force): approach -> close (or open) -> lift -> hold [-> shake].
// Verdicts in the paper's order (docs/grasping.md, "Signals"): a contact before the grasp pose is R_fe; after closing,
// jaws at (near) zero width are R_fl, a pinch wider than max_pinch_width R_ft; after opening, a
// side_contact plan without outer-side touch is R_fc, any other opening grasp at full width R_fh; then
// lift and hold: holding = jaws not closed empty (or opened fully) and, with tactile sensing, touch on
// both pads (closing) or both outer sides (opening); without tactile sensing, the width kept within
// drop_width_delta. The transfer to the pre-grasp passes through a plane above the objects
// (transfer_height). Touch thresholds are newtons: raw-count tips need ExecutionParams::readout.
// Contract: Execute() never reads the simulator. It reports the robot's verdict as an Outcome and
// calls the observer at phase boundaries, so a referee (ground truth) can take its own snapshots.
#pragma once

#include <string>

#include "algorithms/grasping/outcome.h"
#include "devices/motion.h"
#include "devices/robot.h"

namespace tb {

struct GraspPlan {
  Pose X_WE = Pose::Identity();  // TCP pose at grasp time (z = approach, y = closing line)
  double opening = 0.08;         // m, initial jaw width
  bool close = true;             // false: an opening grasp (opens against the object from inside)
  bool pinch = false;            // a pinch: too wide a stop is a failure (R_ft)
  // An opening grasp that must end with contact on the OUTER (back) side of a finger, sensed by the
  // tactile frame's `outer` touch (EGA4: the jaw opens up against an edge's underside). Without it
  // after opening, the verdict is R_fc (kNoSideContact); without a tactile sensor the test cannot
  // pass, as the paper says such a sensor is required.
  bool side_contact = false;
};

struct ExecutionParams {
  double pregrasp_distance = 0.10;  // m
  // Transfer to the pre-grasp through a safe plane: up to this world height first (orientation
  // kept), across above the pre-grasp (turning to the grasp orientation), then straight down to it.
  // The robot knows nothing of the scene, but everything it may grasp stands on the table below
  // this plane; a straight transfer from the park pose sweeps through the objects. <= 0: direct.
  double transfer_height = 0.30;    // m, world z
  double transfer_speed = 0.15;     // m/s
  double approach_speed = 0.05;     // m/s
  double approach_max_force = 4.0;  // N
  double approach_max_touch = 0.3;  // N
  double grip_force = 20.0;         // N per jaw
  double close_speed = 0.05;        // m/s
  double lift_height = 0.15;        // m
  double lift_speed = 0.10;         // m/s
  double hold_time = 2.0;           // s
  bool shake = false;
  double shake_amplitude = 0.03;  // m
  int shake_cycles = 2;
  double shake_speed = 0.2;         // m/s
  double empty_width = 0.004;       // m: closed to this or less = nothing held
  double max_pinch_width = 0.0;     // m: pinch stopping wider = too wide (0: no check)
  double drop_width_delta = 0.004;  // m: width shrinking more than this after closing = lost
  double hold_touch = 0.2;          // N: each tip must read at least this while holding (if tactile);
                                    // for an opening grasp each finger's outer side instead
  double side_touch = 0.2;          // N: outer-side touch that counts as contact (R_fc of side_contact plans)
  // Raw tip readings → newtons for every touch threshold above (devices/fingertip_sensor.h); null:
  // the tips report newtons. Not owned.
  const TouchReadout* readout = nullptr;
};

enum class Phase { kStart, kTransferred, kApproached, kGripped, kLifted, kHeld, kDone };

class ExecutionObserver {
 public:
  virtual ~ExecutionObserver() = default;
  virtual void OnPhase(Phase phase) = 0;
};

struct ExecutionLog {
  Outcome outcome = Outcome::kSimError;
  std::string stop_reason;  // MoveStop of the approach (or of the move that ended the trial)
  std::string detail;       // human-readable why, for failures
  double width_after_close = 0.0;
  double width_final = 0.0;
  double approach_travel = 0.0;
  double peak_force = 0.0;
};

ExecutionLog ExecuteGrasp(Robot& robot, const GraspPlan& plan, const ExecutionParams& params,
                          ExecutionObserver* observer = nullptr);

}  // namespace tb
