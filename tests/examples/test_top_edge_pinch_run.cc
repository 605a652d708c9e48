// The worked example of docs/developing.md end to end, as a newcomer runs it:
//   testbed run examples/top_edge_pinch/plate.yaml --db <scratch> --report <scratch>
// and the checks the guide tells them to read: the campaign's generator, its row in the success
// tables (tested > 0), and an independent property from the store's ground-truth columns: every
// executed pinch lies on the plate (within its true radius of the settled plate's centre), although
// the source only saw the robot's camera images. No success rate is asserted.
// The same for the perception-stage example (examples/perception_stage/plate.yaml, generator
// ega_table_filter): its Table I row "plate [table_filter]" is tested, and every executed EGA's pair
// lies within the stage's height band above the table (the stored primitive positions).
// Also: an unknown generator name is refused, listing the registered ones (top_edge_pinch among them).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "campaign/results_store.h"
#include "tests/apps/cli_harness.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;

namespace {
fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "examples" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The column `name` of the CSV row whose first field is `key` (and second `key2`, if given); "" if absent.
std::string CsvCell(const std::string& csv, const std::string& key, const std::string& name,
                    const std::string& key2 = "") {
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, cell, ',');) header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    for (std::istringstream r(line); std::getline(r, cell, ',');) row.push_back(cell);
    if (row.empty() || row[0] != key || (!key2.empty() && (row.size() < 2 || row[1] != key2))) continue;
    for (size_t c = 0; c < header.size() && c < row.size(); ++c)
      if (header[c] == name) return row[c];
  }
  return "";
}
}  // namespace

TEST_CASE("examples/top_edge_pinch/plate.yaml runs through testbed and is scored", "[examples]") {
  const fs::path dir = FreshDir("top_edge_pinch_run");
  const fs::path scenario = fs::path(TB_SOURCE_DIR) / "examples" / "top_edge_pinch" / "plate.yaml";
  const fs::path db = dir / "results.sqlite", report = dir / "report";
  const tb::testing::CliResult r = tb::testing::RunTestbed(
      {"run", scenario.string(), "--db", db.string(), "--report", report.string(), "--workers", "2", "-q"}, dir);
  INFO(r.err);
  REQUIRE(r.code == 0);

  // The report: the resolved scenario names the generator; the success-by-type table has its row.
  const std::string resolved = tb::testing::ReadBytes(report / "scenario.yaml");
  CHECK(resolved.find("top_edge_pinch") != std::string::npos);
  const std::string by_type = tb::testing::ReadBytes(report / "success_by_type.csv");
  const std::string tested = CsvCell(by_type, "top_edge_pinch", "tested");
  REQUIRE(!tested.empty());
  CHECK(std::stoi(tested) > 0);
  CHECK(tb::testing::ReadBytes(report / "report.md").find("top_edge_pinch") != std::string::npos);

  // The store: every executed grasp is a top_edge_pinch on the plate, by ground truth.
  tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(db.string());
  const auto campaigns = store.Campaigns();
  REQUIRE(campaigns.size() == 1);
  const std::vector<tb::TrialRecord> trials = store.Trials(campaigns[0].id);
  int executed = 0;
  for (const tb::TrialRecord& t : trials) {
    if (t.grasp_type.empty()) continue;  // a slot the source left empty (fewer edges than pinches)
    ++executed;
    CHECK(t.grasp_type == "top_edge_pinch");
    const nlohmann::json layout = nlohmann::json::parse(t.layout_json);
    REQUIRE(layout.contains("plate"));
    const Eigen::Vector2d centre(layout["plate"][0].get<double>(), layout["plate"][1].get<double>());
    const double from_centre = (t.grasp_position.head<2>() - centre).norm();
    INFO("trial " << t.trial_index << ": TCP " << from_centre << " m from the plate's centre");
    CHECK(from_centre <= 0.100 + 0.010);  // plate radius 100 mm (models/objects/plate), 10 mm of stereo error
    // The TCP is straight above the pinched edge, as the rule says (x, y of the perceived edge).
    CHECK((t.grasp_position.head<2>() - t.prim_i_pos.head<2>()).norm() < 1e-9);
    const nlohmann::json info = nlohmann::json::parse(t.plan_info);
    CHECK(info.at("generator") == "top_edge_pinch");
    CHECK(info.at("edges").get<int>() > 0);
  }
  CHECK(executed > 0);
}

TEST_CASE("an unknown generator is refused, naming the registered ones", "[examples]") {
  const fs::path dir = FreshDir("unknown_generator");
  std::string text = tb::testing::ReadBytes(fs::path(TB_SOURCE_DIR) / "examples" / "top_edge_pinch" / "plate.yaml");
  const std::string from = "name: top_edge_pinch";
  text.replace(text.find(from), from.size(), "name: top_edge_pinch_typo");
  const std::string scene = "../../models/scenes/plate.xml";
  text.replace(text.find(scene), scene.size(), (fs::path(TB_SOURCE_DIR) / "models/scenes/plate.xml").string());
  tb::testing::WriteBytes(dir / "typo.yaml", text);
  const fs::path db = dir / "results.sqlite";
  const tb::testing::CliResult r = tb::testing::RunTestbed(
      {"run", (dir / "typo.yaml").string(), "--db", db.string(), "--report", (dir / "report").string(), "-q"}, dir);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Catch::Contains("unknown grasp generator 'top_edge_pinch_typo'") &&
                        Catch::Contains("top_edge_pinch") && Catch::Contains("ega") && Catch::Contains("scripted"));
  CHECK(!fs::exists(dir / "report"));
  CHECK(!fs::exists(db));  // refused before anything is written
}

TEST_CASE("examples/perception_stage/plate.yaml: the reflex with the table filter has its own Table I row",
          "[examples]") {
  const fs::path dir = FreshDir("table_filter_run");
  const fs::path scenario = fs::path(TB_SOURCE_DIR) / "examples" / "perception_stage" / "plate.yaml";
  const fs::path db = dir / "results.sqlite", report = dir / "report";
  const tb::testing::CliResult r = tb::testing::RunTestbed(
      {"run", scenario.string(), "--db", db.string(), "--report", report.string(), "--workers", "2", "-q"}, dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string table1 = tb::testing::ReadBytes(report / "paper_table1.csv");
  const std::string tested = CsvCell(table1, "plate [table_filter]", "tested", "gr");
  INFO(table1);
  REQUIRE(!tested.empty());
  CHECK(std::stoi(tested) > 0);
  CHECK(tb::testing::ReadBytes(report / "report.md").find("plate [table_filter]") != std::string::npos);

  tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(db.string());
  const auto campaigns = store.Campaigns();
  REQUIRE(campaigns.size() == 1);
  int executed = 0;
  for (const tb::TrialRecord& t : store.Trials(campaigns[0].id)) {
    if (t.grasp_type.empty()) continue;
    ++executed;
    CHECK(t.filter_mode == "gr");
    for (const Eigen::Vector3d& X : {t.prim_i_pos, t.prim_j_pos}) {  // table at 0; band [5, 35] mm
      CHECK(X.z() >= 0.005);
      CHECK(X.z() <= 0.035);
    }
    const nlohmann::json info = nlohmann::json::parse(t.plan_info);
    CHECK(info.at("variant") == "table_filter");
    CHECK(info.at("table_filter").at("before").get<int>() - info.at("table_filter").at("dropped").get<int>() ==
          info.at("primitives").get<int>());
  }
  CHECK(executed > 0);
}
