// The plane from a primitive pair and the five EGAs (algorithms/grasping/ega.h) against hand-computed
// cases, the degenerate pairs, and the TCP frame convention of devices/types.h.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "algorithms/grasping/ega.h"
#include "algorithms/grasping/grasp_execution.h"

namespace tb {
namespace {

using Catch::Matchers::WithinAbs;
using Eigen::Vector3d;

constexpr double kTol = 1e-12;

GraspPrimitive Prim(const Vector3d& X, const Vector3d& t) {
  GraspPrimitive p;
  p.X = X;
  p.t = t;
  return p;
}

void CheckVec(const Vector3d& got, const Vector3d& want, double tol = kTol) {
  INFO("got " << got.transpose() << ", want " << want.transpose());
  CHECK((got - want).norm() < tol);
}

// The rotation of a hypothesis is proper and orthonormal, the last row is (0 0 0 1).
void CheckFrame(const Pose& X) {
  const Eigen::Matrix3d R = X.linear();
  INFO("R =\n" << R);
  CHECK(X.matrix().allFinite());
  CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK_THAT(R.determinant(), WithinAbs(1.0, 1e-12));
  CHECK(X.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)));
}

// The expected pose of one hypothesis: TCP position, approach z and paper [A]'s a (= x).
struct Expected {
  EgaType type;
  int variant;
  Vector3d tcp, z, x;
  double opening;
  bool close, pinch;
};

void CheckHypothesis(const GraspHypothesis& h, const Expected& e) {
  INFO(ToString(e.type) << " variant " << e.variant);
  CHECK(h.type == e.type);
  CHECK(h.variant == e.variant);
  CheckFrame(h.X_WE);
  CheckVec(h.X_WE.translation(), e.tcp);
  CheckVec(h.X_WE.linear().col(2), e.z);
  CheckVec(h.X_WE.linear().col(0), e.x);
  CheckVec(h.X_WE.linear().col(1), e.z.cross(e.x));  // y = z × a
  CHECK_THAT(h.opening, WithinAbs(e.opening, kTol));
  CHECK(h.close == e.close);
  CHECK(h.pinch == e.pinch);
}

// Two opposite top edges of a box, 60 mm apart, with opposite direction signs (n1·n2 < 0).
const Vector3d kX1(0, 0, 0.1), kX2(0, 0.06, 0.1);

TEST_CASE("plane from a pair: hand-computed box top with the s_w sign flip", "[ega]") {
  const EgaParams params;
  PairPlane plane;
  REQUIRE(PlaneFromPair(Prim(kX1, Vector3d::UnitX()), Prim(kX2, -Vector3d::UnitX()), params, &plane) ==
          PairStatus::kOk);
  // d = (0, 0.06, 0); n1 = x × d = 0.06 z; n2 = (−x) × d = −0.06 z: n1·n2 < 0, s_w = −1.
  CheckVec(plane.d, Vector3d(0, 0.06, 0));
  CheckVec(plane.n1, Vector3d(0, 0, 0.06));
  CheckVec(plane.n2, Vector3d(0, 0, -0.06));
  CHECK(plane.s_w == -1.0);
  // Without the flip the normals would cancel: n1 + n2 = 0.
  CHECK(plane.n1 + plane.n2 == Vector3d::Zero());
  CheckVec(plane.P_p, Vector3d(0, 0.03, 0.1));
  // (n1 − n2)/|…| = z, and z·(viewpoint − P_p) = 0.6 − 0.1 > 0: no re-orientation.
  CheckVec(plane.n_p, Vector3d::UnitZ());
  CHECK(plane.orientation == 1.0);
  CHECK_THAT(plane.sin1, WithinAbs(1.0, kTol));
  CHECK_THAT(plane.sin2, WithinAbs(1.0, kTol));

  SECTION("same directions: s_w = +1, same plane") {
    PairPlane same;
    REQUIRE(PlaneFromPair(Prim(kX1, Vector3d::UnitX()), Prim(kX2, Vector3d::UnitX()), params, &same) ==
            PairStatus::kOk);
    CHECK(same.s_w == 1.0);
    CheckVec(same.n_p, Vector3d::UnitZ());
  }
  SECTION("unnormalised sum: the normal closer to the joining line weighs less") {
    // t1 at 30° to d (|n1| = |d| sin 30°), t2 ⊥ d in the tilted plane: n_p = (0.5 a + b)/|…|.
    const Vector3d d(0, 0.06, 0);
    const Vector3d t1(0.0, std::cos(M_PI / 6), std::sin(M_PI / 6));  // n1 = t1 × d ∝ −x · 0.5
    const Vector3d t2 = Vector3d::UnitX();                           // n2 = x × d ∝ +z
    PairPlane p;
    REQUIRE(PlaneFromPair(Prim(kX1, t1), Prim(kX1 + d, t2), params, &p) == PairStatus::kOk);
    CHECK_THAT(p.sin1, WithinAbs(0.5, kTol));
    CHECK_THAT(p.sin2, WithinAbs(1.0, kTol));
    // n1 = t1 × d = (0, cos 30°, sin 30°) × (0, 0.06, 0) = (−0.03, 0, 0); n2 = x × d = (0, 0, 0.06);
    // n1·n2 = 0 → s_w = +1; n = (−0.03, 0, 0.06)/|…| = (−1, 0, 2)/√5, which faces the cameras.
    CHECK(p.s_w == 1.0);
    CheckVec(p.n_p, Vector3d(-1, 0, 2) / std::sqrt(5.0));
  }
}

