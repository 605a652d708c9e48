// Inverse response: the closed-form inverse (paper eq. 11) against the forward model, and the sign
// conventions of P for offset and tilted presses.
#include <catch2/catch.hpp>
#include <cmath>

#include "algorithms/haptics/tip_response.h"
#include "sim/tactile/pad_mechanics.h"
#include "tests/algorithms/haptics/tactile_test_util.h"

using namespace tb::haptics;
using namespace tb::testing;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using tb::tactile::PadContact;
using tb::tactile::PadMechanics;
using tb::tactile::TactilePreset;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Quad ForwardLoads(TactilePreset preset, const PadContact& c) {
  const tb::tactile::PadLoad l = PadMechanics(tb::tactile::MakePresetConfig(preset).mechanics).Distribute({c});
  return l.q;
}

double AngleDiff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

}  // namespace

TEST_CASE("eq. 11: x = (e-w)/2a, y = (s-n)/2a, z = n+s+e+w in our axes", "[haptics][response]") {
  const TipResponseModel nav = TipResponseModel::MicroNav();
  const Quad q{1.0, 0.6, 0.9, 0.7};  // |P| = 0.14: inside the linear range
  const TipForceEstimate est = EstimateTipForce(nav, q);
  REQUIRE(est.valid);
  CHECK_THAT(est.f.z(), WithinRel(3.2, 1e-12));
  CHECK_THAT(est.f.x(), WithinRel((1.0 - 0.6) / (2 * nav.alpha), 1e-12));  // north = −paper y
  CHECK_THAT(est.f.y(), WithinRel((0.9 - 0.7) / (2 * nav.alpha), 1e-12));  // east = paper x
  CHECK_THAT(est.p.x(), WithinRel(0.4 / 3.2, 1e-12));
  CHECK_THAT(est.p.y(), WithinRel(0.2 / 3.2, 1e-12));
}

TEST_CASE("forward model then inverse returns the applied force (MicroNav)", "[haptics][response]") {
  const TipResponseModel nav = TipResponseModel::MicroNav();
  for (double tilt_deg : {0.0, 5.0, 10.0, 15.0, 20.0}) {
    for (double roll_deg : {0.0, 45.0, 90.0, 180.0, -135.0}) {
      const PadContact c = TiltedPress(2.5, tilt_deg * kDeg, roll_deg * kDeg);
      const TipForceEstimate est = EstimateTipForce(nav, ForwardLoads(TactilePreset::kMicroNav, c));
      REQUIRE(est.valid);
      CHECK_THAT(est.f.x(), WithinAbs(c.fx, 1e-12));
      CHECK_THAT(est.f.y(), WithinAbs(c.fy, 1e-12));
      CHECK_THAT(est.f.z(), WithinRel(c.fz, 1e-12));
      CHECK_THAT(est.tilt_rad, WithinAbs(tilt_deg * kDeg, 1e-12));
      if (tilt_deg > 0) {
        CHECK_THAT(AngleDiff(est.roll_rad, roll_deg * kDeg), WithinAbs(0.0, 1e-12));
      }
      CHECK_FALSE(est.saturated);
    }
  }
}

TEST_CASE("forward model then inverse returns the applied force (MicroJoystick)", "[haptics][response]") {
  const TipResponseModel joy = TipResponseModel::MicroJoystick();
  for (double tilt_deg : {27.0, 35.0, 45.0}) {
    for (double roll_deg : {0.0, 60.0, 180.0, -90.0}) {
      const PadContact c = TiltedPress(3.0, tilt_deg * kDeg, roll_deg * kDeg);
      const TipForceEstimate est = EstimateTipForce(joy, ForwardLoads(TactilePreset::kMicroJoystick, c));
      REQUIRE(est.valid);
      CHECK_FALSE(est.in_dead_zone);
      CHECK_THAT(est.tilt_rad, WithinAbs(tilt_deg * kDeg, 1e-12));
      CHECK_THAT(AngleDiff(est.roll_rad, roll_deg * kDeg), WithinAbs(0.0, 1e-12));
      CHECK_THAT(est.f.x(), WithinAbs(c.fx, 1e-12));
      CHECK_THAT(est.f.y(), WithinAbs(c.fy, 1e-12));
    }
  }
  // Inside the dead zone the stick transmits no tangential share: the tilt is unresolved.
  const TipForceEstimate dz =
      EstimateTipForce(joy, ForwardLoads(TactilePreset::kMicroJoystick, TiltedPress(3.0, 10 * kDeg, 0.0)));
  CHECK(dz.in_dead_zone);
  CHECK(dz.tilt_rad == 0.0);
}

