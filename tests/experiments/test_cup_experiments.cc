// Shortened runs of the gripper experiments on the compliant cup (softness D.1, weight D.2) and of the
// sensitivity/range check (E.1), each asserting the paper's headline shape.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "experiments/experiment_run.h"
#include "experiments/paper_data.h"

#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using namespace tb::experiments;

namespace {

ExperimentSpec Shipped(const std::string& name) {
  return LoadExperimentSpec((fs::path(TB_SOURCE_DIR) / "scenarios" / "tactile" / (name + ".yaml")).string());
}

std::string OutDir(const std::string& name) {
  const fs::path d = tb::testing::ScratchRoot() / "test_experiments_out" / name;
  fs::remove_all(d);
  return d.string();
}

double Metric(const ExperimentReport& r, const std::string& key) {
  INFO("metric " << key);
  REQUIRE(r.metrics.count(key) == 1);
  return r.metrics.at(key);
}

}  // namespace

TEST_CASE("cup softness: contact after ≈1 mm at the soft 59 mm top, ≈2 mm at the stiff 57.5 mm bottom",
          "[experiments][slow]") {
  ExperimentSpec spec = Shipped("softness");
  spec.heights = {0.092, 0.012};  // top and bottom bands only
  const std::string dir = OutDir("softness");
  const ExperimentReport r = RunExperiment(spec, dir);
  CHECK(r.plot_ok);
  CHECK(fs::exists(fs::path(dir) / "softness.csv"));
  // Geometry: from a 61 mm opening a jaw meets the 59 mm rim after 1.0 mm and the 57.5 mm bottom after
  // 1.75 mm; the tactile first contact (> 0.1 N at 10 Hz) comes at most ~0.5 mm later.
  const double top = Metric(r, "contact_mm_top"), bottom = Metric(r, "contact_mm_bottom");
  CHECK(top == Approx(1e3 * paper::kCupTopContactM).margin(0.6));
  CHECK(bottom == Approx(1e3 * paper::kCupBottomContactM).margin(0.5));
  CHECK(bottom - top > 0.4);
  // Slow rise at the top, fast at the bottom.
  CHECK(Metric(r, "slope_ratio_bottom_over_top") > 3.0);
}

TEST_CASE("weight: the indicator is linear in the cup's mass up to ≈300 g and then levels off", "[experiments][slow]") {
  ExperimentSpec spec = Shipped("weight");
  spec.masses_kg = {0.0, 0.1, 0.2, 0.6};  // cup alone 25 g, then 125, 225 and 625 g in total
  const std::string dir = OutDir("weight");
  const ExperimentReport r = RunExperiment(spec, dir);
  CHECK(r.plot_ok);
  // Linear range: the three masses below 300 g lie on one line within 0.1 N (≈ the noise of one reading).
  CHECK(Metric(r, "slope_n_per_kg_to_300g") > 0.0);
  CHECK(Metric(r, "max_dev_from_line_n") < 0.1);
  // Beyond ≈300 g it levels off: 625 g reads well below the extrapolated line.
  CHECK(Metric(r, "heaviest_over_line") < 0.7);
  CHECK(Metric(r, "mass_at_max_indicator_kg") < 0.65);
  // The cup is held, not dropped, at every mass (the levelling is the sensor's, not slip).
  CHECK(Metric(r, "max_slip_mm") < 2.0);
}

TEST_CASE("sensitivity and range (MicroNav): a few grams detected, saturation near 1.5 kg", "[experiments][slow]") {
  ExperimentSpec spec = Shipped("sensitivity");
  spec.loads_kg = {0.002, 0.010, 1.0, 2.0};
  const std::string dir = OutDir("sensitivity");
  const ExperimentReport r = RunExperiment(spec, dir);
  CHECK(r.plot_ok);
  // Paper: ≈5 g detected with the silicone cap; 2 g is below the break force (4 × 0.0125 N ≈ 5.1 g).
  CHECK(Metric(r, "min_detected_g") == Approx(10.0));
  // Paper: range ≈1.5 kg; the model saturates at 14 N (1.43 kg): 1 kg reads, 2 kg is at the plateau.
  CHECK(Metric(r, "max_unsaturated_g") == Approx(1000.0));  // 9.8 N: 2.45 N per quadrant < 3.5 N
  CHECK(Metric(r, "first_saturated_g") == Approx(2000.0));
}
