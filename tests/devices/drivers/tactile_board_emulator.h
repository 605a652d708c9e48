// A tactile board on a pseudo-terminal, for the serial driver's tests: it streams frames of the
// protocol in docs/tactile_board.md at the FSR model's sample rate, with the counts of the
// simulation's own fingertip model (sim/tactile TipSensorModel, the "microjoystick" preset, the
// seeds the simulated rig gives its left and right tips) under a scripted press: the normal force
// ramps from 0 to 2 N over the first second and stays, 1 mm north of the pad centre.
// The device appears as a symlink (like /dev/serial/by-id/...) to the pty's slave, so a reconnect
// (a new pty) keeps the path. Fault knobs act on the next frame sent.
#pragma once

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "devices/drivers/tactile_board_protocol.h"
#include "sim/tactile/tip_sensor_model.h"

namespace tb::testing {

class TactileBoardEmulator {
 public:
  struct Sent {
    tactile_board::BoardFrame frame;
    bool intact = true;  // sent as encoded (no byte dropped, CRC right)
  };

  explicit TactileBoardEmulator(std::string link, double rate_hz = 10.0) : link_(std::move(link)), rate_(rate_hz) {
    for (int k = 0; k < 2; ++k) {
      tactile::TactileModelConfig c = tactile::MakePresetConfig(tactile::TactilePreset::kMicroJoystick);
      c.noise.noise_seed = 1 + static_cast<uint64_t>(k);
      c.noise.part_seed = 1 + static_cast<uint64_t>(k);
      c.dynamics.sample_rate_hz = rate_hz;
      models_.emplace_back(c, 0.0);
    }
  }
  ~TactileBoardEmulator() { Disconnect(); }

  // The force profile the board's pads feel at time t (s).
  static tactile::PadContact Press(double t) {
    tactile::PadContact c;
    c.x = 0.001;
    c.fz = 2.0 * std::min(1.0, t);
    return c;
  }

  void Start() {
    OpenPty();
    stop_ = false;
    thread_ = std::thread([this] { Loop(); });
  }
  // Closes the line: the reader sees a hang-up; the link disappears.
  void Disconnect() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    master_ = slave_ = -1;
    std::error_code ec;
    std::filesystem::remove(link_, ec);
  }
  // A new pty behind the same link; the stream goes on (sequence and board time continue).
  void Reconnect() {
    Disconnect();
    Start();
  }

  std::atomic<int> drop_bytes{0};  // the next frame loses this many bytes from its middle
  std::atomic<bool> corrupt_crc{false};
  std::atomic<int> skip_frames{0};     // this many frames are never sent (a sequence gap)
  std::atomic<bool> stalled{false};    // nothing is sent while set (the model runs on)
  std::atomic<int> tips_sent{2};       // tips per frame (the configured driver expects 2)
  std::atomic<bool> overrange{false};  // the next frames carry a count of 4095 (> a 10-bit ADC)

  std::vector<Sent> sent() const {
    std::lock_guard<std::mutex> lock(mu_);
    return sent_;
  }
  const std::string& link() const { return link_; }

 private:
  void OpenPty() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
      throw std::runtime_error("pty: openpt failed");
    char name[128];
    if (::ptsname_r(master_, name, sizeof name) != 0) throw std::runtime_error("pty: ptsname failed");
    // Hold the slave open in raw mode: no line discipline mangles the bytes before the driver opens it.
    slave_ = ::open(name, O_RDWR | O_NOCTTY);
    if (slave_ < 0) throw std::runtime_error("pty: cannot open the slave");
    termios tio{};
    ::tcgetattr(slave_, &tio);
    ::cfmakeraw(&tio);
    ::tcsetattr(slave_, TCSANOW, &tio);
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
    std::error_code ec;
    std::filesystem::remove(link_, ec);
    std::filesystem::create_symlink(name, link_);
  }

  void Loop() {
    using Clock = std::chrono::steady_clock;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_));
    auto next = Clock::now();
    while (!stop_) {
      std::this_thread::sleep_until(next);
      next += period;
      ++k_;
      const double t = static_cast<double>(k_) / rate_;
      tactile_board::BoardFrame f;
      f.seq = static_cast<uint16_t>(k_);
      f.time_us = static_cast<uint32_t>(k_ * static_cast<long long>(1e6 / rate_));
      for (int tip = 0; tip < tips_sent; ++tip) {
        tactile::TipSensorModel& m = models_[static_cast<size_t>(tip % 2)];
        if (tip < 2) m.Update(t, {Press(t)});
        const QuadrantReading r = m.Sample(t);
        std::array<uint16_t, 4> q{};
        for (size_t i = 0; i < 4; ++i) q[i] = static_cast<uint16_t>(r.q[i]);
        if (overrange) q[0] = 4095;
        f.tips.push_back(q);
      }
      if (stalled) continue;
      if (skip_frames > 0) {
        --skip_frames;
        continue;
      }
      std::vector<uint8_t> bytes = tactile_board::Encode(f);
      bool intact = true;
      if (corrupt_crc.exchange(false)) {
        bytes.back() ^= 0x5A;
        intact = false;
      }
      if (const int d = drop_bytes.exchange(0); d > 0) {
        bytes.erase(bytes.begin() + 6, bytes.begin() + 6 + std::min<int>(d, static_cast<int>(bytes.size()) - 8));
        intact = false;
      }
      if (::write(master_, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) continue;  // no reader
      std::lock_guard<std::mutex> lock(mu_);
      sent_.push_back({f, intact});
    }
  }

  std::string link_;
  double rate_;
  std::vector<tactile::TipSensorModel> models_;
  int master_ = -1, slave_ = -1;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  long long k_ = 0;
  mutable std::mutex mu_;
  std::vector<Sent> sent_;
};

}  // namespace tb::testing
