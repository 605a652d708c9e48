// The malformed-input corpus tests/data/bad/ (scenarios, MJCF scenes, calibration files, images)
// plus damaged databases made here from a good one. Every case, through the real binary: non-zero
// exit, "error: <file>" and the field on stderr, nothing written (no report, no JSON), and an
// existing good results database left byte-for-byte unchanged. A file in tests/data/bad/ without a
// case here fails the test, so the corpus and its expectations stay together.
#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/apps/cli_harness.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using tb::testing::CliResult;
using tb::testing::ReadBytes;
using tb::testing::RunTestbed;
using tb::testing::WriteBytes;

namespace {

const fs::path kData = fs::path(TB_SOURCE_DIR) / "tests" / "data";
const fs::path kBad = kData / "bad";

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "bad_corpus" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void RawExec(const fs::path& db, const char* sql) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  REQUIRE(sqlite3_exec(h, sql, nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(h);
}

// A finished campaign (cup_small, 6 trials), run once per process: every section of a test case
// re-runs the code before it, so making it per section ran 30+ campaigns (minutes under ASan).
const fs::path& GoodDbMaster() {
  static const fs::path master = [] {
    const fs::path dir = FreshDir("good_master");
    fs::path db = dir / "good.sqlite";
    const CliResult r =
        RunTestbed({"run", (kData / "cup_small.yaml").string(), "--db", db.string(), "--no-report", "-q"}, dir);
    INFO(r.err);
    REQUIRE(r.code == 0);
    return db;
  }();
  return master;
}

// A fresh copy of the good database in dir/good.sqlite.
fs::path GoodDb(const fs::path& dir) {
  fs::path db = dir / "good.sqlite";
  fs::copy_file(GoodDbMaster(), db, fs::copy_options::overwrite_existing);
  return db;
}

void RequireError(const CliResult& r, const fs::path& file, const std::vector<std::string>& needles) {
  INFO("stderr: " << r.err.substr(0, 2000));
  CHECK(r.code == 1);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Contains("error: " + file.string()));
  for (const std::string& n : needles) CHECK_THAT(r.err, Contains(n));
  CHECK(r.err.find("starting campaign") == std::string::npos);
}

// Scenario and scene files: what stderr must name besides the file.
const std::map<std::string, std::vector<std::string>> kScenarioCases = {
    {"bad_mode.yaml", {":5:", "grasps[0].mode", "'squeeze'"}},
    {"badattr_scene.yaml", {"scene: ", "badattr_scene.xml", "frobnicate"}},
    {"broken_scene.yaml", {"scene: ", "broken_scene.xml", "XML"}},
    {"colour_range.yaml", {"randomise.cup.colour_range"}},
    {"deep_nesting.yaml", {"YAML nesting too deep"}},
    {"duplicate_grasp.yaml", {"grasps[1].name", "unique"}},
    {"empty.yaml", {"(top level)", "expected a map"}},
    {"grip_force_limit.yaml", {"execution.grip_force", "safety limit"}},
    {"huge_trials.yaml", {"layouts: ", "1073741825 x 1 grasp slots = 1073741825 trials", "at most 10000000"}},
    {"long_hold.yaml", {"execution.hold_time", "steps per trial"}},
    {"long_settle.yaml", {"settle_time", "steps per trial"}},
    {"missing_scene.yaml", {"scene: ", "no_such_scene.xml"}},
    {"nan_value.yaml", {"settle_time", "finite"}},
    {"negative_opening.yaml", {"grasps[0].opening", "> 0"}},
    {"nogripper_scene.yaml", {"scene: ", "nogripper_scene.xml", "gripper"}},
    {"not_a_map.yaml", {"(top level)", "a list"}},
    {"opening_stroke.yaml", {"grasps.wide_open.opening", "stroke"}},
    {"parallel.yaml", {":8:", "grasps[0].closing", "parallel"}},
    {"scene_dir.yaml", {"scene: ", "models/scenes"}},
    {"shake_cycles.yaml", {"execution.shake_cycles", "steps per trial"}},
    {"short_vector.yaml", {"grasps[0].position", "3 numbers"}},
    {"slow_approach.yaml", {"execution.approach_speed", "steps per trial"}},
    {"syntax.yaml", {":4:", "YAML syntax error"}},
    {"tiny_timestep.yaml", {"timestep: expected at least"}},
    {"typo.yaml", {":5:", "execution.grip_forse", "grip_force"}},
    {"unknown_body.yaml", {"randomise.mug", "'mug'"}},
    {"unknown_frame.yaml", {"grasps.on_bottle.frame", "'bottle'"}},
    {"unknown_generator.yaml", {"generator.name", "telepathy"}},
    {"wrong_type.yaml", {":4:", "layouts", "expected an integer"}},
    {"yaw_range.yaml", {"randomise.cup.yaw_deg"}},
    {"zero_approach.yaml", {"grasps[0].approach", "non-zero"}},
    {"zero_trials.yaml", {"layouts", ">= 1"}},
};
// Scene files used by the cases above (not run on their own).
const std::set<std::string> kSceneFiles = {"badattr_scene.xml", "broken_scene.xml", "nogripper_scene.xml"};
// Calibration files, given to `perceive` with a good image pair.
const std::map<std::string, std::vector<std::string>> kCalibrationCases = {
    {"calib_bad_K.yaml", {"K1", "3x3"}},       {"calib_empty.yaml", {"empty"}},
    {"calib_garbage.yaml", {"cannot parse"}},  {"calib_missing_key.yaml", {"image_height", "missing"}},
    {"calib_nan.yaml", {"'T'", "non-finite"}}, {"calib_directory", {"directory"}},
};
// Images, given to `perceive` as the left image with a good calibration.
const std::map<std::string, std::vector<std::string>> kImageCases = {
    {"empty.png", {"empty"}},           {"huge_header.png", {"40000x40000"}},
    {"text.png", {"cannot decode"}},    {"truncated.png", {"cannot decode"}},
    {"wrong_size.png", {"4x4", "8x8"}},
};

}  // namespace

