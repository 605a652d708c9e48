// Stereo correspondence of 2D primitives along the epipolar lines of a RECTIFIED pair (spec 3 §4.1).
//
// Input: the primitives of the left and right rectified images (primitive2d.h). For each left
// primitive i at (x, y), every right primitive j whose patch crosses the row y (within
// epipolar_tolerance) is a candidate. The patch of j is its tangent segment of half-length segment_fraction·ρ_j;
// the correspondence point x*_j is where j's line, extrapolated if need be, crosses the row y (for
// lines within min_crossing_angle of the horizontal, the centre x_j itself), so the left and right points lie on
// one epipolar line even when the two primitives sample different points of a slanted contour — the
// "left ray meets the right back-projected plane" construction of spec 3 §4.2. A candidate needs a
// disparity d = x − x*_j in [min_disparity, max_disparity].
// Each candidate (a "hypothesis") stores the per-modality distances (primitive_distance.h), so ROC
// curves per modality can be drawn later, and the combined d_m; the internal confidence is 1 − d_m.
// best[i] is the winner-take-all choice (smallest d_m among hypotheses not rejected; among equal
// d_m, the right primitive whose centre is closest to the row).
#pragma once

#include <vector>

#include "algorithms/perception/primitive2d.h"
#include "algorithms/perception/primitive_distance.h"

namespace tb {

struct StereoMatchParams {
  double min_disparity = 0.0;         // [px]
  double max_disparity = 200.0;       // [px], spec 3 §4.1 / §9.5
  double epipolar_tolerance = 1.5;    // [px] ([GAP]; spec suggests 1–2 px)
  double min_crossing_angle = 0.2618; // [rad] (15°): flatter lines use their centre x
  double segment_fraction = 0.5;      // half-length of a right primitive's segment, in units of its ρ
  double max_distance = 1.0;          // hypotheses with d_m above this are not kept (1: keep all)
  double flow_epsilon = 1.0;          // [px/frame] ε of the flow distance
  ModalityWeights weights;            // spec 3 §4.1 [IMPL]: θ 0.25, ϕ 0.25, colour 0.35, flow 0.15
  void ValidateOrThrow() const;       // throws std::invalid_argument naming StereoMatchParams.<field>
};

struct StereoHypothesis {
  int left = -1, right = -1;   // indices into the left / right primitive lists
  double disparity = 0;        // x_left − x*_right [px]
  cv::Point2d right_point;     // (x*_right, y_left): the right correspondence point on the row
  double row_offset = 0;       // y_left − y_right of the two primitive centres [px]
  ModalityDistances d;         // per-modality distances in [0, 1]
  double distance = 1;         // combined multi-modal distance d_m ∈ [0, 1]
  double internal_confidence = 0;  // 1 − d_m
  double external_confidence = 0;  // c_ext ∈ [−1, 1] from grouping (grouping.h); 0 until computed
  bool rejected = false;       // removed by the external-confidence filter
};

struct StereoMatches {
  std::vector<StereoHypothesis> hypotheses;  // sorted by left index, then ascending d_m
  std::vector<int> first;  // per left primitive: its hypotheses are [first[i], first[i+1]); size L+1
  std::vector<int> best;   // per left primitive: index into hypotheses, or −1 (no candidate)
  int CandidateCount(int left) const { return first[left + 1] - first[left]; }
};

// Throws std::invalid_argument on bad parameters.
StereoMatches MatchStereo(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                          const StereoMatchParams& params);

// Re-runs winner-take-all over the hypotheses not rejected (after a filter changed `rejected`).
void SelectBest(StereoMatches* matches);

}  // namespace tb
