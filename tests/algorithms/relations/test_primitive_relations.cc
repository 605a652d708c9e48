#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "algorithms/relations/primitive_relations.h"

namespace tb {
namespace {

using Eigen::Vector3d;
constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d RandomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  T.translation() = Vector3d(n(rng), n(rng), n(rng));
  return T;
}

TEST_CASE("Co-planarity: two line elements in one plane give 1 in any pose", "[relations][coplanarity]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Isometry3d T = RandomPose(rng);
    // Both elements in the plane z = 0 of the local frame, arbitrary in-plane directions.
    const Vector3d Mi = T * Vector3d(u(rng), u(rng), 0), Mj = T * Vector3d(u(rng), u(rng), 0);
    const Vector3d ti = T.linear() * Vector3d(u(rng), u(rng), 0), tj = T.linear() * Vector3d(u(rng), u(rng), 0);
    CHECK(Coplanarity(Mi, ti, Mj, tj) == Approx(1.0).margin(1e-9));
    CHECK(Coplanarity(Mi, 3.0 * ti, Mj, -0.1 * tj) == Approx(1.0).margin(1e-9));
  }
}

// Planes (v, t_i) and (v, t_j) with v = y, t_i = x and t_j tilted by β out of the x–y plane
// about y: the dihedral angle is β, so cop = 1 − 2β/π.
TEST_CASE("Co-planarity: normalised, monotone in the dihedral angle", "[relations][coplanarity]") {
  const double beta_deg = GENERATE(0.0, 10.0, 30.0, 45.0, 60.0, 89.0, 90.0);
  const double beta = beta_deg * kDeg;
  const Vector3d Mi(0, 0, 0), Mj(0, -2.5, 0);                           // v = Mi − Mj = (0, 2.5, 0)
  const Vector3d ti(1, 0, 0), tj(std::cos(beta), 0.7, std::sin(beta));  // the y part lies in v
  CHECK(CoplanarityAngle(Mi, ti, Mj, tj) == Approx(beta).margin(1e-9));
  CHECK(Coplanarity(Mi, ti, Mj, tj) == Approx(1.0 - 2.0 * beta / M_PI).margin(1e-9));
  // Independent of |v| and the orientation norms and signs.
  CHECK(Coplanarity(Mi, -4 * ti, Vector3d(0, -100, 0), 0.01 * tj) == Approx(1.0 - 2.0 * beta / M_PI).margin(1e-9));
  // Symmetric.
  CHECK(Coplanarity(Mj, tj, Mi, ti) == Approx(Coplanarity(Mi, ti, Mj, tj)).margin(1e-12));
}

TEST_CASE("Co-planarity: skew perpendicular lines give 0", "[relations][coplanarity]") {
  CHECK(Coplanarity({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}) == Approx(0.0).margin(1e-12));
  CHECK_FALSE(Coplanarity({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0.2, 1}) > 0.5);
}

