#include "sim/sim_rig.h"

#include <stdexcept>

namespace tb {

SimRig::SimRig(const std::string& scene_path, const SimRigOptions& options) {
  options.limits.ValidateOrThrow();
  world_ = SimWorld::Load(scene_path, options.timestep);
  clock_ = std::make_unique<SimClock>(world_.get());
  arm_ = std::make_unique<SimEndEffector>(world_.get(), options.limits, options.names);
  gripper_ = std::make_unique<SimGripper>(world_.get(), options.limits, options.names);
  if (options.fingertips == "load_cell") {
    tactile_ = std::make_unique<SimFingertips>(world_.get(), options.names);
  } else {
    SimTactileOptions tactile_options;
    try {
      tactile_options = MakeSimTactileOptions(options.fingertips, 1, "SimRigOptions.fingertips");
    } catch (const std::runtime_error&) {
      throw std::runtime_error(scene_path + ": SimRigOptions.fingertips = '" + options.fingertips +
                               "': expected one of load_cell, microjoystick, micronav");
    }
    tactile_ = std::make_unique<SimTactileFingertips>(world_.get(), tactile_options, options.names);
  }
  truth_ = std::make_unique<GroundTruth>(world_.get(), options.names);
  for (Component* c : std::initializer_list<Component*>{arm_.get(), gripper_.get(), tactile_.get()}) {
    if (Status s = c->Configure(); !s.ok()) {
      throw std::runtime_error(scene_path + ": cannot configure " + c->name() + ": " + s.message());
    }
  }
  robot_.clock = clock_.get();
  robot_.arm = arm_.get();
  robot_.gripper = gripper_.get();
  robot_.tactile = tactile_.get();
  if (Status s = ReactivateAll(devices()); !s.ok()) throw std::runtime_error(scene_path + ": " + s.message());
}

SimRig::~SimRig() = default;

std::vector<Component*> SimRig::devices() { return {arm_.get(), gripper_.get(), tactile_.get()}; }

Status SimRig::Reset() {
  if (Status s = DeactivateAll(devices()); !s.ok()) return s;
  world_->Reset();
  return ReactivateAll(devices());
}

Status SimRig::Resync() {
  if (Status s = DeactivateAll(devices()); !s.ok()) return s;
  world_->Forward();
  return ReactivateAll(devices());
}

}  // namespace tb
