// The campaign-runner benchmark: trials per second on one worker for a scripted campaign, the share
// of that time spent inside mj_step (measured in the same run), the speed-up on N workers, and the
// memory one worker costs. Prints a Markdown table; returns a process exit code.
#pragma once

#include <string>

namespace tb {

struct BenchOptions {
  std::string scenario = "scenarios/bench_cup.yaml";
  int trials = 200;  // trials to run (the scenario's layouts are cut or repeated to this many)
  int workers = 2;   // for the parallel run
};

int RunBenchmark(const BenchOptions& options);

}  // namespace tb