TEST_CASE("plane normal faces the cameras, whatever the pair order", "[ega]") {
  const EgaParams params;
  PairPlane a, b;
  // Reversed order: d = −0.06 y, n1 = x × d = −0.06 z, raw n = −z, flipped to +z (orientation −1).
  REQUIRE(PlaneFromPair(Prim(kX2, Vector3d::UnitX()), Prim(kX1, Vector3d::UnitX()), params, &a) == PairStatus::kOk);
  CheckVec(a.n_p, Vector3d::UnitZ());
  CHECK(a.orientation == -1.0);

  SECTION("a vertical face towards the cameras gets n_p = −y (cameras at y = −0.6)") {
    // Both edges along x on the plane y = 0.1, 50 mm apart in z: n1 = x × (0.05 z) = −0.05 y.
    const Vector3d P1(0, 0.1, 0.05), P2(0, 0.1, 0.1);
    REQUIRE(PlaneFromPair(Prim(P1, Vector3d::UnitX()), Prim(P2, Vector3d::UnitX()), params, &b) == PairStatus::kOk);
    CheckVec(b.n_p, -Vector3d::UnitY());
    CHECK(b.orientation == 1.0);
    REQUIRE(PlaneFromPair(Prim(P2, Vector3d::UnitX()), Prim(P1, Vector3d::UnitX()), params, &b) == PairStatus::kOk);
    CheckVec(b.n_p, -Vector3d::UnitY());
    CHECK(b.orientation == -1.0);
  }
  SECTION("a plane seen exactly edge-on (it contains the viewpoint) falls back to up, then +x") {
    // The plane x = 0 contains the viewpoint (0, −0.6, 0.6): n_p·(viewpoint − P_p) = 0 exactly.
    const Vector3d P1(0, 0, 0), P2(0, 0, 0.05);
    REQUIRE(PlaneFromPair(Prim(P1, Vector3d::UnitY()), Prim(P2, Vector3d::UnitY()), params, &b) == PairStatus::kOk);
    CheckVec(b.n_p, Vector3d::UnitX());  // raw y × 0.05 z = +0.05 x: n_z = 0, x > 0 kept
    REQUIRE(PlaneFromPair(Prim(P2, Vector3d::UnitY()), Prim(P1, Vector3d::UnitY()), params, &b) == PairStatus::kOk);
    CheckVec(b.n_p, Vector3d::UnitX());  // raw −x, flipped
    CHECK(b.orientation == -1.0);
  }
}

