// Shortened runs of the bench experiments (linearisation, Exp. 1, 2, 4) through the device layer, each
// asserting the headline shape of the paper's result with tolerances taken from the paper's numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "experiments/experiment_run.h"
#include "experiments/paper_data.h"

#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using namespace tb::experiments;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

ExperimentSpec Shipped(const std::string& name) {
  return LoadExperimentSpec((fs::path(TB_SOURCE_DIR) / "scenarios" / "tactile" / (name + ".yaml")).string());
}

std::string OutDir(const std::string& name) {
  const fs::path d = tb::testing::ScratchRoot() / "test_experiments_out" / name;
  fs::remove_all(d);
  return d.string();
}

// Every run writes its CSV, Markdown and gnuplot script, and a PNG (gnuplot-nox is part of the setup).
void CheckOutputs(const ExperimentReport& r, const std::string& dir) {
  CHECK(fs::exists(fs::path(dir) / (r.name + ".csv")));
  CHECK(fs::exists(fs::path(dir) / (r.name + ".md")));
  CHECK(fs::exists(fs::path(dir) / (r.name + ".gp")));
  CHECK(r.plot_ok);
  CHECK(fs::exists(fs::path(dir) / (r.name + ".png")));
  CHECK(r.markdown.find("paper") != std::string::npos);
}

double Metric(const ExperimentReport& r, const std::string& key) {
  INFO("metric " << key);
  REQUIRE(r.metrics.count(key) == 1);
  return r.metrics.at(key);
}

}  // namespace

TEST_CASE("linearisation: the sum-of-conductances fit returns the paper's 100.5 µS/N and 0.2 N break",
          "[experiments][slow]") {
  ExperimentSpec spec = Shipped("linearisation");
  spec.steps_per_branch = 24;  // 48 measurements instead of 156
  spec.max_load_n = 12.0;
  spec.settle_s = 0.2;
  const std::string dir = OutDir("linearisation");
  const ExperimentReport r = RunExperiment(spec, dir);
  CheckOutputs(r, dir);
  // The nominal unit with the sim's noise: slope within 4 % of eq. 4 (the noise alone moves it ±2 %).
  CHECK(Metric(r, "slope_us_per_n") == Approx(1e6 * paper::kCalSlopeSPerN).epsilon(0.04));
  // Break ≈ 0.2 N per quadrant: under a normal press nothing conducts below 4 × 0.2 N, and everything
  // conducts within one load step (0.5 N) above it.
  CHECK(Metric(r, "first_conduction_n") >= 4 * paper::kBreakPerQuadrantN);
  CHECK(Metric(r, "first_conduction_n") <= 4 * paper::kBreakPerQuadrantN + 0.5 + 0.05);
  // Second order at the top of the range: below the ≤ 8 N line; the unloading branch reads higher.
  CHECK(Metric(r, "top_vs_line_rel") < -0.05);
  CHECK(Metric(r, "unloading_minus_loading_rel") > 0.0);
  CHECK(Metric(r, "measurements") == 48);
}

TEST_CASE("Exp. 2 tilt sweep (MicroJoystick): N−S stays in the dead zone below 22.5° and reaches ≈0.70 at 45°",
          "[experiments][slow]") {
  ExperimentSpec spec = Shipped("tilt_sweep");
  spec.tilts_rad = {0.0, -22.5 * kDeg, -45.0 * kDeg};
  spec.touches = 3;
  spec.variant_frictions.clear();
  spec.variant_dead_zones_rad.clear();
  spec.hold_s = 0.5;
  const std::string dir = OutDir("tilt_sweep");
  const ExperimentReport r = RunExperiment(spec, dir);
  CheckOutputs(r, dir);
  CHECK(Metric(r, "failed_touches") == 0);
  // Paper Table 3: |N−S| ≤ 0.1 up to 22.5° (0.04–0.1, "behaves randomly"); 0.702 ± 0.004 at 45°.
  CHECK(std::abs(Metric(r, "ns_roll0_tilt0.00")) < 0.1);
  CHECK(std::abs(Metric(r, "ns_roll0_tilt-22.50")) < 0.1);
  CHECK(Metric(r, "ns_roll0_tilt-45.00") == Approx(0.702).margin(0.05));
  // The lean is purely N–S, so E−W stays small (the paper's leakage of up to 0.15 is not modelled).
  CHECK(std::abs(Metric(r, "ew_roll0_tilt-45.00")) < 0.1);
  // Repeatability of Ŝ: the paper's mean std is 0.009; the simulated noise is set to that.
  CHECK(Metric(r, "mean_share_std") < 2 * 0.0177);
}

TEST_CASE("Exp. 1 force invariance: the shares do not depend on the stop force once above the break",
          "[experiments][slow]") {
  ExperimentSpec spec = Shipped("force_invariance");
  spec.tilts_rad = {0.0, -33.75 * kDeg};
  spec.hold_s = 0.5;
  const std::string dir = OutDir("force_invariance");
  const ExperimentReport r = RunExperiment(spec, dir);
  CheckOutputs(r, dir);
  CHECK(Metric(r, "groups") == 8);
  // Paper: mean within-group std 0.018, a worst case.
  CHECK(Metric(r, "mean_within_group_std") < paper::kExp1WithinGroupStd);
  // With an instant stop the MicroJoystick's 0.2 N-per-quadrant break makes the shares force-dependent.
  CHECK(Metric(r, "mean_within_group_std_instant_stop") > 2 * paper::kExp1WithinGroupStd);
}

TEST_CASE("Exp. 4 roll × tilt (MicroNav): ΔP ≈ tan(tilt) up to 22.5°, then it falls, roll recovered",
          "[experiments][slow]") {
  ExperimentSpec spec = Shipped("roll_tilt_micronav");
  spec.tilts_rad = {0.0, 11.25 * kDeg, 22.5 * kDeg, 33.75 * kDeg};
  spec.rolls_rad = {0.0, 90 * kDeg};
  spec.touches = 2;
  spec.hold_s = 0.5;
  const std::string dir = OutDir("roll_tilt_micronav");
  const ExperimentReport r = RunExperiment(spec, dir);
  CheckOutputs(r, dir);
  // Spec G.3 [derived from Tables 7–10]: |ΔP| ≈ 0.99·tan(tilt) for tilts ≤ 22.5°.
  CHECK(Metric(r, "slope_k_tan") == Approx(0.99).margin(0.1));
  // The response peaks at 4/32π = 22.5° and falls by 33.75° (β = 0: 0.389 → 0.311 after zeroing).
  CHECK(Metric(r, "peak_tilt_deg_roll0") == Approx(22.5).margin(0.01));
  CHECK(Metric(r, "dp_along_roll0_tilt33.75") < Metric(r, "dp_along_roll0_tilt22.50"));
  CHECK(Metric(r, "dp_along_roll0_tilt33.75") == Approx(0.311).margin(0.06));
  // The paper's 90° roll carries a −17° bias from cross-talk; the model has none: within 10°.
  CHECK(Metric(r, "mean_abs_roll_err_deg_lin") < 10.0);
}
