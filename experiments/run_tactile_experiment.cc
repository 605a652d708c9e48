// run_tactile_experiment FILE OUT_DIR: one tactile scenario → CSV, PNG, Markdown in OUT_DIR.
// (The testbed CLI's `experiment FILE --out DIR` calls the same function.)
#include <cstdio>

#include "experiments/tactile_experiments.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: run_tactile_experiment SCENARIO.yaml OUT_DIR\n");
    return 2;
  }
  return tb::RunTactileExperiment(argv[1], argv[2]);
}
