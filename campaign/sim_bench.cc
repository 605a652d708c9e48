#include "campaign/sim_bench.h"

#include <stdexcept>

#include "sim/render/sim_stereo_camera.h"

namespace tb {

class SimBench::Truth : public WorldTruth {
 public:
  explicit Truth(const GroundTruth& t) : t_(t) {}
  std::vector<std::string> Objects() const override { return t_.Objects(); }
  bool HasObject(const std::string& body) const override { return t_.HasObject(body); }
  Pose BodyPose(const std::string& body) const override { return t_.BodyPose(body); }
  Pose TcpPose() const override { return t_.TcpPose(); }

 private:
  const GroundTruth& t_;
};

SimBench::SimBench(const Scenario& scenario) : scenario_(scenario) {
  SimRigOptions opts;
  opts.timestep = scenario.timestep;
  opts.fingertips = scenario.fingertips;
  try {
    rig_ = std::make_unique<SimRig>(scenario.scene, opts);
  } catch (const std::exception& e) {
    throw std::runtime_error(scenario.source_path + ": scene: " + e.what());
  }
  truth_ = std::make_unique<Truth>(rig_->truth());
}

SimBench::~SimBench() = default;

const WorldTruth& SimBench::truth() const { return *truth_; }

Status SimBench::Reset() { return rig_->Reset(); }

Status SimBench::ApplyLayout(uint64_t layout_seed) {
  // Made here, after the caller checked the bodies, and before any layout changed a colour.
  if (layout_ == nullptr) layout_ = std::make_unique<LayoutRandomiser>(&rig_->world(), scenario_.randomise);
  layout_->Apply(layout_seed);
  return rig_->Resync();
}

Status SimBench::Settle(int steps) { return rig_->world().Step(steps); }

void SimBench::SetStepBudget(int64_t steps) {
  SimWorld& w = rig_->world();
  w.set_step_limit(steps < 0 ? -1 : w.step_count() + steps);
}

PhysicsCounters SimBench::counters() const {
  const SimWorld& w = rig_->world();
  PhysicsCounters c;
  c.steps = w.step_count();
  c.step_seconds = w.step_seconds();
  c.time = w.time();
  c.timestep = w.timestep();
  c.diverged = w.diverged();
  c.divergence = w.divergence();
  c.over_budget = w.over_budget();
  c.interrupted = w.interrupted();
  return c;
}

void SimBench::set_interrupt(const std::atomic<bool>* flag) { rig_->world().set_interrupt(flag); }

StereoCamera* SimBench::camera() {
  if (camera_ == nullptr) {
    SimStereoCameraOptions options;
    options.render.width = scenario_.camera.width;
    options.render.height = scenario_.camera.height;
    options.realism = scenario_.camera.realism;
    camera_ = std::make_unique<SimStereoCamera>(rig_->world(), options);
  }
  return camera_.get();
}

void SimBench::ReseedCamera(uint64_t seed, uint64_t first_frame) {
  if (camera_ != nullptr) camera_->ReseedRealism(seed, first_frame);
}

}  // namespace tb
