// Where the grasps of a trial come from: the plug-in point for generated grasps.
// A GraspSource turns one randomised layout into a list of planned grasps. It is one of two kinds,
// and the kind decides what it may see:
//   RobotGraspSource         plans from the Robot alone (its camera, its sensors): everything that
//                            could run on a real robot, e.g. the "ega" reflex;
//   ExperimenterGraspSource  also receives the ExperimenterView (ground truth): the "scripted"
//                            source (grasps placed on objects by the experimenter) and evaluation
//                            tools such as the oracle ablation. They exist only in simulation.
// The trial runner hands the view to the second kind only, so a perception-driven source cannot
// read ground truth through this interface.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "campaign/campaign_spec.h"
#include "campaign/trial_record.h"
#include "devices/robot.h"

namespace tb {
class SimStereoCamera;
class SimWorld;
}  // namespace tb

namespace tb {

struct PlannedGrasp {
  bool none = false;  // no grasp for this slot (nothing else is read)
  // target: object body meant to be lifted; "" = the object nearest the TCP; "*" = whichever object
  // the grasp lifts (the referee takes the one that rose most; for grasps planned without knowing
  // the objects, e.g. from perception).
  std::string name, type, target;
  Pose X_WE = Pose::Identity();  // TCP at grasp time
  double opening = 0.08;         // m
  bool close = true;
  bool pinch = false;
  bool side_contact = false;      // an opening grasp that must touch with the fingers' outer sides (EGA4)
  double max_pinch_width = -1.0;  // m; >= 0 overrides the scenario's verdict.max_pinch_width
  // Where a generated grasp came from (TrialRecord's hypothesis fields; defaults for scripted ones).
  std::string filter_mode;
  int variant = -1, pair_rank = -1, pair_index = -1, prim_i = -1, prim_j = -1;
  Vec3 prim_i_pos = Vec3::Zero(), prim_j_pos = Vec3::Zero();
};

// The experimenter's knowledge of the layout (object poses from ground truth, the rendered truth of
// the robot's camera). Only ExperimenterGraspSources receive it.
class ExperimenterView {
 public:
  virtual ~ExperimenterView() = default;
  virtual bool HasObject(const std::string& body) const = 0;
  virtual Pose ObjectPose(const std::string& body) const = 0;
  virtual std::vector<std::string> Objects() const = 0;
  // The simulated camera and world, for sources that score or replace perception with ground truth
  // (nullptr where there is none).
  virtual SimStereoCamera* truth_camera() const { return nullptr; }
  virtual const SimWorld* world() const { return nullptr; }
};

class GraspSource {
 public:
  virtual ~GraspSource() = default;
  virtual std::string name() const = 0;
  // The fixed number of grasp slots per layout (trial indices are layout * slots + slot).
  virtual int slots() const = 0;

  // Optional hooks (defaults: none of it).
  // True if planning needs robot.camera: the trial runner then gives the robot a (simulated) stereo
  // camera; scripted campaigns do not pay for a GL context.
  virtual bool needs_camera() const { return false; }
  // Called before planning with the layout's index and seed, so a sampling source is deterministic in
  // the layout (and not in the order layouts reach a worker).
  virtual void SetLayout(int /*layout_index*/, uint64_t /*layout_seed*/) {}
  // A JSON object describing the last plan (e.g. hypothesis counts), stored with each trial.
  virtual std::string LayoutInfo() const { return ""; }
  // Explanation images: whether slot `slot` of the current layout wants one, and drawing it
  // (end_left: the left camera's view after the trial, BGR; path: the PNG to write).
  virtual bool WantsExplanation(int /*slot*/) const { return false; }
  virtual void Explain(int /*slot*/, const TrialRecord& /*record*/, const cv::Mat& /*end_left*/,
                       const std::string& /*path*/) {}
};

// Plans from the robot alone. Grasps for the current layout, at most slots(); slot i of the result
// is trial slot i (PlannedGrasp::none: no grasp for that slot).
class RobotGraspSource : public GraspSource {
 public:
  virtual std::vector<PlannedGrasp> Plan(Robot& robot) = 0;
};

// Plans with the experimenter's knowledge; same result contract as RobotGraspSource::Plan.
class ExperimenterGraspSource : public GraspSource {
 public:
  virtual std::vector<PlannedGrasp> Plan(Robot& robot, const ExperimenterView& view) = 0;
  // True if Plan() needs the view's simulator itself (truth_camera(), world()), which only an
  // in-process bench has: the trial runner refuses such a source on a remote robot up front.
  virtual bool needs_simulator() const { return false; }
};

using GraspSourceFactory = std::function<std::unique_ptr<GraspSource>(const Scenario&)>;

// Registers a named source; the scenario's generator.name selects it. Thread-safe.
void RegisterGraspSource(const std::string& name, GraspSourceFactory factory);
// The scenario's source: its generator if named, else "scripted". Throws naming unknown generators.
std::unique_ptr<GraspSource> MakeGraspSource(const Scenario& scenario);

// The built-in source: the scenario's explicit grasps, placed in world or object frames.
class ScriptedGraspSource : public ExperimenterGraspSource {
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
