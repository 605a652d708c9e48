// Scoring ONE processed stereo pair of a simulated scene against its rendered ground truth.
//
//  2D  every primitive of both images against the true edges of its view (edge_truth.h): distance [px]
//      to the local boundary line, orientation error [deg] against the boundary's direction.
//  3D  every 3D primitive: distance [m] from X to the rendered surface in a (2r+1)² window around
//      its left pixel (surface_truth.h, both sides of a depth edge count), and the angle [deg] between
//      Θ and the 3D direction of the true boundary (the inliers of the 2D fit, back-projected at the
//      occluding side's depth).
//  stereo  the true disparity of a left primitive is f·B / z, where z is the depth of the occluding
//      side of the nearest occluding boundary (body or depth crack) within foreground_reach px — at an
//      occluding contour the edge belongs to the occluder and the right image shows it at the
//      occluder's disparity, and on a curved object the depth changes fast just inside its silhouette,
//      so the pixel at the boundary is the one that counts — or, with no such boundary near, the
//      depth at the primitive's pixel. A hypothesis is correct iff |d − d_true| < correct_px.
//      Primitives with no finite depth are left out. (Two cameras see slightly different contour
//      generators of a curved surface: for the 4 cm cup radius at 0.85 m and a 0.12 m baseline the
//      silhouette disparity differs from the boundary pixel's by ≈ r·tan(4°)·d/z ≈ 0.3 px.)
// The ground truth images are of the raw cameras; scoring needs a rig whose rectification is the
// identity (R1 = R2 = I, P1/P2 intrinsics = K1/K2, as for the simulator's parallel rig), else it throws.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "algorithms/perception/stereo_front_end.h"
#include "evaluation/edge_truth.h"
#include "sim/render/sim_stereo_camera.h"

namespace tb {

struct ScoringParams {
  EdgeTruthParams edges;
  bool refine_boundaries = true;  // sub-pixel boundaries by ray casting (BoundaryRefiner); off: pixel midpoints
  double correct_px = 1.0;        // disparity tolerance of a correct match [px]
  int surface_window = 3;         // half-size of the 3D truth window [px]
  int foreground_reach = 2;       // [px] occluding boundaries this near a primitive give its true depth
  double horizontal_deg = 20.0;   // primitives within this of the epipolar direction are "near-horizontal"
};

struct Primitive2DScore {
  int view = 0;    // 0 left, 1 right
  int index = -1;  // into the view's primitive list
  cv::Point2d pos;
  double theta = 0;
  bool near_horizontal = false;
  bool edge_found = false;  // a true edge within edges.search_radius
  double distance_px = 0;   // to the local true boundary line
  bool has_theta = false;
  double theta_error_deg = 0;  // in [0, 90]
  int kinds = 0;               // EdgeKind bits of that boundary
};

struct HypothesisScore {
  int hypothesis = -1, left = -1;
  bool correct = false;
  bool near_horizontal = false;
  double d_orientation = 0, d_phase = 0, d_colour = 0, d_flow = 0, distance = 0;
  bool has_flow = false;
  double external_confidence = 0;
};

struct LeftPrimitiveTruth {
  bool has_truth = false;     // finite depth near it
  double true_disparity = 0;  // [px]
  bool ambiguous = false;     // the disparity varies by more than correct_px within ±reach (a depth edge)
  bool near_horizontal = false;
  int candidates = 0;        // hypotheses
  bool any_correct = false;  // at least one hypothesis is correct ("oracle")
  // Winner-take-all by one distance alone (smallest d of that cue, first in d_m order on ties): correct?
  bool wta_orientation = false, wta_phase = false, wta_colour = false, wta_combined = false;
  bool matched = false, match_correct = false;  // the front end's own choice (after the c_ext filter)
  // Multiple hypotheses (StereoFrontEndParams.hypotheses): over this left primitive's 3D primitives,
  // rank 0 and alternatives; correct as above, with the (refined) disparity of each one's hypothesis.
  int kept3d = 0;
  bool rank0_correct = false, kept_correct = false;
};

struct Primitive3DScore {
  int index = -1, left = -1;
  bool near_horizontal = false;
  double conditioning = 0;
  bool match_correct = false;   // its hypothesis is a correct match
  double position_error_m = 0;  // NaN if no truth in the window
  bool has_direction = false;
  double orientation_error_deg = 0;  // in [0, 90]
  double depth = 0;                  // z in C1 [m]
  bool depth_reliable = true;        // Primitive3D::depth_reliable
  int orientation_source = 0;        // Primitive3D::orientation_source (0 two planes, 1 contour line fit)
};

struct PairScore {
  std::vector<Primitive2DScore> primitives2d;  // left then right
  std::vector<LeftPrimitiveTruth> left_truth;  // per left primitive
  std::vector<HypothesisScore> hypotheses;     // hypotheses of left primitives with truth
  std::vector<Primitive3DScore> primitives3d;
  double refined_fraction[2] = {0, 0};  // of each view's boundary points, refined by ray casting
};

// world: the world in the captured state (for analytic normals and geom colours).
// Throws std::runtime_error if the rectification is not the identity or images are missing.
PairScore ScorePair(const StereoPerception& perception, const StereoTruth& truth, const StereoCalibration& calibration,
                    const mjModel* m, const mjData* d, const ScoringParams& params = {});

// The true depth [m] of a left primitive at p as defined above (+inf if none); `edges` of the left view.
double TrueDepth(const EdgeTruth& edges, const cv::Mat& depth, cv::Point2d p, double reach);

// Intrinsics of the rectified views and the baseline [m]; throws as ScorePair.
struct RigIntrinsics {
  cv::Matx33d K1, K2;
  double baseline = 0;
  Eigen::Isometry3d X_WC2 = Eigen::Isometry3d::Identity();
};
RigIntrinsics CheckIdentityRectification(const StereoCalibration& calibration);

}  // namespace tb
