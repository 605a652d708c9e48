// Tactile primitive Πt = (X, n, e, w) and the multi-sensorial pairing, against hand-computed geometry and
// closed-form loads.
#include <catch2/catch.hpp>
#include <cmath>

#include "algorithms/haptics/multisensorial_primitive.h"
#include "algorithms/haptics/tactile_primitive.h"
#include "sim/tactile/pad_mechanics.h"
#include "tests/algorithms/haptics/tactile_test_util.h"

using namespace tb::haptics;
using namespace tb::testing;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using tb::tactile::PadContact;
using tb::tactile::TactilePreset;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// TCP pointing straight down (approach −z_W), closing line along world x.
Pose DownwardTcp(const Eigen::Vector3d& at) {
  Pose X_WE = Pose::Identity();
  X_WE.linear().col(2) = Eigen::Vector3d(0, 0, -1);  // z_E approach
  X_WE.linear().col(1) = Eigen::Vector3d(1, 0, 0);   // y_E closing line
  X_WE.linear().col(0) = X_WE.linear().col(1).cross(X_WE.linear().col(2));
  X_WE.translation() = at;
  return X_WE;
}

}  // namespace

TEST_CASE("standard tip poses follow the TCP convention", "[haptics][primitive]") {
  const Pose L = StandardTipPose(FingerSide::kLeft, 0.03, 0.01);
  const Pose R = StandardTipPose(FingerSide::kRight, 0.03, 0.01);
  CHECK_THAT(L.linear().determinant(), WithinRel(1.0, 1e-12));
  CHECK_THAT(R.linear().determinant(), WithinRel(1.0, 1e-12));
  // Left pad at +y, its normal towards the other jaw (−y_E); north = approach (+z_E).
  CHECK(L.translation().isApprox(Eigen::Vector3d(0, 0.03, 0.01)));
  CHECK(L.linear().col(2).isApprox(Eigen::Vector3d(0, -1, 0)));
  CHECK(L.linear().col(0).isApprox(Eigen::Vector3d(0, 0, 1)));
  CHECK(R.linear().col(2).isApprox(Eigen::Vector3d(0, 1, 0)));
  // y = z × x.
  CHECK(R.linear().col(1).isApprox(R.linear().col(2).cross(R.linear().col(0))));
}

TEST_CASE("contact position composes the end-effector pose and the tip offset", "[haptics][primitive]") {
  const Pose X_WE = DownwardTcp(Eigen::Vector3d(0.5, 0.1, 0.3));
  const Pose X_ET = StandardTipPose(FingerSide::kLeft, 0.02, 0.005);
  // Tip origin in E is (0, 0.02, 0.005); E's y is world x, E's z is world −z → world (0.52, 0.1, 0.295).
  CHECK(ContactPosition(X_WE, X_ET).isApprox(Eigen::Vector3d(0.52, 0.1, 0.295), 1e-12));
  // 1 mm north on the pad = 1 mm further along the approach = 1 mm lower.
  CHECK(ContactPosition(X_WE, X_ET, Eigen::Vector3d(0.001, 0, 0)).isApprox(Eigen::Vector3d(0.52, 0.1, 0.294)));
}

TEST_CASE("surface normal from the tip readings matches the plate's normal", "[haptics][primitive]") {
  // The left pad touches a plate whose outward normal leans 15° away from the pad normal; the plate pushes
  // the pad along that normal (frictionless). Forward through the sim, back through the host.
  const Pose X_WE = DownwardTcp(Eigen::Vector3d(0, 0, 0.2));
  const Pose X_ET = StandardTipPose(FingerSide::kLeft, 0.02, 0.0);
  const Eigen::Matrix3d R_WT = X_WE.linear() * X_ET.linear();
  const double tilt = 15 * kDeg, roll = 40 * kDeg;
  const Eigen::Vector3d n_T = SurfaceNormalInTip(tilt, roll);
  const Eigen::Vector3d n_W = R_WT * n_T;
  const Eigen::Vector3d f_on_pad_T = 2.0 * n_T;
  const auto cfg = QuietConfig(TactilePreset::kMicroNav);
  const PadContact c = tb::tactile::ContactFromForceOnPad(Eigen::Vector3d::Zero(), f_on_pad_T);

  // Exact through the mechanics alone.
  const Quad q = tb::tactile::PadMechanics(cfg.mechanics).Distribute({c}).q;
  const TactilePrimitive exact = MakeTactilePrimitive(X_WE, X_ET, EstimateTipForce(TipResponseModel::MicroNav(), q));
  CHECK(exact.n.isApprox(n_W, 1e-12));
  CHECK_FALSE(exact.normal_from_dead_zone);
  CHECK(exact.X.isApprox(ContactPosition(X_WE, X_ET)));

  // Through the full chain (counts): within a degree.
  tb::tactile::TipSensorModel m(cfg);
  const Quad qf = CountsToForces(ReadoutOf(cfg), NominalCalibrationOf(cfg), PressAndHold(&m, {c}));
  const TactilePrimitive prim = MakeTactilePrimitive(X_WE, X_ET, EstimateTipForce(TipResponseModel::MicroNav(), qf));
  CHECK(std::acos(std::min(1.0, prim.n.dot(n_W))) < 1.0 * kDeg);
}

