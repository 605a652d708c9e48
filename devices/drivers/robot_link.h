// The loopback robot protocol's wire format (docs/robot_server.md): framed request/reply messages over
// one TCP connection, and the encoding of the device layer's types.
//
// Contract
//  - A frame is a 12-byte header (magic "GB" as u16 0x4247, message type u16, sequence u32, payload
//    length u32) and the payload; every integer and double is little-endian, doubles as their IEEE-754
//    bits, so a value crosses the link bit for bit (the same trial gives the same numbers on both ends).
//  - Every request gets exactly one reply with the request's type and sequence number. A reply's
//    payload starts with a Status (code u8, message string); what follows depends on the type.
//  - Strings and byte blocks are a u32 length and the bytes. A payload larger than kMaxPayload, a
//    wrong magic or a truncated field is a protocol error (WireError), never undefined behaviour.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "devices/end_effector.h"
#include "devices/fingertip_sensor.h"
#include "devices/gripper.h"
#include "devices/lifecycle.h"
#include "devices/safety_limits.h"
#include "devices/status.h"
#include "devices/stereo_camera.h"

namespace tb::wire {

constexpr uint16_t kMagic = 0x4247;
constexpr uint32_t kVersion = 1;
constexpr uint32_t kMaxPayload = 64u << 20;  // 64 MiB: two 1920x1080 colour images fit many times

enum class Msg : uint16_t {
  kHello = 1,  // version u32, scenario YAML (resolved), scenario path -> the robot's description
  kBye = 2,
  // Device layer: what a real arm's driver would carry.
  kClockNow = 10,      // -> time f64
  kClockSleep = 11,    // seconds f64 -> status
  kArmWrite = 20,      // pose -> device state
  kArmRead = 21,       // -> device state, EndEffectorState
  kGripCommand = 30,   // GripperCommand -> device state
  kGripRead = 31,      // -> device state, GripperState
  kTactileRead = 40,   // -> device state, TactileFrame
  kCamCreate = 50,     // -> (the camera exists; errors name the problem)
  kCamConfigure = 51,  // -> device state, StereoCalibration
  kCamActivate = 52,   // -> device state
  kCamDeactivate = 53,
  kCamCapture = 54,  // -> device state, StereoFrame
  kCamReseed = 55,   // seed u64, first frame u64 (image realism of a simulated camera)
  // The experimenter's bench (simulated robots only; campaign/trial_bench.h).
  kBenchReset = 60,
  kBenchLayout = 61,    // layout seed u64
  kBenchSettle = 62,    // steps i32
  kBenchBudget = 63,    // steps i64 (-1: none)
  kBenchCounters = 64,  // -> PhysicsCounters
  kTruthObjects = 70,   // -> names
  kTruthBodyPose = 71,  // body -> pose
  kTruthTcpPose = 72,   // -> pose
};
const char* ToString(Msg m);

class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Appends little-endian fields to a payload.
class Writer {
 public:
  void U8(uint8_t v) { buf_.push_back(static_cast<char>(v)); }
  void U16(uint16_t v);
  void U32(uint32_t v);
  void U64(uint64_t v);
  void I32(int32_t v) { U32(static_cast<uint32_t>(v)); }
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void F64(double v);
  void Bool(bool v) { U8(v ? 1 : 0); }
  void Str(const std::string& s);
  void Vec(const Vec3& v);
  void Pose(const tb::Pose& X);  // translation and the 3x3 rotation, row-major
  void Mat(const cv::Mat& m);    // rows, cols, type, then the pixels (continuous copy)
  void Status(const tb::Status& s);
  // A device's lifecycle state and fault reason, after the call a reply answers.
  void DeviceState(const Component& c);
  void Limits(const SafetyLimits& l);
  void GripperInfo(const tb::GripperInfo& i);
  void GripperCommand(const tb::GripperCommand& c);
  void GripperState(const tb::GripperState& s);
  void ArmState(const EndEffectorState& s);
  void Tactile(const TactileFrame& f);
  void Tips(const std::vector<TipInfo>& tips);
  void Calibration(const StereoCalibration& c);
  void Frame(const StereoFrame& f);
  const std::string& bytes() const { return buf_; }
  std::string take() { return std::move(buf_); }

 private:
  std::string buf_;
};

// Reads the fields back; throws WireError on a truncated or malformed payload.
class Reader {
 public:
  explicit Reader(const std::string& payload) : p_(payload.data()), end_(payload.data() + payload.size()) {}
  uint8_t U8();
  uint16_t U16();
  uint32_t U32();
  uint64_t U64();
  int32_t I32() { return static_cast<int32_t>(U32()); }
  int64_t I64() { return static_cast<int64_t>(U64()); }
  double F64();
  bool Bool() { return U8() != 0; }
  std::string Str();
  Vec3 Vec();
  tb::Pose Pose();
  cv::Mat Mat();
  tb::Status Status();
  struct Device {
    LifecycleState state = LifecycleState::kActive;
    std::string fault_reason;
  };
  Device DeviceState();
  SafetyLimits Limits();
  tb::GripperInfo GripperInfo();
  tb::GripperCommand GripperCommand();
  tb::GripperState GripperState();
  EndEffectorState ArmState();
  TactileFrame Tactile();
  std::vector<TipInfo> Tips();
  StereoCalibration Calibration();
  StereoFrame Frame();
  bool done() const { return p_ == end_; }

 private:
  const char* Take(size_t n);
  const char* p_;
  const char* end_;
};

struct Frame {
  Msg type = Msg::kHello;
  uint32_t seq = 0;
  std::string payload;
};

// Blocking frame I/O on a connected socket. Send: false (with *error) if the peer is gone. Receive:
// waits up to timeout_s (< 0: forever); false with *error on a closed peer, a timeout ("timed out")
// or a malformed header.
bool SendFrame(int fd, const Frame& f, std::string* error);
// True when fd has bytes (or end of file) to read within timeout_s: a server's idle wait, which
// unlike a short ReceiveFrame timeout never cuts a frame in two.
bool WaitForData(int fd, double timeout_s);
bool ReceiveFrame(int fd, double timeout_s, Frame* f, std::string* error);

// "tcp://HOST:PORT" -> host and port; false with *error naming what was expected.
bool ParseTcpUrl(const std::string& url, std::string* host, int* port, std::string* error);
// A socket connected to host:port (TCP_NODELAY), or -1 with *error.
int ConnectTcp(const std::string& host, int port, double timeout_s, std::string* error);
// A listening socket on 127.0.0.1:port (0: any free port; *bound_port gets the one chosen), or -1.
int ListenLoopback(int port, int* bound_port, std::string* error);
// Accepts one connection (TCP_NODELAY), waiting up to timeout_s (< 0: forever); -1 on timeout/error.
int AcceptOne(int listen_fd, double timeout_s, std::string* error);

}  // namespace tb::wire
