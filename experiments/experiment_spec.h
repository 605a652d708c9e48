// Stage 1 of the experiment stack (experiment_spec.h → experiment_run.h → experiment_report.h).
//
// A tactile experiment scenario (scenarios/tactile/*.yaml): which of the paper's experiments to run, on
// which scene, with which simulated sensor, and its protocol parameters. One flat struct: every kind reads
// the fields it needs and ignores the rest (each field says which kinds use it).
// Units in the YAML: millimetres, degrees, grams where the field name says so (…_mm, …_deg, …_g),
// otherwise SI. Here: SI (m, rad, kg, N, s).
//
// Contract: LoadExperimentSpec() throws std::runtime_error "<file>[:line]: <field>: <what was found>:
// expected <what>" for a missing file, bad YAML, an unknown key (with the closest known one), a wrong type
// or an out-of-range value. Relative paths (scene) are resolved against the YAML file's directory.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tb::experiments {

enum class ExperimentKind {
  kLinearisation,    // C.5: normal load steps on a scale to ~14 N and back; sum-conductance fit
  kTiltSweep,        // Exp. 2 / Exp. 3 (MicroJoystick): tilts (× rolls), N repeated touches each
  kForceInvariance,  // Exp. 1: tilts × stop forces, one touch each; within-group std of Ŝ
  kTiltRoll,         // Exp. 4 (MicroNav): tilts × rolls, P − P0, roll and tilt estimates
  kSoftness,         // D.1: closing on the compliant cup at several heights; force vs closing
  kWeight,           // D.2: lifting the cup with payloads; mean vertical quadrant difference vs mass
  kSensitivity,      // E.1: smallest detected load and the saturation load (weights on the pad)
};
const char* ToString(ExperimentKind kind);

// The simulated sensor (sim/tactile presets plus the overrides an experiment needs).
struct SensorSpec {
  std::string preset = "microjoystick";  // microjoystick | micronav
  bool nominal_part = false;             // part: nominal (no part-to-part spread) | drawn (from seed)
  std::uint64_t seed = 1;                // noise/part seed of the left tip (right = seed + 1)
  double share_noise_std = -1;           // < 0: the preset's (0.009)
  double dead_zone_rad = -1;             // < 0: the preset's
  double position_gain = -1;             // < 0: the preset's
  double creep_frac = 0.0;               // preset default 0 (off)
  double hysteresis_frac = 0.0;          // preset default 0 (off)
  double sample_rate_hz = -1;            // < 0: the preset's (10 Hz)
};

struct ExperimentSpec {
  std::string file;   // the YAML file it came from ("" if built in code)
  std::string name;   // experiment id (default: the file's stem)
  std::string title;  // free text for the report
  ExperimentKind kind = ExperimentKind::kTiltSweep;
  std::string scene;  // absolute path of the MJCF scene
  SensorSpec sensor;

  // Surface touches (tilt_sweep, force_invariance, tilt_roll).
  double surface_friction = 0.0;  // friction of the pad-plate pair (0: frictionless, condim 1)
  // The paper's convention ([F] §4.1): signed tilt α ∈ [−π/2, π/2] and roll β ∈ [0, π): the surface normal
  // leans by |α| towards β (0 = N, π/2 = W) if α > 0, towards β + π if α < 0 (Exp. 2: α < 0, β = 0 = S).
  std::vector<double> tilts_rad;
  std::vector<double> rolls_rad{0.0};
  int touches = 10;                            // per (tilt, roll), or per (tilt, stop force)
  std::vector<double> stop_forces_n;           // force_invariance: the stop thresholds; else stop_force_n
  double stop_force_n = 1.0;                   // N, calibrated force estimate that stops the approach
  double approach_speed = 0.0015;              // m/s along the sensor axis
  double standoff = 0.002;                     // m, pad-to-surface gap at the start of each touch
  double hold_s = 1.0;                         // s, hold after the stop; the measurement is the last sample
  double stop_latency_s = 0.0;                 // s the motion goes on after the threshold is seen (reaction time)
  std::vector<double> variant_dead_zones_rad;  // extra runs with these sensor dead zones (tilt_sweep)
  std::vector<double> variant_frictions;       // … and these pair frictions (same length)

  // Linearisation.
  double max_load_n = 14.0;   // N
  int steps_per_branch = 78;  // loading steps (the same number unloading): 156 measurements
  double settle_s = 0.3;      // s per step

  // Cup experiments (softness, weight).
  std::vector<double> heights;    // m, grasp heights above the cup bottom (softness)
  double start_opening = 0.061;   // m, jaw opening at the start of the close
  double close_speed = 0.004;     // m/s, width rate (per jaw: half)
  double grip_force_n = 3.0;      // N per jaw: the stop force (softness) / holding force (weight)
  std::vector<double> masses_kg;  // payloads (weight)
  double grasp_height = 0.05;     // m above the cup bottom (weight)
  double lift = 0.05;             // m (weight)

  // Sensitivity: masses put on the pad.
  std::vector<double> loads_kg;
};

ExperimentSpec LoadExperimentSpec(const std::string& yaml_path);

}  // namespace tb::experiments
