// Sparse multi-modal 2D primitives ([P] §2–§3): edge/line-like (i1D) image patches, each
// condensed to position, orientation, phase, three colours, optic flow and patch size.
// Method: docs/primitives_stereo.md §Primitives to §Attributes.
//
// Pipeline (contour mode, one scale): local signal (local_signal.h) → hexagonal tiles, i1D position =
// argmax of the amplitude along the normal through the tile centre → sub-pixel position → keep i1D
// (origin variance > 0.3, line variance < 0.3) → two-stage winner-take-all (d_leb, then d_k with the
// independence test) → attributes sampled at the sub-pixel position.
//
// Conventions (image coordinates: x right, y down, pixel centres at integers, origin top-left):
//   θ ∈ [0, π): orientation of the edge TANGENT t = (cos θ, sin θ) (not of the gradient).
//   n = (−sin θ, cos θ): the canonical normal. Walking along t on the screen, n points to the RIGHT.
//   ϕ ∈ [−π, π): phase; +π/2 = dark→bright step going along n (dark on the left, bright on the right),
//     −π/2 = bright→dark along n, 0 = bright line on dark, −π (≡ π) = dark line on bright.
//   c_left / c_right: mean colour of the half-disc at −n / +n; c_middle: the strip on the ridge.
//   Colours are RGB (not BGR) in [0, 1].
// θ and n flip together at the 0/π seam; the distances in primitive_distance.h undo that flip.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

namespace tb {

struct Primitive2D {
  cv::Point2d pos;                      // sub-pixel centre m [px]
  double theta = 0;                     // tangent orientation [rad], [0, π)
  double phase = 0;                     // [rad], [−π, π)
  double amplitude = 0;                 // local amplitude m(x) (intensity units, step of contrast C → C)
  double i1d_confidence = 0;            // barycentric c_i1D ∈ [0, 1]
  double origin_variance = 0;           // ∈ [0, 1): normalised amplitude a / (a + contrast_constant)
  double line_variance = 0;             // ∈ [0, 1]: 1 − structure-tensor coherence
  bool is_line = false;                 // phase closer to a line (0, π) than to a step (±π/2)
  cv::Vec3d c_left, c_middle, c_right;  // RGB in [0, 1]
  cv::Point2d flow;                     // optic flow [px/frame] from the previous frame to this one at pos
  bool has_flow = false;
  double rho = 0;  // patch size [px] (diameter of the generating patch = filter taps)
  int scale = 1;   // the filter scale that produced it (PrimitiveParams::scale)

  cv::Point2d tangent() const { return {std::cos(theta), std::sin(theta)}; }
  cv::Point2d normal() const { return {-std::sin(theta), std::cos(theta)}; }
};

struct PrimitiveParams {
  // Filter (local_signal.h). sigma = s1 / ln 2 matches the DOP peak frequency of scale s1.
  double sigma = 1.4426950408889634;  // [px], scale 1 (s1 = 1)
  double even_weight = 1.0;           // κ, in (1/√3, 1]
  // Condensation ([P] Table 1, scale 1 column; docs/primitives_stereo.md §Condensation).
  double d_leb = 3.0;                // line/edge bifurcation distance [px]; WTA stage 1 radius
  double grid_dx = 2.55;             // hex grid spacing d_x [px]; d_y = (√3/2) d_x, odd rows shifted d_x/2
  double search_radius = 4.0;        // tile radius r_s = round((2/√3) d_x) + 1 [px]
  double d_k = 6.6;                  // WTA stage 2 radius (2.2 d_leb) [px]
  double d_co = 1.5;                 // independence test offset along the normal [px] ([GAP]: d_leb / 2)
  double subpixel_half_width = 3.0;  // w_s = d_leb [px]
  int subpixel_iterations = 2;
  // Intrinsic dimensionality (docs/primitives_stereo.md §Intrinsic dimension; README D4).
  double contrast_constant = 0.08;   // k in origin variance a / (a + k), intensity units
  double min_origin_variance = 0.3;  // keep i1D with origin variance > this
  double max_line_variance = 0.3;    // and line variance < this
  int coherence_radius = 3;          // structure-tensor window half-size [px]
  // Attributes.
  double rho = 11.0;        // patch size [px]: colour half-discs have radius rho / 2
  double colour_gap = 1.0;  // band |d| <= gap around the ridge excluded from side colours (edges) [px]
  int border_margin = -1;   // primitives closer than this to the border are dropped; -1: kernel radius
  int flow_preset = 0;      // cv::DISOpticalFlow preset (0 ultrafast ≈ 3 ms, 1 fast ≈ 25 ms, 2 medium)

  int scale = 1;  // label copied into each primitive (ForScale sets it)

  // Parameters of [P]'s scale 1, 2 or 3 ((s1, s2) = (1,2), (2,4), (4,8)); Table 1 values.
  static PrimitiveParams ForScale(int scale);
  // Throws std::invalid_argument naming "PrimitiveParams.<field>" and the expected range.
  void ValidateOrThrow() const;
};

// Extracts the i1D primitives of a CV_8UC3 BGR image. prev_bgr, if given (same size and type), is the
// previous frame: each primitive then gets the optic flow prev → current at its position (DIS flow, a
// stand-in for Nagel–Enkelmann; README D9). Output order: descending amplitude.
// Throws std::invalid_argument on a bad image or bad parameters.
std::vector<Primitive2D> ExtractPrimitives(const cv::Mat& bgr, const PrimitiveParams& params,
                                           const cv::Mat* prev_bgr = nullptr);

// The same, keeping its work buffers between calls (use one per camera stream; not thread-safe).
class PrimitiveExtractor {
 public:
  explicit PrimitiveExtractor(const PrimitiveParams& params);  // validates params
  std::vector<Primitive2D> Extract(const cv::Mat& bgr, const cv::Mat* prev_bgr = nullptr);
  const PrimitiveParams& params() const { return params_; }

 private:
  PrimitiveParams params_;
  struct Workspace;
  std::shared_ptr<Workspace> ws_;
};

}  // namespace tb
