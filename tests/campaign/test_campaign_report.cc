// Report tables on a hand-built set of trials (counts worked out by hand below), the CSV files,
// the Markdown header, the plot, and the all-or-nothing output directory.
#include "campaign/campaign_report.h"

#include <catch2/catch.hpp>

#include "tests/test_files.h"
#include "tests/test_scratch.h"

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using tb::Outcome;

namespace {

const char* kShelf = "shelf, high";  // a comma, so the CSV quoting is exercised

tb::TrialRecord R(const std::string& scene, const std::string& type, Outcome o, bool gt) {
  static int index = 0;
  tb::TrialRecord r;
  r.trial_index = index++;
  r.scene = scene;
  r.grasp_type = type;
  r.outcome = o;
  r.gt_success = gt;
  return r;
}

// 14 trials. Robot/GT per trial, with the confusion cell each lands in:
//   table/pinch: success/1 tp, success/1 tp, success/0 fp, closed_empty/0 tn, sim_error/0 (excluded)
//   table/wide:  lost/1 fn, too_wide/0 tn, success/1 tp
//   shelf/pinch: early_contact/0 tn, sim_error/1 (excluded, even though GT says success)
//   shelf/wide:  success/1 tp, unreachable/0 tn, no_side_contact/1 fn, opened_no_contact/0 tn
std::vector<tb::TrialRecord> Records() {
  return {R("table", "pinch", Outcome::kSuccess, true),      R("table", "pinch", Outcome::kSuccess, true),
          R("table", "pinch", Outcome::kSuccess, false),     R("table", "pinch", Outcome::kClosedEmpty, false),
          R("table", "pinch", Outcome::kSimError, false),    R("table", "wide", Outcome::kLost, true),
          R("table", "wide", Outcome::kTooWide, false),      R("table", "wide", Outcome::kSuccess, true),
          R(kShelf, "pinch", Outcome::kEarlyContact, false), R(kShelf, "pinch", Outcome::kSimError, true),
          R(kShelf, "wide", Outcome::kSuccess, true),        R(kShelf, "wide", Outcome::kUnreachable, false),
          R(kShelf, "wide", Outcome::kNoSideContact, true),  R(kShelf, "wide", Outcome::kOpenedNoContact, false)};
}

void CheckRow(const tb::SuccessRow& r, int trials, int sim, int tested, int gt, int robot) {
  INFO("scene '" << r.scene << "' type '" << r.grasp_type << "'");
  CHECK(r.trials == trials);
  CHECK(r.sim_errors == sim);
  CHECK(r.tested == tested);
  CHECK(r.gt_successes == gt);
  CHECK(r.robot_successes == robot);
  const tb::Interval g = tb::Wilson95(gt, tested), b = tb::Wilson95(robot, tested);
  CHECK(r.gt_ci.lo == g.lo);
  CHECK(r.gt_ci.hi == g.hi);
  CHECK(r.robot_ci.lo == b.lo);
  CHECK(r.robot_ci.hi == b.hi);
}

// Minimal RFC 4180 reader: rows of fields, quotes and doubled quotes handled.
std::vector<std::vector<std::string>> ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
        field += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field), field.clear();
    } else if (c == '\n') {
      row.push_back(field), field.clear();
      rows.push_back(row), row.clear();
    } else {
      field += c;
    }
  }
  REQUIRE_FALSE(quoted);
  REQUIRE(field.empty());  // every line ends in a newline
  return rows;
}

// Checks the shape: a header and `data_rows` rows, all as wide as the header.
std::vector<std::vector<std::string>> CheckCsv(const fs::path& path, size_t data_rows) {
  INFO(path);
  auto rows = ReadCsv(path);
  REQUIRE(rows.size() == data_rows + 1);
  for (const auto& r : rows) CHECK(r.size() == rows[0].size());
  return rows;
}

