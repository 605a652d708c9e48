// Model alignment against constructed geometry: two samplings of the same box edges and rim circle,
// one of them expressed in a frame whose true pose is known, the start perturbed as a grasp that
// slipped while closing would perturb it.
#include <catch2/catch.hpp>

#include <random>

#include "algorithms/objectbirth/model_alignment.h"

using namespace tb::objectbirth;

namespace {

// Points every `step` m along the 12 edges of a 60 × 40 × 100 mm box and a 35 mm circle above it,
// starting `phase` m into each, with their directions; every `skip`-th edge is left out (partial views).
std::vector<OrientedPoint> Sample(double step, double phase, int skip_edge) {
  std::vector<OrientedPoint> out;
  const Eigen::Vector3d h(0.03, 0.02, 0.05);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> edges;
  for (int axis = 0; axis < 3; ++axis)
    for (int a = -1; a <= 1; a += 2)
      for (int b = -1; b <= 1; b += 2) {
        Eigen::Vector3d s = h, e = h;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        s[axis] = -h[axis], e[axis] = h[axis];
        s[u] = e[u] = a * h[u];
        s[v] = e[v] = b * h[v];
        edges.emplace_back(s, e);
      }
  for (size_t k = 0; k < edges.size(); ++k) {
    if (skip_edge > 0 && static_cast<int>(k) % skip_edge == 0) continue;
    const Eigen::Vector3d d = (edges[k].second - edges[k].first).normalized();
    const double len = (edges[k].second - edges[k].first).norm();
    for (double t = phase; t < len; t += step) out.push_back({edges[k].first + t * d, d});
  }
  for (double a = phase / 0.035; a < 2 * M_PI; a += step / 0.035)
    out.push_back({Eigen::Vector3d(0.035 * std::cos(a), 0.035 * std::sin(a), 0.08),
                   Eigen::Vector3d(-std::sin(a), std::cos(a), 0)});
  return out;
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& axis, double deg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()).toRotationMatrix();
  X.translation() = t;
  return X;
}

double Deg(const Eigen::Isometry3d& X) { return Eigen::AngleAxisd(X.linear()).angle() * 180 / M_PI; }

}  // namespace

TEST_CASE("AlignModels recovers a slipped grasp from two partial samplings of one object", "[objectbirth]") {
  const std::vector<OrientedPoint> ref = Sample(0.003, 0.0, 4);
  std::vector<OrientedPoint> mov_obj = Sample(0.003, 0.0015, 5);                 // other samples, other edges missing
  const Eigen::Isometry3d truth = Pose({0.3, 1, 0.2}, 35, {0.01, -0.02, 0.11});  // reference <- moving
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.0003);
  std::uniform_real_distribution<double> box(-0.06, 0.06);
  std::vector<OrientedPoint> mov;
  for (const OrientedPoint& p : mov_obj) {
    const Eigen::Vector3d x = p.x + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    mov.push_back({truth.inverse() * x, truth.inverse().linear() * p.d});
  }
  for (int k = 0; k < 20; ++k)  // background clutter that survived in the model
    mov.push_back({truth.inverse() * Eigen::Vector3d(box(rng), box(rng), box(rng) + 0.1), Eigen::Vector3d::UnitX()});
  // The robot's estimate: 8 mm and 2° off, as the bottle's side grasp.
  const Eigen::Isometry3d estimate = Pose({1, -0.5, 0.3}, 2.0, {0.006, -0.004, 0.0035}) * truth;
  REQUIRE(1000 * (estimate.translation() - truth.translation()).norm() > 7);

  const AlignmentResult r = AlignModels(ref, mov, estimate);
  CHECK(r.refined);
  CHECK(r.reason.empty());
  const Eigen::Isometry3d err = r.X * truth.inverse();
  CHECK(1000 * err.translation().norm() < 1.0);
  CHECK(Deg(err) < 0.3);
  CHECK(r.rms_after < r.rms_before);
  CHECK(r.rms_after < 0.001);
  CHECK(r.pairs >= 100);
  CHECK(r.shift * 1000 > 5);
}

TEST_CASE("AlignModels keeps the estimate when the correction is larger than allowed", "[objectbirth]") {
  const std::vector<OrientedPoint> ref = Sample(0.003, 0.0, 0);
  const std::vector<OrientedPoint> mov = Sample(0.003, 0.001, 0);  // truth: the identity
  const Eigen::Isometry3d estimate = Pose({0, 0, 1}, 1.0, {0.008, 0, 0});
  AlignmentParams p;
  p.max_shift = 0.004;
  const AlignmentResult r = AlignModels(ref, mov, estimate, p);
  CHECK_FALSE(r.refined);
  CHECK(r.reason == "correction too large");
  CHECK(r.X.isApprox(estimate));
  CHECK(r.shift > 0.004);
  // Allowed, the same start is corrected to the truth.
  const AlignmentResult ok = AlignModels(ref, mov, estimate);
  CHECK(ok.refined);
  CHECK(1000 * ok.X.translation().norm() < 0.5);
}

TEST_CASE("AlignModels keeps the estimate without enough pairs, and names bad parameters", "[objectbirth]") {
  const std::vector<OrientedPoint> ref = Sample(0.003, 0.0, 0);
  const std::vector<OrientedPoint> mov = Sample(0.003, 0.0, 0);
  const Eigen::Isometry3d far = Pose({0, 0, 1}, 0, {0.2, 0, 0});  // nothing within the gates
  const AlignmentResult r = AlignModels(ref, mov, far);
  CHECK_FALSE(r.refined);
  CHECK(r.reason.rfind("too few pairs", 0) == 0);
  CHECK(r.X.isApprox(far));
  AlignmentParams bad;
  bad.trim = 0;
  CHECK_THROWS_WITH(AlignModels(ref, mov, far, bad), Catch::Contains("AlignmentParams.trim"));
  bad = AlignmentParams{};
  bad.gate = 0.001;
  CHECK_THROWS_WITH(AlignModels(ref, mov, far, bad), Catch::Contains("AlignmentParams.gate"));
}
