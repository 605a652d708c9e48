// A Robotiq 2F-85-style parallel gripper over Modbus RTU (libmodbus), with the vendor's public
// register map (docs/gripper_modbus.md):
//   write (function 16) at 0x03E8: [action request << 8, position request rPR, speed rSP << 8 | force rFR]
//     action request bits: rACT (0) activate, rGTO (3) go to the requested position
//   read (function 4) at 0x07D0: [gripper status << 8, fault gFLT << 8 | position echo gPR,
//                                 position gPO << 8 | current gCU]
//     gripper status bits: gACT (0), gGTO (3), gSTA (4-5: 3 = activation complete),
//                          gOBJ (6-7: 0 moving, 1 contact while opening, 2 contact while closing,
//                          3 at the requested position, nothing met)
// Positions are 0 (open) .. 255 (closed), mapped linearly onto [max_width, min_width]; speed and
// force requests 0..255 map linearly onto the configured ranges.
//
// Contract
//  - Configure() opens the line (a missing port fails naming it); Activate() resets and activates the
//    gripper and waits up to activation_timeout for gSTA = 3 (kTimeout otherwise).
//  - Command() goes through Gripper::command, so the device layer's range and safety checks apply
//    before anything is written; the request is rounded to the nearest step.
//  - Read() polls the status registers: width from gPO, moving = gGTO and gOBJ = 0, stalled = gOBJ 1
//    or 2, the rate from consecutive reads, the stamp in seconds since activation.
//  - Faults (the device goes to Error; recover + configure + activate reconnects): a gripper fault
//    code gFLT != 0 (named in the message), max_failures consecutive failed transactions (a lost or
//    silent line), or the activation lost (gSTA != 3).
#pragma once

#include <chrono>
#include <string>

#include "devices/gripper.h"

// libmodbus's own declaration of its handle type (modbus.h stays out of this header).
typedef struct _modbus modbus_t;  // NOLINT(bugprone-reserved-identifier): libmodbus's name

namespace tb {

struct RobotiqConfig {
  std::string port;  // e.g. /dev/ttyUSB0
  int baud = 115200;
  int slave_id = 9;                             // the gripper's default Modbus address
  double min_width = 0.0, max_width = 0.085;    // m at rPR 255 / 0
  double min_speed = 0.020, max_speed = 0.150;  // m/s at rSP 0 / 255
  double min_force = 20.0, max_force = 235.0;   // N at rFR 0 / 255
  double response_timeout = 0.1;                // s per Modbus transaction
  int max_failures = 3;                         // consecutive failed transactions before the device faults
  double activation_timeout = 5.0;              // s
};

// The register codec, shared with the tests' emulator.
namespace robotiq {
inline constexpr int kOutputAddress = 0x03E8, kInputAddress = 0x07D0, kRegisters = 3;
struct Status {
  bool gACT = false, gGTO = false;
  int gSTA = 0, gOBJ = 0, gFLT = 0, gPR = 0, gPO = 0, gCU = 0;
};
Status DecodeStatus(const uint16_t regs[3]);
void EncodeStatus(const Status& s, uint16_t regs[3]);
}  // namespace robotiq

class RobotiqGripper : public Gripper {
 public:
  RobotiqGripper(RobotiqConfig config, SafetyLimits limits, std::string name = "robotiq_2f85");
  ~RobotiqGripper() override;
  GripperInfo info() const override;
  // Byte values of a request (exposed for tests and the docs' worked example).
  int PositionRequest(double width) const;
  int SpeedRequest(double speed) const;
  int ForceRequest(double force) const;

 protected:
  Status OnConfigure() override;
  Status OnActivate() override;
  Status OnDeactivate() override;
  Status OnCleanup() override;
  Status OnShutdown() override;
  void OnRecover() override;
  Status DoCommand(const GripperCommand& cmd) override;
  Result<GripperState> DoRead() override;

 private:
  Status Write(int action, int pr, int sp, int fr);
  Result<robotiq::Status> ReadStatus();
  Status Failure(const std::string& what);  // counts a failed transaction; faults after max_failures
  void Close();
  double Width(int position) const;
  double Since() const;

  RobotiqConfig config_;
  modbus_t* ctx_ = nullptr;
  int failures_ = 0;
  std::chrono::steady_clock::time_point t0_;
  double last_width_ = 0.0, last_stamp_ = -1.0;
};

}  // namespace tb
