// A bench whose simulator runs in another process (`testbed serve-robot`), reached over the loopback
// robot protocol (docs/robot_server.md): the devices are RemoteRobot's proxies, the experimenter's
// calls (reset, layout, settle, counters, ground truth) are requests of their own. With it,
// `testbed run S.yaml --robot tcp://127.0.0.1:PORT` gives the same trials as in-process.
#pragma once

#include <memory>
#include <string>

#include "campaign/campaign_spec.h"
#include "campaign/trial_bench.h"
#include "devices/drivers/remote_robot.h"

namespace tb {

class RemoteBench : public TrialBench {
 public:
  // Connects to `url` and hands the robot the scenario (fully resolved); throws std::runtime_error
  // naming the address if the robot is not there or refuses it (another scene, another version).
  RemoteBench(const Scenario& scenario, const std::string& url, double reply_timeout_s = 60.0);
  ~RemoteBench() override;

  Robot& robot() override { return remote_->robot(); }
  const WorldTruth& truth() const override;
  Status Reset() override;
  Status ApplyLayout(uint64_t layout_seed) override;
  Status Settle(int steps) override;
  void SetStepBudget(int64_t steps) override;
  PhysicsCounters counters() const override;
  void set_interrupt(const std::atomic<bool>* flag) override { link_->set_interrupt(flag); }
  StereoCamera* camera() override { return remote_->camera(); }
  bool has_camera() const override { return remote_->has_camera(); }
  void ReseedCamera(uint64_t seed, uint64_t first_frame) override;
  std::string where() const override { return link_->url(); }
  std::string broken() const override { return link_->broken(); }

  RobotLink& link() { return *link_; }

 private:
  class Truth;
  // After the robot re-activated its devices (reset, layout): the proxies follow, as SimRig does.
  Status CycleDevices();
  std::unique_ptr<RobotLink> link_;
  std::unique_ptr<RemoteRobot> remote_;
  std::unique_ptr<Truth> truth_;
};

}  // namespace tb
