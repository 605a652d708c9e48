#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "algorithms/perception/grouping.h"
#include "algorithms/perception/primitive3d.h"
#include "algorithms/perception/stereo_matching.h"
#include "tests/algorithms/perception/synthetic_images.h"

namespace tb {
namespace {

constexpr double kF = 400.0, kB = 0.1;  // focal length [px], baseline [m]

// An ideal rectified rig (as cv::stereoRectify gives it with CALIB_ZERO_DISPARITY): P2 = K[I | −B·x̂].
StereoCalibration MakeCalibration(cv::Size size, const Eigen::Matrix3d& R1 = Eigen::Matrix3d::Identity()) {
  StereoCalibration c;
  c.image_size = size;
  const double cx = 0.5 * (size.width - 1), cy = 0.5 * (size.height - 1);
  c.K1 = (cv::Mat_<double>(3, 3) << kF, 0, cx, 0, kF, cy, 0, 0, 1);
  c.K2 = c.K1.clone();
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  c.R = cv::Mat::eye(3, 3, CV_64F);
  c.T = (cv::Mat_<double>(3, 1) << -kB, 0, 0);
  c.P1 = (cv::Mat_<double>(3, 4) << kF, 0, cx, 0, 0, kF, cy, 0, 0, 0, 1, 0);
  c.P2 = (cv::Mat_<double>(3, 4) << kF, 0, cx, -kF * kB, 0, kF, cy, 0, 0, 0, 1, 0);
  c.R1 = cv::Mat(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.R1.at<double>(r, k) = R1(r, k);
  c.R2 = c.R1.clone();
  c.Q = (cv::Mat_<double>(4, 4) << 1, 0, 0, -cx, 0, 1, 0, -cy, 0, 0, 0, kF, 0, 0, 1 / kB, 0);
  return c;
}

Eigen::Vector2d ProjectPoint(const Eigen::Matrix<double, 3, 4>& P, const Eigen::Vector3d& X) {
  const Eigen::Vector3d h = P * X.homogeneous();
  return h.head<2>() / h.z();
}

Primitive2D ImagePrimitive(const Eigen::Matrix<double, 3, 4>& P, const Eigen::Vector3d& X, const Eigen::Vector3d& D) {
  const Eigen::Vector2d a = ProjectPoint(P, X), b = ProjectPoint(P, X + 1e-3 * D);
  Primitive2D q;
  q.pos = {a.x(), a.y()};
  double th = std::atan2(b.y() - a.y(), b.x() - a.x());
  if (th < 0) th += M_PI;
  if (th >= M_PI) th -= M_PI;
  q.theta = th;
  q.rho = 11;
  return q;
}

// The 3D orientation from intersecting the two back-projected planes, against an analytically
// projected 3D segment (exact up to rounding).
TEST_CASE("3D position and orientation of an analytically projected segment", "[perception][stereo]") {
  const bool rotated = GENERATE(false, true);
  const Eigen::Matrix3d R1 = rotated
                                 ? Eigen::Matrix3d(Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, -1, 0.5).normalized()))
                                 : Eigen::Matrix3d::Identity();
  const StereoCalibration calib = MakeCalibration({640, 480}, R1);
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(calib);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), uz(0.8, 3.0);
  int tested = 0;
  while (tested < 40) {
    const Eigen::Vector3d X(0.5 * u(rng), 0.4 * u(rng), uz(rng));  // rectified left frame
    const Eigen::Vector3d D = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Primitive2D l = ImagePrimitive(g.P1, X, D), r = ImagePrimitive(g.P2, X, D);
    if (std::abs(std::sin(l.theta)) < 0.3) continue;  // near-horizontal lines are ill-conditioned
    ++tested;
    Primitive3D p;
    REQUIRE(ReconstructPair(l, r, r.pos, g, &p));
    const Eigen::Vector3d X_c1 = R1.transpose() * X, D_c1 = R1.transpose() * D;
    CHECK((p.X - X_c1).norm() < 1e-9 * X.norm());
    CHECK(std::abs(p.t.dot(D_c1)) == Approx(1.0).margin(1e-9));
    CHECK(p.t.norm() == Approx(1.0));
    CHECK(p.conditioning > 0);
    CHECK(std::abs(p.gamma.dot(p.t)) < 1e-9);
    // Sign: the left projection of t runs along +t of the left primitive.
    cv::Point2d pos;
    double th;
    REQUIRE(ProjectPrimitive(p, g, 0, &pos, &th));
    CHECK(cv::norm(pos - l.pos) < 1e-6);
    CHECK(testing::OrientationError(th, l.theta) < 1e-6);
    const Eigen::Vector3d t_rect = R1 * p.t;
    const Eigen::Vector2d dl = ProjectPoint(g.P1, X + 1e-3 * t_rect) - ProjectPoint(g.P1, X);
    CHECK(dl.x() * std::cos(l.theta) + dl.y() * std::sin(l.theta) > 0);
    // Γ points to the left (−n) side of the left primitive in the image.
    const Eigen::Vector2d dg = ProjectPoint(g.P1, X + 1e-3 * (R1 * p.gamma)) - ProjectPoint(g.P1, X);
    CHECK(dg.x() * (-std::sin(l.theta)) + dg.y() * std::cos(l.theta) < 0);
    REQUIRE(ProjectPrimitive(p, g, 1, &pos, &th));
    CHECK(cv::norm(pos - r.pos) < 1e-6);
  }
}

