#include <cmath>
#include <random>
#include <set>

#include <catch2/catch.hpp>

#include "algorithms/perception/grouping.h"
#include "tests/algorithms/perception/synthetic_images.h"

namespace tb {
namespace {

Primitive2D At(double x, double y, double theta, double phase = M_PI / 2, double rho = 11) {
  Primitive2D q;
  q.pos = {x, y};
  q.theta = theta;
  q.phase = phase;
  q.rho = rho;
  q.c_left = {0.2, 0.2, 0.2};
  q.c_right = {0.8, 0.8, 0.8};
  return q;
}

TEST_CASE("Affinity follows the printed formulas", "[perception][grouping]") {
  const GroupingParams p;
  const double rho_tau = p.rho_tau_factor * 11;
  // Collinear, identical appearance: c_co = c_ci = 1, M = 1 → A = sqrt(G (αG + 1 − α)), G = ∛c_p.
  const Affinity a = ComputeAffinity(At(10, 10, 0), At(15, 10, 0), p);
  const double cp = 1 - std::exp(-(1 - 5 / rho_tau));
  CHECK(a.proximity == Approx(cp));
  CHECK(a.collinearity == Approx(1.0));
  CHECK(a.cocircularity == Approx(1.0));
  CHECK(a.multimodal == Approx(1.0));
  const double G = std::cbrt(cp);
  CHECK(a.geometric == Approx(G));
  CHECK(a.value == Approx(std::sqrt(G * (p.alpha * G + 1 - p.alpha))));
  CHECK(a.value > p.link_threshold);
  // Side by side (parallel, offset along the normal): no good continuation.
  CHECK(ComputeAffinity(At(10, 10, 0), At(10, 14, 0), p).value == Approx(0.0).margin(1e-9));
  // Out of reach.
  CHECK(ComputeAffinity(At(10, 10, 0), At(10 + rho_tau + 1, 10, 0), p).value == 0.0);
  // Opposite phase lowers M only: d_ϕ = 1 with w_ϕ = 0.3 of the weights.
  const Affinity b = ComputeAffinity(At(10, 10, 0), At(15, 10, 0, -M_PI / 2), p);
  CHECK(b.multimodal == Approx(1.0 - 0.3 / 0.8).margin(1e-9));  // no flow: weights renormalised (0.3 + 0.5)
}

TEST_CASE("Groups: one per straight edge, transitive, partitioning", "[perception][grouping]") {
  // Two vertical step edges 40 px apart (dark | bright | mid).
  const cv::Mat img = testing::Render({120, 96}, [](double x, double) {
    return x < 40.3 ? cv::Vec3d(0.1, 0.1, 0.1) : (x < 80.6 ? cv::Vec3d(0.9, 0.9, 0.9) : cv::Vec3d(0.4, 0.4, 0.4));
  });
  const std::vector<Primitive2D> prims = ExtractPrimitives(img, {});
  REQUIRE(prims.size() > 20);
  const Grouping g = GroupPrimitives(prims, {});
  REQUIRE(g.group.size() == prims.size());
  std::set<int> left_ids, right_ids;
  for (size_t i = 0; i < prims.size(); ++i) (prims[i].pos.x < 60 ? left_ids : right_ids).insert(g.group[i]);
  CHECK(left_ids.size() == 1);
  CHECK(right_ids.size() == 1);
  CHECK(*left_ids.begin() != *right_ids.begin());
  CHECK(g.num_groups == 2);
  int total = 0;
  for (int s : g.group_size) total += s;
  CHECK(total == static_cast<int>(prims.size()));
  // Links are symmetric.
  for (size_t i = 0; i < prims.size(); ++i)
    for (int j : g.neighbours[i]) CHECK(g.Linked(j, static_cast<int>(i)));
}

TEST_CASE("Groups: a circle is one contour (co-circularity)", "[perception][grouping]") {
  const cv::Mat img = testing::Render({100, 100}, [](double x, double y) {
    return std::hypot(x - 49.5, y - 50.2) < 30 ? cv::Vec3d(0.9, 0.3, 0.2) : cv::Vec3d(0.1, 0.2, 0.6);
  });
  const std::vector<Primitive2D> prims = ExtractPrimitives(img, {});
  REQUIRE(prims.size() > 30);
  const Grouping g = GroupPrimitives(prims, {});
  CHECK(g.num_groups == 1);
}

// Left: a vertical contour of 8 primitives at x = 50. Right: the same contour at x = 30
// (disparity 20) plus, for left primitive 4, an isolated distractor at x = 40 that looks even better
// to the multi-modal criterion. Winner-take-all alone picks the distractor; the BSCE does not.
// Patches of ρ = 4 px so that each right primitive covers only its own row band (|dy| <= 3.5 px).
TEST_CASE("External confidence removes a hypothesis that breaks its group", "[perception][grouping]") {
  const double rho = 4;
  std::vector<Primitive2D> L, R;
  for (int k = 0; k < 8; ++k) L.push_back(At(50, 20 + 4 * k, M_PI / 2, M_PI / 2, rho));
  for (int k = 0; k < 8; ++k) {
    Primitive2D r = At(30, 20 + 4 * k, M_PI / 2, M_PI / 2, rho);
    if (k == 4) r.theta = M_PI / 2 + 0.05;  // the true match is slightly off in orientation
    R.push_back(r);
  }
  R.push_back(At(40, 36, M_PI / 2, M_PI / 2, rho));  // distractor, index 8, perfect match for L[4]
  const GroupingParams gp;
  const Grouping lg = GroupPrimitives(L, gp), rg = GroupPrimitives(R, gp);
  REQUIRE(lg.num_groups == 1);
  REQUIRE(rg.group[8] != rg.group[0]);  // the distractor is isolated
  StereoMatches m = MatchStereo(L, R, StereoMatchParams{});
  REQUIRE(m.best[4] >= 0);
  CHECK(m.hypotheses[m.best[4]].right == 8);  // fooled

  ExternalConfidenceParams ep;
  ep.iterations = 2;  // the second round sees the corrected best of L[4] from its neighbours' side
  ApplyExternalConfidence(lg, rg, ep, &m);
  REQUIRE(m.best[4] >= 0);
  CHECK(m.hypotheses[m.best[4]].right == 4);
  for (int i = 0; i < 8; ++i) {
    REQUIRE(m.best[i] >= 0);
    CHECK(m.hypotheses[m.best[i]].right == i);
    CHECK(m.hypotheses[m.best[i]].external_confidence > 0);
  }
  // The distractor's c_ext is the negative mean of sqrt(c · A) over L[4]'s neighbours.
  for (int h = m.first[4]; h < m.first[5]; ++h) {
    const StereoHypothesis& s = m.hypotheses[h];
    if (s.right != 8) continue;
    // Neighbour best hypotheses are the true ones, with d_m = 0 (internal confidence 1), and none
    // of their right primitives is linked to the distractor.
    double expect = 0;
    for (size_t k = 0; k < lg.neighbours[4].size(); ++k) expect -= std::sqrt(1.0 * lg.affinity[4][k]);
    REQUIRE(!lg.neighbours[4].empty());
    expect /= static_cast<double>(lg.neighbours[4].size());
    CHECK(s.external_confidence == Approx(expect));
    CHECK(s.rejected);
  }
}

TEST_CASE("Isolated primitives get c_ext = 0 and survive τ = −0.3 but not τ = 0+", "[perception][grouping]") {
  std::vector<Primitive2D> L = {At(50, 50, 1.0)}, R = {At(30, 50, 1.0)};
  const Grouping lg = GroupPrimitives(L, {}), rg = GroupPrimitives(R, {});
  StereoMatches m = MatchStereo(L, R, {});
  ApplyExternalConfidence(lg, rg, {}, &m);
  REQUIRE(m.best[0] >= 0);
  CHECK(m.hypotheses[0].external_confidence == 0.0);
  ExternalConfidenceParams strict;
  strict.threshold = 0.01;
  ApplyExternalConfidence(lg, rg, strict, &m);
  CHECK(m.best[0] == -1);
}

TEST_CASE("Smoothing along groups reduces noise and keeps straight lines", "[perception][grouping]") {
  // 2D primitives along a horizontal row of a left image, 4 px apart, all linked.
  std::vector<Primitive2D> L;
  L.reserve(15);
  for (int k = 0; k < 15; ++k) L.push_back(At(20 + 4 * k, 40, 0.0));
  const Grouping lg = GroupPrimitives(L, {});
  REQUIRE(lg.num_groups == 1);
  auto make = [&](double noise, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<Primitive3D> P;
    for (int k = 0; k < 15; ++k) {
      Primitive3D p;
      p.left = k;
      p.X = Eigen::Vector3d(0.01 * k, 0.0, 2.0) + noise * Eigen::Vector3d(n(rng), n(rng), n(rng));
      p.t = Eigen::Vector3d(1, 50 * noise * n(rng), 0).normalized();
      P.push_back(p);
    }
    return P;
  };
  auto rms = [](const std::vector<Primitive3D>& P) {  // distance to the line y = 0, z = 2
    double s = 0;
    for (const auto& p : P) s += p.X.y() * p.X.y() + (p.X.z() - 2) * (p.X.z() - 2);
    return std::sqrt(s / P.size());
  };
  std::vector<Primitive3D> exact = make(0.0, 1);
  const std::vector<Primitive3D> before = exact;
  SmoothAlongGroups(L, lg, 3, &exact);
  for (size_t k = 0; k < exact.size(); ++k) {
    CHECK((exact[k].X - before[k].X).norm() < 1e-12);
    CHECK(exact[k].group == lg.group[k]);
  }
  std::vector<Primitive3D> noisy = make(0.003, 2);
  const std::vector<Primitive3D> orig = noisy;
  SmoothAlongGroups(L, lg, 3, &noisy);
  CHECK(rms(noisy) < 0.7 * rms(orig));
  CHECK((noisy.front().X - orig.front().X).norm() == 0.0);  // boundary primitives stay
  CHECK((noisy.back().X - orig.back().X).norm() == 0.0);
}

}  // namespace
}  // namespace tb