TEST_CASE("degenerate pairs give no hypothesis and no NaN", "[ega]") {
  const EgaParams params;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY();
  struct Case {
    const char* what;
    GraspPrimitive a, b;
    PairStatus want;
  };
  const double c5 = std::cos(5 * M_PI / 180), s5 = std::sin(5 * M_PI / 180);
  const Case cases[] = {
      {"coincident", Prim(kX1, x), Prim(kX1, y), PairStatus::kCoincident},
      {"0.5 mm apart (< min_pair_distance 1 mm)", Prim(kX1, x), Prim(kX1 + Vector3d(0, 0.0005, 0), x),
       PairStatus::kCoincident},
      {"collinear, same direction", Prim(kX1, x), Prim(kX1 + 0.05 * x, x), PairStatus::kCollinear},
      {"collinear, opposite directions", Prim(kX1, x), Prim(kX1 + 0.05 * x, -x), PairStatus::kCollinear},
      {"both within 5° of the joining line", Prim(kX1, Vector3d(c5, s5, 0)), Prim(kX1 + 0.05 * x, Vector3d(c5, 0, -s5)),
       PairStatus::kCollinear},
      {"10 mm apart, both 11.5° off the line (sine 0.2 >= min_sine) but only 2 mm across (< min_offset)",
       Prim(kX1, Vector3d(std::sqrt(0.96), 0.2, 0)), Prim(kX1 + 0.01 * x, Vector3d(std::sqrt(0.96), -0.2, 0)),
       PairStatus::kCollinear},
      {"zero direction", Prim(kX1, Vector3d::Zero()), Prim(kX2, x), PairStatus::kInvalidPrimitive},
      {"NaN position", Prim(Vector3d(nan, 0, 0), x), Prim(kX2, x), PairStatus::kInvalidPrimitive},
      {"infinite direction", Prim(kX1, x), Prim(kX2, Vector3d(inf, 0, 0)), PairStatus::kInvalidPrimitive},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    PairPlane plane;
    CHECK(PlaneFromPair(c.a, c.b, params, &plane) == c.want);
    std::array<GraspHypothesis, kEgasPerPair> out;
    PairStatus status = PairStatus::kOk;
    CHECK(GenerateEgas(c.a, c.b, params, &out, &status) == 0);
    CHECK(status == c.want);
  }

  SECTION("not degenerate: parallel but offset lines, and one direction along the joining line") {
    PairPlane plane;
    // The 2 mm-offset pair above is a plane once min_offset is lowered.
    EgaParams loose = params;
    loose.min_offset = 0.001;
    CHECK(PlaneFromPair(Prim(kX1, Vector3d(std::sqrt(0.96), 0.2, 0)),
                        Prim(kX1 + 0.01 * x, Vector3d(std::sqrt(0.96), -0.2, 0)), loose, &plane) == PairStatus::kOk);
    CHECK(PlaneFromPair(Prim(kX1, x), Prim(kX2, x), params, &plane) == PairStatus::kOk);
    // t1 ∥ d: n1 = 0 and the plane is the one of d and t2: n2 = z × (0.06 y) = −0.06 x. It contains
    // the viewpoint ((−x)·(viewpoint − P_p) = (−x)·(0, −0.63, 0.5) = 0) and is vertical, so the
    // fallback makes its first component positive: n_p = +x.
    REQUIRE(PlaneFromPair(Prim(kX1, y), Prim(kX2, Vector3d::UnitZ()), params, &plane) == PairStatus::kOk);
    CHECK(plane.sin1 == 0.0);
    CheckVec(plane.n_p, x);
    std::array<GraspHypothesis, kEgasPerPair> out;
    CHECK(GenerateEgas(Prim(kX1, y), Prim(kX2, Vector3d::UnitZ()), params, &out) == kEgasPerPair);
    for (const GraspHypothesis& h : out) CheckFrame(h.X_WE);
  }
}

