// The voting model against closed formulas: hand-made edges on a known plane (every vote must land on
// it), a sphere for the quadric, hand-made vote sets for the histogram, a ring of edges for the search.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "algorithms/surfaces/front_end_adapter.h"
#include "algorithms/surfaces/monos.h"
#include "algorithms/surfaces/voting.h"

using namespace tb::surfaces;
using Catch::Matchers::WithinAbs;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix<double, 3, 4> Camera() {
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  P(0, 0) = 500;
  P(1, 1) = 500;
  P(0, 2) = 320;
  P(1, 2) = 240;
  P(2, 2) = 1;
  return P;
}

// The plane n·X = d (n unit).
struct TruePlane {
  Eigen::Vector3d n;
  double d;
  Eigen::Vector3d Hit(const Ray& r) const { return r.origin + (d - n.dot(r.origin)) / n.dot(r.dir) * r.dir; }
};

cv::Point2d Project(const Eigen::Matrix<double, 3, 4>& P, const Eigen::Vector3d& X) {
  const Eigen::Vector3d x = P * X.homogeneous();
  return {x.x() / x.z(), x.y() / x.z()};
}

// Edge primitives every `step` px along the image segment a→b, lifted onto the plane; inside (the
// region to the right of a→b... chosen by `inside_point`) coloured `in`, outside `out`.
void AddSide(std::vector<VotingEdge>* edges, const Eigen::Matrix<double, 3, 4>& P, const TruePlane& pl, cv::Point2d a,
             cv::Point2d b, cv::Point2d inside_point, const cv::Vec3d& in, const cv::Vec3d& out, int group,
             double step = 4.0) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = static_cast<int>(len / step);
  for (int k = 1; k < n; ++k) {
    VotingEdge e;
    e.x = a + (b - a) * (static_cast<double>(k) / n);
    e.theta = std::atan2(b.y - a.y, b.x - a.x);
    if (e.theta < 0) e.theta += kPi;
    if (e.theta >= kPi) e.theta -= kPi;
    const cv::Point2d nrm(-std::sin(e.theta), std::cos(e.theta));
    const bool inside_right = (inside_point - e.x).dot(nrm) > 0;
    e.c_right = inside_right ? in : out;
    e.c_left = inside_right ? out : in;
    const Eigen::Vector3d X0 = pl.Hit(BackProject(P, e.x));
    const Eigen::Vector3d X1 = pl.Hit(BackProject(P, e.x + cv::Point2d(std::cos(e.theta), std::sin(e.theta))));
    e.X = X0;
    e.t = (X1 - X0).normalized();
    e.group = group;
    edges->push_back(e);
  }
}

// A square [x0, x1] × [y0, y1] on the plane, white inside, black outside.
std::vector<VotingEdge> Square(const Eigen::Matrix<double, 3, 4>& P, const TruePlane& pl, double x0, double y0,
                               double x1, double y1, const cv::Vec3d& in = {0.9, 0.9, 0.9},
                               const cv::Vec3d& out = {0.1, 0.1, 0.1}) {
  std::vector<VotingEdge> e;
  const cv::Point2d c((x0 + x1) / 2, (y0 + y1) / 2);
  AddSide(&e, P, pl, {x0, y0}, {x1, y0}, c, in, out, 0);
  AddSide(&e, P, pl, {x1, y0}, {x1, y1}, c, in, out, 1);
  AddSide(&e, P, pl, {x1, y1}, {x0, y1}, c, in, out, 2);
  AddSide(&e, P, pl, {x0, y1}, {x0, y0}, c, in, out, 3);
  return e;
}

TruePlane Tilted() {
  TruePlane pl;
  pl.n = Eigen::Vector3d(0.2, -0.6, -1.0).normalized();  // faces the camera (n·dir < 0 on the axis)
  pl.d = pl.n.dot(Eigen::Vector3d(0, 0, 0.8));
  return pl;
}

}  // namespace

