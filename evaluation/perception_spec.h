// Stage 1 of the perception-report stack (perception_spec.h → perception_run.h → perception_report.h): the options
// of `testbed perception-report` (what the report is, what it writes: perception_report.h).
// Contract: ValidatePerceptionReport() throws std::runtime_error naming the option or scene before any work or
// output, and returns the scene files (absolute paths, in the order of options.scenes).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/perception/stereo_front_end.h"
#include "evaluation/scoring.h"
#include "sim/render/sim_stereo_camera.h"

namespace tb {

struct PerceptionReportOptions {
  std::vector<std::string> scenes = {"plate", "cup", "cup_knife", "box_cup_bottle"};  // names or paths
  int layouts = 10;                                                                   // randomised layouts per scene
  uint64_t seed = 1;                                                                  // campaign seed of the layouts
  double settle_time = 0.3;                                                           // s of physics after randomising
  double randomise_xy = 0.02;               // m, half-range of the object offsets
  double randomise_yaw = 3.14159265358979;  // rad, half-range of the object yaw
  bool randomise_colour = true;
  std::string out_dir = "results/perception";
  SimStereoCameraOptions camera;
  StereoFrontEndParams params;  // params.external.iterations must be 1 (see above)
  ScoringParams scoring;
  std::vector<double> external_thresholds = {-0.6, -0.3, 0.0, 0.3};
  bool benchmark = true;  // RunVisionBenchmark on layout 0 of the last scene
  int benchmark_runs = 10;
  bool plots = true;  // run gnuplot
  bool per_primitive_csv = true;
  bool progress = true;  // one line per pair on stderr
};

// Everything that is checked before any work or output; returns the scene files.
std::vector<std::string> ValidatePerceptionReport(const PerceptionReportOptions& options);

}  // namespace tb
