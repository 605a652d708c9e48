// 3D primitives from stereo hypotheses of a rectified pair (docs/primitives_stereo.md §Reconstruction).
//
// Frame and units: every Primitive3D is expressed in the LEFT CAMERA optical frame C1 of the
// calibration (x right, y down, z forward; OpenCV convention), in the units of the calibration's T
// (metres in this project). The rectified left frame used internally (P1 = K'[I | 0]) differs from
// C1 by the rectifying rotation R1 (x_rect = R1 · x_C1); we rotate back with R1ᵀ (identity if R1 is
// empty). ToWorld() maps to the world with calibration.X_WC1.
//
// Reconstruction of one hypothesis (left primitive l, right primitive r, right point x*_r on l's row):
//   X      linear (DLT) triangulation of l.pos and x*_r with P1, P2;
//   t (Θ)  direction of the line where the planes P1ᵀ l_L and P2ᵀ l_R meet (l_F = the image line
//          through the primitive with its orientation), signed so that its left projection runs
//          along +t of the left primitive;
//   Γ      = normalize(Θ × V_pov), V_pov = ½ ((X − C_L) + (X − C_R)); with Θ signed as above, +Γ
//          points to the LEFT (−n) side of the left primitive, as seen from the cameras;
//   phase  circular mean of ϕ_L and ϕ_R (ϕ_R in the left primitive's orientation convention);
//   colour mean of the left and right side colours, sides named as in the LEFT image.
// conditioning = sin of the angle between the two back-projected planes: ≈ 0 for contours parallel
// to the epipolar lines (horizontal), where Θ and X are ill-defined (docs/primitives_stereo.md
// §Reconstruction).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "algorithms/perception/primitive2d.h"
#include "algorithms/perception/stereo_matching.h"
#include "devices/stereo_camera.h"

