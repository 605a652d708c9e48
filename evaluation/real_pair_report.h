// Scoring the stereo front end on a REAL rectified image pair against a Middlebury-format disparity
// image (8- or 16-bit, value = disparity in pixels of the ground-truth image, 0 = unknown), and
// comparing with cv::StereoSGBM and cv::StereoBM at the same pixels.
//
// Pixels scored: every matched left primitive whose position has a ground-truth disparity (nearest
// ground-truth pixel of the primitive's sub-pixel position). Each method is read at exactly those
// pixels: ours = the chosen hypothesis' disparity; SGBM / BM = their dense map at the rounded pixel,
// where an invalid value is counted separately and not in the error figures.
// Ground-truth scale S: the ground-truth image is S times the size of the images (S = 1: the same
// size); a pixel x of the images is ground-truth pixel S·x + (S − 1)/2 (area downsampling), and a
// ground-truth value g is g / S image pixels.
// Times: thread CPU time with cv::setNumThreads(1), median over `runs` runs after one warm-up.
// Bad input (unreadable image, sizes that differ from each other or the calibration, a ground truth
// whose size matches neither the images nor gt_scale, an unreadable or unrectified calibration)
// throws std::runtime_error naming the file, before anything is written.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "algorithms/perception/stereo_front_end.h"

