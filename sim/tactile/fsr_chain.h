// Electrical part of the fingertip model, one quadrant at a time: force (N) → FSR conductance (S) →
// divider voltage (V) → ADC counts. Pure functions of an FsrConfig and a drawn part (FsrPart).
//
// Conductance of a quadrant with gain g and break force b under force f (N), c2 = SecondOrderCoefficient():
//   f < b                  : 0                                    (no conduction below the break force)
//   b ≤ f ≤ f_lin          : g·(c0/4 + c1·f)                      (the paper's eq. 4 per quadrant)
//   f_lin < f ≤ f_sat      : g·(c0/4 + c1·f + c2·(f − f_lin)²)    (concave, C¹ at f_lin and at f_sat)
//   f > f_sat              : g·C(f_sat)                           (saturated)
// floored at 0. Four equal quadrants under a normal press F sum to ΣC = g·(c0 + c1·F) for F ≤ 4·f_lin.
// Divider: FSR on the high side, r_ref to ground: V = Vcc·G·R/(1 + G·R), so 0 ≤ V < Vcc.
// ADC: counts = round(V/Vcc·(2^bits − 1)), clamped to [0, 2^bits − 1]; 0 V reads 0 counts exactly.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "sim/tactile/tactile_config.h"

namespace tb::tactile {

// One manufactured unit: per-quadrant gain and break force (indexed by tb::Quadrant).
struct FsrPart {
  std::array<double, 4> gain{1.0, 1.0, 1.0, 1.0};           // dimensionless multiplier on conductance
  std::array<double, 4> break_force_n{0.2, 0.2, 0.2, 0.2};  // N
};

// The nominal unit: gains 1, break forces = fsr.break_force_n.
FsrPart NominalPart(const FsrConfig& fsr);
// A unit drawn from noise.part_seed: gain 1 + gain_spread·N(0,1) (floored at 0.2), break force
// b·(1 + break_spread·N(0,1)) (floored at 0.1·b). Same seed → same part on every platform.
FsrPart DrawPart(const FsrConfig& fsr, const NoiseConfig& noise);

double QuadrantConductance(const FsrConfig& fsr, double force_n, double gain, double break_force_n);
double DividerVoltage(const FsrConfig& fsr, double conductance_s);
double VoltageToCounts(const FsrConfig& fsr, double voltage_v);
// Full chain for one quadrant, without noise: counts.
double ForceToCounts(const FsrConfig& fsr, double force_n, double gain, double break_force_n);

// Portable standard normal draws: mt19937_64 (output fixed by the C++ standard) + Box–Muller, so a seed
// gives the same sequence with any standard library (std::normal_distribution does not promise that).
class NormalRng {
 public:
  explicit NormalRng(std::uint64_t seed) : engine_(seed) {}
  double operator()();
  void Seed(std::uint64_t seed) {
    engine_.seed(seed);
    has_spare_ = false;
  }

 private:
  double Uniform01();  // in (0, 1)
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace tb::tactile
