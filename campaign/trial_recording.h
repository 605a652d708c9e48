// Recorded campaigns (testbed run --record DIR) and their replay (testbed replay DIR).
// The format is in docs/record_replay.md. In short: DIR/recording.json and DIR/scenario.yaml (the
// resolved scenario), and one folder per trial, DIR/trial_<index 6 digits>/, holding the device
// streams (devices/drivers/recording.h), trial.json (what was executed and the robot's verdict) and,
// for the trial that planned its layout, plan.json (the perception output and every slot's plan).
//
// Contract
//  - PlanRecordJson is the comparison key of a plan: the planned grasps of every slot, and for the
//    "ega" source its perception output (world-frame 3D primitives, counts), wall-clock timings left
//    out. Doubles are written round-trip exact, so equal text means bit-identical values.
//  - ReplayTrial re-runs, on the replay drivers: the planning (when the recorded trial planned and
//    the source plans from the robot alone; a source that plans with ground truth cannot be replayed
//    and its planning events are skipped), then the execution of the recorded grasp through
//    ExecuteGrasp, and compares both with the recording. A recording that does not parse throws
//    std::runtime_error naming the file and field.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "algorithms/grasping/grasp_execution.h"
#include "campaign/campaign_spec.h"
#include "campaign/grasp_source.h"

namespace tb {

inline constexpr const char* kExecuteMarker = "execute";

nlohmann::json PlannedGraspJson(const PlannedGrasp& g);
PlannedGrasp PlannedGraspFrom(const nlohmann::json& j);
nlohmann::json ExecutionLogJson(const ExecutionLog& log);
nlohmann::json PlanRecordJson(const GraspSource& source, const std::vector<PlannedGrasp>& plan);

// The execution parameters a scenario gives every trial (before per-grasp overrides).
ExecutionParams ExecutionParamsFor(const Scenario& s);
// What the executor needs of a planned grasp (the trial runner and the replay execute the same plan).
GraspPlan ExecutorPlan(const PlannedGrasp& g);

// Writes DIR/recording.json and DIR/scenario.yaml (atomically; the same content from every worker).
void WriteRecordingHeader(const std::string& dir, const Scenario& scenario);
// The trial folder of trial `index` under DIR.
std::string TrialRecordingDir(const std::string& dir, int index);

// bugprone-exception-escape flags its implicit move: the throw the check sees is inside nlohmann::json's
// own noexcept move (a struct with just a json member gets the same finding).
// NOLINTNEXTLINE(bugprone-exception-escape): see above
struct TrialReplay {
  std::string dir;
  int trial_index = -1;
  bool planned = false;              // the recorded trial planned its layout
  bool plan_replayable = false;      // ... with a source that plans from the robot alone
  bool plan_identical = false;       // replayed perception + plan == recorded, bit for bit
  int plan_grasps = 0;               // non-empty slots of the replayed plan
  int primitives = -1;               // 3D primitives of the replayed perception (ega), else -1
  bool executed = false;             // the recorded trial executed a grasp (not a reused duplicate)
  bool execution_identical = false;  // the same calls, data and verdict
  std::string outcome;               // replayed verdict
  std::string detail;                // the first difference, or "" when identical
  nlohmann::json replayed_plan;      // PlanRecordJson of the replay (null if not planned)
  bool ok() const { return (!planned || !plan_replayable || plan_identical) && (!executed || execution_identical); }
};

// Replays one trial folder with `scenario` (the recording's).
TrialReplay ReplayTrial(const std::string& trial_dir, const Scenario& scenario);
// Loads DIR/scenario.yaml and replays every trial folder, in trial order.
std::vector<TrialReplay> ReplayRecording(const std::string& dir);

}  // namespace tb
