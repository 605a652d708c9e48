#include "evaluation/verify_spec.h"

#include <stdexcept>

#include "evaluation/scene_capture.h"

namespace tb {

std::vector<std::string> ValidateVerifyOptions(const VerifyOptions& options) {
  if (options.scenes.empty()) throw std::runtime_error("verify: --scenes: expected at least one scene");
  if (options.layouts < 0) throw std::runtime_error("verify: --layouts: expected >= 0");
  std::vector<std::string> all = options.scenes;
  all.insert(all.end(), options.held_out.begin(), options.held_out.end());
  for (const std::string& s : all) (void)ResolveScenePath(s);  // fails naming the scene
  options.run.voting.ValidateOrThrow();
  options.run.monos.ValidateOrThrow();
  options.run.probe_params.ValidateOrThrow();
  return all;
}

}  // namespace tb