TEST_CASE("BackProject: the ray of a pixel reprojects onto it and starts at the camera centre", "[surfaces]") {
  Eigen::Matrix<double, 3, 4> P = Camera();
  // A camera translated to (0.1, 0, 0): P = K[I | −C].
  P.col(3) = -P.leftCols<3>() * Eigen::Vector3d(0.1, 0, 0);
  const Ray r = BackProject(P, {100, 50});
  REQUIRE((r.origin - Eigen::Vector3d(0.1, 0, 0)).norm() < 1e-12);
  REQUIRE(r.dir.z() > 0);
  const cv::Point2d x = Project(P, r.origin + 0.7 * r.dir);
  REQUIRE_THAT(x.x, WithinAbs(100, 1e-9));
  REQUIRE_THAT(x.y, WithinAbs(50, 1e-9));
}

TEST_CASE("FindBoundingEdges: one edge per direction, the first hit along it", "[surfaces]") {
  // A ring of radius 30 px around the mono, plus one closer edge at 12 px straight to the right.
  std::vector<VotingEdge> edges;
  const cv::Point2d c(200, 200);
  for (int a = 0; a < 360; ++a) {
    VotingEdge e;
    e.x = c + 30.0 * cv::Point2d(std::cos(a * kPi / 180), std::sin(a * kPi / 180));
    edges.push_back(e);
  }
  VotingEdge near;
  near.x = c + cv::Point2d(12, 0);
  edges.push_back(near);
  VotingParams p;
  const EdgeIndex index(edges, p.omega);
  const std::vector<int> b = FindBoundingEdges(c, edges, index, p);
  REQUIRE(static_cast<int>(b.size()) == p.n_directions);
  int close = 0;
  for (int k : b) {
    const double r = std::hypot(edges[k].x.x - c.x, edges[k].x.y - c.y);
    if (k == static_cast<int>(edges.size()) - 1) {
      ++close;
    } else {
      REQUIRE(std::abs(r - 30) < 1e-9);
    }
  }
  REQUIRE(close == 1);
  // Nothing beyond R_max is found.
  p.r_max = 20;
  p.n_steps = 9;
  const std::vector<int> b2 = FindBoundingEdges(c, edges, EdgeIndex(edges, p.omega), p);
  REQUIRE(b2.size() == 1);
}

TEST_CASE("CastVotes: every vote of edges on a plane lands on that plane with its normal", "[surfaces]") {
  const auto P = Camera();
  const TruePlane pl = Tilted();
  const std::vector<VotingEdge> edges = Square(P, pl, 220, 160, 420, 320);
  Mono2D m;
  m.x = {300, 230};
  m.c = {0.9, 0.9, 0.9};
  const VotingParams params;
  const Ray ray = BackProject(P, m.x);
  const std::vector<int> bounding = FindBoundingEdges(m.x, edges, EdgeIndex(edges, params.omega), params);
  REQUIRE(bounding.size() >= 8);
  const std::vector<Vote> votes = CastVotes(m, ray, edges, bounding, params);
  REQUIRE(votes.size() >= 10);
  const Eigen::Vector3d truth = pl.Hit(ray);
  for (const Vote& v : votes) {
    REQUIRE(std::abs(pl.n.dot(v.X) - pl.d) < 1e-9);
    REQUIRE((v.X - truth).norm() < 1e-9);
    REQUIRE(std::abs(std::abs(v.n.dot(pl.n)) - 1) < 1e-9);
    REQUIRE(v.n.dot(ray.dir) < 0);  // towards the camera
    REQUIRE(v.reliability > 0);
    REQUIRE(v.reliability <= 1);
  }
  // A mono of another colour gets no vote (its bounding edges' facing sides are white).
  Mono2D dark = m;
  dark.c = {0.1, 0.1, 0.1};
  REQUIRE(CastVotes(dark, ray, edges, bounding, params).empty());
}

