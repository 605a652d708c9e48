// A Robotiq 2F-85-style gripper on a pseudo-terminal, for the Modbus driver's tests: a libmodbus
// RTU server (slave 9) on the pty's master side, with the register map of
// devices/drivers/robotiq_gripper.h, backed by a simple gripper model:
//   - activation: rACT 0 -> reset (gSTA 0); rACT 1 -> gSTA 1 for 0.1 s, then 3;
//   - with rGTO set, the position moves towards rPR at the requested speed (rSP 0..255 ->
//     20..150 mm/s over a 0..255 stroke of 85 mm); closing onto the object (object_width, m) stops
//     there with gOBJ 2; reaching rPR gives gOBJ 3; moving, 0; the current gCU is rFR while gripping.
// The device is a symlink to the pty's slave, so a reconnect keeps the path. Fault knobs: a fault
// code, a silent line (requests go unanswered), a disconnect.
#pragma once

#include <fcntl.h>
#include <modbus/modbus.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "devices/drivers/robotiq_gripper.h"

namespace tb::testing {

class RobotiqEmulator {
 public:
  explicit RobotiqEmulator(std::string link) : link_(std::move(link)) {}
  ~RobotiqEmulator() { Disconnect(); }

  void Start() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
      throw std::runtime_error("pty: openpt failed");
    char name[128];
    if (::ptsname_r(master_, name, sizeof name) != 0) throw std::runtime_error("pty: ptsname failed");
    slave_ = ::open(name, O_RDWR | O_NOCTTY);  // held open in raw mode until the driver takes over
    termios tio{};
    ::tcgetattr(slave_, &tio);
    ::cfmakeraw(&tio);
    ::tcsetattr(slave_, TCSANOW, &tio);
    std::error_code ec;
    std::filesystem::remove(link_, ec);
    std::filesystem::create_symlink(name, link_);
    ctx_ = modbus_new_rtu("/dev/null", 115200, 'N', 8, 1);  // never connected: it serves the pty master
    modbus_set_slave(ctx_, 9);
    modbus_set_socket(ctx_, master_);
    modbus_set_indication_timeout(ctx_, 0, 20000);
    map_ = modbus_mapping_new_start_address(0, 0, 0, 0, robotiq::kOutputAddress, robotiq::kRegisters,
                                            robotiq::kInputAddress, robotiq::kRegisters);
    stop_ = false;
    last_ = std::chrono::steady_clock::now();
    thread_ = std::thread([this] { Loop(); });
  }

  void Disconnect() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (map_ != nullptr) modbus_mapping_free(map_);
    if (ctx_ != nullptr) modbus_free(ctx_);
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    map_ = nullptr;
    ctx_ = nullptr;
    master_ = slave_ = -1;
    std::error_code ec;
    std::filesystem::remove(link_, ec);
  }
  void Reconnect() {
    Disconnect();
    Start();
  }

  std::atomic<double> object_width{-1.0};  // m; < 0: nothing between the jaws
  std::atomic<int> fault_code{0};
  std::atomic<bool> silent{false};
  std::atomic<int> writes{0};  // request-register writes received
  const std::string& link() const { return link_; }

 private:
  void Step() {
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    const int action = map_->tab_registers[0] >> 8;
    const bool act = (action & 0x01) != 0, go = (action & 0x08) != 0;
    const int pr = map_->tab_registers[1] & 0xFF;
    const int sp = map_->tab_registers[2] >> 8, fr = map_->tab_registers[2] & 0xFF;
    if (!act) {
      sta_ = 0;
      activating_ = 0.0;
    } else if (sta_ != 3) {
      sta_ = 1;
      activating_ += dt;
      if (activating_ >= 0.1) sta_ = 3;
    }
    int obj = 0;
    if (sta_ == 3 && go) {
      const double speed = (0.020 + 0.130 * sp / 255.0) / 0.085 * 255.0;  // counts/s
      const double ow = object_width;
      const double p_obj = ow >= 0.0 ? (0.085 - ow) / 0.085 * 255.0 : 1e9;
      const double step = speed * dt;
      if (pr > pos_) {
        pos_ = std::min<double>(pr, pos_ + step);
        if (pos_ >= p_obj) pos_ = p_obj, obj = 2;
      } else {
        pos_ = std::max<double>(pr, pos_ - step);
      }
      if (obj == 0 && std::abs(pos_ - pr) < 1e-9) obj = 3;
    }
    robotiq::Status s;
    s.gACT = act;
    s.gGTO = go;
    s.gSTA = sta_;
    s.gOBJ = obj;
    s.gFLT = fault_code;
    s.gPR = pr;
    s.gPO = static_cast<int>(std::lround(pos_));
    s.gCU = obj == 2 ? fr : 0;
    uint16_t regs[3];
    robotiq::EncodeStatus(s, regs);
    std::copy(regs, regs + 3, map_->tab_input_registers);
  }

  void Loop() {
    uint8_t query[MODBUS_RTU_MAX_ADU_LENGTH];
    while (!stop_) {
      const int rc = modbus_receive(ctx_, query);
      std::lock_guard<std::mutex> lock(mu_);
      Step();
      if (rc <= 0) continue;  // timeout or garbage
      if (silent) continue;
      if (query[1] == 0x10) ++writes;
      modbus_reply(ctx_, query, rc, map_);
      Step();
    }
  }

  std::string link_;
  int master_ = -1, slave_ = -1;
  modbus_t* ctx_ = nullptr;
  modbus_mapping_t* map_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::chrono::steady_clock::time_point last_;
  int sta_ = 0;
  double activating_ = 0.0;
  double pos_ = 0.0;  // counts, 0 = open
};

}  // namespace tb::testing
