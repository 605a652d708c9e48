#include <catch2/catch.hpp>

#include "devices/motion.h"
#include "mock_devices.h"

using Catch::Matchers::WithinAbs;

namespace {

struct Rig {
  tb::testing::MockClock clock;
  tb::testing::MockArm arm;
  tb::testing::MockGripper gripper;
  tb::Robot robot;
  Rig() {
    arm.X_.translation() = tb::Vec3(0, 0, 0.5);
    arm.clock = &clock;
    REQUIRE(arm.Configure().ok());
    REQUIRE(arm.Activate().ok());
    REQUIRE(gripper.Configure().ok());
    REQUIRE(gripper.Activate().ok());
    clock.on_tick = [this](double dt) { gripper.Tick(dt); };
    robot.clock = &clock;
    robot.arm = &arm;
    robot.gripper = &gripper;
  }
};

tb::Pose At(double x, double y, double z) {
  tb::Pose X = tb::Pose::Identity();
  X.translation() = tb::Vec3(x, y, z);
  return X;
}

}  // namespace

TEST_CASE("MoveLinear reaches the target at the requested speed", "[devices]") {
  Rig r;
  const double speed = 0.1, dist = 0.2;
  const tb::MoveResult m = tb::MoveLinear(r.robot, At(dist, 0, 0.5), speed, tb::Guard{});
  CHECK(m.stop == tb::MoveStop::kReached);
  CHECK_THAT(m.X_WE.translation().x(), WithinAbs(dist, 1e-9));
  CHECK_THAT(m.travelled, WithinAbs(dist, 1e-9));
  // Trapezoid: duration = dist/speed + ramp time (0.1 s), to one period.
  CHECK_THAT(m.duration, WithinAbs(dist / speed + 0.1, 0.0021));
  // Never faster than requested in any period.
  CHECK(r.arm.max_step <= speed * r.clock.period() + 1e-12);
}

TEST_CASE("MoveLinear stops on the force guard and reports it", "[devices]") {
  Rig r;
  r.arm.wall_z = 0.45;  // a surface 5 cm below
  tb::Guard g;
  g.max_force = 5.0;  // N: reached after 1 mm of penetration at 5000 N/m
  const tb::MoveResult m = tb::MoveLinear(r.robot, At(0, 0, 0.3), 0.05, g);
  CHECK(m.stop == tb::MoveStop::kForce);
  CHECK(m.peak_force > 5.0);
  // Stops within one period of crossing the threshold (0.1 mm per period at 5 cm/s).
  CHECK_THAT(m.X_WE.translation().z(), WithinAbs(0.45 - 5.0 / 5000.0, 1e-4));
  CHECK_THAT(m.travelled, WithinAbs(0.051, 1e-4));
}

TEST_CASE("the safety force limit applies even with the guard disabled", "[devices]") {
  Rig r;
  r.arm.wall_z = 0.45;
  tb::Guard g;
  g.max_force = 0.0;  // disabled
  const tb::MoveResult m = tb::MoveLinear(r.robot, At(0, 0, 0.3), 0.05, g);
  CHECK(m.stop == tb::MoveStop::kSafetyLimit);
  CHECK(m.status.code() == tb::StatusCode::kLimitExceeded);
  CHECK(m.peak_force > r.arm.limits().max_wrist_force);
  CHECK(m.peak_force < r.arm.limits().max_wrist_force + 5000 * 0.05 * 0.002 + 1e-9);
}

TEST_CASE("MoveLinear refuses targets outside the workspace and speeds above the limit", "[devices]") {
  Rig r;
  CHECK(tb::MoveLinear(r.robot, At(3, 0, 0), 0.1, {}).stop == tb::MoveStop::kSafetyLimit);
  CHECK(tb::MoveLinear(r.robot, At(0.1, 0, 0.5), 10.0, {}).stop == tb::MoveStop::kSafetyLimit);
  CHECK(r.arm.setpoints == 0);
}

TEST_CASE("GripperMoveAndWait returns the width where an object stops the jaws", "[devices]") {
  Rig r;
  r.gripper.object_width = 0.03;
  const tb::GripResult g = tb::GripperMoveAndWait(r.robot, {0.0, 0.05, 20});
  REQUIRE(g.status.ok());
  CHECK_THAT(g.state.width, WithinAbs(0.03, 1e-12));
  CHECK(g.state.stalled);
  // From 50 mm to 30 mm at 50 mm/s: 0.4 s, plus a few periods to see it stop.
  CHECK_THAT(g.duration, WithinAbs(0.4, 0.02));
}

TEST_CASE("Wait stops with kLimitExceeded when the contact force passes the safety limit", "[devices]") {
  Rig r;
  r.arm.wall_z = 0.5 + 0.01;  // already 1 cm into a stiff wall: 50 N > 40 N
  const tb::Status s = tb::Wait(r.robot, 1.0);
  CHECK(s.code() == tb::StatusCode::kLimitExceeded);
  CHECK(r.clock.now() < 0.01);  // after the first period, not after a second
}

TEST_CASE("MoveLinear may back away from a contact above the safety limit", "[devices]") {
  Rig r;
  r.arm.wall_z = 0.5 + 0.01;
  CHECK(tb::MoveLinear(r.robot, At(0, 0, 0.4), 0.05, tb::Guard{}).stop == tb::MoveStop::kSafetyLimit);
  tb::Guard no_guard;
  no_guard.max_force = 0;  // the caller's guard off: only the safety limit remains
  const tb::MoveResult up = tb::MoveLinear(r.robot, At(0, 0, 0.6), 0.05, no_guard);
  CHECK(up.stop == tb::MoveStop::kReached);
}

TEST_CASE("MoveLinear refuses a target whose rotation is not a rotation", "[devices]") {
  Rig r;
  tb::Pose bad = At(0.1, 0, 0.5);
  bad.linear() *= 2.0;
  const tb::MoveResult m = tb::MoveLinear(r.robot, bad, 0.05, tb::Guard{});
  CHECK(m.stop == tb::MoveStop::kSafetyLimit);
  CHECK(m.status.code() == tb::StatusCode::kInvalidArgument);
  CHECK(r.arm.setpoints == 0);
}