TEST_CASE("CastVotes: collinear pairs and non-coplanar pairs do not vote", "[surfaces]") {
  const auto P = Camera();
  const TruePlane pl = Tilted();
  // Only one side of the square: all pairs are linearly dependent.
  std::vector<VotingEdge> side;
  AddSide(&side, P, pl, {220, 160}, {420, 160}, {320, 240}, {0.9, 0.9, 0.9}, {0.1, 0.1, 0.1}, 0);
  Mono2D m;
  m.x = {320, 200};
  m.c = {0.9, 0.9, 0.9};
  std::vector<int> all(side.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const VotingParams params;
  REQUIRE(CastVotes(m, BackProject(P, m.x), side, all, params).empty());
}

TEST_CASE("CastVotes: a pair votes iff its dihedral angle is below 20 degrees", "[surfaces]") {
  // a: vertical line at X = (−0.05, 0, 1); b: at (0.05, 0, 1), direction (0, cos δ, sin δ). The planes
  // (t_a, v) and (t_b, v), v = X_a − X_b, meet at exactly δ.
  const auto P = Camera();
  auto make = [&](const Eigen::Vector3d& X, const Eigen::Vector3d& t, bool mono_on_right) {
    VotingEdge e;
    e.X = X;
    e.t = t.normalized();
    e.x = Project(P, X);
    const cv::Point2d x2 = Project(P, X + 0.01 * e.t);
    e.theta = std::atan2(x2.y - e.x.y, x2.x - e.x.x);
    while (e.theta < 0) e.theta += kPi;
    while (e.theta >= kPi) e.theta -= kPi;
    const cv::Point2d nrm(-std::sin(e.theta), std::cos(e.theta));
    const bool right = (cv::Point2d(320, 240) - e.x).dot(nrm) > 0;
    (void)mono_on_right;
    e.c_right = right ? cv::Vec3d(0.9, 0.9, 0.9) : cv::Vec3d(0.1, 0.1, 0.1);
    e.c_left = right ? cv::Vec3d(0.1, 0.1, 0.1) : cv::Vec3d(0.9, 0.9, 0.9);
    return e;
  };
  Mono2D m;
  m.x = {320, 240};
  m.c = {0.9, 0.9, 0.9};
  const VotingParams params;
  for (double deg : {0.0, 10.0, 19.0, 21.0, 30.0, 60.0}) {
    const double d = deg * kPi / 180;
    const std::vector<VotingEdge> e = {make({-0.05, 0, 1}, {0, 1, 0}, true),
                                       make({0.05, 0, 1}, {0, std::cos(d), std::sin(d)}, false)};
    const std::vector<Vote> v = CastVotes(m, BackProject(P, m.x), e, {0, 1}, params);
    INFO("dihedral " << deg << " deg");
    REQUIRE(v.size() == (deg < 20 ? 1u : 0u));
    if (!v.empty()) {
      // The vote's plane contains both centres and its normal bisects the two plane normals.
      const Eigen::Vector3d n_expect =
          (Eigen::Vector3d(0, 0, 1) + Eigen::Vector3d(0, -std::sin(d), std::cos(d))).normalized();
      REQUIRE(std::abs(std::abs(v[0].n.dot(n_expect)) - 1) < 1e-9);
      REQUIRE(std::abs(v[0].n.dot(v[0].X - Eigen::Vector3d(0, 0, 1))) < 1e-9);
    }
  }
}

TEST_CASE("CombineHistogram: the crowded bin wins where the weighted mean is pulled by outliers", "[surfaces]") {
  Ray ray;
  std::vector<Vote> votes;
  auto add = [&](double depth, double r) {
    Vote v;
    v.depth = depth;
    v.X = depth * ray.dir;
    v.n = -Eigen::Vector3d::UnitZ();
    v.reliability = r;
    votes.push_back(v);
  };
  for (int i = 0; i < 5; ++i) add(1.0, 0.5);
  add(1.3, 0.5);
  add(1.3, 0.5);
  VotingParams p;
  const Combined h = CombineHistogram(votes, ray, p);
  REQUIRE(h.valid);
  REQUIRE(h.votes_in_bin == 5);
  REQUIRE_THAT(h.depth, WithinAbs(1.0, 1e-12));
  const Combined w = CombineWeightedMean(votes, ray);
  REQUIRE_THAT(w.depth, WithinAbs((5 * 1.0 + 2 * 1.3) / 7, 1e-12));
  // Ties in count: the bin with the larger reliability sum wins.
  votes.clear();
  add(1.0, 0.2);
  add(1.0, 0.2);
  add(2.0, 0.9);
  add(2.0, 0.9);
  REQUIRE_THAT(CombineHistogram(votes, ray, p).depth, WithinAbs(2.0, 1e-12));
  REQUIRE_FALSE(CombineHistogram({}, ray, p).valid);
}

TEST_CASE("FitQuadric: a sphere is recovered, ray intersection and gradient match the closed form", "[surfaces]") {
  const Eigen::Vector3d c(0.05, -0.02, 1.0);
  const double R = 0.2;
  std::vector<Eigen::Vector3d> pts;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      const double th = 0.08 * i, ph = 0.08 * j;
      pts.push_back(c + R * Eigen::Vector3d(std::sin(th), std::sin(ph) * std::cos(th), -std::cos(th) * std::cos(ph)));
    }
  const Quadric q = FitQuadric(pts, 0.002);
  REQUIRE_FALSE(q.planar);
  REQUIRE(q.rms < 1e-9);
  Ray ray;
  ray.dir = Eigen::Vector3d(0.03, 0.01, 1).normalized();
  // Closed form: |s·d − c|² = R², near root.
  const double b = ray.dir.dot(c), disc = b * b - (c.squaredNorm() - R * R);
  const double s_near = b - std::sqrt(disc), s_far = b + std::sqrt(disc);
  double s = 0;
  REQUIRE(q.Intersect(ray, 0.7, &s));
  REQUIRE_THAT(s, WithinAbs(s_near, 1e-9));
  REQUIRE(q.Intersect(ray, 1.3, &s));
  REQUIRE_THAT(s, WithinAbs(s_far, 1e-9));
  const Eigen::Vector3d X = s_near * ray.dir;
  const Eigen::Vector3d n = q.Gradient(X).normalized();
  REQUIRE(std::abs(std::abs(n.dot((X - c) / R)) - 1) < 1e-9);
}

