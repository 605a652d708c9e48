// A complete simulated robot on one scene: the world, the four simulated devices and the
// ground-truth referee, wired together. Reset() puts the world back to its initial state and cycles
// the devices through deactivate/activate so their internal state follows (as after a re-home).
#pragma once

#include <memory>
#include <string>

#include "devices/robot.h"
#include "sim/ground_truth.h"
#include "sim/sim_devices.h"
#include "sim/sim_tactile_fingertips.h"

namespace tb {

struct SimRigOptions {
  double timestep = 0.0;  // s; 0 = the scene's own
  SafetyLimits limits;
  GripperNames names;
  // Fingertip model: "load_cell" (SimFingertips, newtons) or "microjoystick" / "micronav"
  // (SimTactileFingertips, FSR quadrants in ADC counts at 10 Hz; sim/tactile/README.md).
  std::string fingertips = "load_cell";  // or "microjoystick", "micronav"
};

class SimRig {
 public:
  // Throws MujocoError (bad MJCF) or std::runtime_error (a device failed to configure), naming the file.
  explicit SimRig(const std::string& scene_path, const SimRigOptions& options = {});
  ~SimRig();

  // World back to its initial state, devices re-activated. Fails if a device cannot activate.
  Status Reset();
  // After editing the state directly (layout randomisation): recompute and re-sync the devices.
  Status Resync();

  SimWorld& world() { return *world_; }
  const GroundTruth& truth() const { return *truth_; }
  Robot& robot() { return robot_; }
  SimGripper& gripper() { return *gripper_; }
  SimEndEffector& arm() { return *arm_; }

 private:
  std::vector<Component*> devices();  // arm, gripper, fingertips: the order they are cycled in

  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<SimClock> clock_;
  std::unique_ptr<SimEndEffector> arm_;
  std::unique_ptr<SimGripper> gripper_;
  std::unique_ptr<FingertipSensor> tactile_;
  std::unique_ptr<GroundTruth> truth_;
  Robot robot_;
};

}  // namespace tb
