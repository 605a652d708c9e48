// The testbed command line, run as a child process (TB_TESTBED_EXE):
//   - --help of the tool and of each subcommand; unknown or missing subcommands fail;
//   - validate prints the resolved scenario, or the error on stderr;
//   - run shows progress on stderr, stops after --stop-after (exit 130), resumes, writes the report;
//   - report regenerates the tables from the database;
//   - a run killed with SIGKILL (or stopped with SIGINT) resumes to exactly the uninterrupted result;
//   - bad input exits non-zero naming file and field, and creates no database.
// Every command gets an explicit --db and --report/--no-report so nothing lands in the working directory.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "tests/test_scratch.h"

#include "campaign/campaign_run.h"
#include "campaign/campaign_spec.h"
#include "campaign/results_store.h"
#include "tests/apps/cli_harness.h"
#include "tests/apps/trial_compare.h"
#include "tests/test_files.h"

extern char** environ;

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const std::string kExe = TB_TESTBED_EXE;
const fs::path kData = fs::path(TB_SOURCE_DIR) / "tests" / "data";

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// How a child ended: exit code, or the signal that killed it.
struct Ended {
  bool exited = false;
  int code = -1;   // if exited
  int signal = 0;  // if killed by a signal
};

Ended Wait(pid_t pid) {
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  Ended e;
  if (WIFEXITED(status)) {
    e.exited = true;
    e.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signal = WTERMSIG(status);
  }
  return e;
}

struct Result {
  int code = -1;  // exit code; -1 if killed by a signal
  std::string out, err;
};

// Runs the testbed with `args` to completion; stdout/stderr go through files in `dir`.
Result Testbed(const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<std::string> full{kExe};
  full.insert(full.end(), args.begin(), args.end());
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const Ended e = Wait(tb::testing::SpawnProgram(full, out, err));
  Result r;
  r.code = e.exited ? e.code : -1;
  r.out = tb::testing::ReadBytes(out);
  r.err = tb::testing::ReadBytes(err);
  return r;
}

// Opens the database read-only with the plain sqlite3 API (what an outside reader would do while a
// run is in progress or after it was killed). nullptr if it cannot be opened yet.
sqlite3* OpenReadOnly(const fs::path& db) {
  if (!fs::exists(db)) return nullptr;
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return nullptr;
  }
  sqlite3_busy_timeout(h, 2000);
  return h;
}

// The single integer (or text) result of `sql`; nullopt if the query fails (e.g. no table yet).
std::optional<std::string> Query(sqlite3* h, const char* sql) {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(h, sql, -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    return std::nullopt;
  }
  std::optional<std::string> v;
  if (sqlite3_step(st) == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(st, 0);
    v = t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  }
  sqlite3_finalize(st);
  return v;
}

int StoredTrials(const fs::path& db) {
  sqlite3* h = OpenReadOnly(db);
  if (h == nullptr) return -1;
  const std::optional<std::string> n = Query(h, "SELECT COUNT(*) FROM trials");
  sqlite3_close(h);
  return n ? std::stoi(*n) : -1;
}

// Waits until at least `n` trials are stored (the child keeps running); fails if the child ends
// first or nothing shows up within a minute.
void WaitForTrials(pid_t pid, const fs::path& db, int n) {
  const auto t0 = std::chrono::steady_clock::now();
  while (StoredTrials(db) < n) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) FAIL("the child ended before " << n << " trials were stored");
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(60)) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      FAIL("fewer than " << n << " trials stored after 60 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// The one campaign of a database and its trials, read back through the results store.
struct Stored {
  tb::CampaignInfo info;
  std::vector<tb::TrialRecord> trials;
};
Stored OnlyCampaign(const fs::path& db) {
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const std::vector<tb::CampaignInfo> cs = store.Campaigns();
  REQUIRE(cs.size() == 1);
  return {cs[0], store.Trials(cs[0].id)};
}

void RequireCompleteOnce(const std::vector<tb::TrialRecord>& trials, int total) {
  REQUIRE(static_cast<int>(trials.size()) == total);
  for (int i = 0; i < total; ++i) CHECK(trials[i].trial_index == i);
}

// A CSV file as rows of column name -> cell (the report's cells hold no commas or quotes).
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& p) {
  std::istringstream in(tb::testing::ReadBytes(p));
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(l);
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!l.empty() && l.back() == ',') cells.emplace_back();
    return cells;
  };
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    REQUIRE(cells.size() == header.size());
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

