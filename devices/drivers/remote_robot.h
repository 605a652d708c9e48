// Device-layer drivers for a robot in another process, over the loopback robot protocol
// (devices/drivers/robot_link.h, docs/robot_server.md): a clock, an end effector, a gripper,
// fingertip sensors and a stereo camera whose every call is one request and one reply. This is the
// shape of a real arm's driver (a UR RTDE or Franka bridge): setpoints in, state out, each period.
//
// Contract
//  - RobotLink::Connect() connects and says hello with the scenario; the robot answers with its
//    description (device names, safety limits, gripper range, tips, control period). It throws
//    std::runtime_error naming the address on failure (refused, wrong protocol version, a scene the
//    robot does not serve).
//  - Calls are lock-step: the robot's simulator advances only inside clock.SleepFor(), so the same
//    algorithms give the same numbers as in-process, bit for bit.
//  - A lost connection, a reply that does not arrive within the link's timeout or a malformed reply
//    breaks the link: that call and every later one fail with kFault naming the reason, and each
//    device moves to Error (the watchdog of docs/hardware.md); motion routines then stop.
//  - A device the robot reports in Error after a call moves to Error here too, with the robot's
//    reason, so a faulted device refuses the next call with the same message as in-process.
//  - Lifecycle of the arm, gripper and fingertips: local (the robot's devices are active while it
//    serves); the camera's configure/activate/deactivate are forwarded.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "devices/clock.h"
#include "devices/drivers/robot_link.h"
#include "devices/end_effector.h"
#include "devices/fingertip_sensor.h"
#include "devices/gripper.h"
#include "devices/robot.h"
#include "devices/stereo_camera.h"

namespace tb {

// What the robot said about itself in reply to hello.
struct RemoteRobotInfo {
  std::string scene;  // the scene it simulates (absolute path)
  double period = 0.0;
  std::string arm_name, gripper_name, tactile_name;
  SafetyLimits arm_limits, gripper_limits;
  GripperInfo gripper;
  bool has_tactile = false;
  std::vector<TipInfo> tips;
};

// Round trips of one kind of request, for the benchmark.
struct LinkStats {
  int64_t calls = 0;
  int64_t bytes_out = 0, bytes_in = 0;
  std::vector<double> sleep_rtt_s;  // clock.sleep_for round trips (one control period each)
};

class RobotLink {
 public:
  // Connects to tcp://HOST:PORT and says hello (see above). reply_timeout_s bounds every reply.
  RobotLink(const std::string& url, const std::string& scenario_yaml, const std::string& scenario_path,
            double reply_timeout_s = 60.0);
  ~RobotLink();
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  // One request and its reply. The reply's leading Status is returned; the rest of the payload is
  // left in *rest (may be null). A broken link returns kFault "<url>: <reason>" without sending.
  Status Call(wire::Msg type, const std::string& payload, std::string* rest);
  // The reason the link broke ("" while it works).
  const std::string& broken() const { return broken_; }
  const std::string& url() const { return url_; }
  const RemoteRobotInfo& info() const { return info_; }
  // Calls fail with kFault "interrupted" once *flag is true (checked before each request).
  void set_interrupt(const std::atomic<bool>* flag) { interrupt_ = flag; }
  bool interrupted() const { return interrupted_; }
  LinkStats& stats() { return stats_; }

 private:
  void Hello(const std::string& scenario_yaml, const std::string& scenario_path);
  Status Break(const std::string& why);
  std::string url_;
  int fd_ = -1;
  double timeout_s_;
  uint32_t seq_ = 0;
  std::string broken_;
  const std::atomic<bool>* interrupt_ = nullptr;
  bool interrupted_ = false;
  RemoteRobotInfo info_;
  LinkStats stats_;
};

// The robot's devices over one link. robot().camera stays null until camera() is asked for.
class RemoteRobot {
 public:
  explicit RemoteRobot(RobotLink* link);
  ~RemoteRobot();
  Robot& robot() { return robot_; }
  // The arm, gripper and fingertips, in the order a rig cycles them.
  std::vector<Component*> devices();
  // Asks the robot to make its stereo camera (throws std::runtime_error with the robot's reason) and
  // returns the proxy (configure/activate it as any camera).
  StereoCamera* camera();
  bool has_camera() const { return camera_ != nullptr; }

 private:
  class Clock;
  class Arm;
  class Grip;
  class Tactile;
  class Camera;
  RobotLink* link_;
  std::unique_ptr<Clock> clock_;
  std::unique_ptr<Arm> arm_;
  std::unique_ptr<Grip> gripper_;
  std::unique_ptr<Tactile> tactile_;
  std::unique_ptr<Camera> camera_;
  Robot robot_;
};

}  // namespace tb