TEST_CASE("World transform uses X_WC1", "[perception][stereo]") {
  StereoCalibration calib = MakeCalibration({64, 48});
  calib.X_WC1 = Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  Primitive3D p;
  p.X = {1, 0, 0};
  p.t = {0, 1, 0};
  const Primitive3D w = ToWorld(p, calib);
  CHECK(w.X.isApprox(Eigen::Vector3d(1, 3, 3)));
  CHECK(w.t.isApprox(Eigen::Vector3d(-1, 0, 0)));
}

TEST_CASE("Reconstruction requires a rectified calibration", "[perception][stereo]") {
  StereoCalibration calib = MakeCalibration({64, 48});
  calib.P1 = cv::Mat();
  CHECK_THROWS_WITH(RectifiedGeometry::FromCalibration(calib), Catch::Contains("StereoCalibration.P1"));
  StereoMatchParams p;
  p.max_disparity = -5;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("StereoMatchParams.max_disparity"));
  p = StereoMatchParams{};
  p.weights.colour = -1;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("weights.colour"));
}

// AUC of "correct hypotheses have smaller distance than wrong ones" (Mann–Whitney).
double Auc(const std::vector<double>& correct, const std::vector<double>& wrong) {
  double wins = 0;
  for (double c : correct)
    for (double w : wrong) wins += c < w ? 1.0 : (c == w ? 0.5 : 0.0);
  return wins / (static_cast<double>(correct.size()) * static_cast<double>(wrong.size()));
}