const char* const kReportFiles[] = {
    "report.md",    "success_by_scene.csv", "success_by_type.csv", "success_by_scene_type.csv", "outcomes_by_type.csv",
    "confusion.csv"};

}  // namespace

TEST_CASE("--help lists the subcommands and each subcommand's options", "[apps][cli]") {
  const fs::path dir = FreshDir("help");
  const Result top = Testbed({"--help"}, dir);
  CHECK(top.code == 0);
  for (const char* sub : {"run", "report", "validate", "campaigns", "bench"}) CHECK_THAT(top.out, Contains(sub));

  const std::map<std::string, std::vector<std::string>> options = {
      {"run", {"--db", "--workers", "--fresh", "--report", "--no-report", "--quiet", "--stop-after"}},
      {"report", {"--db", "--campaign", "--all", "--out"}},
      {"validate", {"scenarios"}},
      {"campaigns", {"--db"}},
      {"bench", {"--scenario", "--trials", "--workers"}},
  };
  for (const auto& [sub, opts] : options) {
    INFO(sub);
    const Result r = Testbed({sub, "--help"}, dir);
    CHECK(r.code == 0);
    for (const std::string& o : opts) CHECK_THAT(r.out, Contains(o));
  }

  const Result version = Testbed({"--version"}, dir);
  CHECK(version.code == 0);
  CHECK_THAT(version.out, Contains(tb::CodeVersion()));

  CHECK(Testbed({}, dir).code != 0);               // a subcommand is required
  CHECK(Testbed({"frobnicate"}, dir).code != 0);   // unknown subcommand
  CHECK(Testbed({"run", "--db"}, dir).code != 0);  // option without its value
}

TEST_CASE("validate prints the resolved scenario of a good file", "[apps][cli][validate]") {
  const fs::path dir = FreshDir("validate_good");
  const std::string file = (kData / "cup_small.yaml").string();
  const tb::Scenario s = tb::LoadScenario(file);
  const Result r = Testbed({"validate", file}, dir);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("# " + file + ": ok, " + std::to_string(s.total_trials()) + " trials, hash " +
                             tb::ScenarioHash(s)));
  CHECK_THAT(r.out, Contains(tb::ResolvedScenarioYaml(s)));
  // The printed text parses back to the same scenario (it is what gets stored with the results).
  const std::string yaml = r.out.substr(r.out.find('\n') + 1);
  CHECK(tb::ResolvedScenarioYaml(tb::ParseScenario(yaml, file, "")) == tb::ResolvedScenarioYaml(s));
}

TEST_CASE("bad input: non-zero exit, message naming file and field on stderr, no database", "[apps][cli][errors]") {
  const fs::path dir = FreshDir("bad_input");
  const fs::path bad = kData / "bad";
  // file -> what the message must contain besides the file name.
  std::vector<std::pair<fs::path, std::vector<std::string>>> cases = {
      {bad / "syntax.yaml", {":4:", "YAML syntax error"}},
      {bad / "typo.yaml", {":5:", "execution.grip_forse", "grip_force"}},
      {bad / "wrong_type.yaml", {":4:", "layouts", "expected an integer"}},
      {bad / "missing_scene.yaml", {"scene", "no_such_scene.xml"}},
      {bad / "unknown_body.yaml", {"randomise.mug", "'mug'"}},
      {bad / "unknown_frame.yaml", {"on_bottle", "frame", "'bottle'"}},
      {bad / "parallel.yaml", {":8:", "grasps[0].closing", "parallel"}},
  };
  tb::testing::WriteBytes(
      dir / "broken.xml",
      "<mujoco>\n  <worldbody>\n    <geom type=\"sphere\" size=\"0.1\"\n  </worldbody>\n</mujoco>\n");
  tb::testing::WriteBytes(dir / "broken.yaml", "scene: broken.xml\ngrasps:\n  - {name: g, position: [0, 0, 0.1]}\n");
  cases.push_back({dir / "broken.yaml", {"scene", (dir / "broken.xml").string(), "XML"}});

  for (const auto& [file, needles] : cases) {
    INFO(file);
    const fs::path db = dir / (file.stem().string() + ".sqlite");
    const fs::path report = dir / (file.stem().string() + "_report");
    for (const std::string& sub : {std::string("validate"), std::string("run")}) {
      INFO(sub);
      std::vector<std::string> args{sub, file.string()};
      if (sub == "run") args.insert(args.end(), {"--db", db.string(), "--report", report.string()});
      const Result r = Testbed(args, dir);
      INFO("stderr: " << r.err);
      CHECK(r.code != 0);
      CHECK(r.out.empty());
      CHECK_THAT(r.err, Contains("error: " + file.string()));
      for (const std::string& n : needles) CHECK_THAT(r.err, Contains(n));
      CHECK(r.err.find("starting campaign") == std::string::npos);
    }
    CHECK_FALSE(fs::exists(db));
    CHECK_FALSE(fs::exists(report));
  }

  {  // a scenario file that does not exist
    const Result r = Testbed({"run", (dir / "nope.yaml").string(), "--db", (dir / "nope.sqlite").string()}, dir);
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains("nope.yaml"));
    CHECK_FALSE(fs::exists(dir / "nope.sqlite"));
  }
}

