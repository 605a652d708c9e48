#include "evaluation/scoring.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "evaluation/surface_truth.h"

namespace tb {
namespace {

cv::Matx33d Left3x3(const cv::Mat& P) {
  cv::Mat d;
  P.convertTo(d, CV_64F);
  cv::Matx33d K;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = d.at<double>(r, c);
  return K;
}

double MaxAbsDiff(const cv::Matx33d& a, const cv::Matx33d& b) {
  double m = 0;
  for (int i = 0; i < 9; ++i) m = std::max(m, std::abs(a.val[i] - b.val[i]));
  return m;
}

cv::Matx33d AsMatx(const cv::Mat& M) {
  if (M.empty()) return cv::Matx33d::eye();
  return Left3x3(M);
}

// Orientation difference of two tangents in [0, 90] deg.
double ThetaErrorDeg(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  if (d > M_PI / 2) d = M_PI - d;
  return d * 180.0 / M_PI;
}

}  // namespace

RigIntrinsics CheckIdentityRectification(const StereoCalibration& c) {
  if (!c.rectified()) throw std::runtime_error("scoring: the calibration has no rectification (P1, P2)");
  if (c.K1.empty() || c.K2.empty()) throw std::runtime_error("scoring: the calibration has no K1/K2");
  RigIntrinsics r;
  r.K1 = Left3x3(c.P1);
  r.K2 = Left3x3(c.P2);
  const double tol = 1e-6 * std::max(1.0, r.K1(0, 0));
  if (MaxAbsDiff(AsMatx(c.R1), cv::Matx33d::eye()) > 1e-9 || MaxAbsDiff(AsMatx(c.R2), cv::Matx33d::eye()) > 1e-9 ||
      MaxAbsDiff(r.K1, AsMatx(c.K1)) > tol || MaxAbsDiff(r.K2, AsMatx(c.K2)) > tol) {
    throw std::runtime_error(
        "scoring: the rig's rectification is not the identity (R1, R2 = I and P1/P2 = K1/K2 [I|t]); the rendered "
        "ground truth is of the raw cameras and cannot be compared");
  }
  cv::Mat P2;
  c.P2.convertTo(P2, CV_64F);
  r.baseline = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  // x2 = R x1 + T: X_C2C1 = [R | T], so X_WC2 = X_WC1 · X_C2C1⁻¹.
  cv::Mat R, T;
  c.R.convertTo(R, CV_64F);
  c.T.convertTo(T, CV_64F);
  Eigen::Isometry3d X_C2C1 = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X_C2C1.linear()(i, j) = R.at<double>(i, j);
    X_C2C1.translation()(i) = T.at<double>(i);
  }
  r.X_WC2 = c.X_WC1 * X_C2C1.inverse();
  return r;
}

double TrueDepth(const EdgeTruth& edges, const cv::Mat& depth, cv::Point2d p, double reach) {
  if (const EdgeTruth::Crack* c = edges.NearestCrack(p, reach, kEdgeBody | kEdgeDepth)) {
    if (std::isfinite(c->X.z())) return c->X.z();
  }
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) return std::numeric_limits<double>::infinity();
  const float z = depth.at<float>(y, x);
  return std::isfinite(z) ? z : std::numeric_limits<double>::infinity();
}