namespace tb {

struct RealPairOptions {
  std::string left_image, right_image, calibration_file, gt_disparity;
  double gt_scale = 1.0;    // ground-truth image size / image size
  int downscale = 1;        // resize the input images by 1/downscale (INTER_AREA) before use
  int num_disparities = 0;  // BM/SGBM range [0, n); 0 = from the ground truth's maximum, a multiple of 16
  int bm_block = 15, sgbm_block = 5;
  // The front end searches the disparities BM and SGBM search, [0, num_disparities − 1] (its
  // StereoMatchParams.min/max_disparity are set so); false = its own range (params.matching).
  bool same_disparity_range = true;
  int runs = 5;                  // timing runs (after one warm-up)
  double horizontal_deg = 20.0;  // "near-horizontal" primitives: tangent within this of the rows
  // Error analysis: a primitive is at a depth discontinuity if the known ground truth within this
  // radius [image px] spreads by more than discontinuity_px, or an unknown ground-truth pixel is there.
  int discontinuity_radius = 3;
  double discontinuity_px = 2.0;
  std::string out_dir;  // "" = write nothing (score only)
  StereoFrontEndParams params;
  // RunRealPairReport also scores scales 1, 2, 3 and all three (real_pair_scales.h): real_scales.csv
  // and a "Scales" section of the report. Four more scoring runs.
  bool scale_table = false;
};

struct RealMethodScore {
  std::string method, population;  // "ours" / "sgbm" / "bm"; "all" / "non-horizontal" / "depth-reliable"
  int left_primitives = 0;         // left primitives in the population
  int matched = 0;                 // of those, matched by the front end (same for every method)
  int scored = 0;                  // matched with ground truth: the pixels compared
  int invalid = 0;                 // of the scored pixels, where this method gave no value
  double median_abs = 0, over_1px = 0, over_2px = 0;  // over the valid scored pixels [px], fractions
  double ms = 0;                                      // one thread, whole method
};

// One left primitive, for diagnosing the matcher (real_primitives.csv): where it is, what each method
// says at its pixel, and whether any of the front end's candidates for it was right.
struct RealPrimitiveRow {
  int index = -1;  // into the left primitive list
  double x = 0, y = 0, theta_deg = 0;
  bool non_horizontal = false;                    // tangent more than horizontal_deg off the rows
  double gt = 0;                                  // ground-truth disparity [px]; 0 = unknown
  double ours = std::nan("");                     // the chosen hypothesis' (refined) disparity; NaN = unmatched
  double sgbm = std::nan(""), bm = std::nan("");  // dense maps at the rounded pixel; NaN = invalid
  int depth_reliable = -1;                        // -1: no 3D primitive; 0 / 1: its depth_reliable flag
  int candidates = 0;                             // stereo candidates (hypotheses) of this primitive
  // Rank (by multi-modal distance d_m, 0 = smallest) of the candidate nearest the ground truth if it
  // is within 1 px, else -1 (no candidate was right: the matcher could not have chosen well). -1 too
  // without ground truth.
  int correct_rank = -1;
  double best_distance = std::nan(""), correct_distance = std::nan("");  // d_m of the chosen / that one
  // Ground truth around the primitive (within discontinuity_radius image px): the spread (max − min)
  // of the known disparities [px] and whether an unknown (occluded) ground-truth pixel is there.
  double gt_spread = 0;
  bool gt_unknown_near = false;
  double gt_lo_near = 0, gt_hi_near = 0;  // the smallest / largest known disparity there (0: none)
};

// One row of the error analysis of ours (report.md "Error analysis"): the scored primitives of a class
// and how many of them are more than 1 px off (and of those, how many by at most 2 px).
struct RealErrorClass {
  std::string name;
  int scored = 0, over_1px = 0, over_1px_within_2px = 0;
  // The same pixels for SGBM: where it has a value, how many of those it is more than 1 px off, and
  // ours more than 1 px off at those pixels (like for like).
  int sgbm_valid = 0, sgbm_over_1px = 0, ours_over_1px_sgbm_valid = 0;
};

struct RealPairResult {
  int width = 0, height = 0, num_disparities = 0;
  size_t left = 0, right = 0, hypotheses = 0, primitives3d = 0;
  std::vector<RealMethodScore> scores;
  StereoFrontEndTiming stages;  // medians of the front end's per-stage wall times (one thread)
  double ours_ms = 0, sgbm_ms = 0, bm_ms = 0;
  std::vector<std::string> files;
  // Multiple hypotheses (params.hypotheses): over the matched left primitives with ground truth, the
  // fraction whose best hypothesis is within 1 px of it, whose kept ones (best and alternatives with a
  // 3D primitive) include one within 1 px, and the mean number kept.
  int max_hypotheses = 1, kept_scored = 0;
  double rank0_within_1px = 0, kept_within_1px = 0, kept_per_primitive = 0;
  std::vector<RealPrimitiveRow> rows;  // every left primitive (real_primitives.csv)
  // Of the scored primitives more than 1 px off: how many had no candidate within 1 px (a matching
  // problem upstream of the choice: features or search range), and how many had one but chose another.
  int wrong = 0, wrong_no_correct_candidate = 0, wrong_correct_not_chosen = 0;
  // Ours on the same pixels as SGBM's figure (those where SGBM has a value): SGBM's invalid pixels
  // (occlusions, weak texture) are left out of its error, so this is the like-for-like comparison.
  int scored_sgbm_valid = 0;
  double ours_over_1px_sgbm_valid = std::nan("");
  // Error analysis of ours over the scored primitives: overlapping classes (near-horizontal, at a
  // ground-truth discontinuity, SGBM invalid, no correct candidate, correct candidate not chosen,
  // and SGBM-valid away from discontinuities), then `error_cascade`: every primitive more than 1 px
  // off assigned to the first class that applies, in that order, with "1-2 px" (sub-pixel) before
  // the two candidate classes.
  std::vector<RealErrorClass> error_classes, error_cascade;
  // Of the primitives at a discontinuity more than 1 px off: how many lie within the range of the known
  // ground truth around them, ±1 px (the disparity of the other side of the boundary, or between):
  // ours, and SGBM at its valid pixels of that class.
  int disc_over_1px_in_range = 0, sgbm_disc_over_1px = 0, sgbm_disc_over_1px_in_range = 0;
  const RealMethodScore* Find(const std::string& method, const std::string& population) const;
};

RealPairResult ScoreRealPair(const RealPairOptions& options);

// Sets one front-end parameter from "key=value" (the command line's --param), so a run with an
// earlier configuration can be reproduced: patch_radius, patch_weight, uniqueness_ratio,
// uniqueness_gap, left_right_check, lr_tolerance, subpixel_refine, contour_orientation, contour_hops,
// contour_radius, contour_quadratic, contour_snap, contour_borrow_hops, contour_min_points,
// contour_min_extent, contour_max_angle, contour_max_offset, contour_outlier_factor,
// use_external_confidence, external_threshold, smoothing_iterations, epipolar_tolerance,
// w_orientation, w_phase, w_colour, reliable_conditioning, max_hypotheses, hypothesis_margin,
// hypothesis_separation, hypothesis_unmatched; scale=S (one of [P]'s scales 1..3 alone, with its
// Table 1 parameters) and scales=1,2,3 (a comma-separated subset, each processed on its own and the
// results concatenated). Throws std::runtime_error naming the key.
void SetFrontEndParam(const std::string& key_value, StereoFrontEndParams* params);
// ScoreRealPair + real.csv and report.md in out_dir + one line on stdout. Returns 0.
int RunRealPairReport(const RealPairOptions& options);

}  // namespace tb
