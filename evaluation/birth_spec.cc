#include "evaluation/birth_spec.h"

#include <stdexcept>
#include <string>

namespace tb {

BirthVariant ParseBirthVariant(const std::string& spec, const objectbirth::AccumulatorParams& base) {
  BirthVariant v;
  v.spec = spec;
  v.params = base;
  const size_t colon = spec.find(':');
  v.name = spec.substr(0, colon);
  if (v.name.empty()) throw std::invalid_argument("birth: --variant '" + spec + "': expected NAME:key=value,...");
  std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  size_t pos = 0;
  while (pos < rest.size()) {
    size_t end = rest.find(',', pos);
    if (end == std::string::npos) end = rest.size();
    const std::string kv = rest.substr(pos, end - pos);
    pos = end + 1;
    const size_t eq = kv.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("birth: --variant " + v.name + ": '" + kv + "': expected key=value");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    double x = 0;
    try {
      size_t used = 0;
      x = std::stod(value, &used);
      if (used != value.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw std::invalid_argument("birth: --variant " + v.name + ": " + key + ": expected a number, got '" + value +
                                  "'");
    }
    if (key == "r2d")
      v.params.confirm.r2d_px = x;
    else if (key == "t_theta")
      v.params.confirm.t_theta_deg = x;
    else if (key == "keep")
      v.params.bayes.keep = x;
    else if (key == "margin")
      v.params.gripper.margin = x;
    else if (key == "keep_unreliable")
      v.params.skip_unreliable_depth = x == 0;
    else if (key == "explain_nearest")
      v.params.explain_nearest_only = x != 0;
    else if (key == "disparity")
      v.params.confirm.disparity_px = x;
    else if (key == "compete")
      v.params.compete_hypotheses = x != 0;
    else if (key == "depth_agree")
      v.params.depth_agree_px = x;
    else if (key == "rescue")
      v.params.depth_rescue = static_cast<int>(x);
    else if (key == "prune")
      v.params.prune = x != 0;
    else if (key == "siblings")
      v.params.explain_siblings = x != 0;
    else if (key == "all_hypotheses")
      v.params.all_hypotheses = x != 0;
    else if (key == "generator")
      v.params.generator_min = static_cast<int>(x);
    else if (key == "sweep")
      v.params.generator_sweep = x != 0;
    else if (key == "generator_ray_tol")
      v.params.generator_ray_tol = x;
    else
      throw std::invalid_argument("birth: --variant " + v.name + ": unknown key '" + key + "'");
  }
  try {
    v.params.ValidateOrThrow();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("birth: --variant " + v.name + ": " + e.what());
  }
  return v;
}

Scenario ValidateBirthOptions(const BirthOptions& o) {
  o.params.ValidateOrThrow();
  for (const std::string& v : o.variants) ParseBirthVariant(v, o.params.accumulator);
  o.front_end.ValidateOrThrow();
  if (o.layout < 0) throw std::invalid_argument("birth: --layout: expected >= 0, got " + std::to_string(o.layout));
  if (!(o.surface_tolerance > 0)) throw std::invalid_argument("birth: surface tolerance: expected > 0 m");
  if (o.calibration != "model" && o.calibration != "estimated")
    throw std::invalid_argument("birth: calibration: expected 'model' or 'estimated', got '" + o.calibration + "'");
  o.hand_eye.ValidateOrThrow();
  Scenario scenario = LoadScenario(o.scenario);
  if (o.layout >= scenario.layouts)
    throw std::invalid_argument(o.scenario + ": --layout " + std::to_string(o.layout) + ": the scenario has " +
                                std::to_string(scenario.layouts) + " layouts");
  return scenario;
}

}  // namespace tb
