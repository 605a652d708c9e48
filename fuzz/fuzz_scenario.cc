// Fuzz target: the scenario parser (campaign/campaign_spec.h), on YAML text.
// Contract checked beyond "no crash": a rejected input throws std::runtime_error naming the file; an
// accepted one round-trips: parsing ResolvedScenarioYaml(s) gives the same hash, and that text is a
// fixed point of parse + write (the resume logic relies on both).
// Relative scene paths resolve against the repository root (the corpus is written that way).
#include <stdexcept>
#include <string>

#include "campaign/campaign_spec.h"
#include "fuzz/fuzz_target.h"

#ifndef TB_SOURCE_DIR
#error "TB_SOURCE_DIR must name the repository root"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using tb::fuzz::FuzzViolation;
  static const std::string kName = "fuzz_scenario.yaml";
  const std::string text(reinterpret_cast<const char*>(data), size);
  tb::Scenario s;
  try {
    s = tb::ParseScenario(text, kName, TB_SOURCE_DIR);
  } catch (const std::runtime_error& e) {
    tb::fuzz::ExpectNamedError(e.what(), kName);
    return 0;
  } catch (const std::exception& e) {
    FuzzViolation(std::string("ParseScenario threw a non-runtime_error: ") + e.what());
  }
  const std::string resolved = tb::ResolvedScenarioYaml(s);
  tb::Scenario again;
  try {
    again = tb::ParseScenario(resolved, kName, TB_SOURCE_DIR);
  } catch (const std::exception& e) {
    FuzzViolation(std::string("the resolved text of an accepted scenario is rejected: ") + e.what() +
                  "\n--- resolved ---\n" + resolved);
  }
  if (tb::ScenarioHash(again) != tb::ScenarioHash(s)) FuzzViolation("the scenario hash changes on a round trip");
  if (tb::ResolvedScenarioYaml(again) != resolved) {
    FuzzViolation("the resolved text is not a fixed point of parse + write:\n" + resolved);
  }
  return 0;
}
