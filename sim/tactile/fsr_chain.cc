#include "sim/tactile/fsr_chain.h"

#include <algorithm>
#include <cmath>

namespace tb::tactile {

FsrPart NominalPart(const FsrConfig& fsr) {
  FsrPart p;
  p.break_force_n.fill(fsr.break_force_n);
  return p;
}

FsrPart DrawPart(const FsrConfig& fsr, const NoiseConfig& noise) {
  NormalRng rng(noise.part_seed);
  FsrPart p;
  for (int i = 0; i < 4; ++i) {
    p.gain[i] = std::max(0.2, 1.0 + noise.gain_spread * rng());
    p.break_force_n[i] = fsr.break_force_n * std::max(0.1, 1.0 + noise.break_spread * rng());
  }
  return p;
}

double QuadrantConductance(const FsrConfig& fsr, double force_n, double gain, double break_force_n) {
  if (!(force_n >= break_force_n) || force_n <= 0.0) {
    return 0.0;
  }
  const double f = std::min(force_n, fsr.saturation_force_n);
  double c = 0.25 * fsr.c0_sum_s + fsr.c1_s_per_n * f;
  if (f > fsr.linear_limit_n) {
    const double d = f - fsr.linear_limit_n;
    c += SecondOrderCoefficient(fsr) * d * d;
  }
  c *= gain;
  return c > 0.0 ? c : 0.0;
}

double DividerVoltage(const FsrConfig& fsr, double conductance_s) {
  if (!(conductance_s > 0.0)) {
    return 0.0;
  }
  const double gr = conductance_s * fsr.r_ref_ohm;
  return fsr.vcc_v * gr / (1.0 + gr);
}

double VoltageToCounts(const FsrConfig& fsr, double voltage_v) {
  const double full = std::ldexp(1.0, fsr.adc_bits) - 1.0;
  if (!(voltage_v > 0.0)) {
    return 0.0;
  }
  const double counts = std::round(voltage_v / fsr.vcc_v * full);
  return std::min(counts, full);
}

double ForceToCounts(const FsrConfig& fsr, double force_n, double gain, double break_force_n) {
  return VoltageToCounts(fsr, DividerVoltage(fsr, QuadrantConductance(fsr, force_n, gain, break_force_n)));
}

double NormalRng::Uniform01() {
  // 53 random bits, shifted by half a step so the result is never 0 or 1.
  return (static_cast<double>(engine_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double NormalRng::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(Uniform01()));
  const double theta = 6.283185307179586 * Uniform01();
  spare_ = r * std::sin(theta);
  has_spare_ = true;
  return r * std::cos(theta);
}

}  // namespace tb::tactile
