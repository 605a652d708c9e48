// The published numbers of the tactile report ([F] §3.3, §4.3; docs/tactile_model.md),
// transcribed once so every experiment report prints the paper beside the simulation. Tilts are the
// paper's signed tilt in rad, rolls β in rad; Ŝ and P are dimensionless.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace tb::experiments::paper {

// One row of a P table (Tables 3–10): mean and std of N − S and E − W.
struct PRow {
  double tilt_rad;
  double ns, ew;          // means
  double ns_std, ew_std;  // stds (printed unsigned)
};

// Table 1 (means of Ŝ) and Table 2 (stds), Exp. 2, MicroJoystick, β = 0, tilted towards S.
struct ShareRow {
  double tilt_rad;
  double n, e, s, w;                  // Table 1
  double n_std, e_std, s_std, w_std;  // Table 2
};
const std::vector<ShareRow>& Exp2Shares();
const std::vector<PRow>& Exp2P();  // Table 3

// Exp. 3, MicroJoystick roll × tilt (tilts negative: towards β + π). roll_rad ∈ {0, π/6, π/3}.
const std::vector<PRow>& Exp3P(double roll_rad);  // empty for another roll

// Exp. 4, MicroNav + rubber tip, raw P (not zeroed); roll_rad ∈ {0, π/6, π/3, π/2}; tilts ≥ 0.
const std::vector<PRow>& Exp4P(double roll_rad);

// The row of `table` at `tilt_rad` (within 1e-6 rad), if any.
std::optional<PRow> Find(const std::vector<PRow>& table, double tilt_rad);

// Scalars of E.1/E.2/E.6.
constexpr double kCalSlopeSPerN = 100.5e-6;     // eq. 4
constexpr double kCalInterceptS = -3.9336e-6;   // eq. 4
constexpr double kInverseOffsetN = 0.0391384;   // eq. 5
constexpr double kInverseGainNPerS = 9949.88;   // eq. 5
constexpr double kBreakPerQuadrantN = 0.2;      // §3.3
constexpr double kExp1WithinGroupStd = 0.018;   // E.2, Exp. 1
constexpr double kExp2MeanShareStd = 0.00886;   // E.2, Exp. 2
constexpr double kLinearTiltLimitRad = 0.3927;  // ≈22.5°: MicroNav linear / MicroJoystick dead zone
constexpr double kCupTopDiameterM = 0.059, kCupBottomDiameterM = 0.0575;
constexpr double kCupTopContactM = 0.001, kCupBottomContactM = 0.002;  // "≈1 mm", "≈2 mm" of closing
constexpr double kWeightLinearLimitKg = 0.300;
constexpr double kMicroNavMinForceKg = 0.005, kMicroNavRangeKg = 1.5;
constexpr double kMicroJoystickBreakKg = 0.070;  // §2.2 (≈80 g under normal load, §3.3)

}  // namespace tb::experiments::paper
