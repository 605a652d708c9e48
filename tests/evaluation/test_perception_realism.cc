// Clean against realistic renders (evaluation/perception_realism.h): one scene, one layout.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "evaluation/perception_realism.h"

#include "tests/test_files.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;

namespace {

tb::PerceptionReportOptions Small(const fs::path& dir) {
  tb::PerceptionReportOptions o;
  o.scenes = {"cup"};
  o.layouts = 1;
  o.settle_time = 0.1;
  o.out_dir = dir.string();
  o.benchmark = false;
  o.plots = false;
  o.per_primitive_csv = false;
  o.progress = false;
  return o;
}

}  // namespace

TEST_CASE("realism comparison: the clean column is the plain report, the realistic one differs", "[evaluation][gl]") {
  const fs::path dir = tb::testing::ScratchRoot() / "tb_eval_realism";
  fs::remove_all(dir);
  const tb::RealismComparisonResult r = tb::MakeRealismComparison(Small(dir), tb::ImageRealismPreset("realistic"));
  CHECK(r.clean.pairs == 1);
  CHECK(r.realistic.pairs == 1);
  for (const char* f : {"realism.md", "realism.csv", "clean/summary.csv", "realistic/summary.csv", "clean/report.md",
                        "realistic/report.md"}) {
    INFO(f);
    CHECK(fs::is_regular_file(dir / f));
  }
  // The clean run is the report without realism, byte for byte (same layouts, nothing else differs).
  const fs::path plain = dir / "plain";
  tb::MakePerceptionReport(Small(plain));
  CHECK(tb::testing::ReadBytes(plain / "summary.csv") == tb::testing::ReadBytes(dir / "clean" / "summary.csv"));
  // The realistic report says so, and its images gave other primitives.
  CHECK(tb::testing::ReadBytes(dir / "realistic" / "report.md").find("image realism on") != std::string::npos);
  CHECK(tb::testing::ReadBytes(dir / "clean" / "report.md").find("image realism off") != std::string::npos);
  CHECK(tb::testing::ReadBytes(dir / "realistic" / "summary.csv") !=
        tb::testing::ReadBytes(dir / "clean" / "summary.csv"));
  // realism.csv: every summary column of every scene row, clean and realistic side by side.
  std::ifstream csv(dir / "realism.csv");
  std::string line;
  std::getline(csv, line);
  CHECK(line == "scene,metric,clean,realistic");
  std::map<std::string, std::pair<std::string, std::string>> all;
  while (std::getline(csv, line)) {
    std::stringstream s(line);
    std::string scene, metric, a, b;
    std::getline(s, scene, ',');
    std::getline(s, metric, ',');
    std::getline(s, a, ',');
    std::getline(s, b, ',');
    if (scene == "all") all[metric] = {a, b};
  }
  for (const std::string& k : tb::RealismKeyMetrics()) {
    INFO(k);
    REQUIRE(all.count(k) == 1);
    CHECK_FALSE(all[k].first.empty());
    CHECK_FALSE(all[k].second.empty());
  }
  CHECK(all["left_per_pair"].first != all["left_per_pair"].second);
  const std::string md = tb::testing::ReadBytes(dir / "realism.md");
  CHECK(md.find("| all | matched_correct_nonh_frac |") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("realism comparison: invalid realism values are refused before anything is written", "[evaluation]") {
  const fs::path dir = tb::testing::ScratchRoot() / "tb_eval_realism_bad";
  fs::remove_all(dir);
  tb::ImageRealism bad = tb::ImageRealismPreset("realistic");
  bad.read_noise_dn = -1;
  CHECK_THROWS_WITH(tb::MakeRealismComparison(Small(dir), bad), Catch::Contains("realism.read_noise_dn"));
  CHECK_FALSE(fs::exists(dir));
}
