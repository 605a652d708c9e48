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

#include "algorithms/grasping/execution_params.h"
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