tb::CampaignInfo Info() {
  tb::CampaignInfo c;
  c.id = 42;
  c.name = "report test";
  c.scenario_yaml = "# resolved\nname: \"report test\"\n";
  c.scenario_hash = "0123456789abcdef";
  c.code_version = "v9.8.7-test-version";
  c.seed = 777;
  c.scene = "/abs/table.xml";
  c.total_trials = 14;
  c.created_at = "2024-01-02T03:04:05Z";
  c.finished = true;
  return c;
}

// gnuplot-nox is installed by scripts/setup.sh; the plot test needs it.
bool FindGnuplotMissing() { return std::system("command -v gnuplot >/dev/null 2>&1") != 0; }

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "report" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("report tables match hand counts", "[campaign][report]") {
  const tb::ReportTables t = tb::BuildReport(Records());

  CheckRow(t.overall, 14, 2, 12, 6, 5);
  REQUIRE(t.by_scene.size() == 2);  // sorted: "shelf, high" < "table"
  CHECK(t.by_scene[0].scene == kShelf);
  CheckRow(t.by_scene[0], 6, 1, 5, 2, 1);
  CHECK(t.by_scene[1].scene == "table");
  CheckRow(t.by_scene[1], 8, 1, 7, 4, 4);
  CHECK(t.by_scene[1].gt_rate() == Approx(4.0 / 7.0));

  REQUIRE(t.by_type.size() == 2);
  CHECK(t.by_type[0].grasp_type == "pinch");
  CheckRow(t.by_type[0], 7, 2, 5, 2, 3);
  CHECK(t.by_type[1].grasp_type == "wide");
  CheckRow(t.by_type[1], 7, 0, 7, 4, 2);

  REQUIRE(t.by_scene_type.size() == 4);
  CheckRow(t.by_scene_type[0], 2, 1, 1, 0, 0);  // shelf/pinch
  CheckRow(t.by_scene_type[1], 4, 0, 4, 2, 1);  // shelf/wide
  CheckRow(t.by_scene_type[2], 5, 1, 4, 2, 3);  // table/pinch
  CheckRow(t.by_scene_type[3], 3, 0, 3, 2, 1);  // table/wide
  CHECK(t.by_scene_type[3].scene == "table");
  CHECK(t.by_scene_type[3].grasp_type == "wide");

  REQUIRE(t.outcomes_by_type.size() == 2);
  const auto& pinch = t.outcomes_by_type[0];
  CHECK(pinch.grasp_type == "pinch");
  CHECK(pinch.trials == 7);
  CHECK(pinch.counts[tb::OutcomeIndex(Outcome::kSuccess)] == 3);
  CHECK(pinch.counts[tb::OutcomeIndex(Outcome::kClosedEmpty)] == 1);
  CHECK(pinch.counts[tb::OutcomeIndex(Outcome::kEarlyContact)] == 1);
  CHECK(pinch.counts[tb::OutcomeIndex(Outcome::kSimError)] == 2);
  const auto& wide = t.outcomes_by_type[1];
  CHECK(wide.trials == 7);
  for (const Outcome o :
       {Outcome::kLost, Outcome::kTooWide, Outcome::kUnreachable, Outcome::kNoSideContact, Outcome::kOpenedNoContact})
    CHECK(wide.counts[tb::OutcomeIndex(o)] == 1);
  CHECK(wide.counts[tb::OutcomeIndex(Outcome::kSuccess)] == 2);
  CHECK(wide.counts[tb::OutcomeIndex(Outcome::kSimError)] == 0);

  CHECK(t.confusion.tp == 4);
  CHECK(t.confusion.fp == 1);
  CHECK(t.confusion.fn == 2);
  CHECK(t.confusion.tn == 5);
  CHECK(t.confusion.precision() == Approx(0.8));
  CHECK(t.confusion.recall() == Approx(4.0 / 6.0));
  CHECK(t.confusion.accuracy() == Approx(0.75));

  REQUIRE(t.outcome_confusion.size() == 8);  // every class with a verdict: not sim_error, hardware_fault
  const auto cls = [&](Outcome o) {
    for (const auto& r : t.outcome_confusion)
      if (r.outcome == o) return std::make_pair(r.gt_success, r.gt_failure);
    FAIL("missing outcome class");
    return std::make_pair(-1, -1);
  };
  CHECK(cls(Outcome::kSuccess) == std::make_pair(4, 1));
  CHECK(cls(Outcome::kLost) == std::make_pair(1, 0));
  CHECK(cls(Outcome::kNoSideContact) == std::make_pair(1, 0));
  CHECK(cls(Outcome::kClosedEmpty) == std::make_pair(0, 1));
  CHECK(cls(Outcome::kEarlyContact) == std::make_pair(0, 1));
  CHECK(cls(Outcome::kUnreachable) == std::make_pair(0, 1));
}