TEST_CASE("the bad-input corpus: every file has a case, at least 30 cases", "[apps][cli][errors][corpus]") {
  std::set<std::string> covered(kSceneFiles);
  for (const auto* cases : {&kScenarioCases, &kCalibrationCases, &kImageCases}) {
    for (const auto& [name, needles] : *cases) {
      CHECK(fs::exists(kBad / name));
      covered.insert(name);
    }
  }
  for (const auto& e : fs::directory_iterator(kBad)) {
    INFO(e.path());
    CHECK(covered.count(e.path().filename().string()) == 1);
  }
  constexpr size_t kDatabaseCases = 7;  // below
  CHECK(kScenarioCases.size() + kCalibrationCases.size() + kImageCases.size() + kDatabaseCases >= 30);
}

TEST_CASE("bad scenarios and scenes: refused by validate and run, the database untouched",
          "[apps][cli][errors][corpus]") {
  const fs::path dir = FreshDir("scenarios");
  const fs::path db = GoodDb(dir);
  const std::string before = ReadBytes(db);
  const fs::path report = dir / "report";
  for (const auto& [name, needles] : kScenarioCases) {
    DYNAMIC_SECTION(name) {
      const fs::path file = kBad / name;
      RequireError(RunTestbed({"validate", file.string()}, dir), file, needles);
      RequireError(RunTestbed({"run", file.string(), "--db", db.string(), "--report", report.string()}, dir), file,
                   needles);
      CHECK(ReadBytes(db) == before);
      CHECK_FALSE(fs::exists(report));
    }
  }
}