TEST_CASE("Co-planarity: degenerate pairs are finite and flagged", "[relations][coplanarity]") {
  const Vector3d z = Vector3d::Zero();
  SECTION("parallel lines: coplanar and a unique plane") {
    CHECK(Coplanarity({0, 0, 0}, {1, 1, 0}, {0, 0, 3}, {-2, -2, 0}) == Approx(1.0));
    CHECK(DefinesUniquePlane({0, 0, 0}, {1, 1, 0}, {0, 0, 3}, {-2, -2, 0}));
  }
  SECTION("coincident centres") {
    const double c = Coplanarity({1, 2, 3}, {1, 0, 0}, {1, 2, 3}, {0, 0, 1});
    CHECK(std::isfinite(c));
    CHECK(c == Approx(1.0));
    CHECK_FALSE(DefinesUniquePlane({1, 2, 3}, {1, 0, 0}, {1, 2, 3}, {0, 0, 1}));
  }
  SECTION("zero-length orientation") {
    const double c = Coplanarity({0, 0, 0}, z, {1, 0, 0}, {0, 0, 1});
    CHECK(std::isfinite(c));
    CHECK_FALSE(DefinesUniquePlane({0, 0, 0}, z, {1, 0, 0}, {0, 0, 1}));
  }
  SECTION("a line through the other centre (collinear with v)") {
    CHECK(Coplanarity({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 1}) == Approx(1.0));
    CHECK_FALSE(DefinesUniquePlane({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 1}));
  }
  SECTION("all on one line") {
    CHECK(std::isfinite(Coplanarity({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {-1, 0, 0})));
    CHECK_FALSE(DefinesUniquePlane({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {-1, 0, 0}));
  }
  SECTION("NaN input gives a finite answer") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(std::isfinite(Coplanarity({nan, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1})));
    CHECK(std::isfinite(Parallelism({nan, 0, 0}, {1, 0, 0})));
  }
}

TEST_CASE("Parallelism: normalised form and the corrected test", "[relations][parallelism]") {
  CHECK(Parallelism({1, 0, 0}, {2, 0, 0}) == Approx(1.0));
  CHECK(Parallelism({1, 0, 0}, {-1, 0, 0}) == Approx(1.0));  // the sign of Θ is irrelevant
  CHECK(Parallelism({1, 0, 0}, {0, 1, 0}) == Approx(0.0).margin(1e-12));
  CHECK(Parallelism({1, 0, 0}, {1, 1, 0}) == Approx(0.5));
  const double a = GENERATE(0.0, 5.0, 9.9, 10.1, 30.0, 90.0);
  const Vector3d t(std::cos(a * kDeg), std::sin(a * kDeg), 0);
  CHECK(Parallelism({1, 0, 0}, t) == Approx(1.0 - a / 90.0).margin(1e-9));
  // τ = 10° in normalised units; the printed inequality would accept the perpendicular pair.
  CHECK(IsParallel({1, 0, 0}, t, 10.0 / 90.0) == (a < 10.0));
  CHECK(Parallelism({0, 0, 0}, t) == 0.0);
  CHECK_FALSE(IsParallel({0, 0, 0}, {0, 0, 0}));
}

TEST_CASE("2D collinearity and co-circularity", "[relations][collinearity]") {
  // Collinear along the orientation, in either order and across the 0/π seam.
  CHECK(Collinearity2D({0, 0}, 0.3, {10 * std::cos(0.3), 10 * std::sin(0.3)}, 0.3) == Approx(1.0));
  CHECK(Collinearity2D({5, 5}, 2.0, {5 - 3 * std::cos(2.0), 5 - 3 * std::sin(2.0)}, 2.0) == Approx(1.0));
  CHECK(Collinearity2D({0, 0}, 1 * kDeg, {10, 0}, 179 * kDeg) == Approx(1.0 - std::sin(1 * kDeg)).margin(1e-9));
  // Side by side, parallel: α = 90° on both ends.
  CHECK(Collinearity2D({0, 0}, 0.0, {0, 4}, 0.0) == Approx(0.0).margin(1e-12));
  CHECK(CoCircularity2D({0, 0}, 0.0, {0, 4}, 0.0) == Approx(0.0).margin(1e-12));
  // Two tangents of a circle: c_ci = 1, c_co = 1 − |sin(Δ/2)| with Δ the angle between the radii.
  const double a = 20 * kDeg, b = 70 * kDeg, r = 15;
  const cv::Point2d pa(r * std::cos(a), r * std::sin(a)), pb(r * std::cos(b), r * std::sin(b));
  CHECK(CoCircularity2D(pa, a + M_PI / 2, pb, b + M_PI / 2 - M_PI) == Approx(1.0));
  CHECK(Collinearity2D(pa, a + M_PI / 2, pb, b + M_PI / 2) == Approx(1.0 - std::sin((b - a) / 2)));
  // Coincident centres: defined by the orientation difference, never NaN.
  CHECK(Collinearity2D({1, 1}, 0.5, {1, 1}, 0.5) == Approx(1.0));
  CHECK(std::isfinite(Collinearity2D({1, 1}, 0.5, {1, 1}, 2.0)));
  CHECK(Collinearity3D(0.5, 0.8) == Approx(0.4));
}

TEST_CASE("Proximity as printed, and linear dependence", "[relations][collinearity]") {
  CHECK(Proximity(0, 20) == Approx(1 - std::exp(-1.0)));
  CHECK(Proximity(10, 20) == Approx(1 - std::exp(-0.5)));
  CHECK(Proximity(20, 20) == Approx(0.0).margin(1e-12));
  CHECK(Proximity(50, 20) == 0.0);
  CHECK(Proximity(1, 0) == 0.0);
  CHECK(LinearlyDependent2D({0, 0}, 0.0, {10, 0.5}, 0.05));
  CHECK_FALSE(LinearlyDependent2D({0, 0}, 0.0, {10, 0.5}, M_PI / 2));
  CHECK(LinearlyDependent2D({3, 3}, 0.0, {3, 3}, 1.0));
}

TEST_CASE("Co-colority of facing sides", "[relations][cocolority]") {
  const cv::Vec3d red(1, 0, 0), green(0, 1, 0), blue(0, 0, 1), white(1, 1, 1), black(0, 0, 0);
  CHECK(CoColority(red, red) == Approx(1.0));
  CHECK(CoColority(white, black) == Approx(0.0).margin(1e-12));
  CHECK(CoColority(red, green) == Approx(1.0 - std::sqrt(2.0 / 3.0)));
  CHECK(CoColority({2, -1, 0.5}, {1, 0, 0.5}) == Approx(1.0));  // clamped to [0, 1] first
  // Two vertical edges (θ = π/2, n = (−1, 0)): a at x = 0, b at x = 10. a faces b with its −n side
  // ("left"), b faces a with its +n side ("right").
  ColouredEdge2D a{{0, 0}, M_PI / 2, red, blue}, b{{10, 1}, M_PI / 2, blue, red};
  CHECK(FacingSide(a, b) == -1);
  CHECK(FacingSide(b, a) == 1);
  CHECK(CoColority2D(a, b) == Approx(1.0));
  b.right = green;
  CHECK(CoColority2D(a, b) == Approx(CoColority(red, green)));
  // Collinear edges: no facing sides; like sides compared, with the seam flip undone.
  ColouredEdge2D c{{0, 0}, 1 * kDeg, red, blue}, d{{10, 0}, 179 * kDeg, blue, red};
  CHECK(FacingSide(c, d) == 0);
  CHECK(CoColority2D(c, d) == Approx(1.0));
  CHECK(CoColority3D(0.9, 0.4) == 0.4);
}

std::vector<LinePrimitive3D> Segment(const Vector3d& a, const Vector3d& b, int n) {
  std::vector<LinePrimitive3D> out;
  out.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) out.push_back({a + (b - a) * (i / (n - 1.0)), b - a});
  return out;
}