TEST_CASE("elasticity: force-vs-closing slope and first contact", "[haptics][primitive]") {
  // Synthetic closing at constant speed onto a spring F = k·(d − d0) for d > d0.
  auto run = [](double k, double d0) {
    std::vector<ForceDistanceSample> s;
    for (int i = 0; i <= 60; ++i) {
      const double d = 0.0001 * i;
      s.push_back({d, d > d0 ? k * (d - d0) : 0.0});
    }
    return EstimateElasticity(s, 0.3);
  };
  const ElasticityEstimate soft = run(800.0, 0.001), stiff = run(5000.0, 0.002);
  REQUIRE(soft.valid);
  REQUIRE(stiff.valid);
  CHECK_THAT(soft.slope_n_per_m, WithinRel(800.0, 1e-9));
  CHECK_THAT(soft.contact_closing_m, WithinAbs(0.001, 1e-12));
  CHECK_THAT(stiff.slope_n_per_m, WithinRel(5000.0, 1e-9));
  CHECK_THAT(stiff.contact_closing_m, WithinAbs(0.002, 1e-12));

  // Through the sensor: close at 2 mm/s onto a 2000 N/m cup wall touched after 1 mm, read at 10 Hz.
  const auto cfg = QuietConfig(TactilePreset::kMicroNav);
  tb::tactile::TipSensorModel m(cfg);
  std::vector<ForceDistanceSample> s;
  double t = 0.0;
  for (int i = 1; i <= 1250; ++i) {  // to 5 mm closing = 8 N, the end of the linear law
    t = 0.002 * i;
    const double d = 0.002 * t;  // m
    const double f = d > 0.001 ? 2000.0 * (d - 0.001) : 0.0;
    m.Update(t, {PadContact{0, 0, 0, 0, f}});
    if (i % 50 == 0) {
      const Quad q = CountsToForces(ReadoutOf(cfg), NominalCalibrationOf(cfg), m.Sample(t));
      s.push_back({d, q[0] + q[1] + q[2] + q[3]});
    }
  }
  // Above the 0.8 N break: the calibrated sum law is linear, so the slope survives the sensor.
  const ElasticityEstimate est = EstimateElasticity(s, 1.0);
  REQUIRE(est.valid);
  CHECK_THAT(est.slope_n_per_m, WithinRel(2000.0, 0.02));
  CHECK_THAT(est.contact_closing_m, WithinAbs(0.001, 0.0001));
  CHECK_FALSE(EstimateElasticity({{0.0, 0.0}, {0.001, 0.1}}, 0.3).valid);
}

TEST_CASE("weight indicator: two tips' vertical shear gives m g", "[haptics][primitive]") {
  // A 0.2 kg box held between two MicroNav pads from above: each pad carries 5 N of grip and half the
  // weight as shear; the object pulls each pad down (along gravity).
  const double m = 0.2, g = 9.81;
  const Eigen::Vector3d gravity(0, 0, -g);
  const Pose X_WE = DownwardTcp(Eigen::Vector3d(0, 0, 0.3));
  const auto cfg = QuietConfig(TactilePreset::kMicroNav);
  const tb::tactile::PadMechanics mech(cfg.mechanics);
  std::vector<TipObservation> tips;
  for (FingerSide side : {FingerSide::kLeft, FingerSide::kRight}) {
    const Pose X_WT = X_WE * StandardTipPose(side, 0.03, 0.0);
    const Eigen::Vector3d f_on_pad_W = -5.0 * (X_WT.linear().col(2)) + 0.5 * m * gravity;
    const Eigen::Vector3d f_T = X_WT.linear().transpose() * f_on_pad_W;
    const PadContact c = tb::tactile::ContactFromForceOnPad(Eigen::Vector3d::Zero(), f_T);
    tips.push_back({mech.Distribute({c}).q, X_WT});
  }
  const WeightEstimate w = WeightIndicator(TipResponseModel::MicroNav(), tips, gravity);
  REQUIRE(w.valid);
  // Shear/normal = 0.98/5 → 11°, inside the linear range: D·ĝ = 2α·(m g/2) per tip.
  CHECK_THAT(w.tangential_force_n, WithinRel(m * g, 1e-9));
  CHECK_THAT(w.indicator_n, WithinRel(2 * cfg.mechanics.alpha * m * g / 2, 1e-9));
  // An empty grip reads zero.
  std::vector<TipObservation> empty = tips;
  for (TipObservation& tip : empty) {
    tip.quadrant_force_n = {1.25, 1.25, 1.25, 1.25};
  }
  CHECK_THAT(WeightIndicator(TipResponseModel::MicroNav(), empty, gravity).indicator_n, WithinAbs(0.0, 1e-15));
  CHECK_FALSE(WeightIndicator(TipResponseModel::MicroNav(), {}, gravity).valid);
}

TEST_CASE("multi-sensorial primitive pairs a visual mono with a touch", "[haptics][primitive]") {
  VisualMono mono;
  mono.M = Eigen::Vector3d(0.1, 0.2, 0.05);
  mono.n = Eigen::Vector3d(0, 0, 1);
  TactilePrimitive touch;
  touch.X = Eigen::Vector3d(0.1, 0.21, 0.053);
  touch.n = Eigen::Vector3d(0, std::sin(10 * kDeg), -std::cos(10 * kDeg));  // opposite sign, 10° off
  CHECK_THAT(NormalDisagreement(mono, touch), WithinAbs(10 * kDeg, 1e-12));
  CHECK_THAT(OffsetAlongNormal(mono, touch), WithinAbs(0.003, 1e-12));
  MultiSensorialPrimitive ms{mono, touch, Verification::kConfirmed};
  CHECK(ms.tactile.has_value());
  MultiSensorialPrimitive rejected{mono, std::nullopt, Verification::kRejected};
  CHECK_FALSE(rejected.tactile.has_value());
}
