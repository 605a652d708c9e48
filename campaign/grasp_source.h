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
#include "campaign/trial_record.h"
#include "devices/robot.h"

namespace tb {

struct PlannedGrasp {
  // target: object body meant to be lifted; "" = the object nearest the TCP; "*" = whichever object
  // the grasp lifts (the referee takes the one that rose most; for grasps planned without knowing
  // the objects, e.g. from perception).
  std::string name, type, target;
  Pose X_WE = Pose::Identity();    // TCP at grasp time
  double opening = 0.08;           // m
  bool close = true;
  bool pinch = false;
  bool side_contact = false;       // an opening grasp that must touch with the fingers' outer sides (EGA4)
  double max_pinch_width = -1.0;   // m; >= 0 overrides the scenario's verdict.max_pinch_width
  // Where a generated grasp came from (TrialRecord's hypothesis fields; defaults for scripted ones).
  std::string filter_mode;
  int variant = -1, pair_rank = -1, pair_index = -1, prim_i = -1, prim_j = -1;
  Vec3 prim_i_pos = Vec3::Zero(), prim_j_pos = Vec3::Zero();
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

  // Optional hooks (defaults: none of it).
  // True if Plan() needs robot.camera: the trial runner then gives the robot a (simulated) stereo
  // camera; scripted campaigns do not pay for a GL context.
  virtual bool needs_camera() const { return false; }
  // Called before Plan() with the layout's index and seed, so a sampling source is deterministic in
  // the layout (and not in the order layouts reach a worker).
  virtual void SetLayout(int /*layout_index*/, uint64_t /*layout_seed*/) {}
  // A JSON object describing the last Plan() (e.g. hypothesis counts), stored with each trial.
  virtual std::string LayoutInfo() const { return ""; }
  // Explanation images: whether slot `slot` of the current layout wants one, and drawing it
  // (end_left: the left camera's view after the trial, BGR; path: the PNG to write).
  virtual bool WantsExplanation(int /*slot*/) const { return false; }
  virtual void Explain(int /*slot*/, const TrialRecord& /*record*/, const cv::Mat& /*end_left*/,
                       const std::string& /*path*/) {}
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
