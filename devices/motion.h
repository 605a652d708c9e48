// Motion routines built only on the device interfaces, so they behave the same on every driver.
// Each blocks, advancing the shared Clock, and reports why it stopped.
#pragma once

#include "devices/robot.h"

namespace tb {

enum class MoveStop {
  kReached,      // the target was reached (within tolerance)
  kForce,        // wrist contact force exceeded the guard's threshold
  kTouch,        // a fingertip or finger-side reading exceeded the guard's threshold
  kSafetyLimit,  // a safety limit was hit (force above SafetyLimits::max_wrist_force, workspace)
  kTimeout,      // the TCP did not settle on the target in time
  kFault,        // a device fault (e.g. the simulation diverged)
};
const char* ToString(MoveStop stop);

struct Guard {
  double max_force = 5.0;  // N; stop when |contact force| exceeds this. <= 0 disables
  double max_touch = 0.5;  // N; stop when any tip's force or outer touch exceeds. <= 0 disables
  // Raw tip readings → newtons (fingertip_sensor.h); null: the tips report newtons (quadrant sum).
  const TouchReadout* readout = nullptr;
  double settle_timeout = 1.0;  // s after the setpoint arrives to settle within tolerance
  double tolerance = 0.002;     // m, position tolerance for kReached
};

struct MoveResult {
  MoveStop stop = MoveStop::kReached;
  Status status;                 // non-ok for kSafetyLimit/kFault
  Pose X_WE = Pose::Identity();  // measured pose when stopped
  double travelled = 0.0;        // m, along the commanded line
  double peak_force = 0.0;       // N, largest contact force seen
  double duration = 0.0;         // s
};

// Straight-line TCP motion (position linear, orientation slerp) at `speed` m/s, with trapezoidal
// velocity, guarded as `guard` says; the safety limit on wrist force always applies, except to a
// move that backs away from the contact. A non-finite or non-rotation target is refused.
MoveResult MoveLinear(Robot& robot, const Pose& target, double speed, const Guard& guard);

struct GripResult {
  Status status;
  GripperState state;  // when it stopped
  double duration = 0.0;
};

// Commands the gripper and waits until the jaws stop moving (or `timeout` s pass).
GripResult GripperMoveAndWait(Robot& robot, const GripperCommand& cmd, double timeout = 3.0);

// Holds still for `seconds`, keeping the current setpoint; fails on a device fault, and with
// kLimitExceeded as soon as the contact force exceeds the safety limit.
Status Wait(Robot& robot, double seconds);

}  // namespace tb
