// Scoring of predicted surfaces and 3D monos against the rendered ground truth (docs/surfaces.md,
// "Scoring"). Two halves: MonoTruths() ray-casts the true surface under every mono (MuJoCo, scoring
// only); ScoreSurfaces() is plain arithmetic over those truths, so it is tested on hand-made inputs.
//
// Definitions:
//   mono error     depth error |X − X_true| (X_true = the first surface the mono's viewing ray hits) and
//                  normal error ∠(n, n_true) ∈ [0°, 90°] (sign-free: a plane normal has no side);
//   correct mono   truth found and depth error ≤ depth_tolerance;
//   surface        precision = correct monos / monos with truth; it is TRUE when precision ≥ min_precision,
//                  and then matches the surface class most of its correct monos lie on;
//   true surfaces  the surface classes under at least min_support monos (the patches vision could see);
//   precision      true predicted surfaces / predicted surfaces (over the accepted ones, if a mask is given);
//   recall         true surface classes matched by at least one true (accepted) predicted surface / all
//                  true surface classes.
#pragma once

#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "algorithms/surfaces/voting.h"
#include "devices/stereo_camera.h"
#include "sim/render/sim_stereo_camera.h"

namespace tb {

struct MonoTruth {
  bool valid = false;                           // the ray hit a rendered surface
  int surface_class = -1;                       // 8·geom + face (evaluation/surface_truth.h)
  Eigen::Vector3d X = Eigen::Vector3d::Zero();  // camera frame C1, m
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // unit, camera frame (zero if unknown)
  int body = -1;
};

// One truth per mono of `prediction`, in the left camera frame of `calibration` (an identity-rectified
// sim rig; throws like CheckIdentityRectification otherwise).
std::vector<MonoTruth> MonoTruths(const surfaces::SurfacePrediction& prediction, const StereoTruth& truth,
                                  const StereoCalibration& calibration, const mjModel* m, const mjData* d);

struct SurfaceScoringParams {
  double depth_tolerance = 0.01;  // m
  double min_precision = 0.5;
  int min_support = 9;
};

struct SurfaceScore {
  int id = -1;
  int monos = 0, with_truth = 0, correct = 0;
  double precision = 0;
  bool is_true = false;
  int true_class = -1;
  double median_depth_error = 0;  // m
  double median_normal_error_deg = 0;
};

struct SurfaceScoring {
  std::vector<SurfaceScore> surfaces;     // one per predicted surface (accepted or not)
  int predicted = 0, predicted_true = 0;  // over the accepted ones
  int true_classes = 0, recalled = 0;
  double precision = 0, recall = 0;  // NaN-free: 0 when the denominator is 0
  // Over the monos of accepted surfaces with truth.
  int scored_monos = 0;
  double depth_median = 0, depth_p90 = 0;  // m
  double normal_median_deg = 0, normal_p90_deg = 0;
};

// accepted: one flag per predicted surface (null = all accepted).
SurfaceScoring ScoreSurfaces(const surfaces::SurfacePrediction& prediction, const std::vector<MonoTruth>& truths,
                             const SurfaceScoringParams& params = {}, const std::vector<char>* accepted = nullptr);

// ∠(a, b) in degrees, sign-free, in [0, 90].
double NormalErrorDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
// The q-quantile (0..1, nearest rank) of v; 0 for an empty v.
double Quantile(std::vector<double> v, double q);

}  // namespace tb