TEST_CASE("Shifted textured pair: matches at the true disparity and metric depth", "[perception][stereo]") {
  const double disparity = GENERATE(12.0, 27.5);
  const cv::Size size(240, 180);
  const testing::PolygonScene scene = testing::PolygonScene::Random(size, 16, 21);
  // Content at x in the left image appears at x − d in the right one.
  const cv::Mat left_img = scene.Render(size, 0.0), right_img = scene.Render(size, -disparity);
  const PrimitiveParams pp;
  const std::vector<Primitive2D> L = ExtractPrimitives(left_img, pp), R = ExtractPrimitives(right_img, pp);
  StereoMatchParams mp;
  mp.max_disparity = 100;
  const StereoMatches m = MatchStereo(L, R, mp);
  REQUIRE(m.first.size() == L.size() + 1);
  REQUIRE(m.best.size() == L.size());

  const StereoCalibration calib = MakeCalibration(size);
  const std::vector<Primitive3D> P = ReconstructPrimitives(L, R, m, calib);
  const double z_true = kF * kB / disparity;

  int considered = 0, correct = 0;
  double candidates = 0;
  std::vector<double> abs_err;
  for (int i = 0; i < static_cast<int>(L.size()); ++i) {
    // Only primitives whose match is visible (not shifted out of the right image) and not
    // near-horizontal (ambiguous along the epipolar line: docs/primitives_stereo.md §Reconstruction).
    if (L[i].pos.x - disparity < 8 || std::abs(std::sin(L[i].theta)) < 0.34) continue;
    ++considered;
    candidates += m.CandidateCount(i);
    if (m.best[i] < 0) continue;
    const double err = std::abs(m.hypotheses[m.best[i]].disparity - disparity);
    if (err < 0.5) {
      ++correct;
      abs_err.push_back(err);
    }
  }
  REQUIRE(considered > 40);
  INFO(considered << " considered, " << correct << " correct, " << candidates / considered << " candidates each");
  CHECK(correct >= 0.9 * considered);
  std::sort(abs_err.begin(), abs_err.end());
  CHECK(abs_err[abs_err.size() / 2] < 0.1);  // median disparity error of the correct matches [px]

  // Depth (stated tolerance): ≥ 80% of the reconstructions within 2% of the true depth and ≥ 90%
  // within 5%. The tail are primitives next to polygon corners (line variance 0.1–0.3), where the two
  // views sample different points of the junction.
  int close = 0, near = 0, total = 0;
  for (const Primitive3D& p : P) {
    if (p.left_pos.x - disparity < 8 || std::abs(std::sin(L[p.left].theta)) < 0.34) continue;
    ++total;
    if (std::abs(p.X.z() - z_true) < 0.02 * z_true) ++close;
    if (std::abs(p.X.z() - z_true) < 0.05 * z_true) ++near;
    // Lateral position follows from the left pixel and the depth.
    const double x_expect = (p.left_pos.x - calib.P1.at<double>(0, 2)) * p.X.z() / kF;
    CHECK(p.X.x() == Approx(x_expect).margin(1e-9));
    CHECK(p.confidence == Approx(1.0 - m.hypotheses[p.hypothesis].distance));
  }
  REQUIRE(total > 40);
  CHECK(close >= 0.8 * total);
  CHECK(near >= 0.9 * total);

  // Dropping ill-conditioned (near-epipolar) contours.
  ReconstructionParams rp;
  rp.min_conditioning = 0.1;
  const std::vector<Primitive3D> Pc = ReconstructPrimitives(L, R, m, calib, rp);
  CHECK(Pc.size() < P.size());
  for (const Primitive3D& p : Pc) CHECK(p.conditioning >= 0.1);

  // Every modality separates correct from wrong hypotheses better than chance (docs/primitives_stereo.md
  // §Evaluation).
  std::vector<double> ok[4], bad[4];
  for (const StereoHypothesis& h : m.hypotheses) {
    const bool good = std::abs(h.disparity - disparity) < 1.0;
    const double v[4] = {h.d.orientation, h.d.phase, h.d.colour, h.distance};
    for (int k = 0; k < 4; ++k) (good ? ok[k] : bad[k]).push_back(v[k]);
  }
  REQUIRE(ok[0].size() > 20);
  REQUIRE(bad[0].size() > 20);
  const double auc_orientation = Auc(ok[0], bad[0]), auc_phase = Auc(ok[1], bad[1]), auc_colour = Auc(ok[2], bad[2]),
               auc_multi = Auc(ok[3], bad[3]);
  INFO("AUC orientation " << auc_orientation << " phase " << auc_phase << " colour " << auc_colour << " multi "
                          << auc_multi);
  CHECK(auc_orientation > 0.6);
  CHECK(auc_phase > 0.6);
  CHECK(auc_colour > 0.6);
  CHECK(auc_multi >= std::max({auc_orientation, auc_phase, auc_colour}) - 0.02);
}

TEST_CASE("Epipolar search: row tolerance, disparity range and slanted contours", "[perception][stereo]") {
  Primitive2D l;
  l.pos = {100, 50};
  l.theta = M_PI / 4;  // slanted 45°
  l.rho = 11;
  l.phase = M_PI / 2;
  std::vector<Primitive2D> R(4, l);
  R[0].pos = {80 + 3, 50 + 3};  // same contour, sampled 3 px further along it: crosses row 50 at x = 80
  R[1].pos = {80, 60};          // too far off the row for its patch
  R[2].pos = {110, 50};         // negative disparity
  R[3].pos = {-150, 50};        // beyond max disparity 200
  const StereoMatches m = MatchStereo({l}, R, StereoMatchParams{});
  REQUIRE(m.CandidateCount(0) == 1);
  const StereoHypothesis& h = m.hypotheses[m.best[0]];
  CHECK(h.right == 0);
  CHECK(h.disparity == Approx(20.0));
  CHECK(h.right_point.y == Approx(50.0));
  CHECK(h.distance == Approx(0.0).margin(1e-12));
}

