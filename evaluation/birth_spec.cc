#include "evaluation/birth_spec.h"

#include <stdexcept>
#include <string>

namespace tb {

Scenario ValidateBirthOptions(const BirthOptions& o) {
  o.params.ValidateOrThrow();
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