PairScore ScorePair(const StereoPerception& s, const StereoTruth& truth, const StereoCalibration& calibration,
                    const mjModel* m, const mjData* d, const ScoringParams& params) {
  if (truth.depth_left.empty() || truth.depth_right.empty() || truth.geom_left.empty() || truth.body_left.empty() ||
      truth.geom_right.empty() || truth.body_right.empty()) {
    throw std::runtime_error("scoring: the ground truth images are missing");
  }
  const RigIntrinsics rig = CheckIdentityRectification(calibration);
  const std::vector<cv::Vec3f> colours = EffectiveGeomColours(m);
  EdgeTruthInput in[2];
  const cv::Mat* depth[2] = {&truth.depth_left, &truth.depth_right};
  const cv::Mat* geom[2] = {&truth.geom_left, &truth.geom_right};
  const cv::Mat* body[2] = {&truth.body_left, &truth.body_right};
  const cv::Matx33d K[2] = {rig.K1, rig.K2};
  const Eigen::Isometry3d X_WC[2] = {calibration.X_WC1, rig.X_WC2};
  for (int v = 0; v < 2; ++v) {
    in[v].depth = *depth[v];
    in[v].body = *body[v];
    in[v].geom = *geom[v];
    in[v].normal = SurfaceNormals(m, d, *depth[v], *geom[v], K[v], X_WC[v], &in[v].surface);
    in[v].geom_rgb = colours;
    in[v].K = K[v];
  }
  const BoundaryRefiner refiner[2] = {BoundaryRefiner(m, d, rig.K1, calibration.X_WC1),
                                      BoundaryRefiner(m, d, rig.K2, rig.X_WC2)};
  if (params.refine_boundaries) {
    for (int v = 0; v < 2; ++v) {
      const BoundaryRefiner* r = &refiner[v];
      in[v].refine = [r](cv::Point2d a, cv::Point2d b, cv::Point2d* q, Eigen::Vector3d* X) {
        return r->Refine(a, b, q, X);
      };
    }
  }
  const EdgeTruth edges[2] = {EdgeTruth(in[0], params.edges), EdgeTruth(in[1], params.edges)};
  const double sin_h = std::sin(params.horizontal_deg * M_PI / 180.0);

  PairScore out;
  for (int v = 0; v < 2; ++v) out.refined_fraction[v] = edges[v].refined_fraction();
  const std::vector<Primitive2D>* views[2] = {&s.left, &s.right};
  for (int v = 0; v < 2; ++v) {
    for (size_t i = 0; i < views[v]->size(); ++i) {
      const Primitive2D& p = (*views[v])[i];
      Primitive2DScore sc;
      sc.view = v;
      sc.index = static_cast<int>(i);
      sc.pos = p.pos;
      sc.theta = p.theta;
      sc.near_horizontal = std::abs(std::sin(p.theta)) < sin_h;
      const EdgeTruth::Match e = edges[v].Nearest(p.pos);
      sc.edge_found = e.found;
      sc.distance_px = e.distance;
      sc.has_theta = e.has_theta;
      sc.theta_error_deg = e.has_theta ? ThetaErrorDeg(p.theta, e.theta) : 0.0;
      sc.kinds = e.kinds;
      out.primitives2d.push_back(sc);
    }
  }

  // True disparity per left primitive.
  const double fB = rig.K1(0, 0) * rig.baseline;
  out.left_truth.resize(s.left.size());
  for (size_t i = 0; i < s.left.size(); ++i) {
    const Primitive2D& p = s.left[i];
    LeftPrimitiveTruth& t = out.left_truth[i];
    const double z = TrueDepth(edges[0], truth.depth_left, p.pos, params.foreground_reach);
    if (!std::isfinite(z)) continue;
    t.has_truth = true;
    t.true_disparity = fB / z;
    double zmax = 0;
    for (int k = -params.foreground_reach; k <= params.foreground_reach; ++k) {
      const int x = static_cast<int>(std::lround(p.pos.x + k * p.normal().x));
      const int y = static_cast<int>(std::lround(p.pos.y + k * p.normal().y));
      if (x < 0 || y < 0 || x >= truth.depth_left.cols || y >= truth.depth_left.rows) continue;
      const float zk = truth.depth_left.at<float>(y, x);
      zmax = std::isfinite(zk) ? std::max(zmax, static_cast<double>(zk)) : std::numeric_limits<double>::infinity();
    }
    t.ambiguous = !std::isfinite(zmax) || fB / z - fB / zmax > params.correct_px;
  }

  // Hypotheses and winner-take-all per cue.
  const StereoMatches& M = s.matches;
  for (size_t i = 0; i < s.left.size(); ++i) {
    LeftPrimitiveTruth& t = out.left_truth[i];
    const int h0 = M.first[i], h1 = M.first[i + 1];
    t.near_horizontal = std::abs(std::sin(s.left[i].theta)) < sin_h;
    t.candidates = h1 - h0;
    if (!t.has_truth || h1 <= h0) continue;
    auto ok = [&](int h) { return std::abs(M.hypotheses[h].disparity - t.true_disparity) < params.correct_px; };
    int arg[4] = {h0, h0, h0, h0};
    for (int h = h0; h < h1; ++h) {
      const StereoHypothesis& H = M.hypotheses[h];
      HypothesisScore hs;
      hs.hypothesis = h;
      hs.left = static_cast<int>(i);
      hs.correct = ok(h);
      hs.near_horizontal = t.near_horizontal;
      hs.d_orientation = H.d.orientation;
      hs.d_phase = H.d.phase;
      hs.d_colour = H.d.colour;
      hs.d_flow = H.d.flow;
      hs.has_flow = H.d.has_flow;
      hs.distance = H.distance;
      hs.external_confidence = H.external_confidence;
      t.any_correct |= hs.correct;
      out.hypotheses.push_back(hs);
      if (H.d.orientation < M.hypotheses[arg[0]].d.orientation) arg[0] = h;
      if (H.d.phase < M.hypotheses[arg[1]].d.phase) arg[1] = h;
      if (H.d.colour < M.hypotheses[arg[2]].d.colour) arg[2] = h;
      if (H.distance < M.hypotheses[arg[3]].distance) arg[3] = h;
    }
    t.wta_orientation = ok(arg[0]);
    t.wta_phase = ok(arg[1]);
    t.wta_colour = ok(arg[2]);
    t.wta_combined = ok(arg[3]);
    t.matched = M.best[i] >= 0;
    t.match_correct = t.matched && ok(M.best[i]);
  }

  // 3D primitives.
  for (size_t k = 0; k < s.primitives.size(); ++k) {
    const Primitive3D& p = s.primitives[k];
    if (p.left >= 0 && p.left < static_cast<int>(s.left.size()) && p.hypothesis >= 0) {
      LeftPrimitiveTruth& t = out.left_truth[p.left];
      // Rank 0: its hypothesis' disparity, as match_correct; an alternative's refined disparity is
      // only in the 3D primitive (StereoFrontEndParams.hypotheses).
      const double disp = IsBestHypothesis(p) ? M.hypotheses[p.hypothesis].disparity : p.left_pos.x - p.right_pos.x;
      const bool ok3 = t.has_truth && std::abs(disp - t.true_disparity) < params.correct_px;
      ++t.kept3d;
      t.kept_correct |= ok3;
      if (IsBestHypothesis(p)) t.rank0_correct = ok3;
    }
    if (!IsBestHypothesis(p)) continue;  // alternatives only count in kept3d / kept_correct
    Primitive3DScore sc;
    sc.index = static_cast<int>(k);
    sc.left = p.left;
    sc.conditioning = p.conditioning;
    sc.depth = p.X.z();
    sc.depth_reliable = p.depth_reliable;
    sc.orientation_source = p.orientation_source;
    if (p.left >= 0 && p.left < static_cast<int>(s.left.size())) {
      const LeftPrimitiveTruth& t = out.left_truth[p.left];
      sc.near_horizontal = t.near_horizontal;
      sc.match_correct = t.has_truth && p.hypothesis >= 0 &&
                         std::abs(M.hypotheses[p.hypothesis].disparity - t.true_disparity) < params.correct_px;
    }
    sc.position_error_m = DistanceToRenderedSurface(truth.depth_left, rig.K1, p.left_pos, p.X, params.surface_window,
                                                    params.edges.depth_jump);
    const EdgeTruth::Match e = edges[0].Nearest(p.left_pos);
    if (e.found && e.has_direction3d) {
      sc.has_direction = true;
      const double c = std::min(1.0, std::abs(p.t.normalized().dot(e.direction3d)));
      sc.orientation_error_deg = std::acos(c) * 180.0 / M_PI;
    }
    out.primitives3d.push_back(sc);
  }
  return out;
}

}  // namespace tb