std::vector<LinePrimitive3D> Arc(double r, int n) {
  std::vector<LinePrimitive3D> out;
  for (int i = 0; i < n; ++i) {
    const double a = 0.1 * i;
    out.push_back({{r * std::cos(a), r * std::sin(a), 0}, {-std::sin(a), std::cos(a), 0}});
  }
  return out;
}

TEST_CASE("Contour relations and description", "[relations][contours]") {
  const auto l1 = Segment({0, 0, 0}, {10, 0, 0}, 11), l2 = Segment({0, 2, 0}, {10, 2, 0}, 11);
  const auto perp = Segment({0, 2, 0}, {0, 12, 0}, 11), skew = Segment({5, 3, -5}, {5, 3, 5}, 11);
  CHECK(ContoursParallel(l1, l2, 1.0 / 9, 0.5));
  CHECK_FALSE(ContoursParallel(l1, perp, 1.0 / 9, 0.5));
  CHECK(ContoursParallel(Arc(10, 8), Arc(12, 8), 1.0 / 9, 0.5));  // equidistant curves count
  CHECK_FALSE(ContoursParallel(l1, {}, 1.0 / 9, 0.5));
  CHECK(ContoursCoplanar(l1, perp, 0.95, 3.0));
  CHECK_FALSE(ContoursCoplanar(l1, skew, 0.95, 10.0));
  CHECK_FALSE(ContoursCoplanar(l1, l2, 0.95, 1.0));  // coplanar but farther apart than τ_E

  const ContourShape s = DescribeContour(l1);
  CHECK(s.x.isApprox(Vector3d(5, 0, 0)));
  CHECK(std::abs(s.u.x()) == Approx(std::sqrt(10.0)));  // population std of 0, 1, …, 10
  CHECK(s.v.norm() == Approx(0.0).margin(1e-9));
  CHECK(s.p.norm() == Approx(0.0).margin(1e-9));
  const ContourShape empty = DescribeContour({});
  CHECK(empty.u.norm() == 0.0);
}

}  // namespace
}  // namespace tb
