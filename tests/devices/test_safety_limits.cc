#include <catch2/catch.hpp>

#include "mock_devices.h"

using tb::StatusCode;

namespace {
tb::Pose At(double x, double y, double z) {
  tb::Pose X = tb::Pose::Identity();
  X.translation() = tb::Vec3(x, y, z);
  return X;
}
}  // namespace

TEST_CASE("SafetyLimits validation names the bad field", "[devices]") {
  tb::SafetyLimits l;
  CHECK_NOTHROW(l.ValidateOrThrow());
  l.max_wrist_force = 0;
  CHECK_THROWS_WITH(l.ValidateOrThrow(), Catch::Contains("max_wrist_force"));
  l = {};
  l.workspace = Eigen::AlignedBox3d(tb::Vec3(1, 1, 1), tb::Vec3(0, 0, 0));
  CHECK_THROWS_WITH(l.ValidateOrThrow(), Catch::Contains("workspace"));
}

TEST_CASE("end effector refuses setpoints outside the workspace or too fast, sending nothing", "[devices]") {
  tb::SafetyLimits lim;
  lim.max_linear_speed = 0.1;
  tb::testing::MockArm arm(lim);
  REQUIRE(arm.Configure().ok());
  REQUIRE(arm.WriteSetpoint(At(0, 0, 0)).code() == StatusCode::kNotActive);
  REQUIRE(arm.Activate().ok());
  // One period at 0.1 m/s allows 0.2 mm (+10% slack).
  CHECK(arm.WriteSetpoint(At(0.0002, 0, 0)).ok());
  const int sent = arm.setpoints;
  CHECK(arm.WriteSetpoint(At(0.0010, 0, 0)).code() == StatusCode::kLimitExceeded);
  CHECK(arm.WriteSetpoint(At(5.0, 0, 0)).code() == StatusCode::kLimitExceeded);
  tb::Pose nan = At(0, 0, 0);
  nan.translation().x() = std::nan("");
  CHECK(arm.WriteSetpoint(nan).code() == StatusCode::kInvalidArgument);
  CHECK(arm.setpoints == sent);
  CHECK(arm.X_.translation().x() == Approx(0.0002));
}

TEST_CASE("end effector refuses setpoint rotations faster than the limit", "[devices]") {
  tb::SafetyLimits lim;
  lim.max_angular_speed = 1.0;  // rad/s -> 2 mrad per period
  tb::testing::MockArm arm(lim);
  REQUIRE(arm.Configure().ok());
  REQUIRE(arm.Activate().ok());
  tb::Pose X = At(0, 0, 0);
  X.linear() = Eigen::AngleAxisd(0.0015, tb::Vec3::UnitZ()).toRotationMatrix();
  CHECK(arm.WriteSetpoint(X).ok());
  X.linear() = Eigen::AngleAxisd(0.02, tb::Vec3::UnitZ()).toRotationMatrix();
  CHECK(arm.WriteSetpoint(X).code() == StatusCode::kLimitExceeded);
}

TEST_CASE("gripper refuses force, speed and width outside limits", "[devices]") {
  tb::SafetyLimits lim;
  lim.max_grip_force = 30;
  lim.max_finger_speed = 0.1;
  tb::testing::MockGripper g(lim);
  REQUIRE(g.Configure().ok());
  CHECK(g.Command({0.05, 0.05, 10}).code() == StatusCode::kNotActive);
  REQUIRE(g.Activate().ok());
  CHECK(g.Command({0.05, 0.05, 10}).ok());
  CHECK(g.Command({0.05, 0.05, 31}).code() == StatusCode::kLimitExceeded);
  CHECK(g.Command({0.05, 0.11, 10}).code() == StatusCode::kLimitExceeded);
  CHECK(g.Command({0.12, 0.05, 10}).code() == StatusCode::kInvalidArgument);
  CHECK(g.Command({-0.01, 0.05, 10}).code() == StatusCode::kInvalidArgument);
  CHECK(g.Command({0.05, 0.0, 10}).code() == StatusCode::kInvalidArgument);
  CHECK(g.Command({0.05, 0.05, std::nan("")}).code() == StatusCode::kInvalidArgument);
  CHECK(g.cmd.force == 10);  // the last accepted command is still in force
}

TEST_CASE("several setpoints within one period share one period's speed allowance", "[devices]") {
  tb::SafetyLimits lim;
  lim.max_linear_speed = 0.1;  // 0.2 mm per 2 ms period, +10 %
  tb::testing::MockClock clock;
  tb::testing::MockArm arm(lim);
  arm.clock = &clock;
  REQUIRE(arm.Configure().ok());
  REQUIRE(arm.Activate().ok());
  // Ten 0.1 mm steps without the clock advancing: the third already exceeds 0.22 mm from the start.
  int accepted = 0;
  for (int i = 1; i <= 10; ++i) accepted += arm.WriteSetpoint(At(0.0001 * i, 0, 0)).ok();
  CHECK(accepted == 2);
  // Once time passes, motion at the limit is accepted again.
  REQUIRE(clock.SleepFor(0.002).ok());
  CHECK(arm.WriteSetpoint(At(0.0002 + 0.0002, 0, 0)).ok());
}

TEST_CASE("above the force limit only setpoints that back away are accepted", "[devices]") {
  tb::SafetyLimits lim;
  tb::testing::MockClock clock;
  tb::testing::MockArm arm(lim);
  arm.clock = &clock;
  arm.X_.translation() = tb::Vec3(0, 0, 0.3);
  arm.wall_z = 0.31;     // the arm is 1 cm into a wall below it...
  arm.stiffness = 5000;  // ...so the wall pushes up with 50 N (> 40 N)
  REQUIRE(arm.Configure().ok());
  REQUIRE(arm.Activate().ok());
  REQUIRE(clock.SleepFor(0.002).ok());
  CHECK(arm.WriteSetpoint(At(0, 0, 0.2999)).code() == StatusCode::kLimitExceeded);    // pushing further in
  CHECK(arm.WriteSetpoint(At(0.0001, 0, 0.3)).code() == StatusCode::kLimitExceeded);  // sideways
  CHECK(arm.WriteSetpoint(At(0, 0, 0.3001)).ok());                                    // backing out
}