// relative_conditioning of a fronto-parallel contour at image angle α through the optical axis:
// sin(plane angle) / sin(vergence) = |sin α|·sqrt(Z² + B²) / sqrt(Z² + B² sin² α) (closed form).
TEST_CASE("relative conditioning and depth_reliable follow the contour's angle to the epipolar lines",
          "[perception][stereo]") {
  const StereoCalibration c = MakeCalibration({200, 150});
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(c);
  const double Z = 1.0;
  for (double deg : {90.0, 45.0, 20.0, 10.0, 3.0}) {
    const double a = deg * M_PI / 180;
    const Eigen::Vector3d X(0, 0, Z), D(std::cos(a), std::sin(a), 0);
    const Primitive2D l = ImagePrimitive(g.P1, X, D), r = ImagePrimitive(g.P2, X, D);
    Primitive3D p;
    REQUIRE(ReconstructPair(l, r, r.pos, g, &p));
    const double expect =
        std::abs(std::sin(a)) * std::sqrt(Z * Z + kB * kB) / std::sqrt(Z * Z + kB * kB * std::sin(a) * std::sin(a));
    INFO(deg << " deg");
    CHECK(p.relative_conditioning == Approx(expect).margin(1e-3));
    // A wrong right orientation must not make the contour look well conditioned.
    Primitive2D r_bad = r;
    r_bad.theta = std::fmod(r.theta + 1.0, M_PI);
    REQUIRE(ReconstructPair(l, r_bad, r.pos, g, &p));
    CHECK(p.relative_conditioning == Approx(expect).margin(1e-3));
  }
  ReconstructionParams bad;
  bad.reliable_conditioning = 1.5;
  CHECK_THROWS_WITH(bad.ValidateOrThrow(), Catch::Contains("reliable_conditioning"));
}

// Θ from the contour: left primitives sampled along a receding 3D line, their disparities off by
// ±0.1 px, their two-plane Θ replaced by a wrong one; the fit must recover the true direction.
TEST_CASE("FitContourOrientation recovers a receding 3D line from noisy disparities", "[perception][stereo]") {
  const StereoCalibration c = MakeCalibration({320, 240});
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(c);
  const Eigen::Vector3d X0(0.02, -0.05, 0.8), D = Eigen::Vector3d(0.2, 1.0, 0.9).normalized();
  const int n = 11, mid = n / 2;
  std::vector<Primitive2D> left;
  std::vector<Primitive3D> prims;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d X = X0 + (k - mid) * 0.006 * D;
    const Primitive2D l = ImagePrimitive(g.P1, X, D);
    const Eigen::Vector2d xr = ProjectPoint(g.P2, X);
    const double disparity = l.pos.x - xr.x() + ((k % 2) ? 0.1 : -0.1);
    Primitive3D p;
    p.left = k;
    p.left_pos = l.pos;
    p.right_pos = {l.pos.x - disparity, l.pos.y};
    const double z = kF * kB / disparity;
    p.X = Eigen::Vector3d((l.pos.x - 159.5) * z / kF, (l.pos.y - 119.5) * z / kF, z);
    p.t = Eigen::Vector3d(1, 0, 0);  // the wrong two-plane estimate
    p.gamma = Eigen::Vector3d(0, 0, -1);
    p.depth_reliable = true;
    left.push_back(l);
    prims.push_back(p);
  }
  Grouping gr;  // a chain: each primitive linked to its two neighbours on either side
  gr.neighbours.resize(n);
  gr.affinity.resize(n);
  gr.group.assign(n, 0);
  for (int k = 0; k < n; ++k)
    for (int j = std::max(0, k - 2); j <= std::min(n - 1, k + 2); ++j)
      if (j != k) gr.neighbours[k].push_back(j), gr.affinity[k].push_back(1.0);
  ContourOrientationParams params;
  FitContourOrientation(left, gr, g, params, &prims);
  const cv::Point2d t2 = left[n / 2].tangent();
  const Eigen::Vector2d a = ProjectPoint(g.P1, X0), b = ProjectPoint(g.P1, X0 + 1e-3 * D);
  const Eigen::Vector3d Dsigned = ((b - a).dot(Eigen::Vector2d(t2.x, t2.y)) < 0) ? Eigen::Vector3d(-D) : D;
  for (int k = 1; k < n - 1; ++k) {
    INFO("primitive " << k);
    CHECK(prims[k].orientation_source == 1);
    const double err = std::acos(std::clamp(prims[k].t.dot(Dsigned), -1.0, 1.0)) * 180 / M_PI;
    CHECK(err < 2.0);  // signed: the left projection runs along +t of the left primitive
    CHECK(std::abs(prims[k].gamma.dot(prims[k].t)) < 1e-9);
    // snap_position: X ends on the line through the true points within the disparity noise's depth.
    const Eigen::Vector3d v = prims[k].X - X0;
    CHECK((v - v.dot(D) * D).norm() < 0.002);
  }
  // Too little support: one primitive alone keeps its two-plane Θ.
  std::vector<Primitive3D> one = {prims[0]};
  one[0].t = Eigen::Vector3d(1, 0, 0);
  one[0].orientation_source = 0;
  Grouping g1;
  g1.neighbours.resize(n);
  g1.affinity.resize(n);
  g1.group.assign(n, 0);
  FitContourOrientation(left, g1, g, params, &one);
  CHECK(one[0].orientation_source == 0);
  CHECK(one[0].t.x() == 1.0);
}

