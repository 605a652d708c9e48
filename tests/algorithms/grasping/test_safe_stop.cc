// Safe stop (algorithms/grasping/grasp_execution.h, devices/motion.h): a device that faults during a
// grasp (a NaN reading, a stalled stream, a lost line) stops the motion at once (no setpoint and no
// gripper command after the fault), and the trial's outcome is hardware_fault, a trial without a
// verdict, never a grasp outcome. On ideal mock devices, no simulator.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "algorithms/grasping/grasp_execution.h"
#include "tests/devices/mock_devices.h"

using Catch::Matchers::Contains;

namespace {

// Tips that feel 1 N each while the jaws bear on the object (else nothing) until `fail_at` (s of
// device time), then fail as `mode` says.
class FailingTactile : public tb::FingertipSensor {
 public:
  enum class Mode { kNone, kNaN, kStall };
  FailingTactile(const tb::Clock* clock, const tb::testing::MockArm* arm, const tb::testing::MockGripper* gripper)
      : tb::FingertipSensor("failing_tactile"), clock_(clock), arm_(arm), gripper_(gripper) {}
  std::vector<tb::TipInfo> tips() const override { return {{"left"}, {"right"}}; }
  Mode mode = Mode::kNone;
  double fail_at = 1e9;
  int setpoints_at_fault = -1;  // the arm's setpoint count when the fault was reported

 protected:
  tb::Result<tb::TactileFrame> DoRead() override {
    tb::TactileFrame f;
    f.stamp = clock_->now();
    f.tips.assign(2, tb::QuadrantReading{});
    f.outer = {0.0, 0.0};
    if (gripper_->width <= gripper_->object_width + 1e-9) f.tips[0].q[0] = f.tips[1].q[0] = 1.0;
    if (mode != Mode::kNone && clock_->now() >= fail_at) {
      if (setpoints_at_fault < 0) setpoints_at_fault = arm_->setpoints;
      if (mode == Mode::kStall) return {Fault("watchdog: no valid frame for 0.4 s"), {}};
      f.tips[1].q[2] = std::numeric_limits<double>::quiet_NaN();
    }
    return {tb::Status::Ok(), f};
  }

 private:
  const tb::Clock* clock_;
  const tb::testing::MockArm* arm_;
  const tb::testing::MockGripper* gripper_;
};

// A gripper whose line goes away at `lose_at` s.
class LosingGripper : public tb::testing::MockGripper {
 public:
  explicit LosingGripper(const tb::Clock* clock) : clock_(clock) {}
  double lose_at = 1e9;
  int commands = 0, commands_at_fault = -1;

 protected:
  tb::Status DoCommand(const tb::GripperCommand& c) override {
    ++commands;
    return MockGripper::DoCommand(c);
  }
  tb::Result<tb::GripperState> DoRead() override {
    if (clock_->now() >= lose_at) {
      if (commands_at_fault < 0) commands_at_fault = commands;
      return {Fault("/dev/ttyUSB0: 3 failed Modbus transactions in a row: line lost"), {}};
    }
    return MockGripper::DoRead();
  }

 private:
  const tb::Clock* clock_;
};

struct Rig {
  tb::testing::MockClock clock;
  tb::testing::MockArm arm;
  LosingGripper gripper{&clock};
  FailingTactile tactile{&clock, &arm, &gripper};
  tb::Robot robot;
  Rig() {
    arm.X_.translation() = tb::Vec3(0, 0, 0.5);
    arm.clock = &clock;
    gripper.object_width = 0.03;
    for (tb::Component* c : std::initializer_list<tb::Component*>{&arm, &gripper, &tactile}) {
      REQUIRE(c->Configure().ok());
      REQUIRE(c->Activate().ok());
    }
    clock.on_tick = [this](double dt) { gripper.Tick(dt); };
    robot.clock = &clock;
    robot.arm = &arm;
    robot.gripper = &gripper;
    robot.tactile = &tactile;
  }
};

tb::GraspPlan TopGrasp() {
  tb::GraspPlan p;
  REQUIRE(tb::MakeToolPose(tb::Vec3(0, 0, 0.2), tb::Vec3(0, 0, -1), tb::Vec3(0, 1, 0), &p.X_WE));
  p.opening = 0.08;
  return p;
}

tb::ExecutionParams Quick() {
  tb::ExecutionParams p;
  p.hold_time = 0.3;
  p.lift_height = 0.05;
  p.transfer_height = 0.0;
  return p;
}

}  // namespace

