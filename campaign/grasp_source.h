// Where the grasps of a trial come from: the plug-in point for generated grasps.
// A GraspSource turns one randomised layout into a list of planned grasps. The built-in "scripted"
// source reads them from the scenario; perception-driven sources (e.g. EGA from stereo primitives)
// register themselves under their own name and see only the Robot.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "campaign/scenario.h"
#include "devices/robot.h"

namespace tb {

struct PlannedGrasp {
  std::string name, type, target;  // target: object body meant to be lifted ("" = unknown)
  Pose X_WE = Pose::Identity();    // TCP at grasp time
  double opening = 0.08;           // m
  bool close = true;
  bool pinch = false;
};

// The experimenter's knowledge of the layout (object poses from ground truth). Only scripted test
// harnesses may use it; a perception-driven source must plan from the Robot alone.
class ExperimenterView {
 public:
  virtual ~ExperimenterView() = default;
  virtual bool HasObject(const std::string& body) const = 0;
  virtual Pose ObjectPose(const std::string& body) const = 0;
  virtual std::vector<std::string> Objects() const = 0;
};

class GraspSource {
 public:
  virtual ~GraspSource() = default;
  virtual std::string name() const = 0;
  // The fixed number of grasp slots per layout (trial indices are layout * slots + slot).
  virtual int slots() const = 0;
  // Grasps for the current layout, at most slots(); slot i of the result is trial slot i.
  virtual std::vector<PlannedGrasp> Plan(Robot& robot, const ExperimenterView& view) = 0;
};

using GraspSourceFactory = std::function<std::unique_ptr<GraspSource>(const Scenario&)>;

// Registers a named source; the scenario's generator.name selects it. Thread-safe.
void RegisterGraspSource(const std::string& name, GraspSourceFactory factory);
// The scenario's source: its generator if named, else "scripted". Throws naming unknown generators.
std::unique_ptr<GraspSource> MakeGraspSource(const Scenario& scenario);

// The built-in source: the scenario's explicit grasps, placed in world or object frames.
class ScriptedGraspSource : public GraspSource {
 public:
  explicit ScriptedGraspSource(const Scenario& scenario);
  std::string name() const override { return "scripted"; }
  int slots() const override { return static_cast<int>(grasps_.size()); }
  std::vector<PlannedGrasp> Plan(Robot& robot, const ExperimenterView& view) override;

 private:
  std::vector<ScriptedGrasp> grasps_;
  double max_pinch_width_ = 0.0;
};

}  // namespace tb