// A chain of n primitives along the 3D line X0 + τ·D (spacing `step` m), each linked to two
// neighbours on either side, with the given disparity errors [px]; every two-plane Θ set to (1, 0, 0).
struct Chain {
  std::vector<Primitive2D> left;
  std::vector<Primitive3D> prims;
  Grouping groups;
};
Chain MakeChain(const RectifiedGeometry& g, const Eigen::Vector3d& X0, const Eigen::Vector3d& D, double step,
                const std::vector<double>& disparity_error) {
  Chain c;
  const int n = static_cast<int>(disparity_error.size()), mid = n / 2;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d X = X0 + (k - mid) * step * D;
    const Primitive2D l = ImagePrimitive(g.P1, X, D);
    const double disparity = l.pos.x - ProjectPoint(g.P2, X).x() + disparity_error[k];
    Primitive3D p;
    p.left = k;
    p.left_pos = l.pos;
    p.right_pos = {l.pos.x - disparity, l.pos.y};
    const double z = kF * kB / disparity;
    p.X = Eigen::Vector3d((l.pos.x - 159.5) * z / kF, (l.pos.y - 119.5) * z / kF, z);
    p.t = Eigen::Vector3d(1, 0, 0);
    p.gamma = Eigen::Vector3d(0, 0, -1);
    p.depth_reliable = true;
    c.left.push_back(l);
    c.prims.push_back(p);
  }
  c.groups.neighbours.resize(n);
  c.groups.affinity.resize(n);
  c.groups.group.assign(n, 0);
  for (int k = 0; k < n; ++k)
    for (int j = std::max(0, k - 2); j <= std::min(n - 1, k + 2); ++j)
      if (j != k) c.groups.neighbours[k].push_back(j), c.groups.affinity[k].push_back(1.0);
  return c;
}

double AxisErrorDeg(const Eigen::Vector3d& t, const Eigen::Vector3d& D) {
  return std::acos(std::min(1.0, std::abs(t.normalized().dot(D)))) * 180 / M_PI;
}

// The defaults (one median cut at 3×, at least 3 points, no borrowing), stated here so the cases
// below do not depend on them.
ContourOrientationParams OldContourParams() {
  ContourOrientationParams p;
  p.min_points = 3;
  p.outlier_factor = 3.0;
  p.borrow_hops = 0;
  return p;
}

// The borrowing variant (docs/primitives_stereo.md): not the default, because it lowered the grasp
// campaigns' success although it lowers the orientation error a little.
ContourOrientationParams BorrowingContourParams() {
  ContourOrientationParams p;
  p.min_points = 2;
  p.outlier_factor = 2.0;
  p.borrow_hops = 3;
  return p;
}

