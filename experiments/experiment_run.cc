#include "experiments/experiment_run.h"

#include <exception>
#include <iostream>

namespace tb {

namespace experiments {

ExperimentReport RunExperiment(const ExperimentSpec& spec, const std::string& out_dir) {
  try {
    switch (spec.kind) {
      case ExperimentKind::kLinearisation:
        return RunLinearisation(spec, out_dir);
      case ExperimentKind::kTiltSweep:
      case ExperimentKind::kForceInvariance:
      case ExperimentKind::kTiltRoll:
        return RunSurfaceTouches(spec, out_dir);
      case ExperimentKind::kSoftness:
        return RunSoftness(spec, out_dir);
      case ExperimentKind::kWeight:
        return RunWeight(spec, out_dir);
      case ExperimentKind::kSensitivity:
        return RunSensitivity(spec, out_dir);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error((spec.file.empty() ? spec.name : spec.file) + ": " + e.what());
  }
  throw std::logic_error("RunExperiment: unhandled experiment kind");
}

}  // namespace experiments

int RunTactileExperiment(const std::string& yaml_path, const std::string& out_dir) {
  try {
    const experiments::ExperimentSpec spec = experiments::LoadExperimentSpec(yaml_path);
    const experiments::ExperimentReport rep = experiments::RunExperiment(spec, out_dir);
    std::cout << "experiment " << rep.name << " (" << rep.kind << "): wrote";
    for (const auto& f : rep.files) std::cout << "\n  " << f;
    std::cout << "\n";
    for (const auto& [k, v] : rep.metrics) std::cout << "  " << k << " = " << v << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "experiment failed: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tb