TEST_CASE("offset and tilted presses move P the documented way through the full chain", "[haptics][response]") {
  // Returns P of a 3 N press read through counts, readout and calibration.
  auto p_of = [](TactilePreset preset, const PadContact& c) {
    const auto cfg = QuietConfig(preset);
    tb::tactile::TipSensorModel m(cfg);
    const tb::QuadrantReading r = PressAndHold(&m, {c});
    REQUIRE(r.valid);
    return DirectionVector(CountsToForces(ReadoutOf(cfg), NominalCalibrationOf(cfg), r));
  };
  const double r_sup = tb::tactile::MakePresetConfig(TactilePreset::kMicroNav).mechanics.support_radius_m;
  // MicroNav (cap sense): the quadrant the surface leans towards rises ([F] §4.3.5).
  CHECK(p_of(TactilePreset::kMicroNav, TiltedPress(3, 15 * kDeg, 0.0)).x() > 0.1);         // towards N
  CHECK(p_of(TactilePreset::kMicroNav, TiltedPress(3, 15 * kDeg, kPi / 2)).y() < -0.1);    // towards W
  CHECK(p_of(TactilePreset::kMicroNav, PadContact{0, 0.5 * r_sup, 0, 0, 3}).y() > 0.1);    // press E of centre
  CHECK(p_of(TactilePreset::kMicroNav, PadContact{-0.5 * r_sup, 0, 0, 0, 3}).x() < -0.1);  // press S of centre
  // MicroJoystick (lever sense): a surface tilted towards S raises N ([F] §4.3.3, Table 3).
  CHECK(p_of(TactilePreset::kMicroJoystick, TiltedPress(3, 40 * kDeg, kPi)).x() > 0.3);
  CHECK(p_of(TactilePreset::kMicroJoystick, TiltedPress(3, 40 * kDeg, -kPi / 2)).y() < -0.3);  // towards E
}

TEST_CASE("tilt and roll survive the full chain (MicroNav, noise-free)", "[haptics][response]") {
  const auto cfg = QuietConfig(TactilePreset::kMicroNav);
  for (double tilt_deg : {5.0, 12.0, 20.0}) {
    for (double roll_deg : {0.0, 30.0, 60.0, 90.0, 150.0, -120.0}) {
      tb::tactile::TipSensorModel m(cfg);
      const tb::QuadrantReading r = PressAndHold(&m, {TiltedPress(3.0, tilt_deg * kDeg, roll_deg * kDeg)});
      const TipForceEstimate est =
          EstimateTipForce(TipResponseModel::MicroNav(), CountsToForces(ReadoutOf(cfg), NominalCalibrationOf(cfg), r));
      REQUIRE(est.valid);
      // Quantisation (1 count ≈ 0.3 % of a quadrant) bounds P to ≈ 0.003, i.e. ≈ 0.2° of tilt.
      CHECK_THAT(est.tilt_rad, WithinAbs(tilt_deg * kDeg, 0.5 * kDeg));
      CHECK_THAT(AngleDiff(est.roll_rad, roll_deg * kDeg), WithinAbs(0.0, 2.0 * kDeg));
      CHECK_THAT(est.f.z(), WithinRel(3.0 * std::cos(tilt_deg * kDeg), 0.01));
    }
  }
}

TEST_CASE("paper sign convention for tilt and roll", "[haptics][response]") {
  double t = 0, r = 0;
  ToPaperConvention(0.3, kPi, &t, &r);  // a lean towards S: tilt −0.3 at β = 0 (Exp. 2 labels)
  CHECK_THAT(t, WithinAbs(-0.3, 1e-15));
  CHECK_THAT(r, WithinAbs(0.0, 1e-12));
  ToPaperConvention(0.3, kPi / 2, &t, &r);  // towards W
  CHECK_THAT(t, WithinAbs(0.3, 1e-15));
  CHECK_THAT(r, WithinAbs(kPi / 2, 1e-15));
  ToPaperConvention(0.3, -kPi / 2, &t, &r);  // towards E = negative tilt at β = π/2
  CHECK_THAT(t, WithinAbs(-0.3, 1e-15));
  CHECK_THAT(r, WithinAbs(kPi / 2, 1e-12));
  // The outward normal of a surface leaning north has a +x_T component and points into the pad.
  const Eigen::Vector3d n = SurfaceNormalInTip(0.2, 0.0);
  CHECK_THAT(n.norm(), WithinRel(1.0, 1e-15));
  CHECK(n.x() > 0.0);
  CHECK(n.z() < 0.0);
  CHECK_THAT(n.y(), WithinAbs(0.0, 1e-15));
}
