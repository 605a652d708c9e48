// Recording drivers: decorators that implement the device interfaces by forwarding to another
// driver (simulated or real) and write every call that reaches a driver, with its result and the
// device timestamps, to a trial folder (docs/record_replay.md). The replay drivers
// (devices/drivers/replay.h) read that folder back and implement the same interfaces.
//
// Contract
//  - RecordingRobot wraps a Robot whose devices are Active (and stay owned by the caller).
//    Begin(dir) creates the folder (it must not exist), writes devices.json (limits, ranges, tip
//    units, periods, calibration.yaml) and the clock's start time, then (re)activates the wrappers;
//    the end effector's activation read is the first arm event. End() closes the folder's files.
//  - Between Begin and End every do_* call of every wrapper appends one line to streams.jsonl, in
//    call order, numbered by "seq"; stereo frames are written losslessly as PNGs under camera/.
//    Outside a trial the wrappers only forward.
//  - A kFault result from the wrapped driver also faults the wrapper (as it faulted the driver), so
//    the calls that follow are refused by the device layer in the recording and in the replay alike.
//  - Requests the device layer refuses (safety limits, bad arguments) never reach a driver and are
//    not recorded: the replay refuses them again in the same base-class code.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "devices/robot.h"

namespace tb {

// Appends events to one trial folder at a time.
class StreamRecorder {
 public:
  // Creates `dir` (its parent must exist or be creatable; `dir` itself must not exist) and opens
  // streams.jsonl. Throws std::runtime_error naming the path.
  void Begin(const std::string& dir);
  void End();
  bool recording() const { return out_.is_open(); }
  const std::string& dir() const { return dir_; }
  // Appends `event` with "seq" set; no-op outside a trial.
  void Write(nlohmann::json event);
  // A marker event {"dev": "marker", "op": name}: a phase boundary the replay can find again.
  void Mark(const std::string& name);
  // Writes the pair as camera/<n>_left.png and _right.png; returns the relative paths.
  std::pair<std::string, std::string> SaveFrame(const cv::Mat& left, const cv::Mat& right);

 private:
  std::string dir_;
  std::ofstream out_;
  long seq_ = 0;
  int frames_ = 0;
};

class RecordingRobot {
 public:
  // `inner.clock`, `.arm` and `.gripper` are required; tactile and camera may be null (and the
  // camera may be set later with set_camera, before Begin).
  explicit RecordingRobot(const Robot& inner);
  ~RecordingRobot();
  void set_camera(StereoCamera* camera);

  // Starts a trial folder (see the contract above). Throws std::runtime_error if the folder cannot be
  // made; returns a non-ok Status if a wrapper cannot activate.
  Status Begin(const std::string& dir);
  void End();
  // The recording robot: hand this to algorithms instead of the inner one.
  Robot& robot() { return robot_; }
  StreamRecorder& recorder() { return recorder_; }

 private:
  Status Activate(Component& c);
  Robot inner_;
  StreamRecorder recorder_;
  std::unique_ptr<Clock> clock_;
  std::unique_ptr<EndEffector> arm_;
  std::unique_ptr<Gripper> gripper_;
  std::unique_ptr<FingertipSensor> tactile_;
  std::unique_ptr<StereoCamera> camera_;
  Robot robot_;
};

}  // namespace tb