TEST_CASE("FitQuadric: noisy planar points select the plane model", "[surfaces]") {
  const TruePlane pl = Tilted();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.0005);
  std::vector<Eigen::Vector3d> pts;
  const auto P = Camera();
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d X = pl.Hit(BackProject(P, {250.0 + 10 * i, 200.0 + 7 * (i % 4)}));
    pts.push_back(X + noise(rng) * pl.n);
  }
  const Quadric q = FitQuadric(pts, 0.002);
  REQUIRE(q.planar);
  REQUIRE(q.rms < 0.001);
  const Eigen::Vector3d g(q.k[6], q.k[7], q.k[8]);
  REQUIRE(std::abs(std::abs(g.normalized().dot(pl.n)) - 1) < 0.01);
  REQUIRE_THROWS_AS(FitQuadric({Eigen::Vector3d::UnitZ()}, 0.002), std::invalid_argument);
}

TEST_CASE("PredictSurfaces: two squares of two colours on two planes give two surfaces on their planes", "[surfaces]") {
  const auto P = Camera();
  const TruePlane a = Tilted();
  TruePlane b;
  b.n = Eigen::Vector3d(-0.5, 0.1, -1.0).normalized();
  b.d = b.n.dot(Eigen::Vector3d(0, 0, 1.2));
  std::vector<VotingEdge> edges = Square(P, a, 60, 100, 260, 300, {0.9, 0.9, 0.9}, {0.1, 0.1, 0.1});
  const std::vector<VotingEdge> eb = Square(P, b, 360, 100, 560, 300, {0.8, 0.2, 0.2}, {0.1, 0.1, 0.1});
  edges.insert(edges.end(), eb.begin(), eb.end());
  // The image: the two squares on black.
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(25, 25, 25));
  cv::rectangle(img, cv::Point(60, 100), cv::Point(260, 300), cv::Scalar(230, 230, 230), cv::FILLED);
  cv::rectangle(img, cv::Point(360, 100), cv::Point(560, 300), cv::Scalar(51, 51, 204), cv::FILLED);  // BGR
  std::vector<cv::Point2d> pos;
  pos.reserve(edges.size());
  for (const VotingEdge& e : edges) pos.push_back(e.x);
  const MonoGrid grid = ExtractMonos(img, pos);
  const SurfacePrediction sp = PredictSurfaces(grid, edges, P);
  // The black background votes too (for planes through the squares' outer sides, like a false surface),
  // but only the two squares are light.
  int light = 0;
  for (const PredictedSurface& s : sp.surfaces) light += s.colour[0] > 0.5 ? 1 : 0;
  REQUIRE(light == 2);
  int on_a = 0, on_b = 0;
  for (const PredictedSurface& s : sp.surfaces) {
    if (s.colour[0] <= 0.5) continue;
    REQUIRE(static_cast<int>(s.members.size()) >= 9);
    REQUIRE(s.quadric.planar);
    for (int m : s.members) {
      const Mono3D& o = sp.monos[static_cast<size_t>(m)];
      REQUIRE(o.corrected);
      const TruePlane& pl = o.mono.x.x < 310 ? a : b;
      (o.mono.x.x < 310 ? on_a : on_b)++;
      REQUIRE(std::abs(pl.n.dot(o.X) - pl.d) < 1e-6);
      REQUIRE(std::abs(std::abs(o.n.dot(pl.n)) - 1) < 1e-6);
    }
  }
  REQUIRE(on_a >= 100);
  REQUIRE(on_b >= 100);
  // The black background has bounding edges whose facing sides are black on one side only: any of its
  // monos that got votes voted for a plane through two squares' outer sides, not a fitted surface of
  // its own unless it has ≥ 9 coplanar neighbours; either way no mono of a square joined it.
  for (const Mono3D& o : sp.monos)
    if (o.mono.c[0] < 0.3) REQUIRE((o.surface < 0 || sp.surfaces[static_cast<size_t>(o.surface)].colour[0] < 0.3));
}

