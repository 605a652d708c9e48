#include "devices/end_effector.h"

#include <sstream>

namespace tb {

Status EndEffector::on_activate() {
  Result<EndEffectorState> s = do_read();
  if (!s.ok()) return s.status;
  last_setpoint_ = s.value.X_WE;
  have_setpoint_ = true;
  return Status::Ok();
}

Status EndEffector::write_setpoint(const Pose& X_WE) {
  if (Status s = require_active("end-effector setpoint"); !s.ok()) return s;
  const Vec3 p = X_WE.translation();
  if (!p.allFinite() || !X_WE.linear().allFinite()) {
    return {StatusCode::kInvalidArgument, name() + ": setpoint is not finite"};
  }
  std::ostringstream why;
  if (!limits_.workspace.contains(p)) {
    why << "setpoint (" << p.x() << ", " << p.y() << ", " << p.z() << ") m outside the workspace ["
        << limits_.workspace.min().transpose() << "] .. [" << limits_.workspace.max().transpose() << "]";
    return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
  }
  if (have_setpoint_) {
    // Speed limits per control period; 10% slack so a trajectory planned at the limit passes.
    const double dt = period();
    const double dist = (p - last_setpoint_.translation()).norm();
    const double ang = AngleBetween(Quat(X_WE.linear()), Quat(last_setpoint_.linear()));
    if (dist > 1.1 * limits_.max_linear_speed * dt + 1e-9) {
      why << "setpoint step " << dist / dt << " m/s above the speed limit " << limits_.max_linear_speed;
      return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
    }
    if (ang > 1.1 * limits_.max_angular_speed * dt + 1e-9) {
      why << "setpoint rotation " << ang / dt << " rad/s above the limit " << limits_.max_angular_speed;
      return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
    }
  }
  Status s = do_write_setpoint(X_WE);
  if (s.ok()) {
    last_setpoint_ = X_WE;
    have_setpoint_ = true;
  }
  return s;
}

Result<EndEffectorState> EndEffector::read() {
  if (Status s = require_active("end-effector read"); !s.ok()) return {s, {}};
  Result<EndEffectorState> r = do_read();
  if (r.ok() && !(r.value.X_WE.translation().allFinite() && r.value.wrench.force.allFinite())) {
    return {fault("end effector reported a non-finite pose or wrench"), {}};
  }
  return r;
}

}  // namespace tb
