// Test helpers: drive the simulated fingertip like the paper's protocol (press, hold, read) and read the
// counts back through the host-side inverse.
#pragma once

#include <cmath>
#include <vector>

#include "algorithms/haptics/quadrant_readout.h"
#include "sim/tactile/tip_sensor_model.h"

namespace tb::testing {

// A noise-free nominal unit of the preset (no part variation).
inline tactile::TactileModelConfig QuietConfig(tactile::TactilePreset preset) {
  tactile::TactileModelConfig c = tactile::MakePresetConfig(preset);
  c.noise.share_noise_std = 0.0;
  c.noise.gain_spread = 0.0;
  c.noise.break_spread = 0.0;
  return c;
}

inline haptics::ReadoutConfig ReadoutOf(const tactile::TactileModelConfig& c) {
  return haptics::ReadoutConfig{c.fsr.vcc_v, c.fsr.r_ref_ohm, c.fsr.adc_bits};
}
inline haptics::SumCalibration NominalCalibrationOf(const tactile::TactileModelConfig& c) {
  return haptics::SumCalibration{c.fsr.c0_sum_s, c.fsr.c1_s_per_n};
}

// One centred contact whose force on the pad has magnitude F, angle tilt from the pad normal and lean
// direction roll (0 north, π/2 west): the force a frictionless surface with that tilt exerts on the pad.
inline tactile::PadContact TiltedPress(double force_n, double tilt_rad, double roll_rad) {
  return tactile::PadContact{0.0, 0.0, force_n * std::sin(tilt_rad) * std::cos(roll_rad),
                             -force_n * std::sin(tilt_rad) * std::sin(roll_rad), force_n * std::cos(tilt_rad)};
}

// Holds the contacts for hold_s at 2 ms steps (a simulation's rate) and returns the last reading.
inline QuadrantReading PressAndHold(tactile::TipSensorModel* model, const std::vector<tactile::PadContact>& cs,
                                    double hold_s = 1.0) {
  const double t0 = model->time();
  const int steps = static_cast<int>(std::lround(hold_s / 0.002));
  for (int i = 1; i <= steps; ++i) {
    model->Update(t0 + 0.002 * i, cs);
  }
  return model->Sample(model->time());
}

// Counts → per-quadrant forces with the host's readout and calibration.
inline haptics::Quad CountsToForces(const haptics::ReadoutConfig& rc, const haptics::SumCalibration& cal,
                                    const QuadrantReading& r) {
  return haptics::QuadrantForces(cal, haptics::CountsToConductance(rc, haptics::Quad{r.q[0], r.q[1], r.q[2], r.q[3]}));
}

}  // namespace tb::testing
