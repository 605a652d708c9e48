// Benchmark of the stereo front end on one rendered 640×480 pair, on ONE core (cv::setNumThreads(1),
// restored afterwards), against cv::StereoBM and cv::StereoSGBM on the same pair in the same run, and
// the disparity accuracy of the primitives vs SGBM's at the same pixels, both against the true
// disparity (scoring.h, TrueDepth: at an occluding boundary within 2 px, the occluder's depth there).
//
// Times: per stage, the front end's own wall-clock stage timings (StereoFrontEnd::Process); in total
// also the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID), which other processes on a shared
// machine do not inflate. Medians over `runs` runs after one warm-up run.
#pragma once

#include <string>

#include "algorithms/perception/stereo_front_end.h"
#include "evaluation/scene_capture.h"
#include "evaluation/scoring.h"

namespace tb {

struct VisionBenchmarkOptions {
  int runs = 10;
  StereoFrontEndParams params;
  int num_disparities = 128;  // BM/SGBM search range [0, 128): the kitchen scenes span ≈ 55–120 px
  int bm_block = 15;
  int sgbm_block = 5;
  ScoringParams scoring;
};

struct VisionBenchmarkResult {
  int width = 0, height = 0, runs = 0;
  size_t left_primitives = 0, right_primitives = 0, hypotheses = 0, primitives3d = 0;
  // Medians [ms].
  double extract_left = 0, extract_right = 0, match = 0, group = 0, external = 0, reconstruct = 0, smooth = 0,
         total_wall = 0, total_cpu = 0, bm_cpu = 0, sgbm_cpu = 0;
  double filter = 0, orientation = 0;  // match filters, contour Θ fits (StereoFrontEndTiming)
  // Disparity accuracy at the matched left primitives that have truth.
  int primitives_scored = 0;                        // matched left primitives with a true disparity
  double primitive_median_abs = 0;                  // [px]
  double primitive_within_1px = 0;                  // fraction
  int sgbm_valid = 0;                               // of those pixels, where SGBM gave a disparity
  double sgbm_median_abs = 0, sgbm_within_1px = 0;  // over sgbm_valid
  double primitive_median_abs_common = 0, primitive_within_1px_common = 0;  // the primitives at sgbm_valid
  int bm_valid = 0;
  double bm_median_abs = 0, bm_within_1px = 0;
  // The same comparison restricted to non-horizontal primitives (scoring.horizontal_deg).
  int nonh_common = 0;
  double nonh_primitive_median_abs = 0, nonh_primitive_within_1px = 0, nonh_sgbm_median_abs = 0,
         nonh_sgbm_within_1px = 0;
  // Dense: over every pixel with finite truth, right of the search range.
  double sgbm_dense_valid = 0, sgbm_dense_within_1px = 0, bm_dense_valid = 0, bm_dense_within_1px = 0;
};

// pair: a captured pair with its ground truth (SceneCapturer::Capture(..., with_truth = true)).
VisionBenchmarkResult RunVisionBenchmark(const SceneCapture& pair, const StereoCalibration& calibration,
                                         const VisionBenchmarkOptions& options = {});

// Markdown table of a result.
std::string BenchmarkMarkdown(const VisionBenchmarkResult& r);

}  // namespace tb