// The box-top pair by hand, default parameters: shift = grasp_depth − tip_offset = 5 mm along z,
// ε = 23 mm, δ_pinch = 40 mm, δ_wide = 100 mm. n_p = +z, d̂ = +y.
TEST_CASE("the eight EGAs of the box-top pair, hand-computed", "[ega]") {
  const EgaParams params;
  REQUIRE_THAT(params.grasp_depth - params.tip_offset, WithinAbs(0.005, 1e-15));
  std::array<GraspHypothesis, kEgasPerPair> h;
  REQUIRE(GenerateEgas(Prim(kX1, Vector3d::UnitX()), Prim(kX2, -Vector3d::UnitX()), params, &h) == 8);
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY(), z = Vector3d::UnitZ();
  const Vector3d down = -z;
  const Expected want[8] = {
      // EGA1 i=1: at X1, 5 mm down; a = perp_z(x) = x; y_E = (−z) × x = −y (closing across the edge).
      {EgaType::kPinch, 0, Vector3d(0, 0, 0.095), down, x, 0.04, true, true},
      // EGA1 i=2: at X2; a = perp_z(−x) = −x; y_E = (−z) × (−x) = +y.
      {EgaType::kPinch, 1, Vector3d(0, 0.06, 0.095), down, -x, 0.04, true, true},
      // EGA2: at P_p; a = (−z) × y = x; closing line ∥ d; starts closed, opens.
      {EgaType::kInverted, 0, Vector3d(0, 0.03, 0.095), down, x, 0.0, false, false},
      // EGA3 1→2: z = d̂ = y, TCP = X1 + 5 mm y; a = y × z = x; y_E = y × x = −z (across the plane).
      {EgaType::kEdgePinch, 0, Vector3d(0, 0.005, 0.1), y, x, 0.04, true, true},
      // EGA3 2→1: z = −y, TCP = X2 − 5 mm y; a = (−y) × z = −x.
      {EgaType::kEdgePinch, 1, Vector3d(0, 0.055, 0.1), -y, -x, 0.04, true, true},
      // EGA4 1→2: as EGA3, 23 mm below: TCP = X1 − 0.023 z + 0.005 y.
      {EgaType::kBelow, 0, Vector3d(0, 0.005, 0.077), y, x, 0.0, false, false},
      {EgaType::kBelow, 1, Vector3d(0, 0.055, 0.077), -y, -x, 0.0, false, false},
      // EGA5: as EGA2, fully open, closes.
      {EgaType::kWide, 0, Vector3d(0, 0.03, 0.095), down, x, 0.1, true, false},
  };
  for (int k = 0; k < 8; ++k) CheckHypothesis(h[k], want[k]);

  SECTION("the closing lines the EGAs promise") {
    // EGA1 closes across its edge in the plane, EGA2/EGA5 along d, EGA3/EGA4 along the plane normal.
    CHECK(std::abs(h[0].X_WE.linear().col(1).dot(x)) < kTol);
    CHECK(std::abs(h[0].X_WE.linear().col(1).dot(z)) < kTol);
    CHECK_THAT(std::abs(h[2].X_WE.linear().col(1).dot(y)), WithinAbs(1.0, kTol));
    CHECK_THAT(std::abs(h[7].X_WE.linear().col(1).dot(y)), WithinAbs(1.0, kTol));
    CHECK_THAT(std::abs(h[3].X_WE.linear().col(1).dot(z)), WithinAbs(1.0, kTol));
    CHECK_THAT(std::abs(h[5].X_WE.linear().col(1).dot(z)), WithinAbs(1.0, kTol));
  }
  SECTION("fingertips pass the primitive by grasp_depth, the palm face stays 40 mm short") {
    // Fingertip = TCP + 15 mm z, palm face = TCP − 45 mm z (gripper README).
    const Vector3d tip = h[0].X_WE * Vector3d(0, 0, 0.015);
    const Vector3d palm = h[0].X_WE * Vector3d(0, 0, -0.045);
    CheckVec(tip, kX1 + 0.020 * down);
    CheckVec(palm, kX1 - 0.040 * down);
  }
  SECTION("the s_w flip changes only the sign of EGA1(i=2)'s a (a 180° turn of a symmetric gripper)") {
    std::array<GraspHypothesis, kEgasPerPair> g;
    REQUIRE(GenerateEgas(Prim(kX1, Vector3d::UnitX()), Prim(kX2, Vector3d::UnitX()), params, &g) == 8);
    for (int k = 0; k < 8; ++k) {
      INFO("hypothesis " << k);
      CheckVec(g[k].X_WE.translation(), h[k].X_WE.translation());
      CheckVec(g[k].X_WE.linear().col(2), h[k].X_WE.linear().col(2));
      const double sign = k == 1 ? -1.0 : 1.0;
      CheckVec(g[k].X_WE.linear().col(0), sign * h[k].X_WE.linear().col(0));
    }
  }
  SECTION("the plan for the executor") {
    const GraspPlan plan = ToGraspPlan(h[7]);
    CHECK(plan.X_WE.isApprox(h[7].X_WE));
    CHECK(plan.opening == 0.1);
    CHECK(plan.close);
    CHECK_FALSE(plan.pinch);
  }
}

