#include "sim/tactile/tactile_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tb::tactile {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string Lower(const std::string& s) {
  std::string out = s;
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

[[noreturn]] void Fail(const std::string& where, const std::string& field, double value, const std::string& expected) {
  std::ostringstream os;
  os << where << ": " << field << " = " << value << ": expected " << expected;
  throw std::runtime_error(os.str());
}

// Checks lo <op> value <op> hi with inclusive/exclusive ends; NaN always fails.
void CheckRange(const std::string& where, const std::string& field, double value, double lo, bool lo_incl, double hi,
                bool hi_incl, const std::string& expected) {
  const bool lo_ok = lo_incl ? value >= lo : value > lo;
  const bool hi_ok = hi_incl ? value <= hi : value < hi;
  if (!std::isfinite(value) || !lo_ok || !hi_ok) {
    Fail(where, field, value, expected);
  }
}

constexpr double kInf = 1e300;

}  // namespace

const char* ToString(TactilePreset preset) {
  switch (preset) {
    case TactilePreset::kMicroJoystick:
      return "microjoystick";
    case TactilePreset::kMicroNav:
      return "micronav";
  }
  return "unknown";
}

TactilePreset ParsePreset(const std::string& name, const std::string& where) {
  const std::string key = Lower(name);
  if (key == "microjoystick") {
    return TactilePreset::kMicroJoystick;
  }
  if (key == "micronav") {
    return TactilePreset::kMicroNav;
  }
  throw std::runtime_error(where + ": unknown tactile preset '" + name + "': expected one of microjoystick, micronav");
}

TactileModelConfig MakePresetConfig(TactilePreset preset) {
  TactileModelConfig c;
  c.preset = preset;
  switch (preset) {
    case TactilePreset::kMicroJoystick:
      // Stick: force enters at the stick tip (paper assumption 3), lever sense, dead zone then
      // P ≈ 2α·tan(φ − 22°): α = 0.835 is the least-squares fit of Tables 3 and 4 (β = 0) with the dead
      // zone fixed at the paper's ≈22°.
      c.mechanics.alpha = 0.835;
      c.mechanics.sign_sense = -1;
      c.mechanics.position_gain = 0.0;
      c.mechanics.dead_zone_rad = 22.0 * kDeg;
      c.mechanics.knee_rad = kPi / 2.0;
      c.mechanics.post_knee_slope = 0.0;
      break;
    case TactilePreset::kMicroNav:
      // Cap on four FSRs: rigid-cap statics, cap sense, |ΔP| ≈ 0.993·tan(tilt) up to 22.5°
      // (docs/tactile_model.md §Sensor model), falling to 0.8 of the peak at 33.75° (Table 7, β = 0: 0.389 →
      // 0.311) → slope 0.37 past the knee.
      c.mechanics.alpha = 0.497;
      c.mechanics.sign_sense = +1;
      c.mechanics.position_gain = 1.0;
      c.mechanics.dead_zone_rad = 0.0;
      c.mechanics.knee_rad = 22.5 * kDeg;
      c.mechanics.post_knee_slope = 0.37;
      // "Down to the force equivalent of 5 g" with a spherical silicone cap (§2.2): 0.049 N over four
      // quadrants. The 0.2 N break was measured on the MicroJoystick (§3.3).
      c.fsr.break_force_n = 0.0125;
      break;
  }
  return c;
}

TactileModelConfig MakePresetConfig(const std::string& preset_name, const std::string& where) {
  return MakePresetConfig(ParsePreset(preset_name, where));
}

double SecondOrderCoefficient(const FsrConfig& fsr) {
  const double span = fsr.saturation_force_n - fsr.linear_limit_n;
  if (span <= 0.0) {
    return 0.0;
  }
  return -fsr.c1_s_per_n / (2.0 * span);
}

