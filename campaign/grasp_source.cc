#include "campaign/grasp_source.h"

#include <mutex>
#include <stdexcept>

namespace tb {

// The built-in generated source, defined in ega_source.cc. Referenced from here so that the linker
// keeps that object file of the static library (a self-registering static initialiser would be dropped).
GraspSourceFactory EgaGraspSourceFactory();

namespace {

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}

std::map<std::string, GraspSourceFactory>& Registry() {
  // Built-ins first; RegisterGraspSource may replace them.
  static std::map<std::string, GraspSourceFactory> r{{"ega", EgaGraspSourceFactory()}};
  return r;
}

}  // namespace

void RegisterGraspSource(const std::string& name, GraspSourceFactory factory) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry()[name] = std::move(factory);
}

std::unique_ptr<GraspSource> MakeGraspSource(const Scenario& scenario) {
  if (!scenario.generator || scenario.generator->name == "scripted") {
    return std::make_unique<ScriptedGraspSource>(scenario);
  }
  std::lock_guard<std::mutex> lock(RegistryMutex());
  auto it = Registry().find(scenario.generator->name);
  if (it == Registry().end()) {
    std::string known = "scripted";
    for (const auto& [k, v] : Registry()) known += ", " + k;
    throw std::runtime_error(scenario.source_path + ": generator.name: unknown grasp generator '" +
                             scenario.generator->name + "' (known: " + known + ")");
  }
  return it->second(scenario);
}

ScriptedGraspSource::ScriptedGraspSource(const Scenario& scenario)
    : grasps_(scenario.grasps), max_pinch_width_(scenario.execution.max_pinch_width) {}

std::vector<PlannedGrasp> ScriptedGraspSource::Plan(Robot& /*robot*/, const ExperimenterView& view) {
  std::vector<PlannedGrasp> out;
  out.reserve(grasps_.size());
  for (const ScriptedGrasp& g : grasps_) {
    PlannedGrasp p;
    p.name = g.name;
    p.type = g.type;
    p.opening = g.opening;
    p.close = g.mode != "open";
    p.pinch = g.type.find("pinch") != std::string::npos && max_pinch_width_ > 0.0;
    Pose X_WF = Pose::Identity();
    if (g.frame != "world") X_WF = view.ObjectPose(g.frame);
    p.target = !g.target.empty() ? g.target : (g.frame != "world" ? g.frame : "");
    Pose X_FE;
    if (!MakeToolPose(g.position, g.approach, g.closing, &X_FE)) {
      throw std::runtime_error("grasp '" + g.name + "': approach and closing directions are degenerate");
    }
    p.X_WE = X_WF * X_FE;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace tb
