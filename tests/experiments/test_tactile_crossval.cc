// Cross-validated tactile response: the response law is fitted on ONE of the paper's tables and must
// predict ANOTHER table it never saw (the simulated sensors were tuned on all of them, so comparing the
// simulation with the same tables would only restate its inputs). Pure arithmetic on the published
// numbers (experiments/paper_data.h); the laws are those of sim/tactile/README.md: MicroJoystick P = 2α·tan(φ − 22°)
// past its dead zone, MicroNav P = P0 + k·tan φ·(cos β, −sin β) up to 22.5°.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "experiments/paper_data.h"

namespace paper = tb::experiments::paper;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeadZone = 22.0 * kPi / 180;  // the report's "no response below ≈ 22°"

double Gain(double phi) { return phi > kDeadZone ? std::tan(phi - kDeadZone) : 0.0; }

// Least-squares 2α of N − S = 2α·g(|tilt|) over the rows past the dead zone (tilts towards S: N − S > 0).
double FitMicroJoystick(const std::vector<paper::PRow>& rows) {
  double num = 0, den = 0;
  for (const auto& r : rows) {
    const double g = Gain(std::abs(r.tilt_rad));
    num += g * r.ns;
    den += g * g;
  }
  REQUIRE(den > 0);
  return num / den;
}

struct Errors {
  double rms = 0, max = 0;
  int n = 0;
};
Errors PredictMicroJoystick(const std::vector<paper::PRow>& rows, double k) {
  Errors e;
  double ss = 0;
  for (const auto& r : rows) {
    const double d = std::abs(k * Gain(std::abs(r.tilt_rad)) - r.ns);
    ss += d * d;
    e.max = std::max(e.max, d);
    ++e.n;
  }
  e.rms = std::sqrt(ss / e.n);
  return e;
}
}  // namespace

TEST_CASE("MicroJoystick: the law fitted on Table 3 predicts Table 4, and the reverse", "[tactile][crossval]") {
  const double k3 = FitMicroJoystick(paper::Exp2P());
  const double k4 = FitMicroJoystick(paper::Exp3P(0.0));
  const Errors on4 = PredictMicroJoystick(paper::Exp3P(0.0), k3);
  const Errors on3 = PredictMicroJoystick(paper::Exp2P(), k4);
  std::printf(
      "MicroJoystick: 2a from Table 3 = %.3f -> Table 4 rms %.3f max %.3f; 2a from Table 4 = %.3f -> "
      "Table 3 rms %.3f max %.3f\n",
      k3, on4.rms, on4.max, k4, on3.rms, on3.max);
  // The two independent fits agree within 10 %, and each predicts the other table's N − S to within
  // 0.06 RMS (the rows' own stds reach 0.03) and 0.1 at worst (the knee at 28° is the worst row).
  REQUIRE(std::abs(k3 - k4) / k4 < 0.10);
  REQUIRE(on4.rms < 0.06);
  REQUIRE(on4.max < 0.10);
  REQUIRE(on3.rms < 0.06);
  REQUIRE(on3.max < 0.10);
  // Table 1 (shares, the same touches as Table 3): its n − s is Table 3's N − S, a consistency check
  // of the transcription rather than a prediction.
  for (size_t i = 0; i < paper::Exp2Shares().size(); ++i) {
    const auto& s = paper::Exp2Shares()[i];
    const auto p = paper::Find(paper::Exp2P(), s.tilt_rad);
    REQUIRE(p.has_value());
    if (std::abs(s.tilt_rad) > kDeadZone) REQUIRE(std::abs((s.n - s.s) - p->ns) < 0.06);
  }
}

TEST_CASE("MicroNav: the slope fitted on the beta = 0 rows predicts both components of the rolled tables",
          "[tactile][crossval]") {
  const auto& b0 = paper::Exp4P(0.0);
  const auto p0 = paper::Find(b0, 0.0);
  REQUIRE(p0.has_value());
  // Fit ΔP_NS = k·tan φ on β = 0 up to the 22.5° knee.
  double num = 0, den = 0;
  for (const auto& r : b0) {
    if (r.tilt_rad > paper::kLinearTiltLimitRad + 1e-9 || r.tilt_rad <= 0) continue;
    num += std::tan(r.tilt_rad) * (r.ns - p0->ns);
    den += std::tan(r.tilt_rad) * std::tan(r.tilt_rad);
  }
  const double k = num / den;
  std::printf("MicroNav: k from beta=0 = %.3f\n", k);
  REQUIRE(k > 0.8);
  REQUIRE(k < 1.1);
  for (double beta : {kPi / 6, kPi / 3, kPi / 2}) {
    double ss = 0, mx = 0;
    int n = 0;
    for (const auto& r : paper::Exp4P(beta)) {
      if (r.tilt_rad > paper::kLinearTiltLimitRad + 1e-9 || r.tilt_rad <= 0) continue;
      const double t = std::tan(r.tilt_rad);
      const double ns = p0->ns + k * t * std::cos(beta), ew = p0->ew - k * t * std::sin(beta);
      for (double d : {ns - r.ns, ew - r.ew}) {
        ss += d * d;
        mx = std::max(mx, std::abs(d));
        ++n;
      }
    }
    const double rms = std::sqrt(ss / n);
    std::printf("  beta %.0f deg: rms %.3f max %.3f over %d values\n", beta * 180 / kPi, rms, mx, n);
    INFO("beta " << beta * 180 / kPi << " deg");
    // Held-out tables: both components within 0.07 RMS, 0.12 at worst (the paper's cross-talk into the
    // other axis, e.g. N − S rising by 0.11 at β = 90°, is what the law leaves out).
    REQUIRE(rms < 0.07);
    REQUIRE(mx < 0.12);
  }
}
