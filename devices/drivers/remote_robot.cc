#include "devices/drivers/remote_robot.h"

#include <unistd.h>

#include <stdexcept>

namespace tb {

using wire::Msg;

// ---- RobotLink -------------------------------------------------------------------------------
RobotLink::RobotLink(const std::string& url, const std::string& scenario_yaml, const std::string& scenario_path,
                     double reply_timeout_s)
    : url_(url), timeout_s_(reply_timeout_s) {
  std::string host, error;
  int port = 0;
  if (!wire::ParseTcpUrl(url, &host, &port, &error)) throw std::runtime_error("--robot: " + error);
  fd_ = wire::ConnectTcp(host, port, 10.0, &error);
  if (fd_ < 0) throw std::runtime_error(url + ": " + error + " (is `testbed serve-robot` running there?)");
  try {
    Hello(scenario_yaml, scenario_path);
  } catch (...) {  // the destructor does not run for a constructor that throws
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

void RobotLink::Hello(const std::string& scenario_yaml, const std::string& scenario_path) {
  wire::Writer w;
  w.U32(wire::kVersion);
  w.Str(scenario_yaml);
  w.Str(scenario_path);
  std::string rest;
  const Status s = Call(Msg::kHello, w.take(), &rest);
  if (!s.ok()) {
    throw std::runtime_error(url_ + ": " +
                             (broken_.empty() ? "the robot refused the scenario: " + s.message() : broken_));
  }
  try {
    wire::Reader r(rest);
    info_.scene = r.Str();
    info_.period = r.F64();
    info_.arm_name = r.Str();
    info_.arm_limits = r.Limits();
    info_.gripper_name = r.Str();
    info_.gripper_limits = r.Limits();
    info_.gripper = r.GripperInfo();
    info_.has_tactile = r.Bool();
    info_.tactile_name = r.Str();
    info_.tips = r.Tips();
  } catch (const wire::WireError& e) {
    throw std::runtime_error(url_ + ": malformed hello reply: " + e.what());
  }
}

RobotLink::~RobotLink() {
  if (fd_ >= 0) {
    if (broken_.empty()) {
      std::string ignored;
      wire::SendFrame(fd_, {Msg::kBye, ++seq_, {}}, &ignored);
    }
    ::close(fd_);
  }
}

Status RobotLink::Break(const std::string& why) {
  if (broken_.empty()) broken_ = why;
  return {StatusCode::kFault, url_ + ": " + broken_};
}

Status RobotLink::Call(Msg type, const std::string& payload, std::string* rest) {
  if (!broken_.empty()) return {StatusCode::kFault, url_ + ": " + broken_};
  if (interrupt_ != nullptr && interrupt_->load()) {
    interrupted_ = true;
    return {StatusCode::kFault, "interrupted"};
  }
  const bool timed = type == Msg::kClockSleep;
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  wire::Frame f{type, ++seq_, payload};
  if (!wire::SendFrame(fd_, f, &error)) return Break("connection lost: " + error);
  wire::Frame reply;
  if (!wire::ReceiveFrame(fd_, timeout_s_, &reply, &error)) {
    return Break(error == "timed out" ? "no reply to " + std::string(wire::ToString(type)) + " within " +
                                            std::to_string(timeout_s_) + " s"
                                      : "connection lost: " + error);
  }
  if (reply.seq != f.seq || reply.type != type) {
    return Break("reply out of sequence (" + std::string(wire::ToString(reply.type)) + " #" +
                 std::to_string(reply.seq) + " for " + wire::ToString(type) + " #" + std::to_string(f.seq) + ")");
  }
  ++stats_.calls;
  stats_.bytes_out += static_cast<int64_t>(payload.size() + 12);
  stats_.bytes_in += static_cast<int64_t>(reply.payload.size() + 12);
  if (timed) stats_.sleep_rtt_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  try {
    wire::Reader r(reply.payload);
    Status s = r.Status();
    if (rest != nullptr) {
      const size_t used = 1 + 4 + s.message().size();
      *rest = reply.payload.substr(used);
    }
    return s;
  } catch (const wire::WireError& e) {
    return Break(std::string("malformed reply to ") + wire::ToString(type) + ": " + e.what());
  }
}

// ---- Device proxies ----------------------------------------------------------------------------
namespace {

// A device request's reply: status, then the robot-side device state, then the value (if ok).
// Mirrors a robot-side fault into `device` and breaks the device on a broken link.
template <class Device, class Parse>
Status Exchange(RobotLink* link, Device* device, Msg type, const std::string& payload, Parse parse) {
  std::string rest;
  Status s = link->Call(type, payload, &rest);
  if (!link->broken().empty()) return device->MarkFaulted("robot link: " + link->broken());
  if (link->interrupted()) return s;
  try {
    wire::Reader r(rest);
    const wire::Reader::Device d = r.DeviceState();
    if (d.state == LifecycleState::kError && device->state() != LifecycleState::kError)
      device->MarkFaulted(d.fault_reason);
    if (s.ok()) parse(r);
  } catch (const wire::WireError& e) {
    return device->MarkFaulted(std::string("robot link: malformed ") + wire::ToString(type) + " reply: " + e.what());
  }
  return s;
}

}  // namespace

class RemoteRobot::Clock : public tb::Clock {
 public:
  explicit Clock(RobotLink* link) : link_(link) {}
  Timestamp now() const override {
    std::string rest;
    if (!link_->Call(Msg::kClockNow, {}, &rest).ok()) return last_;
    try {
      wire::Reader r(rest);
      last_ = r.F64();
    } catch (const wire::WireError&) {
    }
    return last_;
  }
  Status SleepFor(double seconds) override {
    wire::Writer w;
    w.F64(seconds);
    return link_->Call(Msg::kClockSleep, w.take(), nullptr);
  }
  double period() const override { return link_->info().period; }

 private:
  RobotLink* link_;
  mutable Timestamp last_ = 0.0;  // returned when the link is broken (now() cannot fail)
};

class RemoteRobot::Arm : public EndEffector {
 public:
  explicit Arm(RobotLink* link) : EndEffector(link->info().arm_name, link->info().arm_limits), link_(link) {}
  double period() const override { return link_->info().period; }
  Status MarkFaulted(const std::string& why) { return Fault(why); }  // for Exchange()

 protected:
  Status DoWriteSetpoint(const Pose& X_WE) override {
    wire::Writer w;
    w.Pose(X_WE);
    return Exchange(link_, this, Msg::kArmWrite, w.take(), [](wire::Reader&) {});
  }
  Result<EndEffectorState> DoRead() override {
    Result<EndEffectorState> out;
    out.status = Exchange(link_, this, Msg::kArmRead, {}, [&](wire::Reader& r) { out.value = r.ArmState(); });
    return out;
  }

 private:
  RobotLink* link_;
};

class RemoteRobot::Grip : public Gripper {
 public:
  explicit Grip(RobotLink* link) : Gripper(link->info().gripper_name, link->info().gripper_limits), link_(link) {}
  GripperInfo info() const override { return link_->info().gripper; }
  Status MarkFaulted(const std::string& why) { return Fault(why); }  // for Exchange()

 protected:
  Status DoCommand(const GripperCommand& cmd) override {
    wire::Writer w;
    w.GripperCommand(cmd);
    return Exchange(link_, this, Msg::kGripCommand, w.take(), [](wire::Reader&) {});
  }
  Result<GripperState> DoRead() override {
    Result<GripperState> out;
    out.status = Exchange(link_, this, Msg::kGripRead, {}, [&](wire::Reader& r) { out.value = r.GripperState(); });
    return out;
  }

 private:
  RobotLink* link_;
};

class RemoteRobot::Tactile : public FingertipSensor {
 public:
  explicit Tactile(RobotLink* link) : FingertipSensor(link->info().tactile_name), link_(link) {}
  std::vector<TipInfo> tips() const override { return link_->info().tips; }
  Status MarkFaulted(const std::string& why) { return Fault(why); }  // for Exchange()

 protected:
  Result<TactileFrame> DoRead() override {
    Result<TactileFrame> out;
    out.status = Exchange(link_, this, Msg::kTactileRead, {}, [&](wire::Reader& r) { out.value = r.Tactile(); });
    return out;
  }

 private:
  RobotLink* link_;
};

class RemoteRobot::Camera : public StereoCamera {
 public:
  explicit Camera(RobotLink* link) : StereoCamera("remote_stereo_camera"), link_(link) {}
  const StereoCalibration& calibration() const override { return calibration_; }
  Status MarkFaulted(const std::string& why) { return Fault(why); }  // for Exchange()

 protected:
  Status OnConfigure() override {
    return Exchange(link_, this, Msg::kCamConfigure, {}, [&](wire::Reader& r) { calibration_ = r.Calibration(); });
  }
  Status OnActivate() override {
    return Exchange(link_, this, Msg::kCamActivate, {}, [](wire::Reader&) {});
  }
  Status OnDeactivate() override {
    return Exchange(link_, this, Msg::kCamDeactivate, {}, [](wire::Reader&) {});
  }
  Result<StereoFrame> DoCapture() override {
    Result<StereoFrame> out;
    out.status = Exchange(link_, this, Msg::kCamCapture, {}, [&](wire::Reader& r) { out.value = r.Frame(); });
    return out;
  }

 private:
  RobotLink* link_;
  StereoCalibration calibration_;
};

// ---- RemoteRobot -------------------------------------------------------------------------------
RemoteRobot::RemoteRobot(RobotLink* link) : link_(link) {
  clock_ = std::make_unique<Clock>(link);
  arm_ = std::make_unique<Arm>(link);
  gripper_ = std::make_unique<Grip>(link);
  if (link->info().has_tactile) tactile_ = std::make_unique<Tactile>(link);
  robot_.clock = clock_.get();
  robot_.arm = arm_.get();
  robot_.gripper = gripper_.get();
  robot_.tactile = tactile_.get();
  for (Component* c : devices()) {
    if (Status s = c->Configure(); !s.ok()) throw std::runtime_error(link->url() + ": " + s.message());
    if (Status s = c->Activate(); !s.ok()) throw std::runtime_error(link->url() + ": " + s.message());
  }
}

RemoteRobot::~RemoteRobot() = default;

std::vector<Component*> RemoteRobot::devices() {
  std::vector<Component*> d{arm_.get(), gripper_.get()};
  if (tactile_ != nullptr) d.push_back(tactile_.get());
  return d;
}

StereoCamera* RemoteRobot::camera() {
  if (camera_ == nullptr) {
    const Status s = link_->Call(Msg::kCamCreate, {}, nullptr);
    if (!s.ok()) throw std::runtime_error(s.message());
    camera_ = std::make_unique<Camera>(link_);
  }
  return camera_.get();
}

}  // namespace tb
