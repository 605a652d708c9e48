// Tactile experiment scenarios: every shipped file loads; bad files fail with the file, line, field and
// what was expected.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "experiments/experiment_spec.h"

#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using tb::experiments::ExperimentKind;
using tb::experiments::LoadExperimentSpec;

namespace {

fs::path ScenarioDir() { return fs::path(TB_SOURCE_DIR) / "scenarios" / "tactile"; }

// Writes a scenario next to the shipped ones (so the relative scene path resolves) and removes it after.
class TempScenario {
 public:
  explicit TempScenario(const std::string& yaml) {
    static int n = 0;
    path_ = (tb::testing::ScratchRoot() / ("tactile_spec_" + std::to_string(n++) + ".yaml")).string();
    std::ofstream(path_) << "scene: " << (fs::path(TB_SOURCE_DIR) / "models/scenes/tactile_bench.xml").string() << "\n"
                         << yaml;
  }
  ~TempScenario() { fs::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

TEST_CASE("every shipped tactile scenario loads and names an existing scene", "[experiments]") {
  int n = 0;
  for (const auto& e : fs::directory_iterator(ScenarioDir())) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path().string());
    const auto spec = LoadExperimentSpec(e.path().string());
    CHECK(fs::exists(spec.scene));
    CHECK(spec.name == e.path().stem().string());
    ++n;
  }
  CHECK(n >= 7);  // linearisation, tilt sweep, force invariance, two roll x tilt, softness, weight, sensitivity
}

TEST_CASE("scenario units: degrees, millimetres and grams become radians, metres and kilograms", "[experiments]") {
  TempScenario s(
      "experiment: tilt_roll\ntilts_deg: [0, -45]\nrolls_deg: [90]\napproach_speed_mm_s: 2\nstandoff_mm: 3\n"
      "masses_g: [250]\nsensor: {preset: micronav, part: nominal, dead_zone_deg: 10}\n");
  const auto spec = LoadExperimentSpec(s.path());
  CHECK(spec.kind == ExperimentKind::kTiltRoll);
  REQUIRE(spec.tilts_rad.size() == 2);
  CHECK(spec.tilts_rad[1] == Approx(-3.14159265358979 / 4));
  CHECK(spec.rolls_rad[0] == Approx(3.14159265358979 / 2));
  CHECK(spec.approach_speed == Approx(0.002));
  CHECK(spec.standoff == Approx(0.003));
  CHECK(spec.masses_kg[0] == Approx(0.25));
  CHECK(spec.sensor.preset == "micronav");
  CHECK(spec.sensor.nominal_part);
  CHECK(spec.sensor.dead_zone_rad == Approx(10 * 3.14159265358979 / 180));
}

TEST_CASE("bad tactile scenarios name the file, the field and what was expected", "[experiments]") {
  {
    TempScenario s("experiment: tilt_sweep\ntilts_deg: [0]\ntouchs: 3\n");
    CHECK_THROWS_WITH(LoadExperimentSpec(s.path()),
                      Catch::Contains(s.path() + ":4") && Catch::Contains("touchs") && Catch::Contains("'touches'"));
  }
  {
    TempScenario s("experiment: tilt_sweep\ntilts_deg: [0, 75]\n");
    CHECK_THROWS_WITH(LoadExperimentSpec(s.path()),
                      Catch::Contains("tilts_deg[1]") && Catch::Contains("'75'") && Catch::Contains("[-60, 60] deg"));
  }
  {
    TempScenario s("experiment: tilt_dance\n");
    CHECK_THROWS_WITH(LoadExperimentSpec(s.path()), Catch::Contains("experiment") && Catch::Contains("tilt_dance") &&
                                                        Catch::Contains("linearisation"));
  }
  {
    TempScenario s("experiment: tilt_sweep\n");
    CHECK_THROWS_WITH(LoadExperimentSpec(s.path()), Catch::Contains("tilts_deg") && Catch::Contains("missing"));
  }
  {
    TempScenario s("experiment: softness\nheights_mm: [50]\nsensor: {preset: piezo}\n");
    CHECK_THROWS_WITH(LoadExperimentSpec(s.path()),
                      Catch::Contains("sensor.preset") && Catch::Contains("microjoystick or micronav"));
  }
  {
    TempScenario s("experiment: weight\nmasses_g: [100]\ngrip_force_n: lots\n");
    CHECK_THROWS_WITH(LoadExperimentSpec(s.path()), Catch::Contains("grip_force_n") && Catch::Contains("'lots'"));
  }
  CHECK_THROWS_WITH(LoadExperimentSpec("/nonexistent/x.yaml"),
                    Catch::Contains("/nonexistent/x.yaml") && Catch::Contains("does not exist"));
  {
    const std::string path = (tb::testing::ScratchRoot() / "tactile_spec_noscene.yaml").string();
    std::ofstream(path) << "experiment: linearisation\nscene: nowhere.xml\n";
    CHECK_THROWS_WITH(LoadExperimentSpec(path), Catch::Contains("scene") && Catch::Contains("nowhere.xml"));
    fs::remove(path);
  }
}
