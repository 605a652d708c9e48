// Perceptual grouping of 2D primitives and its use in stereo (docs/primitives_stereo.md §Grouping).
//
// Affinity between two primitives of one image ([G] §3, eqs. 3–7; docs/primitives_stereo.md §Grouping):
//   c_p  = 1 − exp(−max(1 − |v|/ρ_τ, 0))          proximity (as printed: at most 1 − 1/e)
//   c_co = 1 − |sin((|α_i| + |α_j|)/2)|            collinearity
//   c_ci = 1 − |sin((α_i + α_j)/2)|                co-circularity
//   G    = ∛(c_p · c_co · c_ci)                    geometric affinity
//   M    = 1 − Σ w_m d_m / Σ w_m over phase, colour, flow (primitive_distance.h)
//   A    = sqrt(G · (α G + (1 − α) M))
// (algorithms/relations/primitive_relations.h holds c_p, c_co, c_ci.) Neighbourhood
// N(π_i) = { j : |v_ij| < ρ_τ, A_ij > ε }. Small groups are {i} ∪ N(i) (collinear neighbours);
// large groups are the transitive union of overlapping small groups = connected components of the
// link graph (union–find); they partition the primitives, an isolated primitive is a group of one.
//
// External confidence of a stereo hypothesis s_{i→n} (docs/primitives_stereo.md §External confidence):
//   E_j   = +sqrt(c[s_{j→p}] · A_ij) if π^r_n and π^r_p are linked in the right image, else −sqrt(…)
//   c_ext = mean of E_j over the left neighbours j of i that have a current best hypothesis s_{j→p};
//           0 if there are none (isolated primitive). Linked in the right image means p ∈ N^r(n), or
//           p = n (both left neighbours fall on the same right primitive, trivially one contour).
// Hypotheses with c_ext < threshold are rejected (−0.3 was best in [G]; 0 drops every isolated
// primitive) and winner-take-all re-runs on the rest.
#pragma once

#include <vector>

#include "algorithms/perception/primitive2d.h"
#include "algorithms/perception/primitive3d.h"
#include "algorithms/perception/primitive_distance.h"
#include "algorithms/perception/stereo_matching.h"

namespace tb {

struct GroupingParams {
  double rho_tau_factor = 1.5;  // ρ_τ = factor · ρ of the primitive (ρ = patch diameter, 11 px at scale 1)
  double alpha = 0.5;           // α of eq. 7 ([GAP])
  double link_threshold = 0.5;  // ε: link iff A > ε ([GAP])
  double flow_epsilon = 1.0;    // [px/frame]
  // Weights of M (eq. 6): phase, colour, flow; orientation is left to the geometric terms.
  ModalityWeights weights{0.0, 0.3, 0.5, 0.2};
  void ValidateOrThrow() const;  // throws std::invalid_argument naming GroupingParams.<field>
};

struct Affinity {
  double proximity = 0, collinearity = 0, cocircularity = 0, geometric = 0, multimodal = 0, value = 0;
};
Affinity ComputeAffinity(const Primitive2D& a, const Primitive2D& b, const GroupingParams& params);

struct Grouping {
  std::vector<std::vector<int>> neighbours;   // N(π_i), ascending index
  std::vector<std::vector<double>> affinity;  // A_ij, aligned with neighbours[i]
  std::vector<int> group;                     // large-group id per primitive, 0..num_groups−1
  std::vector<int> group_size;                // members per group id
  int num_groups = 0;
  bool Linked(int i, int j) const;  // j ∈ N(i)
};
Grouping GroupPrimitives(const std::vector<Primitive2D>& primitives, const GroupingParams& params);

struct ExternalConfidenceParams {
  double threshold = -0.3;  // τ_ext; hypotheses with c_ext < τ_ext are rejected
  int iterations = 1;       // rounds of (c_ext from the current best → reject → re-select)
  void ValidateOrThrow() const;
};
// Fills external_confidence of every hypothesis, rejects those below the threshold and re-selects
// the best per left primitive. left_groups / right_groups: GroupPrimitives of each image.
void ApplyExternalConfidence(const Grouping& left_groups, const Grouping& right_groups,
                             const ExternalConfidenceParams& params, StereoMatches* matches);

// Interpolation in space along groups (docs/primitives_stereo.md §Smoothing), `iterations` Jacobi rounds
// (3 in [G]): each 3D primitive whose left 2D primitive has linked neighbours with 3D primitives on
// both sides along its tangent moves halfway to the interpolation of the nearest one on each side
// (at its 2D parametric location between them); Θ likewise after sign alignment, renormalised.
// Boundary primitives (a neighbour on one side only) stay unchanged. Also sets group ids.
void SmoothAlongGroups(const std::vector<Primitive2D>& left, const Grouping& left_groups, int iterations,
                       std::vector<Primitive3D>* primitives);

// Θ from the contour (README D33; docs/primitives_stereo.md §Reconstruction): the two back-projected
// planes of one primitive meet at a small angle on a short baseline (≈ B/Z), so Θ from them alone is
// noisy. Instead, for each depth-reliable 3D primitive, the support is the primitive and the left
// primitives reached from it through the left grouping links (within `hops` links and
// radius_factor·ρ px, roughly collinear in 2D, each with a depth-reliable 3D primitive); their
// disparities are regressed linearly on the position along the left tangent (least squares, then once
// more without the points beyond outlier_factor × the median residual), and Θ is the 3D line through
// the left 2D line with that disparity profile, signed as before (left projection along +t) with Γ
// re-orthogonalised. A primitive with fewer than min_points supporting points (itself included), a
// support shorter than min_extent_px or too few inliers takes the line of its nearest fitted collinear
// neighbour (borrow_hops), else keeps the two-plane Θ. orientation_source tells which (primitive3d.h).
struct ContourOrientationParams {
  bool enabled = true;
  int hops = 5;
  double radius_factor = 4.0;   // × ρ of the primitive [px]
  double max_angle_deg = 25.0;  // 2D tangent of a supporting primitive vs the primitive's
  double max_offset_px = 2.5;   // its 2D distance from the primitive's tangent line
  int min_points = 3;
  double min_extent_px = 6.0;  // along the tangent
  double outlier_factor = 3.0;
  // With at least this many inliers the disparity profile is quadratic and Θ uses its slope at the
  // primitive (0 = always linear).
  int quadratic_min_points = 0;
  // Also move X along its left viewing ray to the point nearest the fitted line (its left image
  // position stays; its depth becomes the contour's local average).
  bool snap_position = true;
  // A primitive with too little support of its own takes Θ (and the snap of X) from the 3D line of
  // the nearest fitted primitive reached through up to `borrow_hops` links that passes the same 2D
  // collinearity tests (0 = off: it keeps the two-plane Θ); orientation_source 2.
  int borrow_hops = 0;           // 3 with min_points 2 and outlier_factor 2: docs/primitives_stereo.md
  void ValidateOrThrow() const;  // throws std::invalid_argument naming ContourOrientationParams.<field>
};
void FitContourOrientation(const std::vector<Primitive2D>& left, const Grouping& left_groups,
                           const RectifiedGeometry& geometry, const ContourOrientationParams& params,
                           std::vector<Primitive3D>* primitives);

}  // namespace tb
