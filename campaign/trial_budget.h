// Limits that keep a campaign finite, checked when a scenario is validated (before anything is
// stored) and enforced again while a trial runs.
//   - total trials (layouts x grasp slots) computed in 64 bits and at most kMaxCampaignTrials, so the
//     count can never wrap (it did: 1073741825 x 4 validated as 4 trials);
//   - the simulated timestep at least kMinTimestep;
//   - an upper bound of one trial's simulated time (EstimateTrialBudget: settle, every move at its
//     speed with its settle timeout, the gripper timeouts, hold, shake) at most kMaxStepsPerTrial
//     steps. The trial runner also stops a trial that steps more than twice that bound (+1000) and
//     stores it as sim_error, as a last line of defence against a wrong bound.
#pragma once

#include <cstdint>

#include "campaign/campaign_spec.h"
#include "devices/safety_limits.h"

namespace tb {

constexpr int64_t kMaxCampaignTrials = 10'000'000;
constexpr int64_t kMaxStepsPerTrial = 5'000'000;  // ~100 s of mj_step on one core for the tabletop scenes
constexpr double kMinTimestep = 1e-6;             // s

struct TrialBudget {
  double sim_seconds = 0.0;  // upper bound of one trial's simulated time
  int64_t steps = 0;         // the same in steps of `timestep`
};

// timestep: the one the world runs at (the scenario's, or the scene's own).
TrialBudget EstimateTrialBudget(const Scenario& s, double timestep, const SafetyLimits& limits);

// The step limit the runner enforces on one trial: twice the estimate plus 1000 steps.
int64_t TrialStepLimit(const TrialBudget& b);

// Throws std::runtime_error "<scenario file>: <field>: ..." when a limit above is exceeded.
void ValidateTrialBudget(const Scenario& s, int64_t slots, double timestep, const SafetyLimits& limits);

}  // namespace tb