TEST_CASE("ExtractMonos: homogeneous patches away from edges, on the 10 px grid, with their colour", "[surfaces]") {
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  img(cv::Rect(80, 0, 80, 120)).setTo(cv::Scalar(255, 128, 0));  // BGR: right half orange-ish blue
  // A noisy block in the left half: not homogeneous.
  cv::Mat noise(40, 40, CV_8UC3);
  cv::randu(noise, cv::Scalar(0, 0, 0), cv::Scalar(255, 255, 255));
  noise.copyTo(img(cv::Rect(10, 60, 40, 40)));
  std::vector<cv::Point2d> edges;
  for (int y = 0; y < 120; y += 2) edges.push_back({79.5, static_cast<double>(y)});
  const MonoGrid g = ExtractMonos(img, edges);
  REQUIRE(g.monos.size() > 40);
  for (const Mono2D& m : g.monos) {
    REQUIRE(std::abs(m.x.x - 79.5) >= 6);
    REQUIRE(std::fmod(m.x.x - 8, 10) == 0);
    REQUIRE(std::fmod(m.x.y - 8, 10) == 0);
    REQUIRE_FALSE((m.x.x >= 6 && m.x.x <= 54 && m.x.y >= 56 && m.x.y <= 104));
    if (m.x.x > 80) {
      REQUIRE_THAT(m.c[0], WithinAbs(0, 1e-9));
      REQUIRE_THAT(m.c[1], WithinAbs(128 / 255.0, 1e-9));
      REQUIRE_THAT(m.c[2], WithinAbs(1, 1e-9));
    } else {
      REQUIRE(m.c[0] == 0);
    }
    REQUIRE(g.at(m.row, m.col) >= 0);
  }
  MonoParams bad;
  bad.spacing = 0;
  REQUIRE_THROWS_WITH(ExtractMonos(img, edges, bad), "MonoParams.spacing: expected >= 1 px");
}

