// Stereo correspondence of 2D primitives along the epipolar lines of a RECTIFIED pair
// (docs/primitives_stereo.md §Matching).
//
// Input: the primitives of the left and right rectified images (primitive2d.h). For each left
// primitive i at (x, y), every right primitive j whose patch crosses the row y (within
// epipolar_tolerance) is a candidate. The patch of j is its tangent segment of half-length segment_fraction·ρ_j;
// the correspondence point x*_j is where j's line, extrapolated if need be, crosses the row y (for
// lines within min_crossing_angle of the horizontal, the centre x_j itself), so the left and right points lie on
// one epipolar line even when the two primitives sample different points of a slanted contour — the
// "left ray meets the right back-projected plane" construction of docs/primitives_stereo.md §Reconstruction.
// A candidate needs a disparity d = x − x*_j in [min_disparity, max_disparity].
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
  double min_disparity = 0.0;          // [px]
  double max_disparity = 200.0;        // [px], [G]; docs/primitives_stereo.md §Matching
  double epipolar_tolerance = 1.5;     // [px] (not in the papers; docs/primitives_stereo.md §Matching)
  double min_crossing_angle = 0.2618;  // [rad] (15°): flatter lines use their centre x
  double segment_fraction = 0.5;       // half-length of a right primitive's segment, in units of its ρ
  double max_distance = 1.0;           // hypotheses with d_m above this are not kept (1: keep all)
  double flow_epsilon = 1.0;           // [px/frame] ε of the flow distance
  // docs/primitives_stereo.md §Distances: θ 0.25, ϕ 0.25, colour 0.35, flow 0.15; plus the patch cue (images
  // only).
  ModalityWeights weights{0.25, 0.25, 0.35, 0.15, 1.0};
  // --- cues and checks that need the grey images (MatchStereo with StereoImages; README D29–D32) ---
  // Patch cue: ZNCC of (2 r + 1)² grey-level windows at the left point and the right correspondence
  // point on the same row; d_patch = (1 − ZNCC) / 2. 0 = off.
  int patch_radius = 3;
  // Patch search: also scan the patch cost over the whole disparity range on the row and add its best
  // position as a hypothesis (with the nearest right primitive) when no primitive hypothesis is within
  // 1 px of it.
  bool patch_search = true;
  // ... only for left primitives whose best primitive hypothesis has a patch distance above this.
  // 0 = always: skipping the scan where a candidate has ZNCC > 0.9 (0.05) saved 11 % of the time on
  // Aloe but raised the > 1 px fraction from 30.0 % to 32.5 %.
  double patch_search_above = 0.0;
  // Patch distance = the smallest over the whole window and each side's half (occluding contours).
  bool patch_sides = true;
  // Uniqueness: a left primitive stays matched only if its best d_m is below uniqueness_ratio times
  // the best d_m of the hypotheses whose disparity differs from it by more than uniqueness_gap px
  // (1 = off). Applied by FilterMatches.
  double uniqueness_ratio = 0.9;
  double uniqueness_gap = 1.5;
  // Left-right check: the right primitive of the best hypothesis must prefer (smallest d_m over every
  // left primitive that chose or could choose it) a hypothesis of about the same disparity
  // (within lr_tolerance px). Applied by FilterMatches.
  bool left_right_check = false;
  // A best hypothesis whose patch distance exceeds this is dropped (1 = off; 0.3 ⇔ ZNCC < 0.4).
  // Applied by FilterMatches; hypotheses without a patch distance (flat windows) are kept.
  double max_patch_distance = 0.3;
  double lr_tolerance = 1.0;
  // Sub-pixel refinement of the chosen disparity by the patch cost at x* − 1, x*, x* + 1 (parabola),
  // kept only where the parabola's minimum lies within ±subpixel_max px. Applied by FilterMatches.
  bool subpixel_refine = true;
  double subpixel_max = 0.75;
  // Search variant (either differs from the default): the patch cost at x* + k for k = −reach..reach
  // and the parabola through the smallest interior sample and its neighbours (x* may move by up to
  // reach − 1 + subpixel_max px); with subpixel_sides the cost is that of one part of the window
  // throughout (the whole or a half, as the patch cue's patch_sides: the part best at x*).
  int subpixel_reach = 2;  // README D36: 1 (the parabola through x* ± 1 only) until 2026-12-24
  bool subpixel_sides = false;
  // Disparity vote along the left contours (ContourDisparityVote; README D36). The consensus of a
  // left primitive is the disparity that most of its matched linked neighbours agree on (within
  // vote_tolerance px; at least vote_min_support of them and more than half). A matched primitive
  // that disagrees takes its best hypothesis within vote_tolerance of the consensus (through the
  // patch gate), or is dropped (vote_drop); an unmatched one with such a hypothesis is matched
  // (vote_rescue).
  bool contour_vote = true;
  double vote_tolerance = 1.5;  // [px]
  int vote_min_support = 2;
  bool vote_drop = true;
  bool vote_rescue = true;
  // Before dropping (or leaving unmatched) a primitive without a hypothesis near the consensus: scan
  // the patch cost over the columns within vote_tolerance of the consensus and add its minimum as a
  // hypothesis (with the nearest right primitive, as the patch search) if it passes the patch gate.
  bool vote_search = true;
  void ValidateOrThrow() const;  // throws std::invalid_argument naming StereoMatchParams.<field>
};

