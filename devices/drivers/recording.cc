#include "devices/drivers/recording.h"

#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "devices/drivers/stereo_calibration_io.h"
#include "devices/drivers/stream_json.h"

namespace tb {
namespace fs = std::filesystem;
using stream::Json;

void StreamRecorder::Begin(const std::string& dir) {
  End();
  std::error_code ec;
  if (fs::exists(dir, ec)) throw std::runtime_error(dir + ": recording folder exists already");
  fs::create_directories(fs::path(dir) / "camera", ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the recording folder: " + ec.message());
  out_.open(fs::path(dir) / "streams.jsonl", std::ios::trunc);
  if (!out_) throw std::runtime_error(dir + "/streams.jsonl: cannot open for writing");
  dir_ = dir;
  seq_ = 0;
  frames_ = 0;
}

void StreamRecorder::End() {
  if (out_.is_open()) out_.close();
}

void StreamRecorder::Write(Json event) {
  if (!out_.is_open()) return;
  event["seq"] = seq_++;
  out_ << event.dump() << '\n';
  if (!out_) throw std::runtime_error(dir_ + "/streams.jsonl: write failed");
}

void StreamRecorder::Mark(const std::string& name) {
  Write({{"dev", "marker"}, {"op", name}, {"status", {{"code", "ok"}}}});
}

std::pair<std::string, std::string> StreamRecorder::SaveFrame(const cv::Mat& left, const cv::Mat& right) {
  std::ostringstream n;
  n << "camera/" << std::setw(6) << std::setfill('0') << frames_++;
  const std::string l = n.str() + "_left.png", r = n.str() + "_right.png";
  // PNG is lossless for 8-bit images: the replay reads back the same bytes.
  if (!cv::imwrite((fs::path(dir_) / l).string(), left) || !cv::imwrite((fs::path(dir_) / r).string(), right)) {
    throw std::runtime_error(dir_ + "/" + l + ": cannot write the stereo frame");
  }
  return {l, r};
}

namespace {

Json Event(const char* dev, const char* op, const Status& s) {
  return {{"dev", dev}, {"op", op}, {"status", stream::StatusJson(s)}};
}

class RecClock : public Clock {
 public:
  RecClock(Clock* inner, StreamRecorder* rec) : inner_(inner), rec_(rec) {}
  Timestamp now() const override { return inner_->now(); }
  double period() const override { return inner_->period(); }
  Status SleepFor(double seconds) override {
    Status s = inner_->SleepFor(seconds);
    Json e = Event("clock", "sleep", s);
    e["dt"] = stream::Num(seconds);
    e["now"] = stream::Num(inner_->now());
    rec_->Write(std::move(e));
    return s;
  }

 private:
  Clock* inner_;
  StreamRecorder* rec_;
};

class RecArm : public EndEffector {
 public:
  RecArm(EndEffector* inner, StreamRecorder* rec)
      : EndEffector(inner->name(), inner->limits()), inner_(inner), rec_(rec) {}
  double period() const override { return inner_->period(); }

 protected:
  Status DoWriteSetpoint(const Pose& X) override {
    Status s = inner_->WriteSetpoint(X);
    Json e = Event("arm", "setpoint", s);
    e["X_WE"] = stream::PoseJson(X);
    rec_->Write(std::move(e));
    return s.code() == StatusCode::kFault ? Fault(s.message()) : s;
  }
  Result<EndEffectorState> DoRead() override {
    Result<EndEffectorState> r = inner_->Read();
    Json e = Event("arm", "read", r.status);
    e["state"] = stream::EndEffectorStateJson(r.value);
    rec_->Write(std::move(e));
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  EndEffector* inner_;
  StreamRecorder* rec_;
};

class RecGripper : public Gripper {
 public:
  RecGripper(Gripper* inner, StreamRecorder* rec) : Gripper(inner->name(), inner->limits()), inner_(inner), rec_(rec) {}
  GripperInfo info() const override { return inner_->info(); }

 protected:
  Status DoCommand(const GripperCommand& c) override {
    Status s = inner_->Command(c);
    Json e = Event("gripper", "command", s);
    e["command"] = stream::GripperCommandJson(c);
    rec_->Write(std::move(e));
    return s.code() == StatusCode::kFault ? Fault(s.message()) : s;
  }
  Result<GripperState> DoRead() override {
    Result<GripperState> r = inner_->Read();
    Json e = Event("gripper", "read", r.status);
    e["state"] = stream::GripperStateJson(r.value);
    rec_->Write(std::move(e));
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  Gripper* inner_;
  StreamRecorder* rec_;
};

class RecTactile : public FingertipSensor {
 public:
  RecTactile(FingertipSensor* inner, StreamRecorder* rec) : FingertipSensor(inner->name()), inner_(inner), rec_(rec) {}
  std::vector<TipInfo> tips() const override { return inner_->tips(); }

 protected:
  Result<TactileFrame> DoRead() override {
    Result<TactileFrame> r = inner_->Read();
    Json e = Event("tactile", "read", r.status);
    e["frame"] = stream::TactileFrameJson(r.value);
    rec_->Write(std::move(e));
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  FingertipSensor* inner_;
  StreamRecorder* rec_;
};

class RecCamera : public StereoCamera {
 public:
  RecCamera(StereoCamera* inner, StreamRecorder* rec) : StereoCamera(inner->name()), inner_(inner), rec_(rec) {}
  const StereoCalibration& calibration() const override { return inner_->calibration(); }

 protected:
  Result<StereoFrame> DoCapture() override {
    Result<StereoFrame> r = inner_->Capture();
    Json e = Event("camera", "capture", r.status);
    e["stamp_left"] = stream::Num(r.value.stamp_left);
    e["stamp_right"] = stream::Num(r.value.stamp_right);
    if (r.ok() && rec_->recording()) {
      const auto [l, rr] = rec_->SaveFrame(r.value.left, r.value.right);
      e["left"] = l;
      e["right"] = rr;
    }
    rec_->Write(std::move(e));
    if (r.status.code() == StatusCode::kFault) r.status = Fault(r.status.message());
    return r;
  }

 private:
  StereoCamera* inner_;
  StreamRecorder* rec_;
};

}  // namespace

RecordingRobot::RecordingRobot(const Robot& inner) : inner_(inner) {
  if (inner.clock == nullptr || inner.arm == nullptr || inner.gripper == nullptr) {
    throw std::invalid_argument("RecordingRobot: the robot needs a clock, an arm and a gripper");
  }
  clock_ = std::make_unique<RecClock>(inner.clock, &recorder_);
  arm_ = std::make_unique<RecArm>(inner.arm, &recorder_);
  gripper_ = std::make_unique<RecGripper>(inner.gripper, &recorder_);
  if (inner.tactile != nullptr) tactile_ = std::make_unique<RecTactile>(inner.tactile, &recorder_);
  robot_.clock = clock_.get();
  robot_.arm = arm_.get();
  robot_.gripper = gripper_.get();
  robot_.tactile = tactile_.get();
  set_camera(inner.camera);
}

RecordingRobot::~RecordingRobot() = default;

void RecordingRobot::set_camera(StereoCamera* camera) {
  if (camera == inner_.camera && (camera == nullptr || camera_ != nullptr)) return;
  inner_.camera = camera;
  camera_.reset();
  if (camera != nullptr) camera_ = std::make_unique<RecCamera>(camera, &recorder_);
  robot_.camera = camera_.get();
}

Status RecordingRobot::Activate(Component& c) {
  if (c.state() == LifecycleState::kError) c.Recover();
  if (c.state() == LifecycleState::kActive) {
    if (Status s = c.Deactivate(); !s.ok()) return s;
  }
  if (c.state() == LifecycleState::kUnconfigured) {
    if (Status s = c.Configure(); !s.ok()) return s;
  }
  return c.Activate();
}

Status RecordingRobot::Begin(const std::string& dir) {
  recorder_.Begin(dir);
  // What the device layer's const queries answer: the replay drivers answer the same.
  Json dev;
  dev["format"] = "graspbed-trial-recording";
  dev["version"] = 1;
  dev["clock"] = {{"period", inner_.clock->period()}, {"start", stream::Num(inner_.clock->now())}};
  dev["arm"] = {{"name", inner_.arm->name()},
                {"period", inner_.arm->period()},
                {"limits", stream::SafetyLimitsJson(inner_.arm->limits())}};
  dev["gripper"] = {{"name", inner_.gripper->name()},
                    {"info", stream::GripperInfoJson(inner_.gripper->info())},
                    {"limits", stream::SafetyLimitsJson(inner_.gripper->limits())}};
  if (inner_.tactile != nullptr) {
    Json tips = Json::array();
    for (const TipInfo& t : inner_.tactile->tips()) tips.push_back(stream::TipInfoJson(t));
    dev["tactile"] = {{"name", inner_.tactile->name()}, {"tips", tips}};
  } else {
    dev["tactile"] = nullptr;
  }
  if (inner_.camera != nullptr) {
    WriteStereoCalibration((fs::path(dir) / "calibration.yaml").string(), inner_.camera->calibration());
    dev["camera"] = {{"name", inner_.camera->name()}, {"calibration", "calibration.yaml"}};
  } else {
    dev["camera"] = nullptr;
  }
  {
    std::ofstream f(fs::path(dir) / "devices.json");
    f << dev.dump(2) << '\n';
    if (!f) throw std::runtime_error(dir + "/devices.json: write failed");
  }
  // Fixed order; the replay activates its drivers in the same order.
  for (Component* c : std::initializer_list<Component*>{arm_.get(), gripper_.get(), tactile_.get(), camera_.get()}) {
    if (c == nullptr) continue;
    if (Status s = Activate(*c); !s.ok()) return s;
  }
  return Status::Ok();
}

void RecordingRobot::End() { recorder_.End(); }

}  // namespace tb