void ValidateOrThrow(const TactileModelConfig& config, const std::string& where) {
  const PadMechanicsConfig& m = config.mechanics;
  CheckRange(where, "mechanics.alpha", m.alpha, 0.0, true, 100.0, true,
             "a finite lever ratio l1/l2 >= 0 (dimensionless, at most 100)");
  if (m.sign_sense != 1 && m.sign_sense != -1) {
    Fail(where, "mechanics.sign_sense", m.sign_sense, "+1 (cap) or -1 (stick lever)");
  }
  CheckRange(where, "mechanics.position_gain", m.position_gain, 0.0, true, 1.0, true, "a weight in [0, 1]");
  CheckRange(where, "mechanics.support_radius_m", m.support_radius_m, 0.0, false, 0.1, true, "a radius in (0, 0.1] m");
  CheckRange(where, "mechanics.dead_zone_rad", m.dead_zone_rad, 0.0, true, kPi / 2.0, false,
             "an angle in [0, pi/2) rad");
  CheckRange(where, "mechanics.knee_rad", m.knee_rad, m.dead_zone_rad, false, kPi / 2.0, true,
             "an angle in (dead_zone_rad, pi/2] rad");
  CheckRange(where, "mechanics.post_knee_slope", m.post_knee_slope, 0.0, true, kInf, false, "a finite slope >= 0");
  CheckRange(where, "mechanics.max_contact_offset_m", m.max_contact_offset_m, 0.0, false, kInf, false,
             "a finite distance > 0 m");
  CheckRange(where, "mechanics.max_force_n", m.max_force_n, 0.0, false, kInf, false, "a finite force > 0 N");

  const FsrConfig& f = config.fsr;
  CheckRange(where, "fsr.break_force_n", f.break_force_n, 0.0, true, kInf, false, "a finite force >= 0 N");
  CheckRange(where, "fsr.c0_sum_s", f.c0_sum_s, -kInf, false, kInf, false, "a finite conductance in S");
  CheckRange(where, "fsr.c1_s_per_n", f.c1_s_per_n, 0.0, false, kInf, false, "a finite slope > 0 S/N");
  CheckRange(where, "fsr.linear_limit_n", f.linear_limit_n, f.break_force_n, false, kInf, false,
             "a finite force > fsr.break_force_n (N per quadrant)");
  CheckRange(where, "fsr.saturation_force_n", f.saturation_force_n, f.linear_limit_n, true, kInf, false,
             "a finite force >= fsr.linear_limit_n (N per quadrant)");
  // The linear law must be positive at the break force, or the quadrant would switch on at zero.
  if (f.c0_sum_s / 4.0 + f.c1_s_per_n * std::max(f.break_force_n, 1e-9) <= 0.0) {
    Fail(where, "fsr.c0_sum_s", f.c0_sum_s, "an intercept with c0/4 + c1*break_force > 0 S");
  }
  CheckRange(where, "fsr.vcc_v", f.vcc_v, 0.0, false, kInf, false, "a finite supply > 0 V");
  CheckRange(where, "fsr.r_ref_ohm", f.r_ref_ohm, 0.0, false, kInf, false, "a finite resistance > 0 Ohm");
  if (f.adc_bits < 1 || f.adc_bits > 24) {
    Fail(where, "fsr.adc_bits", f.adc_bits, "an integer in [1, 24]");
  }

  const DynamicsConfig& d = config.dynamics;
  CheckRange(where, "dynamics.sample_rate_hz", d.sample_rate_hz, 0.0, false, 1e6, true, "a rate in (0, 1e6] Hz");
  CheckRange(where, "dynamics.lag_tau_s", d.lag_tau_s, 0.0, true, kInf, false, "a finite time >= 0 s");
  CheckRange(where, "dynamics.creep_frac", d.creep_frac, 0.0, true, 10.0, true, "a fraction in [0, 10]");
  CheckRange(where, "dynamics.creep_tau_s", d.creep_tau_s, 0.0, false, kInf, false, "a finite time > 0 s");
  CheckRange(where, "dynamics.creep_ref_force_n", d.creep_ref_force_n, 0.0, false, kInf, false, "a finite force > 0 N");
  CheckRange(where, "dynamics.hysteresis_frac", d.hysteresis_frac, 0.0, true, 10.0, true, "a fraction in [0, 10]");

  const NoiseConfig& n = config.noise;
  CheckRange(where, "noise.share_noise_std", n.share_noise_std, 0.0, true, 0.2, true,
             "a std in [0, 0.2] of the normalised quadrant share");
  CheckRange(where, "noise.gain_spread", n.gain_spread, 0.0, true, 0.5, true, "a relative std in [0, 0.5]");
  CheckRange(where, "noise.break_spread", n.break_spread, 0.0, true, 0.5, true, "a relative std in [0, 0.5]");
}

}  // namespace tb::tactile
