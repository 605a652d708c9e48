// The tactile board (devices/drivers/tactile_board_protocol.h, tactile_board.h,
// docs/tactile_board.md):
//   - the CRC is CRC-16/CCITT-FALSE (its catalogue check value); frames survive a round trip, byte
//     by byte; a bad CRC, dropped bytes or garbage cost only the frames they hit;
//   - the serial driver against a pty board playing the simulation's FSR model: its readings are
//     frames the board sent, intact, with the board's time; dropped bytes, a bad CRC and a sequence
//     gap are counted and the stream goes on; a stalled stream trips the watchdog (fault); a lost
//     line faults; a reconnect (recover, configure, activate) brings it back; a wrong tip count or
//     an implausible count faults; a missing port fails Configure() naming it;
//   - a guarded move reading the board stops (MoveStop::kFault) when the board stalls.
// About 10 s of wall time (the board streams at the FSR model's 10 Hz).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "devices/drivers/steady_clock.h"
#include "devices/drivers/tactile_board.h"
#include "devices/drivers/tactile_board_protocol.h"
#include "devices/motion.h"
#include "tests/devices/drivers/tactile_board_emulator.h"
#include "tests/devices/mock_devices.h"
#include "tests/test_scratch.h"

using Catch::Matchers::Contains;
namespace tbp = tb::tactile_board;

namespace {

tbp::BoardFrame Sample(uint16_t seq) {
  tbp::BoardFrame f;
  f.seq = seq;
  f.time_us = 100000u * seq;
  f.tips = {{{1, 2, 3, 1023}}, {{400, 0, 65535, 7}}};
  f.outer = {12};
  return f;
}

void Sleep(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

std::string LinkPath(const char* name) {
  const std::filesystem::path dir = tb::testing::ScratchRoot() / "tactile_board";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Waits up to `limit` s for pred().
template <class P>
bool WaitFor(P pred, double limit) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    Sleep(0.01);
  }
  return pred();
}

}  // namespace

