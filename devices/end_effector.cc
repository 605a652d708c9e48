#include "devices/end_effector.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tb {

bool IsRotation(const Eigen::Matrix3d& R, double tol) {
  return R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < tol &&
         std::abs(R.determinant() - 1.0) < tol;
}

Status EndEffector::OnActivate() {
  // Continue from the setpoint the driver holds (not the measured pose, which may lag it under load).
  Result<EndEffectorState> s = DoRead();
  if (!s.ok()) return s.status;
  last_setpoint_ = base_ = s.value.setpoint;
  last_stamp_ = base_stamp_ = s.value.stamp;
  have_setpoint_ = true;
  return Status::Ok();
}

Status EndEffector::WriteSetpoint(const Pose& X_WE) {
  if (Status s = RequireActive("end-effector setpoint"); !s.ok()) return s;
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
  if (!IsRotation(X_WE.linear())) {
    return {StatusCode::kInvalidArgument, name() + ": setpoint rotation is not orthonormal"};
  }
  Result<EndEffectorState> now = DoRead();
  if (!now.ok()) return now.status;
  if (have_setpoint_) {
    // Speed limits against device time: a new period starts from the last accepted setpoint; writes
    // within one period share its allowance. 10% slack so a trajectory planned at the limit passes.
    const double dt = period();
    if (now.value.stamp - last_stamp_ >= 0.5 * dt) {
      base_ = last_setpoint_;
      base_stamp_ = last_stamp_;
    }
    const double elapsed = std::max(dt, now.value.stamp - base_stamp_);
    const double dist = (p - base_.translation()).norm();
    const double ang = AngleBetween(Quat(X_WE.linear()), Quat(base_.linear()));
    if (dist > 1.1 * limits_.max_linear_speed * elapsed + 1e-9) {
      why << "setpoint moves at " << dist / elapsed << " m/s, above the speed limit " << limits_.max_linear_speed;
      return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
    }
    if (ang > 1.1 * limits_.max_angular_speed * elapsed + 1e-9) {
      why << "setpoint rotates at " << ang / elapsed << " rad/s, above the limit " << limits_.max_angular_speed;
      return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
    }
    // Above the force limit only a retreat (a step along the contact force) is allowed.
    const Vec3 f = now.value.wrench.force;
    if (f.norm() > limits_.max_wrist_force && (p - last_setpoint_.translation()).dot(f) <= 0.0) {
      why << "contact force " << f.norm() << " N above the safety limit " << limits_.max_wrist_force
          << " N; only moves that back away are accepted";
      return {StatusCode::kLimitExceeded, name() + ": " + why.str()};
    }
  }
  Status s = DoWriteSetpoint(X_WE);
  if (s.ok()) {
    last_setpoint_ = X_WE;
    last_stamp_ = now.value.stamp;
    have_setpoint_ = true;
  }
  return s;
}

Result<EndEffectorState> EndEffector::Read() {
  if (Status s = RequireActive("end-effector read"); !s.ok()) return {s, {}};
  Result<EndEffectorState> r = DoRead();
  if (r.ok() && !(r.value.X_WE.translation().allFinite() && r.value.wrench.force.allFinite())) {
    return {Fault("end effector reported a non-finite pose or wrench"), {}};
  }
  return r;
}

}  // namespace tb
