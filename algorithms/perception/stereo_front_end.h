// The whole stereo front end of one rectified frame pair (docs/primitives_stereo.md), in the order of [G]:
// 2D primitives in both images → epipolar candidates with multi-modal distances → grouping in each
// image → external confidence (BSCE) filter and re-selection → 3D primitives of the best hypotheses
// → interpolation along groups. One object per camera rig: it keeps work buffers between frames.
//
// Scales (docs/primitives_stereo.md §Scales): by default one scale, `primitives`. With `scales` = {1, 2, 3}
// (or any subset) each listed scale of [P] runs the whole chain above on its own, as the paper
// processes its scales independently: primitives, matches, groups and 3D primitives never mix
// scales. The results are then concatenated in the order listed, every index shifted, so that a
// consumer sees one StereoPerception; Primitive2D::scale says which scale each primitive came from.
#pragma once

#include <vector>

#include "algorithms/perception/grouping.h"
#include "algorithms/perception/primitive2d.h"
#include "algorithms/perception/primitive3d.h"
#include "algorithms/perception/stereo_matching.h"
#include "devices/stereo_camera.h"

namespace tb {

struct StereoFrontEndParams {
  PrimitiveParams primitives;
  StereoMatchParams matching;
  GroupingParams grouping;
  ExternalConfidenceParams external;  // threshold −0.3 ([G]: best overall)
  bool use_external_confidence = true;
  int smoothing_iterations = 3;  // [G] Fig. 7c
  ReconstructionParams reconstruction;
  ContourOrientationParams contour_orientation;  // Θ from a 3D line through collinear neighbours
  // Empty: one scale with `primitives`. Else the scales to run (each 1..3, no repeats), each with
  // PrimitiveParams::ForScale(s) (the `primitives` member is then unused).
  std::vector<int> scales;
  // Several 3D primitives per left primitive (stereo_matching.h MultiHypothesisParams; default K = 1:
  // off, output unchanged). The alternatives (hypothesis_rank >= 1) are sub-pixel refined like the
  // best (the refined disparity is in the Primitive3D, left_pos.x − right_pos.x; `matches` keeps
  // them as matched) and reconstructed after it, appended at the end of `primitives`; they are neither smoothed
  // along groups nor given a contour-fitted Θ (both use rank 0 only), so a wrong alternative is not
  // pulled towards its neighbours' depth.
  MultiHypothesisParams hypotheses;
  void ValidateOrThrow() const;  // validates every member; messages name the field
};

struct StereoFrontEndTiming {  // wall-clock milliseconds per stage
  double extract_left = 0, extract_right = 0, match = 0, group = 0, external = 0, reconstruct = 0, smooth = 0,
         total = 0;
  double filter = 0;       // uniqueness / left-right checks and sub-pixel refinement (FilterMatches)
  double orientation = 0;  // contour line fits of Θ (FitContourOrientation)
};

struct StereoPerception {
  std::vector<Primitive2D> left, right;  // 2D primitives of each rectified image
  StereoMatches matches;                 // all hypotheses, with c_ext and the final best per left primitive
  Grouping left_groups, right_groups;
  // Left camera frame C1 [m]; primitives[k].left indexes `left`. Rank-0 primitives (one per left
  // primitive at most) first, then any alternatives (hypothesis_rank >= 1): a consumer that wants one
  // hypothesis per primitive must skip those (IsBestHypothesis, BestHypotheses).
  std::vector<Primitive3D> primitives;
  StereoFrontEndTiming timing;
};

// The perception with its alternatives (hypothesis_rank >= 1) removed from `primitives`; everything
// else, and every index, unchanged.
StereoPerception BestHypotheses(StereoPerception perception);
// Number of rank-0 primitives.
int CountBestHypotheses(const std::vector<Primitive3D>& primitives);

// Appends `part` (one scale's perception) to `out`, shifting every index (primitives, hypotheses,
// groups) by what `out` already holds; timings add up. Exposed for tests.
void AppendPerception(StereoPerception part, StereoPerception* out);

class StereoFrontEnd {
 public:
  // The calibration must be rectified (P1, P2 3x4); throws std::invalid_argument otherwise.
  StereoFrontEnd(const StereoCalibration& calibration, const StereoFrontEndParams& params);
  // left / right: rectified CV_8UC3 BGR images of the calibration's image_size (if set).
  // prev_left / prev_right (optional, both or neither): the previous rectified pair, for optic flow.
  StereoPerception Process(const cv::Mat& left, const cv::Mat& right, const cv::Mat* prev_left = nullptr,
                           const cv::Mat* prev_right = nullptr);
  const StereoCalibration& calibration() const { return calibration_; }
  const StereoFrontEndParams& params() const { return params_; }

 private:
  StereoCalibration calibration_;
  StereoFrontEndParams params_;
  struct ScaleExtractors {
    PrimitiveExtractor left, right;
  };
  StereoPerception ProcessScale(ScaleExtractors& ex, const cv::Mat& left, const cv::Mat& right,
                                const StereoImages& images, const cv::Mat* prev_left, const cv::Mat* prev_right);
  std::vector<ScaleExtractors> extractors_;  // one per scale
  RectifiedGeometry geometry_;
};

}  // namespace tb