TEST_CASE("FitContourOrientation: a primitive with too short a support takes its neighbour's line",
          "[perception][stereo]") {
  const StereoCalibration c = MakeCalibration({320, 240});
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(c);
  const Eigen::Vector3d X0(0.02, -0.05, 0.8), D = Eigen::Vector3d(0.2, 1.0, 0.9).normalized();
  // Exact disparities; primitive 0 (the chain's end) has ρ = 1.5 px, so its own radius (4ρ = 6 px)
  // holds only its next neighbour (≈ 5 px away): a support shorter than min_extent_px.
  Chain ch = MakeChain(g, X0, D, 0.012, std::vector<double>(9, 0.0));
  ch.left[0].rho = 1.5;
  const double gap = cv::norm(ch.left[1].pos - ch.left[0].pos);
  REQUIRE(gap < 6.0);
  REQUIRE(cv::norm(ch.left[2].pos - ch.left[0].pos) > 6.0);
  Chain old = ch;
  FitContourOrientation(old.left, old.groups, g, OldContourParams(), &old.prims);
  CHECK(old.prims[0].orientation_source == 0);  // the two-plane Θ stays (here the wrong (1, 0, 0))
  CHECK(old.prims[0].t.x() == 1.0);
  CHECK(old.prims[1].orientation_source == 1);
  FitContourOrientation(ch.left, ch.groups, g, BorrowingContourParams(), &ch.prims);
  CHECK(ch.prims[0].orientation_source == 2);
  CHECK(AxisErrorDeg(ch.prims[0].t, D) < 0.5);
  // Signed like its own left tangent, and X on the borrowed line.
  const Eigen::Vector2d a = ProjectPoint(g.P1, ch.prims[0].X),
                        b = ProjectPoint(g.P1, ch.prims[0].X + 1e-3 * ch.prims[0].t);
  CHECK((b - a).dot(Eigen::Vector2d(ch.left[0].tangent().x, ch.left[0].tangent().y)) > 0);
  const Eigen::Vector3d v = ch.prims[0].X - X0;
  CHECK((v - v.dot(D) * D).norm() < 1e-4);
  ContourOrientationParams off = BorrowingContourParams();
  off.borrow_hops = 0;
  Chain none = MakeChain(g, X0, D, 0.012, std::vector<double>(9, 0.0));
  none.left[0].rho = 1.5;
  FitContourOrientation(none.left, none.groups, g, off, &none.prims);
  CHECK(none.prims[0].orientation_source == 0);
}

// Disparities with small noise and, on some primitives, errors of 0.4–0.9 px (still "correct"
// matches by the 1 px rule): the one median cut at 2× drops more of them than at 3×, so Θ's error
// over many trials (closed-form truth: the 3D line) is lower.
TEST_CASE("FitContourOrientation: a tighter outlier cut bounds the error from sub-pixel disparity outliers",
          "[perception][stereo]") {
  const StereoCalibration c = MakeCalibration({320, 240});
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(c);
  const Eigen::Vector3d X0(0.02, -0.05, 0.8), D = Eigen::Vector3d(0.2, 1.0, 0.9).normalized();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> big(0.4, 0.9), u01(0.0, 1.0);
  std::vector<double> err_old, err_new;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> e(7);
    for (double& x : e) x = noise(rng) + (u01(rng) < 0.2 ? (u01(rng) < 0.5 ? -1 : 1) * big(rng) : 0.0);
    e[3] = noise(rng);  // the primitive scored: a good disparity of its own
    Chain a = MakeChain(g, X0, D, 0.004, e), b = a;
    FitContourOrientation(a.left, a.groups, g, OldContourParams(), &a.prims);
    FitContourOrientation(b.left, b.groups, g, BorrowingContourParams(), &b.prims);
    err_old.push_back(AxisErrorDeg(a.prims[3].t, D));
    err_new.push_back(AxisErrorDeg(b.prims[3].t, D));
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * (v.size() - 1))];
  };
  INFO("median old " << quantile(err_old, 0.5) << " new " << quantile(err_new, 0.5) << ", p90 old "
                     << quantile(err_old, 0.9) << " new " << quantile(err_new, 0.9));
  CHECK(quantile(err_new, 0.5) < quantile(err_old, 0.5));
  // Measured: p90 17.4° (3×, ≥ 3 points) vs 14.6° (2×, ≥ 2 points).
  CHECK(quantile(err_new, 0.9) < 16.0);
  CHECK(quantile(err_old, 0.9) > 16.0);
}

}  // namespace
}  // namespace tb