TEST_CASE("the tactile board protocol: CRC, round trip and resynchronisation", "[drivers][tactile_board]") {
  const char* check = "123456789";
  CHECK(tbp::Crc16(reinterpret_cast<const uint8_t*>(check), 9) == 0x29B1);  // CRC-16/CCITT-FALSE check value

  // The worked example of docs/tactile_board.md, byte for byte.
  tbp::BoardFrame ex;
  ex.seq = 1;
  ex.time_us = 100000;
  ex.tips = {{{10, 20, 30, 40}}, {{0, 0, 0, 1023}}};
  const std::vector<uint8_t> ex_bytes = {0xA5, 0x5A, 0x18, 0x01, 0x00, 0xA0, 0x86, 0x01, 0x00, 0x02,
                                         0x00, 0x0A, 0x00, 0x14, 0x00, 0x1E, 0x00, 0x28, 0x00, 0x00,
                                         0x00, 0x00, 0x00, 0x00, 0x00, 0xFF, 0x03, 0x14, 0x55};
  CHECK(tbp::Encode(ex) == ex_bytes);

  std::vector<uint8_t> stream;
  for (uint16_t s = 0; s < 5; ++s) {
    const std::vector<uint8_t> b = tbp::Encode(Sample(s));
    CHECK(b.size() == 3 + 8 + 16 + 2 + 2);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  // Garbage (including a false sync) before, a bad CRC on frame 1, three bytes lost from frame 3.
  const size_t frame = stream.size() / 5;
  stream[frame + frame - 1] ^= 0xFF;
  stream.erase(stream.begin() + 3 * frame + 10, stream.begin() + 3 * frame + 13);
  const std::vector<uint8_t> junk = {0x00, 0xA5, 0x13, 0xA5};
  stream.insert(stream.begin(), junk.begin(), junk.end());

  tbp::Parser p;
  std::vector<tbp::BoardFrame> out;
  for (uint8_t byte : stream) p.Feed(&byte, 1, &out);  // byte by byte, as a slow line delivers them
  REQUIRE(out.size() == 3);
  CHECK(out[0].seq == 0);
  CHECK(out[1].seq == 2);
  CHECK(out[2].seq == 4);
  CHECK(out[2].time_us == 400000u);
  CHECK(out[2].tips == Sample(4).tips);
  CHECK(out[2].outer == Sample(4).outer);
  CHECK(p.stats().frames == 3);
  CHECK(p.stats().crc_errors + p.stats().malformed >= 2);
  CHECK(p.stats().skipped_bytes >= junk.size());
}

TEST_CASE("the serial tactile board driver against a pty board", "[drivers][tactile_board]") {
  tb::testing::TactileBoardEmulator board(LinkPath("board0"));
  board.Start();
  tb::TactileBoardConfig cfg;
  cfg.port = board.link();
  tb::SerialTactileBoard dev(cfg);
  REQUIRE(dev.Configure().ok());
  REQUIRE(dev.Activate().ok());
  REQUIRE(dev.tips().size() == 2);
  CHECK(dev.tips()[0].unit == "counts");

  // Readings are frames the board sent intact; the board time advances by its period.
  Sleep(1.2);
  tb::Result<tb::TactileFrame> r = dev.Read();
  REQUIRE(r.ok());
  const std::vector<tb::testing::TactileBoardEmulator::Sent> sent = board.sent();
  REQUIRE(sent.size() >= 8);
  bool matched = false;
  for (const auto& s : sent) {
    bool same = s.intact;
    for (size_t t = 0; t < 2 && same; ++t)
      for (size_t q = 0; q < 4; ++q) same &= r.value.tips[t].q[q] == s.frame.tips[t][q];
    matched |= same;
  }
  CHECK(matched);
  CHECK(r.value.tips[0].sum() > 0.0);  // pressed with up to 2 N: the FSRs conduct
  const double stamp0 = r.value.stamp;
  CHECK(std::abs(stamp0 * 10.0 - std::round(stamp0 * 10.0)) < 1e-9);  // on the 10 Hz grid
  Sleep(0.35);
  r = dev.Read();
  REQUIRE(r.ok());
  CHECK(r.value.stamp > stamp0);

  SECTION("dropped bytes, a bad CRC and a sequence gap are counted; the stream goes on") {
    const tb::TactileBoardStats before = dev.stats();
    board.drop_bytes = 5;
    REQUIRE(WaitFor([&] { return board.drop_bytes == 0; }, 1.0));
    board.corrupt_crc = true;
    REQUIRE(WaitFor([&] { return !board.corrupt_crc; }, 1.0));
    board.skip_frames = 3;
    REQUIRE(WaitFor([&] { return board.skip_frames == 0; }, 1.0));
    Sleep(0.35);
    const tb::TactileBoardStats after = dev.stats();
    CHECK(after.parser.crc_errors + after.parser.malformed - before.parser.crc_errors - before.parser.malformed >= 2);
    CHECK(after.seq_gaps - before.seq_gaps == 5);  // 1 + 1 damaged frames, 3 never sent
    CHECK(dev.Read().ok());
    CHECK(dev.active());
  }
  SECTION("a stalled stream trips the watchdog; once it streams again, a reconnect recovers") {
    board.stalled = true;
    Sleep(cfg.watchdog + 0.2);
    r = dev.Read();
    CHECK(r.status.code() == tb::StatusCode::kFault);
    CHECK_THAT(r.status.message(), Contains("watchdog"));
    CHECK(dev.state() == tb::LifecycleState::kError);
    CHECK_FALSE(dev.Read().ok());  // stays faulted
    board.stalled = false;
    REQUIRE(dev.Recover().ok());
    REQUIRE(dev.Configure().ok());
    REQUIRE(dev.Activate().ok());
    CHECK(dev.Read().ok());
  }
  SECTION("a lost line faults; a new line on the same path reconnects") {
    board.Disconnect();
    REQUIRE(WaitFor([&] { return !dev.Read().ok(); }, 0.5));
    CHECK(dev.state() == tb::LifecycleState::kError);
    REQUIRE(dev.Recover().ok());
    CHECK(dev.Configure().code() == tb::StatusCode::kInvalidArgument);  // nothing there yet
    board.Reconnect();
    REQUIRE(dev.Configure().ok());
    REQUIRE(dev.Activate().ok());
    r = dev.Read();
    REQUIRE(r.ok());
    CHECK(r.value.tips[0].sum() > 0.0);
  }
  SECTION("a frame with another tip count faults, naming both counts") {
    board.tips_sent = 3;
    Sleep(0.3);
    r = dev.Read();
    CHECK(r.status.code() == tb::StatusCode::kFault);
    CHECK_THAT(r.status.message(), Contains("3 tips") && Contains("names 2"));
  }
  SECTION("a count above the ADC's range is an invalid reading: the device faults") {
    board.overrange = true;
    Sleep(0.3);
    r = dev.Read();
    CHECK(r.status.code() == tb::StatusCode::kFault);
    CHECK(dev.state() == tb::LifecycleState::kError);
  }
  dev.Shutdown();
}

TEST_CASE("the tactile board driver refuses a missing port and a silent one", "[drivers][tactile_board]") {
  tb::TactileBoardConfig cfg;
  cfg.port = LinkPath("no_such_board");
  tb::SerialTactileBoard dev(cfg);
  const tb::Status s = dev.Configure();
  CHECK(s.code() == tb::StatusCode::kInvalidArgument);
  CHECK_THAT(s.message(), Contains("no_such_board"));

  tb::testing::TactileBoardEmulator board(LinkPath("silent"));
  board.stalled = true;
  board.Start();
  cfg.port = board.link();
  cfg.first_frame_timeout = 0.3;
  tb::SerialTactileBoard quiet(cfg);
  REQUIRE(quiet.Configure().ok());
  const tb::Status a = quiet.Activate();
  CHECK(a.code() == tb::StatusCode::kTimeout);
  CHECK(quiet.state() == tb::LifecycleState::kInactive);
}

TEST_CASE("a guarded move stops when the tactile board stalls", "[drivers][tactile_board][safe_stop]") {
  tb::testing::TactileBoardEmulator board(LinkPath("board_move"));
  board.Start();
  tb::TactileBoardConfig cfg;
  cfg.port = board.link();
  tb::SerialTactileBoard dev(cfg);
  REQUIRE(dev.Configure().ok());
  REQUIRE(dev.Activate().ok());
  tb::SteadyClock clock(0.01);
  tb::testing::MockArm arm;
  arm.clock = &clock;
  REQUIRE(arm.Configure().ok());
  REQUIRE(arm.Activate().ok());
  tb::Robot robot;
  robot.clock = &clock;
  robot.arm = &arm;
  robot.tactile = &dev;
  tb::Guard guard;
  guard.max_force = 0.0;
  guard.max_touch = 1e9;  // read the tips every period, never trip on touch
  std::thread staller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    board.stalled = true;
  });
  tb::Pose target = tb::Pose::Identity();
  target.translation() = tb::Vec3(0, 0, 0.1);
  const tb::MoveResult m = tb::MoveLinear(robot, target, 0.05, guard);  // 2 s if nothing happens
  staller.join();
  CHECK(m.stop == tb::MoveStop::kFault);
  CHECK_THAT(m.status.message(), Contains("watchdog"));
  CHECK(m.duration < 0.3 + cfg.watchdog + 0.3);
  CHECK(m.travelled < 0.05);
  const int setpoints = arm.setpoints;
  Sleep(0.1);
  CHECK(arm.setpoints == setpoints);
  dev.Shutdown();
}