TEST_CASE("run with a good file then a bad one runs nothing", "[apps][cli][errors]") {
  const fs::path dir = FreshDir("good_then_bad");
  const std::string good = (kData / "cup_small.yaml").string();
  // One file that fails to parse and one that parses but names a body the scene lacks.
  for (const char* name : {"typo.yaml", "unknown_body.yaml"}) {
    INFO(name);
    const std::string bad = (kData / "bad" / name).string();
    const fs::path db = dir / "results.sqlite";
    const fs::path report = dir / "report";
    const Result r = Testbed({"run", good, bad, "--db", db.string(), "--report", report.string()}, dir);
    INFO("stderr: " << r.err);
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains(bad));
    CHECK(r.err.find("starting campaign") == std::string::npos);
    CHECK_FALSE(fs::exists(db));
    CHECK_FALSE(fs::exists(report));
  }
}

TEST_CASE("run shows progress, --stop-after interrupts, a rerun resumes, report regenerates the tables",
          "[apps][cli][run]") {
  const fs::path dir = FreshDir("run_report");
  const std::string file = (kData / "cup_small.yaml").string();
  const fs::path db = dir / "results.sqlite";
  const fs::path report = dir / "report";

  // Interrupted after 2 trials: exit status 130, no report, two trials stored.
  const Result first =
      Testbed({"run", file, "--db", db.string(), "--report", report.string(), "--stop-after", "2"}, dir);
  INFO("first stderr: " << first.err);
  CHECK(first.code == 130);
  CHECK(first.out.empty());
  CHECK_THAT(first.err, Contains("starting campaign"));
  CHECK_THAT(first.err, Contains("6 trials (0 stored, 6 to run)"));
  CHECK_THAT(first.err, Contains("interrupted"));
  CHECK(StoredTrials(db) == 2);
  CHECK_FALSE(fs::exists(report));

  // The rerun resumes the same campaign, shows progress on stderr only, and reports.
  const Result second = Testbed({"run", file, "--db", db.string(), "--report", report.string(), "-j", "2"}, dir);
  INFO("second stderr: " << second.err);
  CHECK(second.code == 0);
  CHECK(second.out.empty());
  CHECK_THAT(second.err, Contains("resuming campaign"));
  CHECK_THAT(second.err, Contains("(2 stored, 4 to run)"));
  CHECK_THAT(second.err, Contains("100.0%"));
  CHECK_THAT(second.err, Contains("trials/s"));
  CHECK_THAT(second.err, Contains("6/6 stored"));
  const Stored st = OnlyCampaign(db);
  RequireCompleteOnce(st.trials, 6);
  CHECK(st.info.finished);
  for (const char* f : kReportFiles) CHECK(fs::is_regular_file(report / f));

  // `testbed report` from the database gives the same tables as the run's own report.
  const fs::path out = dir / "regenerated";
  const Result rep = Testbed({"report", "--db", db.string(), "--out", out.string()}, dir);
  INFO("report stderr: " << rep.err);
  CHECK(rep.code == 0);
  for (const char* f : kReportFiles) {
    INFO(f);
    REQUIRE(fs::is_regular_file(out / f));
    CHECK(tb::testing::ReadBytes(out / f) == tb::testing::ReadBytes(report / f));
  }

  // ... and the per-type table counts what the database holds.
  std::map<std::string, std::pair<int, int>> want;  // grasp type -> trials, ground-truth successes
  std::map<std::string, int> want_robot;
  for (const tb::TrialRecord& r : st.trials) {
    ++want[r.grasp_type].first;
    want[r.grasp_type].second += r.gt_success;
    want_robot[r.grasp_type] += r.outcome == tb::Outcome::kSuccess;
  }
  const auto rows = ReadCsv(out / "success_by_type.csv");
  REQUIRE(rows.size() == want.size());
  for (const auto& row : rows) {
    const std::string type = row.at("grasp_type");
    INFO(type);
    REQUIRE(want.count(type) == 1);
    CHECK(std::stoi(row.at("trials")) == want[type].first);
    CHECK(std::stoi(row.at("gt_successes")) == want[type].second);
    CHECK(std::stoi(row.at("robot_successes")) == want_robot[type]);
  }

  // `testbed campaigns` lists it as finished with all its trials.
  const Result list = Testbed({"campaigns", "--db", db.string()}, dir);
  CHECK(list.code == 0);
  CHECK_THAT(list.out, Contains("cup_small"));
  CHECK_THAT(list.out, Contains("6/6"));
  CHECK_THAT(list.out, Contains("yes"));

  // A report of a database that does not exist fails without creating it.
  const Result none = Testbed({"report", "--db", (dir / "none.sqlite").string(), "--out", (dir / "x").string()}, dir);
  CHECK(none.code != 0);
  CHECK_FALSE(fs::exists(dir / "none.sqlite"));
}

