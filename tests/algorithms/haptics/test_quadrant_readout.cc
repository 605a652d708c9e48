// Host readout: counts → conductance → force, against closed forms, the paper's eq. 5 and the simulated
// chain.
#include <catch2/catch.hpp>
#include <cmath>

#include "algorithms/haptics/quadrant_readout.h"
#include "sim/tactile/fsr_chain.h"

using namespace tb::haptics;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("counts to conductance follows the divider formula", "[haptics][readout]") {
  const ReadoutConfig rc;
  const double v = 5.0 * 512.0 / 1023.0;
  CHECK_THAT(CountsToConductance(rc, 512.0), WithinRel(v / (10e3 * (5.0 - v)), 1e-12));
  CHECK(CountsToConductance(rc, 0.0) == 0.0);
  CHECK(CountsToConductance(rc, -3.0) == 0.0);
  CHECK(std::isnan(CountsToConductance(rc, std::nan(""))));
  CHECK(std::isfinite(CountsToConductance(rc, 1023.0)));
  CHECK(CountsToConductance(rc, 1023.0) > CountsToConductance(rc, 1022.0));
}

TEST_CASE("readout config validation names the field", "[haptics][readout]") {
  ReadoutConfig rc;
  rc.r_ref_ohm = 0.0;
  CHECK_THROWS_WITH(ValidateOrThrow(rc, "tips.yaml:readout"),
                    Contains("tips.yaml:readout") && Contains("r_ref_ohm") && Contains("expected"));
  rc = ReadoutConfig{};
  rc.adc_bits = 40;
  CHECK_THROWS_WITH(ValidateOrThrow(rc), Contains("adc_bits"));
}

TEST_CASE("the sum-law inverse matches the paper's printed eq. 5", "[haptics][readout]") {
  const SumCalibration cal;
  // Paper: F(c) = 0.0391384 + 9949.88·c. The algebraic inverse of eq. 4 agrees to < 0.01 % over 1–8 N.
  for (double sum : {1e-4, 4e-4, 8e-4}) {
    CHECK_THAT(cal.ForceFromSum(sum), WithinRel(0.0391384 + 9949.88 * sum, 1e-4));
  }
  CHECK_THAT(cal.SumFromForce(cal.ForceFromSum(3.3e-4)), WithinRel(3.3e-4, 1e-12));
}

TEST_CASE("simulated counts read back to the simulated conductance within quantisation", "[haptics][readout]") {
  const tb::tactile::FsrConfig fsr = tb::tactile::MakePresetConfig(tb::tactile::TactilePreset::kMicroNav).fsr;
  const ReadoutConfig rc{fsr.vcc_v, fsr.r_ref_ohm, fsr.adc_bits};
  const SumCalibration cal{fsr.c0_sum_s, fsr.c1_s_per_n};
  for (double f = 0.25; f <= 2.0; f += 0.05) {
    const double g_true = tb::tactile::QuadrantConductance(fsr, f, 1.0, 0.2);
    const double counts = tb::tactile::ForceToCounts(fsr, f, 1.0, 0.2);
    const double g = CountsToConductance(rc, counts);
    // Half a count of voltage, through dG/dV = Vcc / (R·(Vcc − V)²).
    const double v = tb::tactile::DividerVoltage(fsr, g_true);
    const double bound = 0.5 * (fsr.vcc_v / 1023.0) * fsr.vcc_v / (fsr.r_ref_ohm * std::pow(fsr.vcc_v - v, 2));
    CHECK_THAT(g, WithinAbs(g_true, 1.01 * bound));
    const Quad forces = QuadrantForces(cal, {g, g, g, g});
    CHECK_THAT(forces[0], WithinAbs(f, 1.01 * bound / fsr.c1_s_per_n));
    // With all four conducting, the per-quadrant forces add up to the sum law.
    CHECK_THAT(forces[0] * 4.0, WithinRel(cal.ForceFromSum(4.0 * g), 1e-12));
  }
  const Quad silent = QuadrantForces(cal, {0.0, 1e-4, 0.0, 2e-4});
  CHECK(silent[0] == 0.0);
  CHECK(silent[2] == 0.0);
}