TEST_CASE("EGAs are rigid-motion equivariant (primitives and cameras moved together)", "[ega]") {
  // Reference: the hand-checked box-top hypotheses above, moved by T.
  const EgaParams params;
  std::array<GraspHypothesis, kEgasPerPair> ref, moved;
  REQUIRE(GenerateEgas(Prim(kX1, Vector3d::UnitX()), Prim(kX2, -Vector3d::UnitX()), params, &ref) == 8);
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  T.translation() = Vector3d(0.1, -0.05, 0.02);
  EgaParams moved_params = params;
  moved_params.viewpoint = T * params.viewpoint;
  REQUIRE(GenerateEgas(Prim(T * kX1, T.linear() * Vector3d::UnitX()), Prim(T * kX2, -(T.linear() * Vector3d::UnitX())),
                       moved_params, &moved) == 8);
  for (int k = 0; k < 8; ++k) {
    INFO("hypothesis " << k);
    CHECK(((T * ref[k].X_WE).matrix() - moved[k].X_WE.matrix()).norm() < 1e-12);
  }
}

TEST_CASE("every pose of random pairs is a proper rotation with the documented axes", "[ega]") {
  // Random pairs, many of them nearly degenerate; every generated pose must satisfy the convention and
  // MakeToolPose must give the same pose from (position, approach, closing).
  const EgaParams params;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  auto rv = [&] { return Vector3d(g(rng), g(rng), g(rng)); };
  int ok = 0, degenerate = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    GraspPrimitive a = Prim(0.1 * rv(), rv()), b = Prim(0.1 * rv(), rv());
    if (trial % 3 == 0) b.t = (b.X - a.X) + 0.05 * (b.X - a.X).norm() * rv();  // near the joining line
    if (trial % 3 == 0) a.t = (b.X - a.X) + 0.05 * (b.X - a.X).norm() * rv();
    if (trial % 7 == 0) b.X = a.X + 0.003 * rv();  // very close
    PairPlane plane;
    const PairStatus s = PlaneFromPair(a, b, params, &plane);
    std::array<GraspHypothesis, kEgasPerPair> h;
    const int n = GenerateEgas(a, b, params, &h);
    if (s != PairStatus::kOk) {
      CHECK(n == 0);
      ++degenerate;
      continue;
    }
    ++ok;
    REQUIRE(n == kEgasPerPair);  // EGA1 is always defined: |perp_n t̂_i| >= 1/√2 (README)
    const Vector3d dhat = plane.d.normalized();
    CHECK(std::abs(plane.n_p.dot(dhat)) < 1e-12);
    CHECK(plane.n_p.dot(params.viewpoint - plane.P_p) >= 0);
    for (int k = 0; k < n; ++k) {
      const Pose& X = h[k].X_WE;
      CheckFrame(X);
      const Vector3d xa = X.linear().col(0), ya = X.linear().col(1), za = X.linear().col(2);
      const Vector3d ti = (k == 0 ? a.t : b.t).normalized();
      switch (h[k].type) {
        case EgaType::kPinch:
          CheckVec(za, -plane.n_p, 1e-12);
          CHECK(std::abs(ya.dot(ti)) < 1e-12);  // closes across the edge
          CHECK((ti - ti.dot(plane.n_p) * plane.n_p).norm() >= std::sqrt(0.5) - 1e-12);
          break;
        case EgaType::kInverted:
        case EgaType::kWide:
          CheckVec(za, -plane.n_p, 1e-12);
          CHECK_THAT(std::abs(ya.dot(dhat)), WithinAbs(1.0, 1e-12));
          break;
        case EgaType::kEdgePinch:
        case EgaType::kBelow:
          CheckVec(za, h[k].variant == 0 ? dhat : Vector3d(-dhat), 1e-12);
          CHECK_THAT(std::abs(ya.dot(plane.n_p)), WithinAbs(1.0, 1e-12));
          break;
      }
      CheckVec(xa, ya.cross(za), 1e-12);  // x = y × z (devices/types.h)
      Pose viaTool;
      REQUIRE(MakeToolPose(X.translation(), za, ya, &viaTool));
      CHECK((viaTool.matrix() - X.matrix()).norm() < 1e-12);
    }
  }
  // The sample must exercise both branches.
  CHECK(ok > 1000);
  CHECK(degenerate > 100);
}

TEST_CASE("EgaParams validation names the field", "[ega]") {
  EgaParams p;
  CHECK_NOTHROW(p.ValidateOrThrow());
  p.grasp_depth = -0.01;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("EgaParams.grasp_depth"));
  p = EgaParams();
  p.min_sine = 1.5;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("EgaParams.min_sine"));
  p = EgaParams();
  p.pinch_opening = 0.01;  // narrower than max_pinch_width 0.02
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("EgaParams.pinch_opening"));
}

}  // namespace
}  // namespace tb