// Several hypotheses per left primitive ([G]: "multiple hypotheses are kept"; docs/primitives_stereo.md
// §Multiple hypotheses). Off by default (K = 1: only `best`). With K > 1, a left primitive that kept a
// best hypothesis after FilterMatches also keeps, in ascending d_m order, up to K − 1 alternatives:
// hypotheses not rejected with d_m <= d_m(best) + margin, passing the best's patch gate
// (StereoMatchParams.max_patch_distance), whose disparity differs by more than min_separation px from
// the best's and from every alternative already kept (several right samples of one contour give
// nearly the same disparity and would fill the K slots with one hypothesis). The uniqueness and
// left-right checks are not applied to alternatives: they are the ambiguity those checks remove.
// A left primitive that FilterMatches left unmatched (best = −1: ambiguous by the uniqueness check,
// or dropped by the left-right check or the patch gate) gets, with include_unmatched, up to K
// alternatives by the same rule around its winner-take-all hypothesis before the filter (which must
// pass the patch gate itself), and no rank 0: single-hypothesis consumers still see it unmatched.
struct MultiHypothesisParams {
  int max_hypotheses = 1;       // K, 1..16: the best plus up to K − 1 alternatives
  double margin = 0.15;         // on the combined distance d_m ∈ [0, 1]
  double min_separation = 1.5;  // [px]
  bool include_unmatched = true;
  void ValidateOrThrow() const;  // throws std::invalid_argument naming MultiHypothesisParams.<field>
};

// The rectified grey images a matcher may read (CV_8UC1, same size); both empty = no image cues.
struct StereoImages {
  cv::Mat left, right;
};

struct StereoHypothesis {
  int left = -1, right = -1;       // indices into the left / right primitive lists
  double disparity = 0;            // x_left − x*_right [px]
  cv::Point2d right_point;         // (x*_right, y_left): the right correspondence point on the row
  double row_offset = 0;           // y_left − y_right of the two primitive centres [px]
  ModalityDistances d;             // per-modality distances in [0, 1]
  double distance = 1;             // combined multi-modal distance d_m ∈ [0, 1]
  double internal_confidence = 0;  // 1 − d_m
  double external_confidence = 0;  // c_ext ∈ [−1, 1] from grouping (grouping.h); 0 until computed
  bool rejected = false;           // removed by the external-confidence filter
  bool from_patch_search = false;  // added by the patch search (StereoMatchParams.patch_search)
};

struct StereoMatches {
  std::vector<StereoHypothesis> hypotheses;  // sorted by left index, then ascending d_m
  std::vector<int> first;                    // per left primitive: its hypotheses are [first[i], first[i+1]); size L+1
  std::vector<int> best;                     // per left primitive: index into hypotheses, or −1 (no candidate)
  int CandidateCount(int left) const { return first[left + 1] - first[left]; }
};

// Throws std::invalid_argument on bad parameters.
StereoMatches MatchStereo(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                          const StereoMatchParams& params);

// The same, with the image cues of `params` (patch cue) computed from `images` when given.
StereoMatches MatchStereo(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                          const StereoMatchParams& params, const StereoImages& images);

// Re-runs winner-take-all over the hypotheses not rejected (after a filter changed `rejected`).
void SelectBest(StereoMatches* matches);

// After the final winner-take-all: the uniqueness and left-right checks (an ambiguous left primitive
// gets best = −1, its hypotheses are kept) and the sub-pixel refinement of each best hypothesis'
// disparity and right_point (needs images). Returns the number of left primitives unmatched here.
int FilterMatches(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                  const StereoMatchParams& params, const StereoImages& images, StereoMatches* matches);

// The disparity vote along the left contours (StereoMatchParams.contour_vote, vote_*), after
// FilterMatches: `neighbours` are the left grouping's links (Grouping::neighbours, grouping.h). Votes
// come from the matches as they are on entry (Jacobi: the order of the primitives does not matter);
// a re-selected hypothesis is sub-pixel refined (with images). Nothing when contour_vote is off.
// Returns the number of left primitives whose match changed (re-selected, dropped or rescued).
// `right` (the right primitives) is needed by vote_search only (may be empty otherwise). A hypothesis
// vote_search adds is inserted into its primitive's range, which shifts later indices: `indices`
// (optional, e.g. `best` as it was before FilterMatches) are hypothesis indices (or −1) the caller
// keeps, remapped to the new ones.
int ContourDisparityVote(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                         const std::vector<std::vector<int>>& neighbours, const StereoMatchParams& params,
                         const StereoImages& images, StereoMatches* matches, std::vector<int>* indices = nullptr);

// Per left primitive: its alternatives (hypothesis indices, rank 1 first) by the rule of
// MultiHypothesisParams; all empty when max_hypotheses = 1. before_filter: `best` as it was before
// FilterMatches (for include_unmatched; nullptr = no alternatives for unmatched primitives).
std::vector<std::vector<int>> SelectAlternatives(const StereoMatches& matches, const StereoMatchParams& match,
                                                 const MultiHypothesisParams& params,
                                                 const std::vector<int>* before_filter = nullptr);

// The sub-pixel refinement of FilterMatches (StereoMatchParams.subpixel_*, patch_radius) applied to the
// hypotheses `which` (each at most once); nothing without images.
void RefineSubpixel(const std::vector<Primitive2D>& left, const StereoMatchParams& params, const StereoImages& images,
                    const std::vector<int>& which, StereoMatches* matches);

}  // namespace tb