TEST_CASE("empty input gives empty tables and undefined rates", "[campaign][report]") {
  const tb::ReportTables t = tb::BuildReport({});
  CHECK(t.by_scene.empty());
  CHECK(t.overall.tested == 0);
  CHECK(std::isnan(t.overall.gt_rate()));
  CHECK(std::isnan(t.confusion.precision()));
  CHECK(t.overall.gt_ci.lo == 0.0);
  CHECK(t.overall.gt_ci.hi == 1.0);
}

TEST_CASE("WriteReport writes parseable CSVs, Markdown with the header, and a plot", "[campaign][report]") {
  const fs::path out = FreshDir("full") / "report";
  const tb::ReportTables t = tb::BuildReport(Records());
  INFO("gnuplot must be on PATH (scripts/setup.sh installs gnuplot-nox)");
  REQUIRE_FALSE(FindGnuplotMissing());
  tb::WriteReport(t, Info(), out.string());

  const auto scenes = CheckCsv(out / "success_by_scene.csv", 2);
  CHECK(scenes[0][0] == "scene");
  CHECK(scenes[1][0] == kShelf);  // quoted field read back whole
  CHECK(scenes[2][0] == "table");
  // columns: scene,trials,sim_errors,tested,gt_successes,gt_rate,gt_ci_lo,gt_ci_hi,robot_successes,...
  CHECK(scenes[2][1] == "8");
  CHECK(scenes[2][2] == "1");
  CHECK(scenes[2][3] == "7");
  CHECK(scenes[2][4] == "4");
  CHECK(std::stod(scenes[2][5]) == Approx(4.0 / 7.0).margin(1e-6));
  CHECK(std::stod(scenes[2][6]) == Approx(tb::Wilson95(4, 7).lo).margin(1e-6));
  CHECK(scenes[2][8] == "4");
  CheckCsv(out / "success_by_type.csv", 2);
  const auto st = CheckCsv(out / "success_by_scene_type.csv", 4);
  CHECK(st[0][1] == "grasp_type");
  const auto oc = CheckCsv(out / "outcomes_by_type.csv", 2);
  CHECK(oc[0].size() == 2 + tb::kOutcomeCount);
  CHECK(oc[0][oc[0].size() - 2] == "sim_error");
  CHECK(oc[0].back() == "hardware_fault");
  CHECK(oc[1][oc[1].size() - 2] == "2");  // pinch sim errors
  CHECK(oc[1].back() == "0");
  const auto cf = CheckCsv(out / "confusion.csv", 2 + 8);
  CHECK(cf[1] == std::vector<std::string>{"binary", "success", "4", "1", "5"});
  CHECK(cf[2] == std::vector<std::string>{"binary", "not_success", "2", "5", "7"});

  const std::string md = tb::testing::ReadBytes(out / "report.md");
  CHECK_THAT(md, Catch::Matchers::Contains("v9.8.7-test-version"));
  CHECK_THAT(md, Catch::Matchers::Contains("| campaign id | 42 |"));
  CHECK_THAT(md, Catch::Matchers::Contains("0123456789abcdef"));
  CHECK_THAT(md, Catch::Matchers::Contains("2024-01-02T03:04:05Z"));
  CHECK_THAT(md, Catch::Matchers::Contains("| seed | 777 |"));
  CHECK_THAT(md, Catch::Matchers::Contains("4/7 (57.1 %)"));
  CHECK_THAT(md, Catch::Matchers::Contains("precision (robot says success and it was): 80.0 %"));
  CHECK(tb::testing::ReadBytes(out / "scenario.yaml") == Info().scenario_yaml);

  CHECK(fs::exists(out / "success_by_scene.gp"));
  const std::string png = tb::testing::ReadBytes(out / "success_by_scene.png");
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  CHECK_THAT(md, Catch::Matchers::Contains("success_by_scene.png"));
}

