// Kill/resume soak (issue 12): a campaign SIGKILLed at 12 seeded random moments — two of them in the
// window after the last trial is stored, while the report is being written — and resumed each time
// ends with exactly the trials and the report tables of one uninterrupted run.
#include <signal.h>
#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "campaign/results_store.h"
#include "tests/apps/cli_harness.h"
#include "tests/apps/trial_compare.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using tb::testing::ReadBytes;
using tb::testing::RunTestbed;
using tb::testing::SpawnTestbed;
using tb::testing::WaitExit;

namespace {

// Trials stored in the database (0 if it cannot be read yet).
int StoredTrials(const fs::path& db) {
  if (!fs::exists(db)) return 0;
  sqlite3* h = nullptr;
  int n = 0;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT COUNT(*) FROM trials", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return n;
}

const char* kTables[] = {"confusion.csv", "outcomes_by_type.csv", "success_by_scene.csv", "success_by_scene_type.csv",
                         "success_by_type.csv"};

}  // namespace

TEST_CASE("SIGKILL at 12 random moments, report window included: the same trials and tables", "[apps][cli][issue12]") {
  const fs::path dir = tb::testing::ScratchRoot() / "kill_soak";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = tb::testing::CupSmallScenario(dir, "soak.yaml", "layouts: 12\n");  // 36 trials, no GL

  // The reference: one uninterrupted run, timed.
  const fs::path ref_db = dir / "ref.sqlite", ref_report = dir / "ref_report";
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(
      RunTestbed({"run", file.string(), "--db", ref_db.string(), "--report", ref_report.string(), "-q"}, dir).code ==
      0);
  const double clean_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const fs::path db = dir / "soak.sqlite", report = dir / "report";
  const std::vector<std::string> cmd{"run", file.string(), "--db", db.string(), "--report", report.string(), "-q"};
  std::mt19937_64 rng(20261217);
  int kills = 0, window_kills = 0, runs = 0;
  while (kills < 12 && runs < 60) {
    ++runs;
    const pid_t pid = SpawnTestbed(cmd, dir / "out.txt", dir / "err.txt");
    if (kills >= 10) {
      // Into the report window: wait until every trial is stored, then kill at once.
      for (int i = 0; i < 20000 && StoredTrials(db) < 36; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      kill(pid, SIGKILL);
    } else {
      std::uniform_real_distribution<double> at(0.0, 1.1 * clean_s);
      std::this_thread::sleep_for(std::chrono::duration<double>(at(rng)));
      kill(pid, SIGKILL);
    }
    const int code = WaitExit(pid);
    if (code == -SIGKILL) {
      ++kills;
      if (StoredTrials(db) == 36) ++window_kills;
    } else {
      REQUIRE(code == 0);  // finished before the kill: start again from a fresh database
      fs::remove(db);
      fs::remove_all(report);
    }
  }
  INFO("runs " << runs << ", kills " << kills << ", in the report window " << window_kills);
  REQUIRE(kills == 12);
  CHECK(window_kills >= 1);

  // Resume to the end; then the stored trials and every table equal the reference.
  const tb::testing::CliResult last = RunTestbed(cmd, dir);
  INFO("stderr: " << last.err);
  REQUIRE(last.code == 0);
  tb::ResultsStore a = tb::ResultsStore::OpenReadOnly(ref_db.string());
  tb::ResultsStore b = tb::ResultsStore::OpenReadOnly(db.string());
  REQUIRE(b.Campaigns().size() == 1);  // resumed every time, never restarted
  CHECK(tb::testing::DiffTrialLists(a.Trials(a.Campaigns()[0].id), b.Trials(b.Campaigns()[0].id)) == "");
  for (const char* t : kTables) {
    INFO(t);
    CHECK(ReadBytes(report / t) == ReadBytes(ref_report / t));
  }
}
