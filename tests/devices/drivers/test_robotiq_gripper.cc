// The Robotiq 2F-85-style gripper over Modbus RTU (devices/drivers/robotiq_gripper.h,
// docs/gripper_modbus.md), against a libmodbus server on a pty backed by a gripper model:
//   - the register codec round-trips every field; requests map widths, speeds and forces to bytes;
//   - activation, a close that stalls on an object at the model's object width (gOBJ 2), an open
//     that reaches the full stroke (gOBJ 3), through the device layer's GripperMoveAndWait;
//   - the device layer's safety limits refuse a request before anything is written on the line;
//   - a gripper fault code, a silent line and a lost line fault the device; a reconnect recovers.
// About 5 s of wall time.
#include <catch2/catch.hpp>

#include <filesystem>
#include <thread>

#include "devices/drivers/robotiq_gripper.h"
#include "devices/drivers/steady_clock.h"
#include "devices/motion.h"
#include "tests/devices/drivers/robotiq_emulator.h"
#include "tests/test_scratch.h"

using Catch::Matchers::Contains;

namespace {

std::string LinkPath(const char* name) {
  const std::filesystem::path dir = tb::testing::ScratchRoot() / "robotiq";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

tb::RobotiqConfig Config(const std::string& port) {
  tb::RobotiqConfig c;
  c.port = port;
  c.activation_timeout = 1.0;
  return c;
}

}  // namespace

TEST_CASE("the Robotiq register codec and request bytes", "[drivers][robotiq]") {
  tb::robotiq::Status s;
  s.gACT = true;
  s.gGTO = true;
  s.gSTA = 3;
  s.gOBJ = 2;
  s.gFLT = 0x0A;
  s.gPR = 200;
  s.gPO = 187;
  s.gCU = 42;
  uint16_t regs[3];
  tb::robotiq::EncodeStatus(s, regs);
  CHECK(regs[0] == 0xB900);  // 1011 1001: gOBJ 2, gSTA 3, gGTO, gACT
  const tb::robotiq::Status d = tb::robotiq::DecodeStatus(regs);
  CHECK(d.gACT);
  CHECK(d.gGTO);
  CHECK(d.gSTA == 3);
  CHECK(d.gOBJ == 2);
  CHECK(d.gFLT == 0x0A);
  CHECK(d.gPR == 200);
  CHECK(d.gPO == 187);
  CHECK(d.gCU == 42);

  tb::RobotiqGripper g(Config("/nonexistent"), tb::SafetyLimits{});
  CHECK(g.PositionRequest(0.085) == 0);          // open
  CHECK(g.PositionRequest(0.0) == 255);          // closed
  CHECK(g.PositionRequest(0.040) == 255 - 120);  // 40/85 of the stroke open: round(120.0)
  CHECK(g.SpeedRequest(0.020) == 0);
  CHECK(g.SpeedRequest(0.150) == 255);
  CHECK(g.ForceRequest(20.0) == 0);
  CHECK(g.ForceRequest(60.0) == 47);  // (60 − 20) / 215 · 255 = 47.4
}

TEST_CASE("the Modbus gripper driver against a pty gripper", "[drivers][robotiq]") {
  tb::testing::RobotiqEmulator emu(LinkPath("gripper0"));
  emu.Start();
  tb::SafetyLimits limits;  // max_grip_force 60 N, max_finger_speed 0.15 m/s
  tb::RobotiqGripper g(Config(emu.link()), limits);
  REQUIRE(g.Configure().ok());
  REQUIRE(g.Activate().ok());
  tb::SteadyClock clock(0.01);
  tb::Robot robot;
  robot.clock = &clock;
  robot.gripper = &g;

  SECTION("close onto an object stalls at its width; open reaches the stroke") {
    emu.object_width = 0.040;
    tb::GripResult r = tb::GripperMoveAndWait(robot, {0.0, 0.1, 40.0}, 3.0);
    REQUIRE(r.status.ok());
    CHECK(r.state.stalled);
    CHECK_FALSE(r.state.moving);
    CHECK(r.state.width == Approx(0.040).margin(0.0005));  // one position step is 0.33 mm
    CHECK(r.duration > 0.3);                               // 45 mm at 0.1 m/s
    emu.object_width = -1.0;
    r = tb::GripperMoveAndWait(robot, {0.085, 0.15, 40.0}, 3.0);
    REQUIRE(r.status.ok());
    CHECK_FALSE(r.state.stalled);
    CHECK(r.state.width == Approx(0.085).margin(1e-9));
    CHECK(r.state.target_width == Approx(0.085).margin(1e-9));
  }
  SECTION("the safety limits refuse before anything reaches the line") {
    const int before = emu.writes;
    CHECK(g.Command({0.02, 0.05, 100.0}).code() == tb::StatusCode::kLimitExceeded);  // > 60 N
    CHECK(g.Command({0.02, 0.5, 20.0}).code() == tb::StatusCode::kLimitExceeded);    // > 0.15 m/s
    CHECK(g.Command({0.2, 0.05, 20.0}).code() == tb::StatusCode::kInvalidArgument);  // beyond the stroke
    CHECK(emu.writes == before);
    CHECK(g.Command({0.02, 0.05, 20.0}).ok());
    CHECK(emu.writes == before + 1);
  }
  SECTION("a gripper fault code faults the device; a reconnect after clearing it recovers") {
    emu.fault_code = 0x0A;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    tb::Result<tb::GripperState> r = g.Read();
    CHECK(r.status.code() == tb::StatusCode::kFault);
    CHECK_THAT(r.status.message(), Contains("gFLT = 10"));
    CHECK(g.state() == tb::LifecycleState::kError);
    emu.fault_code = 0;
    REQUIRE(g.Recover().ok());
    REQUIRE(g.Configure().ok());
    REQUIRE(g.Activate().ok());
    CHECK(g.Read().ok());
  }
  SECTION("a silent line faults after max_failures transactions, in bounded time") {
    emu.silent = true;
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(g.Read().status.code() == tb::StatusCode::kUnavailable);
    CHECK(g.Read().status.code() == tb::StatusCode::kUnavailable);
    const tb::Result<tb::GripperState> r = g.Read();
    CHECK(r.status.code() == tb::StatusCode::kFault);
    CHECK_THAT(r.status.message(), Contains("line lost"));
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 1.5);
  }
  SECTION("a lost line faults; a new line on the same path reconnects") {
    emu.Disconnect();
    tb::Status last;
    for (int k = 0; k < 5 && g.state() != tb::LifecycleState::kError; ++k) last = g.Read().status;
    CHECK(g.state() == tb::LifecycleState::kError);
    emu.Start();
    REQUIRE(g.Recover().ok());
    REQUIRE(g.Configure().ok());
    REQUIRE(g.Activate().ok());
    CHECK(g.Read().ok());
  }
  g.Shutdown();
}

TEST_CASE("the Modbus gripper refuses a missing port, naming it", "[drivers][robotiq]") {
  tb::RobotiqGripper g(Config(LinkPath("no_such_gripper")), tb::SafetyLimits{});
  const tb::Status s = g.Configure();
  CHECK(s.code() == tb::StatusCode::kInvalidArgument);
  CHECK_THAT(s.message(), Contains("no_such_gripper"));
}