TEST_CASE("bad calibration files and images: perceive refuses, naming the file, writing nothing",
          "[apps][cli][errors][corpus]") {
  const fs::path dir = FreshDir("perceive");
  const fs::path out = dir / "out" / "p.json";
  const std::string good_png = (kData / "grey_8x8.png").string(), good_calib = (kData / "calib_8x8.yaml").string();
  for (const auto& [name, needles] : kCalibrationCases) {
    DYNAMIC_SECTION(name) {
      const fs::path file = kBad / name;
      RequireError(RunTestbed({"perceive", "--left", good_png, "--right", good_png, "--calib", file.string(), "--out",
                               out.string()},
                              dir),
                   file, needles);
      CHECK_FALSE(fs::exists(out));
    }
  }
  for (const auto& [name, needles] : kImageCases) {
    DYNAMIC_SECTION(name) {
      const fs::path file = kBad / name;
      const CliResult r = RunTestbed(
          {"perceive", "--left", file.string(), "--right", good_png, "--calib", good_calib, "--out", out.string()},
          dir);
      RequireError(r, file, needles);
      CHECK(r.err.find("Assertion") == std::string::npos);
      CHECK_FALSE(fs::exists(out));
    }
  }
}

TEST_CASE("bad databases: run, campaigns and report refuse them, unchanged", "[apps][cli][errors][corpus]") {
  const fs::path dir = FreshDir("databases");
  const fs::path good = GoodDb(dir);
  const std::string good_bytes = ReadBytes(good);
  REQUIRE(good_bytes.size() > size_t{3} * 4096);
  // name -> (how to make it from a copy of the good database, what stderr must say)
  struct Case {
    std::string name;
    std::function<void(const fs::path&)> make;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {"text.sqlite", [](const fs::path& f) { WriteBytes(f, std::string(8192, 'x')); },
       "not an SQLite results database"},
      {"foreign.sqlite",
       [](const fs::path& f) {
         fs::remove(f);
         RawExec(f, "CREATE TABLE notes (t TEXT)");
       },
       "not a results database"},
      {"garbage_pages.sqlite",
       [&](const fs::path& f) {
         std::string b = good_bytes;
         for (size_t i = 4096; i < b.size(); ++i) b[i] = static_cast<char>(0x3C ^ (i * 13));
         WriteBytes(f, b);
       },
       "corrupt"},
      {"truncated.sqlite", [&](const fs::path& f) { WriteBytes(f, good_bytes.substr(0, 4096 + 1000)); }, "corrupt"},
      {"no_trials_table.sqlite", [](const fs::path& f) { RawExec(f, "DROP TABLE trials"); },
       "table 'trials' is missing"},
      {"no_outcome_column.sqlite", [](const fs::path& f) { RawExec(f, "ALTER TABLE trials DROP COLUMN outcome"); },
       "table 'trials' has no column 'outcome'"},
      {"newer_schema.sqlite", [](const fs::path& f) { RawExec(f, "PRAGMA user_version=99"); }, "schema version 99"},
  };
  const std::string scenario = (kData / "cup_small.yaml").string();
  const fs::path report = dir / "report";
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const fs::path db = dir / c.name;
      fs::copy_file(good, db, fs::copy_options::overwrite_existing);
      c.make(db);
      const std::string before = ReadBytes(db);
      for (const std::vector<std::string>& args :
           {std::vector<std::string>{"run", scenario, "--db", db.string(), "--report", report.string()},
            std::vector<std::string>{"campaigns", "--db", db.string()},
            std::vector<std::string>{"report", "--db", db.string(), "--out", report.string()}}) {
        INFO(args[0]);
        const CliResult r = RunTestbed(args, dir);
        INFO("stderr: " << r.err);
        CHECK(r.code == 1);
        CHECK_THAT(r.err, Contains("error: " + db.string()) && Contains(c.needle));
        CHECK(ReadBytes(db) == before);
        CHECK_FALSE(fs::exists(report));
      }
    }
  }
  CHECK(ReadBytes(good) == good_bytes);
}
