#include "algorithms/haptics/quadrant_readout.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tb::haptics {

void ValidateOrThrow(const ReadoutConfig& config, const std::string& where) {
  auto fail = [&](const char* field, double value, const char* expected) {
    std::ostringstream os;
    os << where << ": " << field << " = " << value << ": expected " << expected;
    throw std::runtime_error(os.str());
  };
  if (!(std::isfinite(config.vcc_v) && config.vcc_v > 0.0)) {
    fail("vcc_v", config.vcc_v, "a finite supply > 0 V");
  }
  if (!(std::isfinite(config.r_ref_ohm) && config.r_ref_ohm > 0.0)) {
    fail("r_ref_ohm", config.r_ref_ohm, "a finite resistance > 0 Ohm");
  }
  if (config.adc_bits < 1 || config.adc_bits > 24) {
    fail("adc_bits", config.adc_bits, "an integer in [1, 24]");
  }
}

double CountsToConductance(const ReadoutConfig& config, double counts) {
  if (!std::isfinite(counts)) {
    return std::nan("");
  }
  if (counts <= 0.0) {
    return 0.0;
  }
  const double full = std::ldexp(1.0, config.adc_bits) - 1.0;
  const double c = counts >= full ? full - 0.5 : counts;
  const double v = config.vcc_v * c / full;
  return v / (config.r_ref_ohm * (config.vcc_v - v));
}

Quad CountsToConductance(const ReadoutConfig& config, const Quad& counts) {
  Quad g{};
  for (int i = 0; i < 4; ++i) {
    g[i] = CountsToConductance(config, counts[i]);
  }
  return g;
}

Quad QuadrantForces(const SumCalibration& cal, const Quad& conductance_s) {
  Quad f{};
  for (int i = 0; i < 4; ++i) {
    const double g = conductance_s[i];
    f[i] = g > 0.0 ? (g - 0.25 * cal.c0_s) / cal.c1_s_per_n : (std::isnan(g) ? g : 0.0);
  }
  return f;
}

}  // namespace tb::haptics