namespace tb {

struct Primitive3D {
  Eigen::Vector3d X = Eigen::Vector3d::Zero();       // position, C1 frame [m]
  Eigen::Vector3d t = Eigen::Vector3d::UnitX();      // unit orientation Θ
  Eigen::Vector3d gamma = Eigen::Vector3d::UnitY();  // unit side vector Γ (towards c_left)
  double phase = 0;                                  // [rad], [−π, π)
  bool is_line = false;
  cv::Vec3d c_left, c_middle, c_right;  // RGB [0, 1], sides as in the left image
  int left = -1, right = -1;            // 2D primitive indices
  int hypothesis = -1;                  // index into StereoMatches::hypotheses
  cv::Point2d left_pos, right_pos;      // left position and right correspondence point [px]
  double confidence = 0;                // internal confidence 1 − d_m
  double external_confidence = 0;       // c_ext from grouping (0 if not computed)
  double conditioning = 0;              // sin(angle between back-projected planes) ∈ [0, 1]
  // sin(angle between the two back-projected planes of the LEFT image line, through the left point
  // and the right correspondence point) / sin(vergence angle at X): 1 for a contour perpendicular to
  // the epipolar plane, 0 for one in it; scale-free (≈ |sin| of the image angle to the rows for a
  // fronto-parallel contour), unlike `conditioning`, whose maximum is ≈ B / Z, and it ignores the
  // right primitive's orientation, which for a wrong match can make the planes meet at any angle.
  double relative_conditioning = 0;
  // False when relative_conditioning < ReconstructionParams.reliable_conditioning: the contour runs
  // (nearly) along the epipolar lines, so stereo cannot fix its depth (X slides along the contour and
  // its disparity is set by where the right primitive's centre happens to lie). Downstream users
  // (grasping) should not trust X of such a primitive; its 2D position and appearance are fine.
  bool depth_reliable = true;
  // How Θ was estimated: 0 two back-projected planes of this primitive alone; 1 the 3D line fitted to
  // the disparities of this primitive and its collinear left-image neighbours (FitContourOrientation);
  // 2 the 3D line of the nearest such fitted neighbour (ContourOrientationParams.borrow_hops).
  int orientation_source = 0;
  int group = -1;  // left-image group id (grouping.h), −1 if none
  // Multiple hypotheses (MultiHypothesisParams): 0 = the left primitive's best hypothesis, the one
  // single-hypothesis consumers read (IsBestHypothesis); k >= 1 = its k-th alternative. The
  // alternatives of one left primitive share `left` (the hypothesis group) with its rank-0 primitive.
  int hypothesis_rank = 0;
};

// True for the 3D primitives of the best hypotheses: at most one per left primitive.
inline bool IsBestHypothesis(const Primitive3D& p) { return p.hypothesis_rank == 0; }

// The projective geometry of a rectified rig, read from a StereoCalibration.
struct RectifiedGeometry {
  Eigen::Matrix<double, 3, 4> P1, P2;                // rectified projections (rectified left frame → pixels)
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity();  // x_rect = R1 · x_C1
  Eigen::Vector3d C1, C2;                            // camera centres in the rectified left frame
  // Throws std::invalid_argument naming "StereoCalibration.<field>" if P1/P2 are not 3x4 (the
  // calibration is not rectified) or R1 is neither empty nor 3x3.
  static RectifiedGeometry FromCalibration(const StereoCalibration& calibration);
};

struct ReconstructionParams {
  bool best_only = true;    // reconstruct only each left primitive's best hypothesis (else all kept)
  double min_depth = 1e-6;  // discard points with z (rectified frame) at or below this [m]
  double max_depth = 1e9;   // and beyond this [m]
  // Discard primitives whose back-projected planes meet at less than asin(min_conditioning):
  // contours near the epipolar direction (docs/primitives_stereo.md §Reconstruction). 0 keeps all; e.g. 0.05
  // drops the worst.
  double min_conditioning = 0.0;
  // depth_reliable threshold on relative_conditioning; 0.342 = sin 20°, the report's near-horizontal band.
  double reliable_conditioning = 0.342;
  void ValidateOrThrow() const;
};

// One 3D primitive per reconstructed hypothesis; hypotheses that triangulate behind the cameras or
// out of the depth range are skipped.
std::vector<Primitive3D> ReconstructPrimitives(const std::vector<Primitive2D>& left,
                                               const std::vector<Primitive2D>& right, const StereoMatches& matches,
                                               const StereoCalibration& calibration,
                                               const ReconstructionParams& params = {});
// The same for the hypotheses `which` only, in that order (all with hypothesis_rank 0).
std::vector<Primitive3D> ReconstructHypotheses(const std::vector<Primitive2D>& left,
                                               const std::vector<Primitive2D>& right, const StereoMatches& matches,
                                               const StereoCalibration& calibration, const ReconstructionParams& params,
                                               const std::vector<int>& which);
// The same for one pair; returns false (and leaves *out) if the point is not in front of the rig.
bool ReconstructPair(const Primitive2D& left, const Primitive2D& right, cv::Point2d right_point,
                     const RectifiedGeometry& geometry, Primitive3D* out);

// Rigid transform of a primitive: X' = T·X, t' = R·t, Γ' = R·Γ (appearance unchanged).
Primitive3D TransformPrimitive(const Primitive3D& p, const Eigen::Isometry3d& T);
inline Primitive3D ToWorld(const Primitive3D& p, const StereoCalibration& calibration) {
  return TransformPrimitive(p, calibration.X_WC1);
}

// Projection relation P_F (docs/primitives_stereo.md §Reconstruction): position and orientation θ ∈ [0, π) of
// a C1-frame primitive in the rectified left (camera 0) or right (camera 1) image. False if X is not in front
// of it.
bool ProjectPrimitive(const Primitive3D& p, const RectifiedGeometry& geometry, int camera, cv::Point2d* pos,
                      double* theta);

}  // namespace tb
