#include "devices/drivers/robotiq_gripper.h"

#include <modbus/modbus.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <thread>

namespace tb {
namespace robotiq {

Status DecodeStatus(const uint16_t r[3]) {
  Status s;
  const int st = r[0] >> 8;
  s.gACT = (st & 0x01) != 0;
  s.gGTO = (st & 0x08) != 0;
  s.gSTA = (st >> 4) & 0x03;
  s.gOBJ = (st >> 6) & 0x03;
  s.gFLT = (r[1] >> 8) & 0x0F;
  s.gPR = r[1] & 0xFF;
  s.gPO = r[2] >> 8;
  s.gCU = r[2] & 0xFF;
  return s;
}

void EncodeStatus(const Status& s, uint16_t r[3]) {
  const int st = (s.gACT ? 0x01 : 0) | (s.gGTO ? 0x08 : 0) | ((s.gSTA & 3) << 4) | ((s.gOBJ & 3) << 6);
  r[0] = static_cast<uint16_t>(st << 8);
  r[1] = static_cast<uint16_t>(((s.gFLT & 0x0F) << 8) | (s.gPR & 0xFF));
  r[2] = static_cast<uint16_t>(((s.gPO & 0xFF) << 8) | (s.gCU & 0xFF));
}

}  // namespace robotiq

namespace {
int ToByte(double v, double lo, double hi) {
  const double u = hi > lo ? (v - lo) / (hi - lo) : 0.0;
  return static_cast<int>(std::lround(std::clamp(u, 0.0, 1.0) * 255.0));
}
}  // namespace

RobotiqGripper::RobotiqGripper(RobotiqConfig config, SafetyLimits limits, std::string name)
    : Gripper(std::move(name), std::move(limits)), config_(std::move(config)) {}

RobotiqGripper::~RobotiqGripper() { Close(); }

GripperInfo RobotiqGripper::info() const {
  GripperInfo i;
  i.min_width = config_.min_width;
  i.max_width = config_.max_width;
  i.max_force = config_.max_force;
  i.max_speed = config_.max_speed;
  return i;
}

int RobotiqGripper::PositionRequest(double width) const {
  return 255 - ToByte(width, config_.min_width, config_.max_width);
}
int RobotiqGripper::SpeedRequest(double speed) const { return ToByte(speed, config_.min_speed, config_.max_speed); }
int RobotiqGripper::ForceRequest(double force) const { return ToByte(force, config_.min_force, config_.max_force); }

double RobotiqGripper::Width(int position) const {
  return config_.max_width - (config_.max_width - config_.min_width) * position / 255.0;
}

double RobotiqGripper::Since() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void RobotiqGripper::Close() {
  if (ctx_ != nullptr) {
    modbus_close(ctx_);
    modbus_free(ctx_);
  }
  ctx_ = nullptr;
}

Status RobotiqGripper::OnConfigure() {
  Close();
  ctx_ = modbus_new_rtu(config_.port.c_str(), config_.baud, 'N', 8, 1);
  if (ctx_ == nullptr) return {StatusCode::kInvalidArgument, name() + ": " + config_.port + ": bad line settings"};
  modbus_set_slave(ctx_, config_.slave_id);
  const double to = config_.response_timeout;
  modbus_set_response_timeout(ctx_, static_cast<uint32_t>(to), static_cast<uint32_t>((to - std::floor(to)) * 1e6));
  if (modbus_connect(ctx_) != 0) {
    const std::string why = modbus_strerror(errno);
    Close();
    return {StatusCode::kInvalidArgument, name() + ": " + config_.port + ": cannot open the Modbus line: " + why};
  }
  failures_ = 0;
  return Status::Ok();
}

Status RobotiqGripper::Failure(const std::string& what) {
  const std::string why = what + ": " + modbus_strerror(errno);
  if (++failures_ >= config_.max_failures) {
    return Fault(config_.port + ": " + std::to_string(failures_) + " failed Modbus transactions in a row (" + why +
                 "): line lost");
  }
  return {StatusCode::kUnavailable, name() + ": " + why};
}

Status RobotiqGripper::Write(int action, int pr, int sp, int fr) {
  const uint16_t regs[3] = {static_cast<uint16_t>(action << 8), static_cast<uint16_t>(pr & 0xFF),
                            static_cast<uint16_t>(((sp & 0xFF) << 8) | (fr & 0xFF))};
  if (ctx_ == nullptr) return {StatusCode::kFault, name() + ": line closed"};
  if (modbus_write_registers(ctx_, robotiq::kOutputAddress, robotiq::kRegisters, regs) != robotiq::kRegisters) {
    return Failure("writing the request registers");
  }
  failures_ = 0;
  return Status::Ok();
}

Result<robotiq::Status> RobotiqGripper::ReadStatus() {
  uint16_t regs[3] = {0, 0, 0};
  if (ctx_ == nullptr) return {{StatusCode::kFault, name() + ": line closed"}, {}};
  if (modbus_read_input_registers(ctx_, robotiq::kInputAddress, robotiq::kRegisters, regs) != robotiq::kRegisters) {
    return {Failure("reading the status registers"), {}};
  }
  failures_ = 0;
  return {Status::Ok(), robotiq::DecodeStatus(regs)};
}

Status RobotiqGripper::OnActivate() {
  if (ctx_ == nullptr) {
    if (Status s = OnConfigure(); !s.ok()) return s;
  }
  // Reset (rACT 0), then activate (rACT 1): the vendor's activation sequence.
  auto retry = [&](auto op) {
    Status s;
    for (int k = 0; k < config_.max_failures; ++k) {
      s = op();
      if (s.ok() || s.code() == StatusCode::kFault) return s;
    }
    return s;
  };
  if (Status s = retry([&] { return Write(0x00, 0, 0, 0); }); !s.ok()) return s;
  if (Status s = retry([&] { return Write(0x01, 0, 0, 0); }); !s.ok()) return s;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(config_.activation_timeout));
  while (std::chrono::steady_clock::now() < deadline) {
    Result<robotiq::Status> st = ReadStatus();
    if (st.status.code() == StatusCode::kFault) return st.status;
    if (st.ok() && st.value.gFLT != 0) {
      return {StatusCode::kFault, name() + ": fault code 0x" + std::to_string(st.value.gFLT) + " during activation"};
    }
    if (st.ok() && st.value.gSTA == 3) {
      t0_ = std::chrono::steady_clock::now();
      last_stamp_ = -1.0;
      return Status::Ok();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return {StatusCode::kTimeout,
          name() + ": activation not complete within " + std::to_string(config_.activation_timeout) + " s"};
}

Status RobotiqGripper::OnDeactivate() { return Status::Ok(); }
Status RobotiqGripper::OnCleanup() {
  Close();
  return Status::Ok();
}
Status RobotiqGripper::OnShutdown() { return OnCleanup(); }
void RobotiqGripper::OnRecover() { Close(); }

Status RobotiqGripper::DoCommand(const GripperCommand& cmd) {
  return Write(0x09, PositionRequest(cmd.width), SpeedRequest(cmd.speed), ForceRequest(cmd.force));
}

Result<GripperState> RobotiqGripper::DoRead() {
  Result<robotiq::Status> st = ReadStatus();
  if (!st.ok()) return {st.status, {}};
  const robotiq::Status& s = st.value;
  if (s.gFLT != 0) return {Fault("gripper fault code gFLT = " + std::to_string(s.gFLT)), {}};
  if (s.gSTA != 3) return {Fault("activation lost (gSTA = " + std::to_string(s.gSTA) + ")"), {}};
  GripperState out;
  out.stamp = Since();
  out.width = Width(s.gPO);
  out.target_width = Width(s.gPR);
  out.moving = s.gGTO && s.gOBJ == 0;
  out.stalled = s.gOBJ == 1 || s.gOBJ == 2;
  out.width_rate =
      last_stamp_ >= 0.0 && out.stamp > last_stamp_ ? (out.width - last_width_) / (out.stamp - last_stamp_) : 0.0;
  last_width_ = out.width;
  last_stamp_ = out.stamp;
  return {Status::Ok(), out};
}

}  // namespace tb
