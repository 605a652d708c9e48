// The end effector (TCP) of the arm: read its pose and the contact wrench; stream pose setpoints.
// Contract: WriteSetpoint() is called once per Clock::period() by a motion routine (see
// devices/motion.h); the driver's low-level controller tracks it. The base class rejects, without
// sending: a non-finite setpoint or one whose rotation is not orthonormal (kInvalidArgument); a
// setpoint outside the workspace; one that moves faster than the speed limits allow for the device
// time elapsed since the last accepted setpoint (several writes within one period share one period's
// allowance); and, while the measured contact force exceeds max_wrist_force, any setpoint that does
// not back away from it (kLimitExceeded). Read() returns the measured TCP pose and the
// tool-weight-compensated wrench at the wrist (as a wrist F/T sensor with tool compensation gives).
#pragma once

#include "devices/lifecycle.h"
#include "devices/safety_limits.h"
#include "devices/types.h"

namespace tb {

struct EndEffectorState {
  Timestamp stamp = 0.0;
  Pose X_WE = Pose::Identity();  // measured TCP pose
  Pose setpoint = Pose::Identity();
  Wrench wrench;  // contact wrench on the tool, world frame
};

class EndEffector : public Component {
 public:
  EndEffector(std::string name, SafetyLimits limits) : Component(std::move(name)), limits_(std::move(limits)) {}

  Status WriteSetpoint(const Pose& X_WE);
  Result<EndEffectorState> Read();
  const SafetyLimits& limits() const { return limits_; }
  // Control period in seconds, for the per-setpoint speed check.
  virtual double period() const = 0;

 protected:
  virtual Status DoWriteSetpoint(const Pose& X_WE) = 0;
  virtual Result<EndEffectorState> DoRead() = 0;
  // Called on activate: the first setpoint is checked against the measured pose.
  Status OnActivate() override;

 private:
  SafetyLimits limits_;
  Pose last_setpoint_ = Pose::Identity();  // last accepted setpoint
  Timestamp last_stamp_ = 0.0;             // device time it was accepted
  Pose base_ = Pose::Identity();           // setpoint in force at the start of the current period
  Timestamp base_stamp_ = 0.0;
  bool have_setpoint_ = false;
};

// True if R is a rotation matrix (orthonormal, det +1) to within `tol`.
bool IsRotation(const Eigen::Matrix3d& R, double tol = 1e-6);

}  // namespace tb
