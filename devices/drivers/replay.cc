#include "devices/drivers/replay.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "devices/drivers/image_file.h"
#include "devices/drivers/stereo_calibration_io.h"
#include "devices/drivers/stream_json.h"

#include <opencv2/imgcodecs.hpp>

namespace tb {
namespace fs = std::filesystem;
using stream::Json;

// The shared cursor over the recorded events of one trial.
class ReplaySession {
 public:
  std::string dir;
  std::vector<Json> events;
  size_t next = 0;
  std::string divergence;

  // The next event if it is `dev`.`op`; else records the divergence and returns null.
  const Json* Take(const char* dev, const char* op) {
    if (!divergence.empty()) return nullptr;
    if (next >= events.size()) {
      Diverge(std::string("call ") + dev + "." + op + " after the end of the recording (" +
              std::to_string(events.size()) + " events)");
      return nullptr;
    }
    const Json& e = events[next];
    const std::string d = e.at("dev").get<std::string>(), o = e.at("op").get<std::string>();
    if (d != dev || o != op) {
      Diverge("event " + std::to_string(next) + ": the recording has " + d + "." + o + ", the replay called " + dev +
              "." + op);
      return nullptr;
    }
    ++next;
    return &e;
  }
  void Diverge(const std::string& why) {
    if (divergence.empty()) divergence = dir + ": replay diverged: " + why;
  }
  Status Fault() const { return {StatusCode::kFault, divergence}; }
};

namespace {

class ReplayClock : public Clock {
 public:
  ReplayClock(ReplaySession* s, double period, double start) : s_(s), period_(period), now_(start) {}
  Timestamp now() const override { return now_; }
  double period() const override { return period_; }
  Status SleepFor(double seconds) override {
    const Json* e = s_->Take("clock", "sleep");
    if (e == nullptr) return s_->Fault();
    const double dt = stream::NumFrom(e->at("dt"), "dt");
    if (!(dt == seconds)) {
      s_->Diverge("event " + std::to_string(s_->next - 1) + ": clock step of " + std::to_string(seconds) +
                  " s, recorded " + std::to_string(dt) + " s");
      return s_->Fault();
    }
    now_ = stream::NumFrom(e->at("now"), "now");
    return stream::StatusFrom(e->at("status"));
  }

 private:
  ReplaySession* s_;
  double period_;
  double now_;
};

class ReplayArm : public EndEffector {
 public:
  ReplayArm(ReplaySession* s, const Json& j)
      : EndEffector(stream::At(j, "name").get<std::string>(), stream::SafetyLimitsFrom(stream::At(j, "limits"))),
        s_(s),
        period_(stream::At(j, "period").get<double>()) {}
  double period() const override { return period_; }

 protected:
  Status DoWriteSetpoint(const Pose& X) override {
    const Json* e = s_->Take("arm", "setpoint");
    if (e == nullptr) return Fault(s_->divergence);
    if (!(stream::PoseFrom(e->at("X_WE"), "X_WE").matrix() == X.matrix())) {
      s_->Diverge("event " + std::to_string(s_->next - 1) + ": the arm setpoint differs from the recorded one");
      return Fault(s_->divergence);
    }
    Status st = stream::StatusFrom(e->at("status"));
    return st.code() == StatusCode::kFault ? Fault(st.message()) : st;
  }
  Result<EndEffectorState> DoRead() override {
    const Json* e = s_->Take("arm", "read");
    if (e == nullptr) return {Fault(s_->divergence), {}};
    Result<EndEffectorState> r{stream::StatusFrom(e->at("status")), stream::EndEffectorStateFrom(e->at("state"))};
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  ReplaySession* s_;
  double period_;
};

class ReplayGripper : public Gripper {
 public:
  ReplayGripper(ReplaySession* s, const Json& j)
      : Gripper(stream::At(j, "name").get<std::string>(), stream::SafetyLimitsFrom(stream::At(j, "limits"))),
        s_(s),
        info_(stream::GripperInfoFrom(stream::At(j, "info"))) {}
  GripperInfo info() const override { return info_; }

 protected:
  Status DoCommand(const GripperCommand& c) override {
    const Json* e = s_->Take("gripper", "command");
    if (e == nullptr) return Fault(s_->divergence);
    const GripperCommand r = stream::GripperCommandFrom(e->at("command"));
    if (!(r.width == c.width && r.speed == c.speed && r.force == c.force)) {
      s_->Diverge("event " + std::to_string(s_->next - 1) + ": the gripper command differs from the recorded one");
      return Fault(s_->divergence);
    }
    Status st = stream::StatusFrom(e->at("status"));
    return st.code() == StatusCode::kFault ? Fault(st.message()) : st;
  }
  Result<GripperState> DoRead() override {
    const Json* e = s_->Take("gripper", "read");
    if (e == nullptr) return {Fault(s_->divergence), {}};
    Result<GripperState> r{stream::StatusFrom(e->at("status")), stream::GripperStateFrom(e->at("state"))};
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  ReplaySession* s_;
  GripperInfo info_;
};

class ReplayTactile : public FingertipSensor {
 public:
  ReplayTactile(ReplaySession* s, const Json& j) : FingertipSensor(stream::At(j, "name").get<std::string>()), s_(s) {
    for (const Json& t : stream::At(j, "tips")) tips_.push_back(stream::TipInfoFrom(t));
  }
  std::vector<TipInfo> tips() const override { return tips_; }

