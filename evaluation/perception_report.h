// Stage 3 of the perception-report stack (perception_spec.h → perception_run.h → perception_report.h), and the
// command itself: MakePerceptionReport() = ValidatePerceptionReport → RunPerceptionPairs → tables, plots, report.md.
//
// The perception report: the stereo front end scored against rendered ground truth on simulated
// scenes over randomised layouts (object poses and colours), plus the one-core benchmark.
//
// For each scene: one SceneCapturer (one GL context); for layout k the seed LayoutSeed(seed, k)
// (sim/split_mix64.h) randomises the free objects (DefaultRandomisation), the world settles for
// settle_time, the pair and its truth are rendered, the front end runs and ScorePair (scoring.h)
// scores it. Results are pooled per scene and over all scenes.
//
// Files written to out_dir (evaluation/README.md describes every column):
//   report.md          tables and the comparison with [G] Fig. 6 (docs/primitives_stereo.md §Evaluation)
//   summary.csv        one row per scene and one "all": counts, 2D / 3D errors, match accuracy, AUCs
//   layouts.csv        one row per scene × layout
//   roc.csv            population, curve, threshold, fpr, tpr (≤ 400 points per curve)
//   auc.csv            per population and curve: AUC, P, N, kept, end point, TPR at FPR 0.05 / 0.1 / 0.2
//   wta.csv            winner-take-all accuracy per cue and population
//   primitives2d.csv, primitives3d.csv   per primitive (if per_primitive_csv)
//   benchmark.csv      the benchmark (if benchmark)
//   roc_modalities.png, roc_external.png and their .gp scripts (gnuplot, png terminal; skipped with a
//                      note in report.md if gnuplot is not installed)
// ROC (roc.h): every candidate hypothesis of every left primitive with truth; positive = correct
// (|d − d_true| < 1 px); score = 1 − the distance of that cue (orientation, phase, colour; flow only
// with a previous frame, which a single static pair has not), 1 − d_m for the combined distance, and
// "combined (c_ext >= τ)" for each external-confidence threshold τ, where hypotheses with c_ext < τ are
// removed beforehand (c_ext from one BSCE round, so every τ filters the same values exactly).
// Every stereo figure is given for two populations: "all" left primitives, and "non-horizontal" ones
// (tangent more than scoring.horizontal_deg from the epipolar direction, where a contour carries a
// disparity at all).
// Bad input (unknown scene, layouts < 1, ...) throws std::runtime_error before anything is written.
#pragma once

#include <string>
#include <vector>

#include "evaluation/perception_spec.h"

namespace tb {

// What the report found, for callers and tests (the files hold the same numbers).
struct PerceptionReportResult {
  int pairs = 0;
  std::vector<std::string> files;                                               // written, in order
  double auc_combined = 0, auc_orientation = 0, auc_phase = 0, auc_colour = 0;  // all primitives
  double auc_combined_nonh = 0;  // primitives more than horizontal_deg from the epipolar direction
  double median_3d_error_mm = 0, p90_3d_error_mm = 0, fraction_3d_over_1cm = 0, median_3d_error_nonh_mm = 0;
  double median_2d_distance_px = 0, median_2d_theta_deg = 0;
  bool plotted = false;
  // Multiple hypotheses, [0] all / [1] non-horizontal: over left primitives with truth and a kept 3D
  // primitive, the fraction whose rank 0 is correct, whose kept ones include a correct one, and the
  // mean number kept (1 when StereoFrontEndParams.hypotheses.max_hypotheses = 1).
  double recall_rank0[2] = {0, 0}, recall_kept[2] = {0, 0}, kept_per_primitive[2] = {0, 0};
};

PerceptionReportResult MakePerceptionReport(const PerceptionReportOptions& options);
// MakePerceptionReport() plus a summary on stdout. Returns 0; throws std::runtime_error on bad input.
int RunPerceptionReport(const PerceptionReportOptions& options);

}  // namespace tb
