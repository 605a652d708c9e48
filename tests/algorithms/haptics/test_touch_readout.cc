// FSR counts as newtons for guards and verdicts (algorithms/haptics/touch_readout.h), against the
// divider and sum-law formulas written out here, and through MoveLinear's touch guard semantics.
#include <catch2/catch.hpp>

#include <cmath>

#include "algorithms/haptics/touch_readout.h"

namespace tb::haptics {
namespace {

// Counts an ideal 10-bit divider reads for conductance G: V = Vcc·G·R/(1 + G·R).
double CountsFor(double g_s, const ReadoutConfig& c = {}) {
  const double v = c.vcc_v * g_s * c.r_ref_ohm / (1.0 + g_s * c.r_ref_ohm);
  return std::round(v / c.vcc_v * ((1 << c.adc_bits) - 1));
}

QuadrantReading Press(double force_n, const SumCalibration& cal = {}) {
  // A centred press: each quadrant carries a quarter, G_i = c0/4 + c1·F/4 (the sum law per quadrant).
  const double g = cal.c0_s / 4 + cal.c1_s_per_n * force_n / 4;
  QuadrantReading r;
  for (double& q : r.q) q = CountsFor(g);
  return r;
}

}  // namespace

TEST_CASE("FSR counts read back as the pressing force in newtons", "[haptics][touch]") {
  const FsrTouchReadout readout;
  for (double f : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    INFO(f << " N");
    // One count of a 10-bit ADC near these conductances is a few per cent of the force.
    CHECK_THAT(readout.TipNewtons(Press(f), 0), Catch::Matchers::WithinRel(f, 0.06));
  }
  // No conducting quadrant: no touch (not the calibration's 0.04 N offset).
  CHECK(readout.TipNewtons(QuadrantReading{}, 0) == 0.0);
  // The device layer's helper: without a readout the quadrant sum is taken as newtons.
  QuadrantReading n;
  n.q = {0.1, 0.2, 0.3, 0.4};
  CHECK(TipNewtons(n, 0, nullptr) == Approx(1.0));
  CHECK(TipNewtons(Press(2.0), 0, &readout) == Approx(readout.TipNewtons(Press(2.0), 0)));
  // Raw counts are not newtons: a 2 N press reads hundreds of counts.
  CHECK(Press(2.0).sum() > 100.0);
}

TEST_CASE("per-tip calibrations and bad configurations", "[haptics][touch]") {
  SumCalibration stiff;
  stiff.c1_s_per_n = 2 * SumCalibration{}.c1_s_per_n;
  const FsrTouchReadout two(ReadoutConfig{}, {SumCalibration{}, stiff});
  // The same counts read half the force on the stiffer tip 1.
  const QuadrantReading r = Press(4.0);
  CHECK(two.TipNewtons(r, 1) == Approx(0.5 * two.TipNewtons(r, 0)).epsilon(0.03));
  CHECK(two.TipNewtons(r, 7) == two.TipNewtons(r, 1));  // beyond the list: the last one
  CHECK_THROWS_WITH(FsrTouchReadout(ReadoutConfig{}, {}), Catch::Matchers::Contains("calibrations"));
  ReadoutConfig bad;
  bad.adc_bits = 0;
  CHECK_THROWS_WITH(FsrTouchReadout(bad), Catch::Matchers::Contains("FsrTouchReadout.config"));
}

}  // namespace tb::haptics