namespace {

constexpr int kResumeTotal = 10;  // cup_resume.yaml: 5 layouts x 2 grasps

// Runs cup_resume.yaml uninterrupted into `db` and returns its trials.
Stored Reference(const fs::path& dir) {
  const fs::path db = dir / "reference.sqlite";
  const Result r =
      Testbed({"run", (kData / "cup_resume.yaml").string(), "--db", db.string(), "--no-report", "-q", "-j", "1"}, dir);
  INFO("reference stderr: " << r.err);
  REQUIRE(r.code == 0);
  Stored s = OnlyCampaign(db);
  RequireCompleteOnce(s.trials, kResumeTotal);
  return s;
}

// After an interruption: the file is intact, holds k (min_k <= k < kResumeTotal) distinct trials of
// one unfinished campaign. Returns k.
int CheckInterrupted(const fs::path& db, int min_k) {
  sqlite3* h = OpenReadOnly(db);
  REQUIRE(h != nullptr);
  CHECK(Query(h, "PRAGMA integrity_check") == std::optional<std::string>("ok"));
  CHECK(Query(h, "SELECT COUNT(*) FROM campaigns") == std::optional<std::string>("1"));
  CHECK(Query(h, "SELECT finished FROM campaigns") == std::optional<std::string>("0"));
  const int k = std::stoi(Query(h, "SELECT COUNT(*) FROM trials").value_or("-1"));
  CHECK(Query(h, "SELECT COUNT(DISTINCT trial_index) FROM trials") == std::optional<std::string>(std::to_string(k)));
  const std::string out_of_range =
      "SELECT COUNT(*) FROM trials WHERE trial_index < 0 OR trial_index >= " + std::to_string(kResumeTotal);
  CHECK(Query(h, out_of_range.c_str()) == std::optional<std::string>("0"));
  sqlite3_close(h);
  CHECK(k >= min_k);
  CHECK(k < kResumeTotal);
  return k;
}

}  // namespace

