// Calibration as the paper did it ([F] §3.3): 156 load steps 0 → 14 N → 0 on the simulated tip,
// least-squares fit of the conductance sum on the loading branch ≤ 8 N.
#include <catch2/catch.hpp>
#include <cmath>

#include "algorithms/haptics/calibration.h"
#include "tests/algorithms/haptics/tactile_test_util.h"

using namespace tb::haptics;
using namespace tb::testing;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using tb::tactile::TactileModelConfig;
using tb::tactile::TactilePreset;

namespace {

// 78 steps up to 14 N and 78 back down (156 measurements), each held 0.3 s, read at the end of the hold.
std::vector<CalibrationSample> RunProtocol(const TactileModelConfig& cfg) {
  tb::tactile::TipSensorModel m(cfg);
  const ReadoutConfig rc = ReadoutOf(cfg);
  std::vector<CalibrationSample> out;
  auto step = [&](double load) {
    const tb::QuadrantReading r = PressAndHold(&m, {tb::tactile::PadContact{0, 0, 0, 0, load}}, 0.3);
    REQUIRE(r.valid);
    out.push_back({load, CountsToConductance(rc, Quad{r.q[0], r.q[1], r.q[2], r.q[3]})});
  };
  for (int i = 1; i <= 78; ++i) {
    step(14.0 * i / 78.0);
  }
  for (int i = 77; i >= 0; --i) {
    step(14.0 * i / 78.0);
  }
  return out;
}

double Sum(const Quad& g) { return g[0] + g[1] + g[2] + g[3]; }

}  // namespace

TEST_CASE("the fit recovers 100.5 uS/N from noisy load steps", "[haptics][calibration]") {
  TactileModelConfig cfg = tb::tactile::MakePresetConfig(TactilePreset::kMicroJoystick);
  cfg.noise.gain_spread = 0.0;
  cfg.noise.break_spread = 0.0;  // noise stays on: share std 0.009
  const std::vector<CalibrationSample> samples = RunProtocol(cfg);
  REQUIRE(samples.size() == 156);
  const CalibrationFit fit = FitSumCalibration(samples);
  // Loading samples in (0.8 N, 8 N]: i = 5..44 of 78 → 40 used.
  CHECK(fit.n_used == 40);
  // Slope std ≈ σ(ΣC)/√Sxx ≈ 8 µS / 13 N ≈ 0.6 %: a 3 % band is 5σ.
  CHECK_THAT(fit.cal.c1_s_per_n, WithinRel(100.5e-6, 0.03));
  // Intercept std ≈ 3 µS (same noise, lever x̄ ≈ 4.5 N): 4σ band around the paper's −3.93 µS.
  CHECK_THAT(fit.cal.c0_s, WithinAbs(-3.9336e-6, 12e-6));
  CHECK_THAT(fit.inverse_gain_n_per_s(), WithinRel(9949.88, 0.03));  // paper eq. 5
  CHECK(fit.rms_residual_s < 0.05 * 400e-6);

  // Second-order shape over the full range: at 14 N the sum lies below the extrapolated line.
  double at14 = 0.0;
  for (const CalibrationSample& s : samples) {
    if (std::abs(s.load_n - 14.0) < 1e-9) {
      at14 = Sum(s.conductance_s);
    }
  }
  CHECK(at14 < 0.9 * fit.cal.SumFromForce(14.0));
}

TEST_CASE("a drawn part calibrates to its own mean gain", "[haptics][calibration]") {
  TactileModelConfig cfg = tb::tactile::MakePresetConfig(TactilePreset::kMicroNav);
  cfg.noise.part_seed = 5;
  cfg.noise.noise_seed = 8;
  const tb::tactile::TipSensorModel unit(cfg);
  double mean_gain = 0.0;
  for (double g : unit.part().gain) {
    mean_gain += 0.25 * g;
  }
  // Four quadrants of gains g_i under F/4 each: ΣC = mean(g)·(c0 + c1·F), whatever the break forces.
  const CalibrationFit fit = FitSumCalibration(RunProtocol(cfg));
  CHECK_THAT(fit.cal.c1_s_per_n, WithinRel(mean_gain * 100.5e-6, 0.03));
  CHECK(std::abs(mean_gain - 1.0) > 0.005);  // the check above is not just the nominal value
}

TEST_CASE("hysteresis: unloading reads above loading, the loading-only fit ignores it", "[haptics][calibration]") {
  TactileModelConfig cfg = QuietConfig(TactilePreset::kMicroNav);
  cfg.dynamics.hysteresis_frac = 0.2;
  const std::vector<CalibrationSample> samples = RunProtocol(cfg);
  const CalibrationFit fit = FitSumCalibration(samples);
  // Noise-free and below 8 N the loading branch is the paper's line up to quantisation.
  CHECK_THAT(fit.cal.c1_s_per_n, WithinRel(100.5e-6, 0.005));
  CHECK_THAT(fit.cal.c0_s, WithinAbs(-3.9336e-6, 0.5e-6));
  int n_down = 0;
  for (size_t i = 78; i < samples.size(); ++i) {
    const CalibrationSample& s = samples[i];
    if (s.load_n > 8.0 || s.load_n < 1.0) {
      continue;
    }
    CHECK(Sum(s.conductance_s) > fit.cal.SumFromForce(s.load_n));
    ++n_down;
  }
  CHECK(n_down > 30);
  // Fitting both branches instead shifts the line up: the unloading points bias it.
  CalibrationFitOptions both;
  both.loading_branch_only = false;
  CHECK(FitSumCalibration(samples, both).cal.SumFromForce(4.0) > fit.cal.SumFromForce(4.0));
}

TEST_CASE("calibration input errors are explicit", "[haptics][calibration]") {
  std::vector<CalibrationSample> few = {{1.0, {1e-5, 1e-5, 1e-5, 1e-5}}};
  CHECK_THROWS_WITH(FitSumCalibration(few), Contains("1 usable samples") && Contains("expected at least 2"));
  std::vector<CalibrationSample> bad = {{1.0, {1e-5, 1e-5, 1e-5, 1e-5}}, {std::nan(""), {0, 0, 0, 0}}};
  CHECK_THROWS_WITH(FitSumCalibration(bad), Contains("sample 1 is not finite"));
  CHECK_THROWS_WITH(ZeroDirection({}), Contains("at least one normal touch"));
  CHECK(ZeroDirection({Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(0.3, 0.0)}).isApprox(Eigen::Vector2d(0.2, -0.1)));
}
