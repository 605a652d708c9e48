// The in-process bench: a SimRig on the scenario's scene, its layout randomiser and (on first use) a
// simulated stereo camera (campaign/trial_bench.h gives the contract).
#pragma once

#include <memory>
#include <string>

#include "campaign/campaign_spec.h"
#include "campaign/trial_bench.h"
#include "sim/layout_randomiser.h"
#include "sim/sim_rig.h"

namespace tb {

class SimStereoCamera;

class SimBench : public TrialBench {
 public:
  // Loads the scene with the scenario's timestep and fingertip model; throws std::runtime_error naming
  // the scenario file's `scene` field on failure. Body names are checked by the caller.
  explicit SimBench(const Scenario& scenario);
  ~SimBench() override;

  Robot& robot() override { return rig_->robot(); }
  const WorldTruth& truth() const override;
  Status Reset() override;
  Status ApplyLayout(uint64_t layout_seed) override;
  Status Settle(int steps) override;
  void SetStepBudget(int64_t steps) override;
  PhysicsCounters counters() const override;
  void set_interrupt(const std::atomic<bool>* flag) override;
  StereoCamera* camera() override;
  bool has_camera() const override { return camera_ != nullptr; }
  void ReseedCamera(uint64_t seed, uint64_t first_frame) override;
  SimStereoCamera* truth_camera() override { return camera_.get(); }
  const SimWorld* world() const override { return &rig_->world(); }
  std::string where() const override { return "in-process"; }

  SimRig& rig() { return *rig_; }

 private:
  class Truth;
  Scenario scenario_;
  std::unique_ptr<SimRig> rig_;
  std::unique_ptr<Truth> truth_;
  std::unique_ptr<LayoutRandomiser> layout_;  // made on the first layout
  std::unique_ptr<SimStereoCamera> camera_;
};

}  // namespace tb
