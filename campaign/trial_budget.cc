#include "campaign/trial_budget.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Timeouts of the executor's phases (algorithms/grasping/grasp_execution.cc, devices/motion.h).
constexpr double kPreShapeTimeout = 3.0, kCloseTimeout = 4.0;
constexpr double kTransferSettle = 2.0, kCarrySettle = 1.0, kRampTime = 0.1;
constexpr double kMargin = 1.0;  // s per phase: polling periods, rounding

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string Where(const Scenario& s) { return s.source_path.empty() ? "scenario" : s.source_path; }

// The phases of one trial, each with the scenario field that sets its length.
std::vector<std::pair<const char*, double>> Phases(const Scenario& s, const SafetyLimits& lim) {
  const ExecutionParams& e = s.execution;
  const double reach = (lim.workspace.max() - lim.workspace.min()).norm();  // longest straight move
  const double turn = kPi / (0.8 * lim.max_angular_speed);                  // largest reorientation
  auto move = [](double length, double speed, double settle) { return length / speed + kRampTime + settle + kMargin; };
  std::vector<std::pair<const char*, double>> p;
  p.emplace_back("settle_time", s.settle_time + kMargin);
  p.emplace_back("timestep", kPreShapeTimeout + kMargin);
  // Through the safe plane (execution.transfer_height) the transfer is up to three legs: up, across, down.
  const double legs = e.transfer_height > 0 ? 3.0 : 1.0;
  p.emplace_back("execution.transfer_speed", legs * move(reach, e.transfer_speed, kTransferSettle) + turn);
  p.emplace_back("execution.approach_speed", move(e.pregrasp_distance, e.approach_speed, kTransferSettle));
  p.emplace_back("timestep", kCloseTimeout + kMargin);
  p.emplace_back("execution.lift_speed", move(e.lift_height, e.lift_speed, kCarrySettle));
  p.emplace_back("execution.hold_time", e.hold_time + kMargin);
  if (e.shake) {
    const double one = move(2 * e.shake_amplitude, e.shake_speed, kCarrySettle);
    p.emplace_back("execution.shake_cycles", (2.0 * e.shake_cycles + 1.0) * one);
  }
  return p;
}

}  // namespace

TrialBudget EstimateTrialBudget(const Scenario& s, double timestep, const SafetyLimits& limits) {
  TrialBudget b;
  for (const auto& [field, seconds] : Phases(s, limits)) b.sim_seconds += seconds;
  const double steps = std::ceil(b.sim_seconds / timestep);
  b.steps = steps < 9e18 ? static_cast<int64_t>(steps) : INT64_MAX;
  return b;
}

int64_t TrialStepLimit(const TrialBudget& b) { return b.steps > INT64_MAX / 4 ? INT64_MAX : 2 * b.steps + 1000; }

void ValidateTrialBudget(const Scenario& s, int64_t slots, double timestep, const SafetyLimits& limits) {
  const std::string file = Where(s);
  // 64-bit product of two values that each fit in 32 bits: cannot overflow.
  const int64_t total = static_cast<int64_t>(s.layouts) * slots;
  if (total > kMaxCampaignTrials) {
    throw std::runtime_error(file + ": layouts: " + std::to_string(s.layouts) + " x " + std::to_string(slots) +
                             " grasp slots = " + std::to_string(total) + " trials; expected at most " +
                             std::to_string(kMaxCampaignTrials) +
                             " trials per campaign (split the work into several scenarios or seeds)");
  }
  if (!(timestep >= kMinTimestep)) {
    if (s.timestep > 0)
      throw std::runtime_error(file + ": timestep: expected at least " + Num(kMinTimestep) +
                               " s (or 0 for the scene's own), got " + Num(s.timestep));
    throw std::runtime_error(file + ": scene: the scene's timestep " + Num(timestep) + " s is below " +
                             Num(kMinTimestep) + " s; set `timestep` in the scenario");
  }
  const std::string limit_text = "expected at most " + std::to_string(kMaxStepsPerTrial) + " steps per trial (" +
                                 Num(kMaxStepsPerTrial * timestep) + " s simulated at a timestep of " + Num(timestep) +
                                 " s)";
  // The field whose phase alone is too long is the one to name; else the sum.
  double sum = 0.0;
  for (const auto& [field, seconds] : Phases(s, limits)) {
    sum += seconds;
    if (seconds / timestep > static_cast<double>(kMaxStepsPerTrial)) {
      throw std::runtime_error(file + ": " + field + ": makes one trial last up to " + Num(seconds) +
                               " s = " + Num(seconds / timestep) + " steps; " + limit_text);
    }
  }
  if (sum / timestep > static_cast<double>(kMaxStepsPerTrial)) {
    throw std::runtime_error(file + ": execution: one trial lasts up to " + Num(sum) + " s = " + Num(sum / timestep) +
                             " steps (settle, moves, hold, shake); " + limit_text);
  }
}

}  // namespace tb
