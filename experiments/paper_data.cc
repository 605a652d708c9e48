#include "experiments/paper_data.h"

#include <cmath>

namespace tb::experiments::paper {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double k16 = kPi / 16.0;
constexpr double k32 = kPi / 32.0;

bool Same(double a, double b) { return std::abs(a - b) < 1e-6; }

}  // namespace

const std::vector<ShareRow>& Exp2Shares() {
  static const std::vector<ShareRow> rows = {
      {-4 * k16, 0.702, 0.139, 0.0, 0.158, 0.0046, 0.007, 0.0004, 0.0049},
      {-3 * k16, 0.466, 0.168, 0.048, 0.318, 0.0139, 0.0039, 0.0046, 0.0084},
      {-2 * k16, 0.302, 0.174, 0.205, 0.319, 0.0176, 0.0048, 0.0108, 0.0076},
      {-1 * k16, 0.264, 0.216, 0.223, 0.297, 0.008, 0.0026, 0.0048, 0.0052},
      {0.0, 0.204, 0.253, 0.26, 0.283, 0.0126, 0.0212, 0.0111, 0.0233},
  };
  return rows;
}

const std::vector<PRow>& Exp2P() {
  static const std::vector<PRow> rows = {
      {-4 * k16, 0.702, -0.02, 0.004, 0.011},  {-3 * k16, 0.417, -0.15, 0.018, 0.008},
      {-2 * k16, 0.098, -0.145, 0.028, 0.009}, {-1 * k16, 0.04, -0.081, 0.012, 0.006},
      {0.0, -0.056, -0.03, 0.024, 0.044},
  };
  return rows;
}

const std::vector<PRow>& Exp3P(double roll_rad) {
  // Table 4 prints the β = 0 tilts unsigned; per eq. 19 they are negative, as in Tables 5 and 6.
  static const std::vector<PRow> b0 = {
      {-8 * k32, 0.68, -0.038, 0.006, 0.013},  {-7 * k32, 0.547, -0.042, 0.011, 0.013},
      {-6 * k32, 0.343, -0.149, 0.009, 0.008}, {-5 * k32, 0.113, -0.15, 0.017, 0.002},
      {-4 * k32, 0.07, -0.153, 0.026, 0.009},  {-3 * k32, 0.04, -0.093, 0.014, 0.006},
      {-2 * k32, 0.029, -0.077, 0.029, 0.009}, {-1 * k32, 0.051, -0.04, 0.015, 0.041},
      {0.0, 0.008, -0.049, 0.013, 0.02},
  };
  static const std::vector<PRow> b30 = {
      {0.0, 0.0, -0.067, 0.003, 0.014},        {-1 * k32, -0.029, -0.073, 0.008, 0.019},
      {-2 * k32, 0.005, -0.003, 0.013, 0.007}, {-3 * k32, 0.014, 0.048, 0.007, 0.038},
      {-4 * k32, 0.07, 0.024, 0.013, 0.056},   {-5 * k32, 0.08, -0.153, 0.02, 0.05},
  };
  static const std::vector<PRow> b60 = {
      {0.0, -0.007, -0.05, 0.009, 0.013},       {-1 * k32, -0.02, -0.038, 0.002, 0.023},
      {-2 * k32, -0.037, 0.028, 0.009, 0.037},  {-3 * k32, -0.025, -0.014, 0.018, 0.074},
      {-4 * k32, -0.032, -0.049, 0.029, 0.074}, {-5 * k32, 0.031, 0.002, 0.052, 0.058},
  };
  static const std::vector<PRow> none;
  if (Same(roll_rad, 0.0)) return b0;
  if (Same(roll_rad, kPi / 6)) return b30;
  if (Same(roll_rad, kPi / 3)) return b60;
  return none;
}

const std::vector<PRow>& Exp4P(double roll_rad) {
  // Exp. 4 tables: the α = 0 row is shared by every roll; stds as N−S / E−W.
  static const std::vector<PRow> b0 = {
      {0.0, 0.106, -0.206, 0.009, 0.0358},      {1 * k32, 0.2, -0.211, 0.042, 0.0306},
      {2 * k32, 0.35, -0.196, 0.0291, 0.0303},  {3 * k32, 0.439, -0.229, 0.0436, 0.0266},
      {4 * k32, 0.495, -0.219, 0.03, 0.0104},   {5 * k32, 0.478, -0.235, 0.0127, 0.0063},
      {6 * k32, 0.417, -0.254, 0.0125, 0.0094},
  };
  static const std::vector<PRow> b30 = {
      {0.0, 0.106, -0.206, 0.009, 0.0358},      {1 * k32, 0.203, -0.216, 0.016, 0.0407},
      {2 * k32, 0.32, -0.335, 0.0465, 0.0319},  {3 * k32, 0.418, -0.338, 0.0242, 0.0263},
      {4 * k32, 0.422, -0.388, 0.0404, 0.0169}, {5 * k32, 0.44, -0.405, 0.0338, 0.047},
      {6 * k32, 0.354, -0.388, 0.0128, 0.0279},
  };
  static const std::vector<PRow> b60 = {
      {0.0, 0.106, -0.206, 0.009, 0.0358},      {1 * k32, 0.15, -0.321, 0.0533, 0.0055},
      {2 * k32, 0.246, -0.436, 0.0218, 0.0237}, {3 * k32, 0.282, -0.483, 0.0351, 0.046},
      {4 * k32, 0.294, -0.458, 0.0223, 0.0417}, {5 * k32, 0.304, -0.492, 0.0687, 0.0523},
      {6 * k32, 0.307, -0.507, 0.0257, 0.074},
  };
  static const std::vector<PRow> b90 = {
      {0.0, 0.106, -0.206, 0.009, 0.0358},      {1 * k32, 0.082, -0.29, 0.0159, 0.0664},
      {2 * k32, 0.211, -0.407, 0.0211, 0.0203}, {3 * k32, 0.211, -0.518, 0.0364, 0.058},
      {4 * k32, 0.22, -0.577, 0.0324, 0.0246},  {5 * k32, 0.238, -0.593, 0.0485, 0.0558},
      {6 * k32, 0.222, -0.582, 0.0295, 0.0603},
  };
  static const std::vector<PRow> none;
  if (Same(roll_rad, 0.0)) return b0;
  if (Same(roll_rad, kPi / 6)) return b30;
  if (Same(roll_rad, kPi / 3)) return b60;
  if (Same(roll_rad, kPi / 2)) return b90;
  return none;
}

std::optional<PRow> Find(const std::vector<PRow>& table, double tilt_rad) {
  for (const PRow& r : table) {
    if (Same(r.tilt_rad, tilt_rad)) return r;
  }
  return std::nullopt;
}

}  // namespace tb::experiments::paper
