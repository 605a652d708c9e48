#include "devices/gripper.h"

#include <cmath>
#include <sstream>

namespace tb {

Status Gripper::Command(const GripperCommand& cmd) {
  if (Status s = RequireActive("gripper command"); !s.ok()) return s;
  if (!std::isfinite(cmd.width) || !std::isfinite(cmd.speed) || !std::isfinite(cmd.force)) {
    return {StatusCode::kInvalidArgument, name() + ": command has a non-finite field"};
  }
  const GripperInfo range = info();
  std::ostringstream why;
  if (cmd.width < range.min_width - 1e-9 || cmd.width > range.max_width + 1e-9) {
    why << "width " << cmd.width << " m outside the jaw range [" << range.min_width << ", " << range.max_width << "] m";
    return {StatusCode::kInvalidArgument, name() + ": " + why.str()};
  }
  if (!(cmd.speed > 0.0)) return {StatusCode::kInvalidArgument, name() + ": speed must be positive"};
  if (!(cmd.force > 0.0)) return {StatusCode::kInvalidArgument, name() + ": force must be positive"};
  const double max_speed = std::min(range.max_speed, limits_.max_finger_speed);
  if (cmd.speed > max_speed + 1e-12) {
    why << "speed " << cmd.speed << " m/s above the limit " << max_speed << " m/s";
    return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
  }
  const double max_force = std::min(range.max_force, limits_.max_grip_force);
  if (cmd.force > max_force + 1e-12) {
    why << "force " << cmd.force << " N above the limit " << max_force << " N";
    return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
  }
  return DoCommand(cmd);
}

Result<GripperState> Gripper::Read() {
  if (Status s = RequireActive("gripper read"); !s.ok()) return {s, {}};
  Result<GripperState> r = DoRead();
  if (r.ok() && !(std::isfinite(r.value.width) && std::isfinite(r.value.width_rate))) {
    return {Fault("gripper reported a non-finite width"), {}};
  }
  return r;
}

}  // namespace tb
