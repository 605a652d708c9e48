#include "evaluation/perception_spec.h"

#include <stdexcept>
#include <string>

#include "evaluation/scene_capture.h"

namespace tb {

std::vector<std::string> ValidatePerceptionReport(const PerceptionReportOptions& o) {
  if (o.scenes.empty()) throw std::runtime_error("perception report: scenes: none given");
  if (o.layouts < 1)
    throw std::runtime_error("perception report: layouts: expected >= 1, got " + std::to_string(o.layouts));
  if (o.out_dir.empty()) throw std::runtime_error("perception report: out_dir: empty");
  if (o.params.external.iterations != 1) {
    throw std::runtime_error(
        "perception report: params.external.iterations: expected 1 (the c_ext ROC filters the "
        "values of one BSCE round), got " +
        std::to_string(o.params.external.iterations));
  }
  if (o.benchmark && o.benchmark_runs < 1) throw std::runtime_error("perception report: benchmark_runs: expected >= 1");
  try {
    o.params.ValidateOrThrow();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("perception report: ") + e.what());
  }
  std::vector<std::string> paths;
  for (const std::string& s : o.scenes) paths.push_back(ResolveScenePath(s));
  return paths;
}

}  // namespace tb
