// Replay drivers: the device layer played back from a trial folder written by the recording
// drivers (devices/drivers/recording.h; format in docs/record_replay.md).
//
// Contract
//  - ReplayRobot(dir) reads devices.json, calibration.yaml and streams.jsonl; a missing file or a bad
//    line throws std::runtime_error naming the file, the line and the field. Start() configures and
//    activates the drivers in the recording's order.
//  - Every call that reaches a replay driver takes the next recorded event. It must be the same call
//    (device and operation) with the same arguments, bit for bit (a setpoint, a gripper command, a
//    clock step); it then returns the recorded result: the readings, the timestamps, the status.
//    Anything else is a divergence: the driver faults with a message naming the event, and
//    divergence() keeps the first one. So an algorithm replayed on its own recording either makes
//    exactly the same calls and sees exactly the same data, or the replay says where it did not.
//  - Frames come back from the PNGs as recorded (lossless); the clock's now() is the time recorded
//    after the last step.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "devices/robot.h"

namespace tb {

class ReplaySession;

class ReplayRobot {
 public:
  explicit ReplayRobot(const std::string& dir);
  ~ReplayRobot();
  Status Start();
  Robot& robot() { return robot_; }

  // The recording's marker event `name` (StreamRecorder::Mark) must come next; with `skip`, every
  // event before it is passed over (e.g. planning that cannot be replayed). False (and a divergence)
  // if it is not there.
  bool TakeMarker(const std::string& name, bool skip);

  bool diverged() const;
  const std::string& divergence() const;
  size_t consumed() const;  // events replayed so far
  size_t total() const;     // events in the recording
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::unique_ptr<ReplaySession> session_;
  std::unique_ptr<Clock> clock_;
  std::unique_ptr<EndEffector> arm_;
  std::unique_ptr<Gripper> gripper_;
  std::unique_ptr<FingertipSensor> tactile_;
  std::unique_ptr<StereoCamera> camera_;
  Robot robot_;
};

}  // namespace tb
