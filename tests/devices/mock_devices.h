// Ideal in-memory devices for testing the device-layer contracts without any simulator:
// the arm tracks setpoints exactly, a virtual wall at z = wall_z pushes back with stiffness k,
// the gripper moves at the commanded speed and stops on a virtual object of width object_width.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "devices/robot.h"

namespace tb::testing {

class MockClock : public Clock {
 public:
  Timestamp now() const override { return t_; }
  Status SleepFor(double s) override {
    const int n = std::max(1, static_cast<int>(std::lround(s / dt_)));
    for (int i = 0; i < n; ++i) {
      t_ += dt_;
      if (on_tick) on_tick(dt_);
    }
    return Status::Ok();
  }
  double period() const override { return dt_; }
  std::function<void(double)> on_tick;

 private:
  double t_ = 0.0, dt_ = 0.002;
};

class MockArm : public EndEffector {
 public:
  explicit MockArm(SafetyLimits lim = {}) : EndEffector("mock_arm", std::move(lim)) { X_.setIdentity(); }
  double period() const override { return 0.002; }
  double wall_z = -1e9;     // contact plane, m
  double stiffness = 5000;  // N/m
  Pose X_;
  int setpoints = 0;
  double max_step = 0.0;         // largest setpoint step seen, m
  const Clock* clock = nullptr;  // device time for the readings (0 without)

 protected:
  Status DoWriteSetpoint(const Pose& X) override {
    max_step = std::max(max_step, (X.translation() - X_.translation()).norm());
    X_ = X;
    ++setpoints;
    return Status::Ok();
  }
  Result<EndEffectorState> DoRead() override {
    EndEffectorState s;
    s.stamp = clock != nullptr ? clock->now() : 0.0;
    s.X_WE = X_;
    s.setpoint = X_;
    const double pen = wall_z - X_.translation().z();
    if (pen > 0) s.wrench.force = Vec3(0, 0, stiffness * pen);
    return {Status::Ok(), s};
  }
};

class MockGripper : public Gripper {
 public:
  explicit MockGripper(SafetyLimits lim = {}) : Gripper("mock_gripper", std::move(lim)) {}
  GripperInfo info() const override { return {0.0, 0.1, 60.0, 0.15}; }
  double width = 0.05, object_width = 0.0;
  GripperCommand cmd{0.05, 0.05, 20};
  void Tick(double dt) {
    const double step = cmd.speed * dt;
    double next = std::abs(cmd.width - width) <= step ? cmd.width : width + (cmd.width > width ? step : -step);
    if (object_width > 0 && next < object_width && width >= object_width) next = object_width;
    moving_ = next != width;
    width = next;
  }

 protected:
  Status DoCommand(const GripperCommand& c) override {
    cmd = c;
    moving_ = true;
    return Status::Ok();
  }
  Result<GripperState> DoRead() override {
    GripperState s;
    s.width = width;
    s.target_width = cmd.width;
    s.moving = moving_;
    s.stalled = !moving_ && std::abs(width - cmd.width) > 0.002;
    return {Status::Ok(), s};
  }

 private:
  bool moving_ = false;
};

}  // namespace tb::testing
