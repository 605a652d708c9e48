// `testbed serve-robot` and `testbed run --robot` as a user runs them, in two processes on 127.0.0.1
// (docs/robot_server.md):
//   - an EGA campaign (camera, perception, reflex, FSR fingertips) over the loopback robot writes the
//     same trials and the same paper tables as in-process;
//   - a generator that needs the simulator itself (ega_oracle) is refused before anything is written;
//   - a robot killed mid-campaign ends `run` with exit 1 and a message naming the robot; the stored
//     trials are kept, and the same command against a new robot finishes with the same tables.
// About 40 s.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <regex>
#include <thread>

#include "campaign/results_store.h"
#include "tests/apps/cli_harness.h"
#include "tests/apps/trial_compare.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

struct Server {
  pid_t pid = -1;
  std::string url;
};

// serve-robot on a free port; waits (up to 20 s) for the address it prints.
Server StartServer(const fs::path& dir, const std::string& scene, const std::string& tag) {
  Server s;
  const fs::path out = dir / ("serve_" + tag + ".out");
  s.pid = tb::testing::SpawnTestbed({"serve-robot", "--scene", scene, "--port", "0", "--clients", "1"}, out,
                                    dir / ("serve_" + tag + ".err"));
  const std::regex re("listening on (tcp://127\\.0\\.0\\.1:[0-9]+)");
  for (int k = 0; k < 200 && s.url.empty(); ++k) {
    std::smatch m;
    const std::string text = tb::testing::ReadBytes(out);
    if (std::regex_search(text, m, re))
      s.url = m[1];
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  REQUIRE_FALSE(s.url.empty());
  return s;
}

std::vector<tb::TrialRecord> Trials(const fs::path& db) {
  tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(db.string());
  const std::vector<tb::CampaignInfo> c = store.Campaigns();
  REQUIRE(c.size() == 1);
  return store.Trials(c[0].id);
}

void RequireSameOutputs(const fs::path& a_dir, const fs::path& a_db, const fs::path& b_dir, const fs::path& b_db) {
  for (const char* f : {"paper_table1.csv", "paper_table2.csv", "paper_verdict.csv", "ega_types.csv",
                        "success_by_scene.csv", "confusion.csv"}) {
    INFO(f);
    CHECK(tb::testing::ReadBytes(a_dir / f) == tb::testing::ReadBytes(b_dir / f));
    CHECK_FALSE(tb::testing::ReadBytes(a_dir / f).empty());
  }
  const std::vector<tb::TrialRecord> a = Trials(a_db), b = Trials(b_db);
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    INFO(tb::testing::DiffTrials(a[i], b[i]));
    CHECK(tb::testing::DiffTrials(a[i], b[i]).empty());
  }
}

}  // namespace

TEST_CASE("testbed run --robot: the loopback robot gives the in-process trials and tables", "[apps][cli][robot]") {
  const fs::path dir = tb::testing::ScratchRoot() / "cli_robot";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scenario = std::string(TB_SOURCE_DIR) + "/tests/data/plate_robot.yaml";
  const std::string scene = std::string(TB_SOURCE_DIR) + "/models/scenes/plate.xml";

  tb::testing::CliResult local = tb::testing::RunTestbed(
      {"run", scenario, "--db", (dir / "local.sqlite").string(), "-j", "1", "--report", (dir / "local").string(), "-q"},
      dir);
  INFO(local.err);
  REQUIRE(local.code == 0);
  const size_t total = Trials(dir / "local.sqlite").size();
  REQUIRE(total > 10);

  Server robot = StartServer(dir, scene, "a");
  tb::testing::CliResult remote =
      tb::testing::RunTestbed({"run", scenario, "--db", (dir / "remote.sqlite").string(), "--robot", robot.url,
                               "--report", (dir / "remote").string(), "-q"},
                              dir);
  INFO(remote.err);
  REQUIRE(remote.code == 0);
  CHECK(tb::testing::WaitExit(robot.pid) == 0);  // --clients 1: it exits after the campaign
  RequireSameOutputs(dir / "local", dir / "local.sqlite", dir / "remote", dir / "remote.sqlite");

  SECTION("a robot killed mid-campaign: run exits 1, the stored trials are kept, a new robot finishes it") {
    const fs::path db = dir / "killed.sqlite";
    Server doomed = StartServer(dir, scene, "b");
    const pid_t run = tb::testing::SpawnTestbed(
        {"run", scenario, "--db", db.string(), "--robot", doomed.url, "--report", (dir / "killed").string()},
        dir / "killed.out", dir / "killed.err");
    // Kill the robot as soon as the first trial is stored (the progress line says so); the campaign
    // needs seconds more.
    const std::regex progress("\\[ *[0-9]+/ *[0-9]+\\]");  // the first progress line, whatever its count
    for (int k = 0; k < 1500; ++k) {
      if (std::regex_search(tb::testing::ReadBytes(dir / "killed.err"), progress)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(doomed.pid, SIGKILL);
    tb::testing::WaitExit(doomed.pid);
    const int code = tb::testing::WaitExit(run);
    const std::string err = tb::testing::ReadBytes(dir / "killed.err");
    INFO(err);
    CHECK(code == 1);
    CHECK_THAT(err, Contains(doomed.url) && Contains("connection") && Contains("kept"));
    const size_t stored = Trials(db).size();
    CHECK(stored > 0);
    CHECK(stored < total);
    // What was stored before the robot died is exactly what in-process gives for those trials: the
    // trial the lost link cut short is not among them.
    const std::vector<tb::TrialRecord> all = Trials(dir / "local.sqlite");
    for (const tb::TrialRecord& r : Trials(db)) {
      REQUIRE(r.trial_index < static_cast<int>(all.size()));
      INFO(tb::testing::DiffTrials(all[static_cast<size_t>(r.trial_index)], r));
      CHECK(tb::testing::DiffTrials(all[static_cast<size_t>(r.trial_index)], r).empty());
    }

    Server again = StartServer(dir, scene, "c");
    tb::testing::CliResult resumed = tb::testing::RunTestbed(
        {"run", scenario, "--db", db.string(), "--robot", again.url, "--report", (dir / "killed").string(), "-q"}, dir);
    INFO(resumed.err);
    REQUIRE(resumed.code == 0);
    CHECK(tb::testing::WaitExit(again.pid) == 0);
    RequireSameOutputs(dir / "local", dir / "local.sqlite", dir / "killed", db);
  }
}

TEST_CASE("testbed run --robot: a source that plans from the simulator itself is refused, naming the field",
          "[apps][cli][robot]") {
  const fs::path dir = tb::testing::ScratchRoot() / "cli_robot_oracle";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Server cup = StartServer(dir, std::string(TB_SOURCE_DIR) + "/models/scenes/cup.xml", "oracle");
  const tb::testing::CliResult r =
      tb::testing::RunTestbed({"run", std::string(TB_SOURCE_DIR) + "/scenarios/ablation/oracle_cup.yaml", "--db",
                               (dir / "oracle.sqlite").string(), "--robot", cup.url, "-q"},
                              dir);
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("generator.ega_oracle") && Contains("cannot run on the robot at " + cup.url));
  CHECK_FALSE(fs::exists(dir / "oracle.sqlite"));  // nothing written
  ::kill(cup.pid, SIGTERM);
  CHECK(tb::testing::WaitExit(cup.pid) == 0);
}
