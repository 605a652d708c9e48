// Config validation and presets of the fingertip model: every bad field names itself and what was expected.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "sim/tactile/tactile_config.h"
#include "sim/tactile/tip_sensor_model.h"

using namespace tb::tactile;
using Catch::Matchers::Contains;

namespace {

// Runs ValidateOrThrow and returns the message ("" if it did not throw).
std::string ValidationMessage(const TactileModelConfig& c) {
  try {
    ValidateOrThrow(c, "scenario.yaml:tactile");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("both presets are valid and differ in their mechanics", "[tactile][config]") {
  const TactileModelConfig joy = MakePresetConfig(TactilePreset::kMicroJoystick);
  const TactileModelConfig nav = MakePresetConfig(TactilePreset::kMicroNav);
  CHECK(ValidationMessage(joy).empty());
  CHECK(ValidationMessage(nav).empty());
  // Spec C.7 / E.5: the stick reads in the opposite sense to the cap; only the stick has a dead zone.
  CHECK(joy.mechanics.sign_sense == -nav.mechanics.sign_sense);
  CHECK(joy.mechanics.dead_zone_rad > 0.3);
  CHECK(nav.mechanics.dead_zone_rad == 0.0);
  // Electronics as in the paper: 0.2 N break per quadrant for the stick (§3.3), 5 g total for the cap
  // (§2.2), 100.5 µS/N, 0–5 V, 10 Hz.
  CHECK(joy.fsr.break_force_n == 0.2);
  CHECK_THAT(4.0 * nav.fsr.break_force_n, Catch::Matchers::WithinRel(0.005 * 9.81, 0.02));
  CHECK(nav.fsr.c1_s_per_n == 100.5e-6);
  CHECK(nav.fsr.vcc_v == 5.0);
  CHECK(nav.dynamics.sample_rate_hz == 10.0);
  // The default lag meets the < 20 ms rise-time requirement (10–90 % rise of a first-order lag = τ·ln 9).
  CHECK(nav.dynamics.lag_tau_s * std::log(9.0) < 0.020);
}

TEST_CASE("preset names parse case-insensitively and unknown names fail clearly", "[tactile][config]") {
  CHECK(ParsePreset("MicroJoystick") == TactilePreset::kMicroJoystick);
  CHECK(ParsePreset("micronav") == TactilePreset::kMicroNav);
  CHECK(std::string(ToString(ParsePreset(ToString(TactilePreset::kMicroNav)))) == "micronav");
  CHECK_THROWS_WITH(MakePresetConfig("microstick", "cell.yaml:tips.left.preset"),
                    Contains("cell.yaml:tips.left.preset") && Contains("'microstick'") &&
                        Contains("expected one of microjoystick, micronav"));
}

TEST_CASE("invalid fields are rejected with the field name and the expectation", "[tactile][config]") {
  TactileModelConfig c = MakePresetConfig(TactilePreset::kMicroNav);

  SECTION("negative alpha") {
    c.mechanics.alpha = -0.5;
    const std::string msg = ValidationMessage(c);
    CHECK_THAT(msg, Contains("scenario.yaml:tactile") && Contains("mechanics.alpha") && Contains("-0.5") &&
                        Contains("expected"));
  }
  SECTION("zero sample rate") {
    c.dynamics.sample_rate_hz = 0.0;
    CHECK_THAT(ValidationMessage(c), Contains("dynamics.sample_rate_hz") && Contains("Hz"));
  }
  SECTION("NaN support radius") {
    c.mechanics.support_radius_m = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(ValidationMessage(c), Contains("mechanics.support_radius_m"));
  }
  SECTION("sign sense other than +-1") {
    c.mechanics.sign_sense = 0;
    CHECK_THAT(ValidationMessage(c), Contains("mechanics.sign_sense"));
  }
  SECTION("knee not beyond the dead zone") {
    c.mechanics.dead_zone_rad = 0.4;
    c.mechanics.knee_rad = 0.3;
    CHECK_THAT(ValidationMessage(c), Contains("mechanics.knee_rad"));
  }
  SECTION("zero ADC bits") {
    c.fsr.adc_bits = 0;
    CHECK_THAT(ValidationMessage(c), Contains("fsr.adc_bits"));
  }
  SECTION("linear limit below the break force") {
    c.fsr.linear_limit_n = 0.5 * c.fsr.break_force_n;
    CHECK_THAT(ValidationMessage(c), Contains("fsr.linear_limit_n"));
  }
  SECTION("negative lag") {
    c.dynamics.lag_tau_s = -1e-3;
    CHECK_THAT(ValidationMessage(c), Contains("dynamics.lag_tau_s"));
  }
  SECTION("noise std out of range") {
    c.noise.share_noise_std = -0.01;
    CHECK_THAT(ValidationMessage(c), Contains("noise.share_noise_std"));
  }
  SECTION("the model constructor validates too") {
    c.dynamics.sample_rate_hz = 0.0;
    CHECK_THROWS_WITH(TipSensorModel(c), Contains("TipSensorModel config") && Contains("dynamics.sample_rate_hz"));
  }
}