TEST_CASE("EdgeIndex: Nearest and SegmentHits agree with brute force", "[surfaces]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 200);
  std::vector<VotingEdge> edges(300);
  for (VotingEdge& e : edges) e.x = {u(rng), u(rng)};
  const EdgeIndex index(edges, 2.5);
  for (int k = 0; k < 5000; ++k) {
    const cv::Point2d p(u(rng), u(rng));
    for (double radius : {1.0, 2.5, 6.0}) {
      int best = -1;
      double bd = radius;
      for (size_t i = 0; i < edges.size(); ++i) {
        const double d = std::hypot(edges[i].x.x - p.x, edges[i].x.y - p.y);
        if (d <= bd && (best < 0 || d < bd)) {
          best = static_cast<int>(i);
          bd = d;
        }
      }
      const int got = index.Nearest(p, radius);
      INFO("p " << p << " radius " << radius);
      REQUIRE((got < 0) == (best < 0));
      if (got >= 0) REQUIRE(std::hypot(edges[got].x.x - p.x, edges[got].x.y - p.y) == Approx(bd));
    }
  }
}

TEST_CASE("FindBoundingEdges: the skipping search finds what a plain step-by-step search finds", "[surfaces]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 300);
  std::vector<VotingEdge> edges(400);
  for (VotingEdge& e : edges) e.x = {u(rng), u(rng)};
  const VotingParams p;
  const EdgeIndex index(edges, p.omega);
  for (int k = 0; k < 300; ++k) {
    const cv::Point2d x(u(rng), u(rng));
    std::vector<int> plain;
    for (int d = 0; d < p.n_directions; ++d) {
      const double a = 2 * kPi * d / p.n_directions;
      for (int s = 0; s < p.n_steps; ++s) {
        const double r = p.r_min + (p.r_max - p.r_min) * s / (p.n_steps - 1);
        const cv::Point2d q = x + r * cv::Point2d(std::cos(a), std::sin(a));
        int best = -1;
        double bd = p.omega;
        for (size_t i = 0; i < edges.size(); ++i) {
          const double dd = std::hypot(edges[i].x.x - q.x, edges[i].x.y - q.y);
          if (dd <= bd && (best < 0 || dd < bd)) {
            best = static_cast<int>(i);
            bd = dd;
          }
        }
        if (best >= 0) {
          plain.push_back(best);
          break;
        }
      }
    }
    std::sort(plain.begin(), plain.end());
    plain.erase(std::unique(plain.begin(), plain.end()), plain.end());
    REQUIRE(FindBoundingEdges(x, edges, index, p) == plain);
  }
}

// Multiple stereo hypotheses (docs/primitives_stereo.md §Multiple hypotheses): an alternative must not
// overwrite its left primitive's rank-0 3D estimate.
TEST_CASE("edges from perception keep the rank-0 hypothesis", "[surfaces][hypotheses]") {
  tb::StereoPerception per;
  per.left.resize(2);
  tb::Primitive3D best, alt;
  best.X = Eigen::Vector3d(0, 0, 0.8);
  best.left = 0;
  alt.X = Eigen::Vector3d(0, 0, 0.5);
  alt.left = 0;
  alt.hypothesis_rank = 1;
  per.primitives = {best, alt};
  const std::vector<VotingEdge> e = EdgesFromPerception(per);
  REQUIRE(e.size() == 2);
  CHECK(e[0].has_3d);
  CHECK(e[0].X.z() == Approx(0.8));
  CHECK_FALSE(e[1].has_3d);
  per.primitives = {alt};
  CHECK_FALSE(EdgesFromPerception(per)[0].has_3d);
}
