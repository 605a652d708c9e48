// Stage 2 of the experiment stack (experiment_spec.h → experiment_run.h → experiment_report.h), and the command
// `testbed experiment` itself (RunTactileExperiment: LoadExperimentSpec → RunExperiment → ExperimentReport).
// Each kind measures and writes its own tables and page with experiment_report.h's writers.
//
// The tactile report's experiments ([F] §3.3, §4.3, §4.4, §4.5,
// E) run in simulation through the device layer: the robot touches a bench surface, presses a scale or
// grasps the compliant cup, and reads its FSR fingertips (sim/sim_tactile_fingertips.h); the host side
// (algorithms/haptics) turns counts into forces, shares Ŝ, direction vectors P and indicators.
// Each run writes into out_dir: <name>.csv (raw data, one row per measurement), <name>_summary.csv,
// <name>.gp + <name>.png (gnuplot) and <name>.md (paper numbers beside the simulated ones, and where the
// simulation cannot match a figure, why).
//
// Kinds, scenario fields and defaults: experiments/experiment_spec.h, scenarios/tactile/README.md.
#pragma once

#include <string>

#include "experiments/experiment_report.h"
#include "experiments/experiment_spec.h"

namespace tb {

// `testbed experiment FILE --out DIR`: loads the scenario, runs it, writes the outputs. Returns 0 on
// success, 1 on a failure (bad scenario, scene, simulation fault), with the reason on stderr.
int RunTactileExperiment(const std::string& yaml_path, const std::string& out_dir);

namespace experiments {

// Runs one experiment (throws std::runtime_error naming the scenario on failure). out_dir is created.
ExperimentReport RunExperiment(const ExperimentSpec& spec, const std::string& out_dir);

// The kinds one by one (same contract).
ExperimentReport RunLinearisation(const ExperimentSpec& spec, const std::string& out_dir);
ExperimentReport RunSurfaceTouches(const ExperimentSpec& spec, const std::string& out_dir);  // tilt kinds
ExperimentReport RunSoftness(const ExperimentSpec& spec, const std::string& out_dir);
ExperimentReport RunWeight(const ExperimentSpec& spec, const std::string& out_dir);
ExperimentReport RunSensitivity(const ExperimentSpec& spec, const std::string& out_dir);

}  // namespace experiments
}  // namespace tb