 protected:
  Result<TactileFrame> DoRead() override {
    const Json* e = s_->Take("tactile", "read");
    if (e == nullptr) return {Fault(s_->divergence), {}};
    Result<TactileFrame> r{stream::StatusFrom(e->at("status")), stream::TactileFrameFrom(e->at("frame"))};
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  ReplaySession* s_;
  std::vector<TipInfo> tips_;
};

class ReplayCamera : public StereoCamera {
 public:
  ReplayCamera(ReplaySession* s, const Json& j, StereoCalibration calib)
      : StereoCamera(stream::At(j, "name").get<std::string>()), s_(s), calib_(std::move(calib)) {}
  const StereoCalibration& calibration() const override { return calib_; }

 protected:
  Result<StereoFrame> DoCapture() override {
    const Json* e = s_->Take("camera", "capture");
    if (e == nullptr) return {Fault(s_->divergence), {}};
    Result<StereoFrame> r;
    r.status = stream::StatusFrom(e->at("status"));
    r.value.stamp_left = stream::NumFrom(e->at("stamp_left"), "stamp_left");
    r.value.stamp_right = stream::NumFrom(e->at("stamp_right"), "stamp_right");
    if (r.ok()) {
      try {
        r.value.left = ReadImageFile((fs::path(s_->dir) / e->at("left").get<std::string>()).string(), cv::IMREAD_COLOR);
        r.value.right =
            ReadImageFile((fs::path(s_->dir) / e->at("right").get<std::string>()).string(), cv::IMREAD_COLOR);
      } catch (const std::exception& err) {
        return {Fault(err.what()), {}};
      }
    }
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  ReplaySession* s_;
  StereoCalibration calib_;
};

}  // namespace

ReplayRobot::ReplayRobot(const std::string& dir) : dir_(dir), session_(std::make_unique<ReplaySession>()) {
  session_->dir = dir;
  const fs::path root(dir);
  const fs::path devices_path = root / "devices.json";
  const Json dev = stream::ReadJsonFile(devices_path);
  try {
    if (stream::At(dev, "format").get<std::string>() != "graspbed-trial-recording" ||
        stream::At(dev, "version").get<int>() != 1) {
      throw std::runtime_error("field 'format'/'version': expected graspbed-trial-recording version 1");
    }
    const Json& c = stream::At(dev, "clock");
    clock_ = std::make_unique<ReplayClock>(session_.get(), stream::At(c, "period").get<double>(),
                                           stream::NumFrom(stream::At(c, "start"), "clock.start"));
    arm_ = std::make_unique<ReplayArm>(session_.get(), stream::At(dev, "arm"));
    gripper_ = std::make_unique<ReplayGripper>(session_.get(), stream::At(dev, "gripper"));
    if (!stream::At(dev, "tactile").is_null())
      tactile_ = std::make_unique<ReplayTactile>(session_.get(), dev.at("tactile"));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(devices_path.string() + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(devices_path.string() + ": " + e.what());
  }
  if (!dev.at("camera").is_null()) {
    const std::string calib = (root / dev.at("camera").at("calibration").get<std::string>()).string();
    camera_ = std::make_unique<ReplayCamera>(session_.get(), dev.at("camera"), ReadStereoCalibration(calib));
  }
  const fs::path streams = root / "streams.jsonl";
  std::ifstream f(streams);
  if (!f) throw std::runtime_error(streams.string() + ": cannot open");
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    try {
      Json e = Json::parse(line);
      if (stream::At(e, "seq").get<long>() != n - 1)
        throw std::runtime_error("field 'seq': expected " + std::to_string(n - 1));
      stream::At(e, "dev").get<std::string>();
      stream::At(e, "op").get<std::string>();
      stream::StatusFrom(stream::At(e, "status"));
      session_->events.push_back(std::move(e));
    } catch (const std::exception& e) {
      throw std::runtime_error(streams.string() + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  robot_.clock = clock_.get();
  robot_.arm = arm_.get();
  robot_.gripper = gripper_.get();
  robot_.tactile = tactile_.get();
  robot_.camera = camera_.get();
}

ReplayRobot::~ReplayRobot() = default;

Status ReplayRobot::Start() {
  for (Component* c : std::initializer_list<Component*>{arm_.get(), gripper_.get(), tactile_.get(), camera_.get()}) {
    if (c == nullptr) continue;
    if (Status s = c->Configure(); !s.ok()) return s;
    if (Status s = c->Activate(); !s.ok()) return s;
  }
  return Status::Ok();
}

bool ReplayRobot::TakeMarker(const std::string& name, bool skip) {
  ReplaySession& s = *session_;
  if (skip) {
    while (s.next < s.events.size() && !(s.events[s.next].at("dev") == "marker" && s.events[s.next].at("op") == name)) {
      ++s.next;
    }
  }
  return s.Take("marker", name.c_str()) != nullptr;
}

bool ReplayRobot::diverged() const { return !session_->divergence.empty(); }
const std::string& ReplayRobot::divergence() const { return session_->divergence; }
size_t ReplayRobot::consumed() const { return session_->next; }
size_t ReplayRobot::total() const { return session_->events.size(); }

}  // namespace tb