TEST_CASE("without gnuplot the script is written and nothing fails", "[campaign][report]") {
  const fs::path out = FreshDir("nognuplot") / "report";
  const std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (out.parent_path() / "no-such-bin").c_str(), 1);
  CHECK_NOTHROW(tb::WriteReport(tb::BuildReport(Records()), Info(), out.string()));
  ::setenv("PATH", saved.c_str(), 1);
  CHECK(fs::exists(out / "report.md"));
  CHECK(fs::exists(out / "success_by_scene.gp"));
  CHECK_FALSE(fs::exists(out / "success_by_scene.png"));
}

TEST_CASE("the output directory is replaced whole or not at all", "[campaign][report]") {
  const fs::path base = FreshDir("atomic");
  const fs::path out = base / "report";
  const auto t = tb::BuildReport(Records());
  tb::WriteReport(t, Info(), out.string());
  std::ofstream(out / "stale.txt") << "from an older report\n";
  tb::WriteReport(t, Info(), out.string() + "/");  // trailing slash is the same directory
  CHECK(fs::exists(out / "report.md"));
  CHECK_FALSE(fs::exists(out / "stale.txt"));

  const fs::path other = base / "precious";
  fs::create_directories(other);
  std::ofstream(other / "thesis.tex") << "do not delete\n";
  CHECK_THROWS_WITH(tb::WriteReport(t, Info(), other.string()), Catch::Matchers::Contains("refusing"));
  CHECK(fs::exists(other / "thesis.tex"));
  CHECK_FALSE(fs::exists(other / "report.md"));
  // No temporary directory left behind.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(base)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 2);  // report/ and precious/
}

TEST_CASE("a report over several campaigns lists each and keeps each resolved scenario", "[campaign][report]") {
  const fs::path out = FreshDir("multi") / "report";
  tb::CampaignInfo a = Info();
  tb::CampaignInfo b = Info();
  b.id = 43;
  b.name = "second/scene";
  b.scenario_yaml = "# resolved\nname: \"second/scene\"\n";
  b.code_version = "v1.2.3-other";
  tb::WriteReport(tb::BuildReport(Records()), std::vector<tb::CampaignInfo>{a, b}, out.string());
  const std::string md = tb::testing::ReadBytes(out / "report.md");
  CHECK_THAT(md, Catch::Matchers::Contains("Report over 2 campaigns"));
  CHECK_THAT(md, Catch::Matchers::Contains("| 42 | report test |"));
  CHECK_THAT(md, Catch::Matchers::Contains("v1.2.3-other"));
  CHECK_THAT(md, Catch::Matchers::Contains("v9.8.7-test-version"));
  CHECK(tb::testing::ReadBytes(out / "scenarios" / "42_report_test.yaml") == a.scenario_yaml);
  CHECK(tb::testing::ReadBytes(out / "scenarios" / "43_second_scene.yaml") == b.scenario_yaml);
  CHECK_FALSE(fs::exists(out / "scenario.yaml"));
  CHECK_THROWS(tb::WriteReport(tb::BuildReport(Records()), std::vector<tb::CampaignInfo>{}, out.string()));
}