TEST_CASE("a run killed with SIGKILL resumes to exactly the uninterrupted result", "[apps][cli][resume]") {
  const fs::path dir = FreshDir("sigkill");
  const Stored ref = Reference(dir);
  const fs::path db = dir / "killed.sqlite";
  const std::vector<std::string> cmd{
      kExe, "run", (kData / "cup_resume.yaml").string(), "--db", db.string(), "--no-report", "-q", "-j", "2"};

  const pid_t pid = tb::testing::SpawnProgram(cmd, dir / "killed_out.txt", dir / "killed_err.txt");
  WaitForTrials(pid, db, 3);
  REQUIRE(kill(pid, SIGKILL) == 0);
  const Ended e = Wait(pid);
  CHECK_FALSE(e.exited);
  CHECK(e.signal == SIGKILL);
  const int k = CheckInterrupted(db, 3);

  // The same command again finishes the same campaign.
  const Ended again = Wait(tb::testing::SpawnProgram(cmd, dir / "again_out.txt", dir / "again_err.txt"));
  INFO("rerun stderr: " << tb::testing::ReadBytes(dir / "again_err.txt"));
  CHECK(again.exited);
  CHECK(again.code == 0);
  const Stored st = OnlyCampaign(db);
  RequireCompleteOnce(st.trials, kResumeTotal);
  CHECK(st.info.finished);
  CHECK(tb::testing::DiffCampaigns(ref.info, st.info) == "");
  CHECK(tb::testing::DiffTrialLists(ref.trials, st.trials) == "");
  INFO("killed after " << k << " trials");
  SUCCEED();
}

TEST_CASE("a run stopped with SIGINT exits 130, keeps its trials and resumes", "[apps][cli][resume]") {
  const fs::path dir = FreshDir("sigint");
  const Stored ref = Reference(dir);
  const fs::path db = dir / "interrupted.sqlite";
  const std::vector<std::string> cmd{
      kExe, "run", (kData / "cup_resume.yaml").string(), "--db", db.string(), "--no-report", "-j", "2"};

  const pid_t pid = tb::testing::SpawnProgram(cmd, dir / "int_out.txt", dir / "int_err.txt");
  WaitForTrials(pid, db, 2);
  REQUIRE(kill(pid, SIGINT) == 0);
  const Ended e = Wait(pid);
  const std::string err = tb::testing::ReadBytes(dir / "int_err.txt");
  INFO("stderr: " << err);
  CHECK(e.exited);
  CHECK(e.code == 130);
  CHECK_THAT(err, Contains("interrupted"));
  CHECK_THAT(err, Contains("resume"));
  CheckInterrupted(db, 2);

  const Ended again = Wait(tb::testing::SpawnProgram(cmd, dir / "again_out.txt", dir / "again_err.txt"));
  CHECK(again.exited);
  CHECK(again.code == 0);
  CHECK_THAT(tb::testing::ReadBytes(dir / "again_err.txt"), Contains("resuming campaign"));
  const Stored st = OnlyCampaign(db);
  RequireCompleteOnce(st.trials, kResumeTotal);
  CHECK(st.info.finished);
  CHECK(tb::testing::DiffTrialLists(ref.trials, st.trials) == "");
}

TEST_CASE("perception-report --real: bad input exits non-zero naming the file, writes nothing", "[apps][cli][errors]") {
  const fs::path dir = FreshDir("real_bad");
  const std::string data = "/usr/share/doc/opencv-doc/examples/data";
  const std::string calib = std::string(TB_SOURCE_DIR) + "/tests/data/real/aloe_half_calib.yaml";
  const fs::path out = dir / "out";
  const std::string missing = (dir / "nope.jpg").string();
  Result r = Testbed({"perception-report", "--real", missing, data + "/aloeR.jpg", "--downscale", "2", "--calib", calib,
                      "--gt-disparity", data + "/aloeGT.png", "--gt-scale", "2", "-o", out.string()},
                     dir);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains(missing));
  CHECK_FALSE(fs::exists(out / "real.csv"));
  const std::string small = (dir / "gt_small.png").string();
  {
    std::ofstream f(small);  // not a PNG at all
    f << "x";
  }
  r = Testbed({"perception-report", "--real", data + "/aloeL.jpg", data + "/aloeR.jpg", "--downscale", "2", "--calib",
               calib, "--gt-disparity", small, "-o", out.string()},
              dir);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains(small));
  CHECK_FALSE(fs::exists(out / "real.csv"));
  CHECK_FALSE(fs::exists(out / "report.md"));
}
