// The FSR electrical chain against the paper's numbers and closed forms.
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/tactile/fsr_chain.h"

using namespace tb::tactile;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// The MicroJoystick's chain: the unit the paper linearised (§3.3), break force 0.2 N per quadrant.
FsrConfig Fsr() { return MakePresetConfig(TactilePreset::kMicroJoystick).fsr; }
double C(double f) { return QuadrantConductance(Fsr(), f, 1.0, 0.2); }

}  // namespace

TEST_CASE("four equal quadrants follow the paper's sum law up to 8 N", "[tactile][fsr]") {
  // Paper eq. 4: ΣC = −3.9336e−6 + 100.5e−6·F for a normal press F (0.8 N < F ≤ 8 N).
  for (double F : {1.0, 2.5, 4.0, 6.0, 8.0}) {
    const double sum = 4.0 * C(F / 4.0);
    CHECK_THAT(sum, WithinRel(-3.9336e-6 + 100.5e-6 * F, 1e-12));
  }
}

TEST_CASE("break force: no conduction below 0.2 N per quadrant", "[tactile][fsr]") {
  CHECK(C(0.0) == 0.0);
  CHECK(C(0.199) == 0.0);
  // Just at the break: c0/4 + c1·0.2 = −0.9834 µS + 20.1 µS.
  CHECK_THAT(C(0.2), WithinRel(-3.9336e-6 / 4.0 + 100.5e-6 * 0.2, 1e-12));
  CHECK(ForceToCounts(Fsr(), 0.19, 1.0, 0.2) == 0.0);
  CHECK(ForceToCounts(Fsr(), 0.21, 1.0, 0.2) > 0.0);
}

TEST_CASE("second-order branch is continuous, C1 at 8 N and saturates at 14 N", "[tactile][fsr]") {
  const FsrConfig fsr = Fsr();
  // c2 = −c1/(2·(3.5 − 2)) = −33.5 µS/N² (hand-computed from the defaults).
  CHECK_THAT(SecondOrderCoefficient(fsr), WithinRel(-33.5e-6, 1e-12));
  const double h = 1e-6;
  const double fl = fsr.linear_limit_n;
  CHECK_THAT(C(fl + 1e-12), WithinAbs(C(fl), 1e-15));
  const double slope_left = (C(fl) - C(fl - h)) / h;
  const double slope_right = (C(fl + h) - C(fl)) / h;
  CHECK_THAT(slope_left, WithinRel(100.5e-6, 1e-6));
  CHECK_THAT(slope_right, WithinRel(slope_left, 1e-3));
  // Slope vanishes at saturation and the value stays there.
  const double fs = fsr.saturation_force_n;
  CHECK(std::abs((C(fs) - C(fs - h)) / h) < 1e-9);
  CHECK(C(fs + 1.0) == C(fs));
  // Monotone over the whole tested range (the paper steps to 14 N total).
  double prev = 0.0;
  for (double f = 0.2; f <= 5.0; f += 0.01) {
    CHECK(C(f) >= prev);
    prev = C(f);
  }
}

TEST_CASE("resistance range matches the paper's 5 kOhm at high force", "[tactile][fsr]") {
  // Paper §2.3: ≈5 kΩ at high forces (8 N total = 2 N per quadrant on the linear law).
  CHECK_THAT(1.0 / C(2.0), WithinRel(5000.0, 0.02));
  // Above the break the resistance is tens of kΩ (the paper quotes ≈100 kΩ; see README on the jump).
  CHECK(1.0 / C(0.2) > 30e3);
}

TEST_CASE("voltage divider and ADC", "[tactile][fsr]") {
  const FsrConfig fsr = Fsr();
  // R_fsr = R_ref → half the supply; 10-bit: round(0.5·1023) = 512.
  CHECK_THAT(DividerVoltage(fsr, 1.0 / fsr.r_ref_ohm), WithinRel(2.5, 1e-12));
  CHECK(VoltageToCounts(fsr, 2.5) == 512.0);
  CHECK(DividerVoltage(fsr, 0.0) == 0.0);
  CHECK(VoltageToCounts(fsr, 0.0) == 0.0);
  CHECK(DividerVoltage(fsr, 1.0) < fsr.vcc_v);
  CHECK(VoltageToCounts(fsr, 7.0) == 1023.0);  // clamped at full scale
  FsrConfig f12 = fsr;
  f12.adc_bits = 12;
  CHECK(VoltageToCounts(f12, 2.5) == std::round(0.5 * 4095.0));
}

TEST_CASE("part-to-part variation is drawn reproducibly from a seed", "[tactile][fsr]") {
  const FsrConfig fsr = Fsr();
  NoiseConfig n;
  n.gain_spread = 0.1;
  n.break_spread = 0.1;
  n.part_seed = 42;
  const FsrPart a = DrawPart(fsr, n), b = DrawPart(fsr, n);
  CHECK(a.gain == b.gain);
  CHECK(a.break_force_n == b.break_force_n);
  n.part_seed = 43;
  const FsrPart c = DrawPart(fsr, n);
  CHECK(c.gain != a.gain);
  for (double g : a.gain) {
    CHECK(std::abs(g - 1.0) < 0.5);  // 5σ of a 0.1 spread
  }
  const FsrPart nominal = NominalPart(fsr);
  for (int i = 0; i < 4; ++i) {
    CHECK(nominal.gain[i] == 1.0);
    CHECK(nominal.break_force_n[i] == 0.2);
  }
}

TEST_CASE("normal generator has zero mean and unit std", "[tactile][fsr]") {
  NormalRng rng(7);
  const int n = 100000;
  double s = 0.0, ss = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng();
    s += x;
    ss += x * x;
  }
  const double mean = s / n;
  const double sd = std::sqrt(ss / n - mean * mean);
  // 5σ bounds: mean error 1/√n, std error 1/√(2n).
  CHECK(std::abs(mean) < 5.0 / std::sqrt(n));
  CHECK(std::abs(sd - 1.0) < 5.0 / std::sqrt(2.0 * n));
}