TEST_CASE("without a fault the mock grasp succeeds (the reference for the fault cases)", "[grasping][safe_stop]") {
  Rig r;
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, TopGrasp(), Quick());
  CHECK(log.outcome == tb::Outcome::kSuccess);
  CHECK(r.clock.now() > 2.0);  // the whole grasp ran: transfer, approach, close, lift, hold
}

TEST_CASE("a NaN fingertip reading faults the sensor and stops the grasp: hardware_fault", "[grasping][safe_stop]") {
  Rig r;
  r.tactile.mode = FailingTactile::Mode::kNaN;
  r.tactile.fail_at = 0.5;
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, TopGrasp(), Quick());
  CHECK(log.outcome == tb::Outcome::kHardwareFault);
  CHECK_FALSE(tb::HasVerdict(log.outcome));
  CHECK_THAT(log.detail, Contains("invalid"));
  CHECK(r.tactile.state() == tb::LifecycleState::kError);
  REQUIRE(r.tactile.setpoints_at_fault >= 0);
  CHECK(r.arm.setpoints == r.tactile.setpoints_at_fault);  // not one setpoint after the fault
  CHECK(r.clock.now() < 0.5 + 0.01);
}

TEST_CASE("a stalled tactile stream (its watchdog) stops the grasp: hardware_fault", "[grasping][safe_stop]") {
  Rig r;
  r.tactile.mode = FailingTactile::Mode::kStall;
  r.tactile.fail_at = 0.8;
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, TopGrasp(), Quick());
  CHECK(log.outcome == tb::Outcome::kHardwareFault);
  CHECK(log.stop_reason == "fault");
  CHECK_THAT(log.detail, Contains("watchdog"));
  CHECK(r.arm.setpoints == r.tactile.setpoints_at_fault);
}

TEST_CASE("a gripper line lost while closing stops the grasp: hardware_fault, no lift", "[grasping][safe_stop]") {
  Rig r;
  // The line goes as soon as the close command (the second, after the pre-shape) has gone out.
  r.clock.on_tick = [&r](double dt) {
    r.gripper.Tick(dt);
    if (r.gripper.commands >= 2 && r.gripper.lose_at > 1e8) r.gripper.lose_at = r.clock.now();
  };
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, TopGrasp(), Quick());
  CHECK(log.outcome == tb::Outcome::kHardwareFault);
  CHECK_THAT(log.detail, Contains("line lost"));
  CHECK(r.gripper.state() == tb::LifecycleState::kError);
  CHECK(r.gripper.commands == r.gripper.commands_at_fault);       // no command after the fault
  CHECK(r.arm.X_.translation().z() == Approx(0.2).margin(1e-3));  // still at the grasp pose: no lift
}

TEST_CASE("a non-finite TCP pose faults the arm and stops the grasp: hardware_fault", "[grasping][safe_stop]") {
  Rig r;
  r.clock.on_tick = [&r](double dt) {
    r.gripper.Tick(dt);
    if (r.clock.now() > 0.3) r.arm.X_.translation().x() = std::numeric_limits<double>::quiet_NaN();
  };
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, TopGrasp(), Quick());
  CHECK(log.outcome == tb::Outcome::kHardwareFault);
  CHECK(r.arm.state() == tb::LifecycleState::kError);
}
