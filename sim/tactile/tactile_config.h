// Configuration of the simulated four-quadrant FSR fingertip (Interlink MicroJoystick / MicroNav 360 style,
// [F] §2–§3; docs/tactile_model.md). Every default names its source in
// sim/tactile/README.md: [PAPER] stated in the source, [DERIVED] computed from it, [DECISION] chosen here.
//
// Tip frame T (devices/fingertip_sensor.h): z = inward pad normal (out of the pad, towards the object),
// x = north (approach direction, towards the fingertip end), y = z × x = east. Quadrants N, S, E, W lie on
// +x, −x, +y, −y at the support radius from the pad centre.
//
// Contract: a config is plain data; ValidateOrThrow() rejects anything the model cannot run with, with a
// message naming the context, the field and what was expected. MakePresetConfig() returns a valid config.
#pragma once

#include <cstdint>
#include <string>

namespace tb::tactile {

enum class TactilePreset {
  kMicroJoystick,  // FSR quadrants under an actuator stick with a rubber cap: lever sense, ≈22° dead zone
  kMicroNav,       // bare MicroNav 360 under a silicone cap: cap sense, ~linear in tan(tilt) up to ≈22°
};

// "microjoystick" or "micronav" (case-insensitive). The name as written in config files.
const char* ToString(TactilePreset preset);
// Throws std::runtime_error "<where>: unknown tactile preset '<name>': expected one of microjoystick,
// micronav".
TactilePreset ParsePreset(const std::string& name, const std::string& where = "tactile.preset");

// How contact forces on the pad become four quadrant loads (see pad_mechanics.h for the equations).
struct PadMechanicsConfig {
  // Paper α = l1/l2 (dimensionless, eq. 7): each quadrant on the axis of a tangential force T gets ±α·T.
  double alpha = 0.497;
  // +1: a tangential force towards a quadrant loads that quadrant (cap on four FSRs, MicroNav);
  // −1: it loads the opposite quadrant (stick levering about its pivot, MicroJoystick).
  int sign_sense = +1;
  // Weight of contact offsets: 1 = rigid cap on four supports (an off-centre press loads the near
  // quadrant), 0 = paper assumption 3 (the force always enters at the tip centre). Dimensionless, [0, 1].
  double position_gain = 1.0;
  // r: distance of each quadrant's sensing point from the pad centre, m.
  double support_radius_m = 0.003;
  // Force-angle transfer φ → g(φ) for the tangential share (φ = angle of the resultant from the pad normal):
  // g = 0 for φ ≤ dead_zone; g = φ − dead_zone up to knee; beyond the knee g falls with post_knee_slope.
  double dead_zone_rad = 0.0;            // rad, [0, π/2)
  double knee_rad = 1.5707963267948966;  // rad, (dead_zone, π/2]; π/2 = no knee
  double post_knee_slope = 0.0;  // dimensionless, ≥ 0: g = (knee − dead) − slope·(φ − knee), floored at 0
  // Plausibility limits: inputs beyond them make the reading invalid.
  double max_contact_offset_m = 0.02;  // m, contact farther than this from the tip origin
  double max_force_n = 60.0;           // N, magnitude of the resultant contact force
};

// The FSR electrical chain of one quadrant: force → conductance → divider voltage → ADC counts.
struct FsrConfig {
  double break_force_n = 0.2;    // N per quadrant: no conduction below (the FSR switch-on force)
  double c0_sum_s = -3.9336e-6;  // S, intercept of the sum law ΣC = c0 + c1·F (per quadrant c0/4)
  double c1_s_per_n = 100.5e-6;  // S/N, slope of the sum law; per quadrant the same slope vs its own force
  double linear_limit_n = 2.0;   // N per quadrant where the linear law ends (8 N total under a normal press)
  // N per quadrant where the concave second-order branch reaches its maximum and the conductance saturates
  // (14 N total, the end of the tested range). The coefficient follows: see SecondOrderCoefficient().
  double saturation_force_n = 3.5;
  double vcc_v = 5.0;       // V, divider supply = ADC reference (ratiometric)
  double r_ref_ohm = 10e3;  // Ω, divider resistor to ground (FSR on the high side)
  int adc_bits = 10;        // ADC resolution; counts in [0, 2^bits − 1]
};

struct DynamicsConfig {
  double sample_rate_hz = 10.0;  // Hz, ADC sampling; readings are held between samples
  double lag_tau_s = 0.0007;     // s, first-order lag of each quadrant (10–90 % rise = 2.197·τ)
  // Creep: at constant load the conductance rises by creep_frac·min(1, f/creep_ref_force) with time
  // constant creep_tau. 0 disables it.
  double creep_frac = 0.0;         // dimensionless, ≥ 0
  double creep_tau_s = 20.0;       // s
  double creep_ref_force_n = 2.0;  // N per quadrant
  // Hysteresis: when unloading from a peak u_peak (u = min(1, f/creep_ref_force)) the conductance reads
  // higher by hysteresis_frac·(u_peak − u). The peak resets when the quadrant drops below break force.
  double hysteresis_frac = 0.0;  // dimensionless, ≥ 0
};

struct NoiseConfig {
  // Std of each normalised quadrant share Ŝ_i = G_i/ΣG under a centred press. Implemented as independent
  // multiplicative noise on each conductance with relative std share_noise_std·8/√3.
  double share_noise_std = 0.009;
  std::uint64_t noise_seed = 1;  // seed of the per-sample noise stream
  // Part-to-part variation, drawn once from part_seed: per-quadrant conductance gain ~ 1 + gain_spread·N(0,1)
  // and break force ~ break_force_n·(1 + break_spread·N(0,1)). Dimensionless relative stds.
  double gain_spread = 0.1;
  double break_spread = 0.1;
  std::uint64_t part_seed = 1;
};

struct TactileModelConfig {
  TactilePreset preset = TactilePreset::kMicroNav;  // informational once built; the fields below rule
  PadMechanicsConfig mechanics;
  FsrConfig fsr;
  DynamicsConfig dynamics;
  NoiseConfig noise;
};

// The preset's full configuration (mechanics chosen per device; electronics, noise and variation shared).
TactileModelConfig MakePresetConfig(TactilePreset preset);
TactileModelConfig MakePresetConfig(const std::string& preset_name, const std::string& where = "tactile.preset");

// Throws std::runtime_error "<where>: <field> = <value>: expected <what>" on the first bad field.
void ValidateOrThrow(const TactileModelConfig& config, const std::string& where = "TactileModelConfig");

// c2 (S/N², negative) of the per-quadrant branch C = c0/4 + c1·f + c2·(f − f_lin)² on (f_lin, f_sat]:
// zero value and slope mismatch at f_lin by construction; c2 = −c1 / (2·(f_sat − f_lin)) makes the slope
// reach 0 exactly at f_sat, so C is C¹ at both ends and monotone. 0 when f_sat == f_lin.
double SecondOrderCoefficient(const FsrConfig& fsr);

}  // namespace tb::tactile
