// The paper's surface-normal experiments replayed on the simulated tips (docs/tactile_model.md):
// press along the tip axis onto a frictionless plate of known tilt, hold 1 s, read the last sample,
// convert with the host readout, compute P. 10 touches per tilt (Exp. 2), 6 per tilt/roll (Exp. 4).
//
// The model's α and dead zone were fitted to these tables (README): these tests check that the whole chain
// (mechanics, break force, FSR law, divider, ADC, noise, host inverse) reproduces the published shape,
// not an independent validation of the device.
#include <catch2/catch.hpp>
#include <cmath>

#include "algorithms/haptics/tip_response.h"
#include "tests/algorithms/haptics/tactile_test_util.h"

using namespace tb::haptics;
using namespace tb::testing;
using Catch::Matchers::WithinAbs;
using tb::tactile::TactileModelConfig;
using tb::tactile::TactilePreset;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Mean P over `touches` presses of force_n on a plate leaning at tilt towards roll, each from rest, with
// the noise stream running on between touches (one unit, nominal part).
Eigen::Vector2d MeanP(const TactileModelConfig& cfg, double tilt, double roll, int touches, double force_n) {
  tb::tactile::TipSensorModel m(cfg);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < touches; ++k) {
    const tb::QuadrantReading r = PressAndHold(&m, {TiltedPress(force_n, tilt, roll)}, 1.0);
    REQUIRE(r.valid);
    sum += DirectionVector(CountsToForces(ReadoutOf(cfg), NominalCalibrationOf(cfg), r));
    PressAndHold(&m, {}, 0.5);  // retract
  }
  return sum / touches;
}

TactileModelConfig NoisyNominal(TactilePreset preset) {
  TactileModelConfig cfg = tb::tactile::MakePresetConfig(preset);
  cfg.noise.gain_spread = 0.0;
  cfg.noise.break_spread = 0.0;
  return cfg;  // share noise 0.009 stays on
}

}  // namespace

TEST_CASE("MicroJoystick tilt sweep: dead zone then rise, as in Table 3", "[haptics][tiltsweep]") {
  // Exp. 2, β = 0, tilt towards S in steps of π/16; paper mean N − S per tilt (Table 3).
  const double paper[5] = {-0.056, 0.04, 0.098, 0.417, 0.702};
  // Tolerance from the paper's own spread: the two MicroJoystick experiments disagree at the same tilts by
  // up to 0.074 (33.75°: 0.417 in Exp. 2 vs 0.343 in Exp. 3), and a Table 3 mean has std up to 0.028;
  // 0.074 + 0.028 ≈ 0.10.
  const double tol = 0.10;
  const TactileModelConfig cfg = NoisyNominal(TactilePreset::kMicroJoystick);
  double p_ns[5];
  for (int i = 0; i < 5; ++i) {
    // A lean towards S is roll π. 3 N keeps the lightly loaded quadrants above the 0.2 N break at 45°.
    const Eigen::Vector2d p = MeanP(cfg, i * 11.25 * kDeg, kPi, 10, 3.0);
    p_ns[i] = p.x();
    INFO("tilt " << i * 11.25 << " deg: model N-S " << p.x() << ", paper " << paper[i]);
    CHECK_THAT(p.x(), WithinAbs(paper[i], tol));
    CHECK_THAT(p.y(), WithinAbs(0.0, 0.05));  // no cross-axis leakage in the model (see README gaps)
  }
  // Shape: flat (|N−S| < 0.1) through 22.5°, then rising steeply, ≈0.7 at 45°.
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(p_ns[i]) < 0.1);
  }
  CHECK(p_ns[3] > p_ns[2] + 0.2);
  CHECK(p_ns[4] > p_ns[3] + 0.2);
}

TEST_CASE("MicroNav: linear response to 22.5 deg then falling, as in Table 7", "[haptics][tiltsweep]") {
  // Exp. 4, β = 0, tilt towards N in π/32 steps; paper N − S minus P0 = 0.106 (Table 7).
  const double paper[6] = {0.2 - 0.106, 0.35 - 0.106, 0.439 - 0.106, 0.495 - 0.106, 0.478 - 0.106, 0.417 - 0.106};
  // Tolerance: the paper's per-touch std reaches 0.044 here, and the four rolls' |ΔP| at one tilt spread by
  // up to 0.05 (11.25°: 0.227–0.269; 22.5°: 0.314–0.389) while the model has a single k: 0.07.
  const TactileModelConfig cfg = NoisyNominal(TactilePreset::kMicroNav);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector2d p = MeanP(cfg, (i + 1) * kPi / 32.0, 0.0, 6, 3.0);
    INFO("tilt " << (i + 1) * 5.625 << " deg: model N-S " << p.x() << ", paper " << paper[i]);
    CHECK_THAT(p.x(), WithinAbs(paper[i], 0.07));
  }
}

TEST_CASE("MicroNav: roll is recoverable below 22 deg", "[haptics][tiltsweep]") {
  const TactileModelConfig cfg = NoisyNominal(TactilePreset::kMicroNav);
  const TipResponseModel host = TipResponseModel::MicroNav();
  for (double roll_deg : {0.0, 30.0, 60.0, 90.0}) {
    for (double tilt_deg : {11.25, 16.875, 22.0}) {
      const Eigen::Vector2d p = MeanP(cfg, tilt_deg * kDeg, roll_deg * kDeg, 6, 3.0);
      // Build quadrant forces with that mean P (sum 1) and invert.
      const Quad q{0.25 + p.x() / 2, 0.25 - p.x() / 2, 0.25 + p.y() / 2, 0.25 - p.y() / 2};
      const TipForceEstimate est = EstimateTipForce(host, q);
      REQUIRE(est.valid);
      // Noise: per-touch P std ≈ 0.013, mean of 6 ≈ 0.005 → ≤ 1.5° of roll at |P| ≥ 0.2; bands are 3σ+.
      INFO("roll " << roll_deg << " tilt " << tilt_deg);
      CHECK_THAT(std::remainder(est.roll_rad - roll_deg * kDeg, 2 * kPi), WithinAbs(0.0, 5.0 * kDeg));
      CHECK_THAT(est.tilt_rad, WithinAbs(tilt_deg * kDeg, 1.5 * kDeg));
    }
  }
}
