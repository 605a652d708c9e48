// Parallel-jaw gripper: command an opening width with a speed and a grip-force limit, read the width.
// Contract: Command() returns at once (like a gripper's firmware interface); the motion completes in
// the background as the clock advances. Read() reports the measured width between the pads, its
// rate, whether the jaws are still moving, and whether they stalled against something before
// reaching the target (the classic "object detected" flag). Widths in m, forces in N.
#pragma once

#include "devices/lifecycle.h"
#include "devices/safety_limits.h"
#include "devices/types.h"

namespace tb {

struct GripperCommand {
  double width = 0.0;   // m, target distance between the pads
  double speed = 0.05;  // m/s, width rate
  double force = 20.0;  // N, per-jaw force limit
};

struct GripperState {
  Timestamp stamp = 0.0;
  double width = 0.0;         // m, measured distance between the pads
  double width_rate = 0.0;    // m/s
  double target_width = 0.0;  // m, last accepted target
  bool moving = false;        // the width is still changing
  bool stalled = false;       // stopped before the target: something is between (or against) the jaws
};

struct GripperInfo {
  double min_width = 0.0;   // m
  double max_width = 0.1;   // m
  double max_force = 60.0;  // N, hardware maximum per jaw
  double max_speed = 0.15;  // m/s
};

class Gripper : public Component {
 public:
  Gripper(std::string name, SafetyLimits limits) : Component(std::move(name)), limits_(std::move(limits)) {}

  // Validates against the device range and the safety limits; nothing is sent on failure.
  Status Command(const GripperCommand& cmd);
  Result<GripperState> Read();
  virtual GripperInfo info() const = 0;
  const SafetyLimits& limits() const { return limits_; }

 protected:
  virtual Status DoCommand(const GripperCommand& cmd) = 0;
  virtual Result<GripperState> DoRead() = 0;

 private:
  SafetyLimits limits_;
};

}  // namespace tb
