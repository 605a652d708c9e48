// The end effector (TCP) of the arm: read its pose and the contact wrench; stream pose setpoints.
// Contract: write_setpoint() is called once per Clock::period() by a motion routine (see
// devices/motion.h); the driver's low-level controller tracks it. The base class rejects, with
// kLimitExceeded and without sending, any setpoint outside the workspace or further from the previous
// setpoint than the speed limits allow in one period. read() returns the measured TCP pose and the
// tool-weight-compensated wrench at the wrist (as a wrist F/T sensor with tool compensation gives).
#pragma once

#include "devices/lifecycle.h"
#include "devices/safety_limits.h"
#include "devices/types.h"

namespace tb {

struct EndEffectorState {
  Timestamp stamp = 0.0;
  Pose X_WE = Pose::Identity();   // measured TCP pose
  Pose setpoint = Pose::Identity();
  Wrench wrench;                  // contact wrench on the tool, world frame
};

class EndEffector : public Component {
 public:
  EndEffector(std::string name, SafetyLimits limits) : Component(std::move(name)), limits_(limits) {}

  Status write_setpoint(const Pose& X_WE);
  Result<EndEffectorState> read();
  const SafetyLimits& limits() const { return limits_; }
  // Control period in seconds, for the per-setpoint speed check.
  virtual double period() const = 0;

 protected:
  virtual Status do_write_setpoint(const Pose& X_WE) = 0;
  virtual Result<EndEffectorState> do_read() = 0;
  // Called on activate: the first setpoint is checked against the measured pose.
  Status on_activate() override;

 private:
  SafetyLimits limits_;
  Pose last_setpoint_ = Pose::Identity();
  bool have_setpoint_ = false;
};

}  // namespace tb
