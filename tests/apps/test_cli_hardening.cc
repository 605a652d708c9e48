// The testbed command line against hostile input and interruptions (issue 12), as a child process:
//   - trial counts that overflow 32 bits, and time/step budgets, are refused before anything runs;
//   - SIGTERM / SIGINT during a long trial end it at once (143 / 130) and store nothing of it;
//   - a run whose last trial was stored but whose report was not published resumes to the report;
//   - read-only commands never modify a file; corrupt and damaged databases are refused by every
//     command, leaving the file byte-for-byte unchanged;
//   - messages name the file: deep YAML, bad calibration files, oversized PNG headers; huge names
//     are shortened on the console.
#include <sqlite3.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "campaign/results_store.h"
#include "tests/apps/cli_harness.h"
#include "tests/apps/trial_compare.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using tb::testing::CliResult;
using tb::testing::CupSmallScenario;
using tb::testing::ReadBytes;
using tb::testing::RunTestbed;
using tb::testing::WriteBytes;

namespace {

const fs::path kData = fs::path(TB_SOURCE_DIR) / "tests" / "data";

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "cli_hardening" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::optional<std::string> Query(const fs::path& db, const char* sql) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return std::nullopt;
  }
  sqlite3_stmt* st = nullptr;
  std::optional<std::string> v;
  if (sqlite3_prepare_v2(h, sql, -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(st, 0);
    v = t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return v;
}

void RawExec(const fs::path& db, const char* sql) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  REQUIRE(sqlite3_exec(h, sql, nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(h);
}

// A finished 6-trial campaign of cup_small in dir/good.sqlite (no report).
fs::path GoodDb(const fs::path& dir) {
  fs::path db = dir / "good.sqlite";
  const CliResult r =
      RunTestbed({"run", CupSmallScenario(dir, "good.yaml").string(), "--db", db.string(), "--no-report", "-q"}, dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  return db;
}

// validate and run both fail with every needle on stderr (and the file name), and run leaves no
// database and no report behind.
void RequireRefused(const fs::path& dir, const fs::path& file, const std::vector<std::string>& needles) {
  INFO(file);
  const fs::path db = dir / (file.stem().string() + ".sqlite");
  const fs::path report = dir / (file.stem().string() + "_report");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"validate", file.string()},
        std::vector<std::string>{"run", file.string(), "--db", db.string(), "--report", report.string()}}) {
    INFO(args[0]);
    const CliResult r = RunTestbed(args, dir);
    INFO("stderr: " << r.err);
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("error: " + file.string()));
    for (const std::string& n : needles) CHECK_THAT(r.err, Contains(n));
    CHECK(r.err.find("starting campaign") == std::string::npos);
  }
  CHECK_FALSE(fs::exists(db));
  CHECK_FALSE(fs::exists(report));
}

}  // namespace

TEST_CASE("trial counts past 32 bits are refused, never wrapped", "[apps][cli][errors][issue12]") {
  const fs::path dir = FreshDir("counts");
  // 3 grasps: 1073741825 x 3 = 3221225475 wraps to a negative int; 1e9 x 3 as well.
  RequireRefused(dir, CupSmallScenario(dir, "wrap.yaml", "layouts: 1073741825\n"),
                 {"layouts: 1073741825 x 3 grasp slots = 3221225475 trials", "at most 10000000"});
  RequireRefused(dir, CupSmallScenario(dir, "billion.yaml", "layouts: 1000000000\n"), {"= 3000000000 trials"});
}

TEST_CASE("time and step budgets are refused up front, naming file and field", "[apps][cli][errors][issue12]") {
  const fs::path dir = FreshDir("budgets");
  RequireRefused(dir, CupSmallScenario(dir, "tiny_step.yaml", "timestep: 1e-300\n"), {"timestep: expected at least"});
  RequireRefused(dir, CupSmallScenario(dir, "settle.yaml", "settle_time: 1e12\n"), {"settle_time:", "steps per trial"});
  RequireRefused(dir, CupSmallScenario(dir, "hold.yaml", "", "{hold_time: 1e9}"),
                 {"execution.hold_time:", "steps per trial"});
  RequireRefused(dir,
                 CupSmallScenario(dir, "shake.yaml", "", "{hold_time: 0.3, shake: true, shake_cycles: 2000000000}"),
                 {"execution.shake_cycles:", "steps per trial"});
}

TEST_CASE("SIGTERM and SIGINT end a long trial at once, store nothing of it, exit 143 and 130",
          "[apps][cli][issue12]") {
  const fs::path dir = FreshDir("signals");
  // One trial holds for 4000 s (2M steps, tens of seconds): only an in-trial check stops it early.
  const fs::path file = CupSmallScenario(dir, "long.yaml", "", "{hold_time: 4000}");
  for (const int sig : {SIGTERM, SIGINT}) {
    INFO("signal " << sig);
    const fs::path db = dir / ("s" + std::to_string(sig) + ".sqlite");
    const fs::path err = dir / "err.txt";
    const pid_t pid =
        tb::testing::SpawnTestbed({"run", file.string(), "--db", db.string(), "--no-report"}, dir / "out.txt", err);
    // The progress header is printed after the handlers are installed, just before trial 0 starts.
    while (ReadBytes(err).find("starting campaign") == std::string::npos) {
      int status = 0;
      REQUIRE(waitpid(pid, &status, WNOHANG) == 0);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    REQUIRE(kill(pid, sig) == 0);
    const int code = tb::testing::WaitExit(pid);
    INFO("stderr: " << ReadBytes(err));
    CHECK(code == 128 + sig);
    CHECK_THAT(ReadBytes(err), Contains("interrupted"));
    // Trial 0 was abandoned, not finished and stored (it needs far longer than the test ran).
    CHECK(Query(db, "SELECT COUNT(*) FROM trials") == std::optional<std::string>("0"));
    CHECK(Query(db, "SELECT finished FROM campaigns") == std::optional<std::string>("0"));
  }
}

TEST_CASE("killed after the last trial was stored, the same command resumes and reports", "[apps][cli][issue12]") {
  const fs::path dir = FreshDir("resume_report");
  const fs::path file = CupSmallScenario(dir, "s.yaml");
  const fs::path db = dir / "r.sqlite";
  const fs::path report = dir / "report";
  const std::vector<std::string> cmd{"run", file.string(), "--db", db.string(), "--report", report.string()};
  // The two states a kill in that window leaves: every trial stored and marked finished or not yet,
  // no report; plus a temporary report directory of the killed process (pid beyond pid_max).
  for (const bool marked : {true, false}) {
    INFO("marked finished: " << marked);
    fs::remove_all(report);
    fs::remove(db);
    {
      const CliResult r = RunTestbed({"run", file.string(), "--db", db.string(), "--no-report", "-q"}, dir);
      REQUIRE(r.code == 0);
    }
    if (!marked) RawExec(db, "UPDATE campaigns SET finished = 0");
    const fs::path stray = dir / ".report.tmp-99999999-0";
    fs::create_directories(stray);
    WriteBytes(stray / "report.md", "half written");

    const CliResult r = RunTestbed(cmd, dir);
    INFO("stderr: " << r.err);
    CHECK(r.code == 0);
    CHECK_THAT(r.err, Contains("resuming campaign 1"));
    CHECK_THAT(r.err, Contains("(6 stored, 0 to run)"));
    CHECK(fs::is_regular_file(report / "report.md"));
    CHECK(Query(db, "SELECT COUNT(*) FROM campaigns") == std::optional<std::string>("1"));
    CHECK(Query(db, "SELECT finished FROM campaigns") == std::optional<std::string>("1"));
    CHECK_FALSE(fs::exists(stray));
  }
}

TEST_CASE("campaigns and report never modify the file they read", "[apps][cli][issue12]") {
  const fs::path dir = FreshDir("read_only");
  const fs::path foreign = dir / "foreign.sqlite";
  RawExec(foreign, "CREATE TABLE notes (t TEXT); INSERT INTO notes VALUES ('keep me');");
  const fs::path empty = dir / "empty.sqlite";
  WriteBytes(empty, "");
  const fs::path good = GoodDb(dir);
  for (const auto& [db, needle] : std::vector<std::pair<fs::path, std::string>>{
           {foreign, "not a results database"}, {empty, "empty"}, {good, ""}}) {
    INFO(db);
    const std::string before = ReadBytes(db);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"campaigns", "--db", db.string()},
          std::vector<std::string>{"report", "--db", db.string(), "--out", (dir / "rep").string()}}) {
      INFO(args[0]);
      const CliResult r = RunTestbed(args, dir);
      INFO("stderr: " << r.err);
      if (needle.empty()) {
        CHECK(r.code == 0);
      } else {
        CHECK(r.code == 1);
        CHECK_THAT(r.err, Contains(db.string()) && Contains(needle));
      }
      CHECK(ReadBytes(db) == before);
    }
  }
  CHECK(Query(foreign, "PRAGMA journal_mode") == std::optional<std::string>("delete"));
  CHECK(fs::file_size(empty) == 0);
}

TEST_CASE("a corrupt or damaged database is refused by every command, unchanged", "[apps][cli][issue12]") {
  const fs::path dir = FreshDir("corrupt");
  const fs::path good = GoodDb(dir);
  const std::string scenario = CupSmallScenario(dir, "s.yaml").string();
  // Garbage over every page after the first (the schema page), as a torn write would leave.
  const fs::path corrupt = dir / "corrupt.sqlite";
  std::string bytes = ReadBytes(good);
  REQUIRE(bytes.size() > size_t{3} * 4096);
  for (size_t i = 4096; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0x5A ^ (i * 7));
  WriteBytes(corrupt, bytes);
  // The trials table dropped: `run` used to add a campaign row before failing.
  const fs::path damaged = dir / "damaged.sqlite";
  fs::copy_file(good, damaged);
  RawExec(damaged, "DROP TABLE trials");

  for (const auto& [db, needle] :
       std::vector<std::pair<fs::path, std::string>>{{corrupt, "corrupt"}, {damaged, "table 'trials' is missing"}}) {
    INFO(db);
    const std::string before = ReadBytes(db);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"campaigns", "--db", db.string()},
          std::vector<std::string>{"report", "--db", db.string(), "--out", (dir / "rep").string()},
          std::vector<std::string>{"run", scenario, "--db", db.string(), "--report", (dir / "rep").string()}}) {
      INFO(args[0]);
      const CliResult r = RunTestbed(args, dir);
      INFO("stderr: " << r.err);
      CHECK(r.code == 1);
      CHECK_THAT(r.err, Contains("error: " + db.string()) && Contains(needle));
      CHECK(r.err.find("campaign 2") == std::string::npos);
      CHECK(ReadBytes(db) == before);
      CHECK_FALSE(fs::exists(dir / "rep"));
    }
  }
}

TEST_CASE("messages name the file: deep YAML, calibration files, oversized PNG", "[apps][cli][errors][issue12]") {
  const fs::path dir = FreshDir("messages");
  {  // 3000 nested lists: past yaml-cpp's depth limit, which it reports as "bad file"
    const fs::path f = dir / "deep.yaml";
    WriteBytes(f, "name: deep\nscene: x.xml\nrandomise: " + std::string(3000, '[') + std::string(3000, ']') + "\n");
    const CliResult r = RunTestbed({"validate", f.string()}, dir);
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains(f.string()) && Contains("YAML nesting too deep"));
    CHECK(r.err.find("bad file") == std::string::npos);
  }
  // A real PNG for the other side of the pair.
  const fs::path png = dir / "ok.png";
  {
    // 1x1 grey PNG.
    const unsigned char kPng[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
                                  0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00,
                                  0x00, 0x3a, 0x7e, 0x9b, 0x55, 0x00, 0x00, 0x00, 0x0a, 0x49, 0x44, 0x41, 0x54, 0x08,
                                  0xd7, 0x63, 0x68, 0x00, 0x00, 0x00, 0x82, 0x00, 0x81, 0xdd, 0x43, 0x6a, 0xf4, 0x00,
                                  0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
    WriteBytes(png, std::string(reinterpret_cast<const char*>(kPng), sizeof(kPng)));
  }
  for (const auto& [calib, needle] : std::vector<std::pair<fs::path, std::string>>{{dir / "empty_calib.yaml", "empty"},
                                                                                   {dir / "calib_dir", "directory"}}) {
    INFO(calib);
    if (calib.extension() == ".yaml")
      WriteBytes(calib, "");
    else
      fs::create_directories(calib);
    const CliResult r = RunTestbed({"perceive", "--left", png.string(), "--right", png.string(), "--calib",
                                    calib.string(), "--out", (dir / "p.json").string()},
                                   dir);
    INFO("stderr: " << r.err);
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains(calib.string()) && Contains(needle));
    CHECK(r.err.find("Assertion") == std::string::npos);
  }
  {  // a PNG header claiming 40000 x 40000 pixels (1.6e9, past OpenCV's limit)
    std::string big = ReadBytes(png);
    const unsigned char dim[4] = {0x00, 0x00, 0x9c, 0x40};  // 40000 big-endian
    for (int k = 0; k < 4; ++k) big[16 + k] = big[20 + k] = static_cast<char>(dim[k]);
    fs::create_directories(dir / "L");
    fs::create_directories(dir / "R");
    WriteBytes(dir / "L" / "huge.png", big);
    WriteBytes(dir / "R" / "huge.png", big);
    const CliResult r = RunTestbed({"calibrate", "--left", (dir / "L").string(), "--right", (dir / "R").string(),
                                    "--out", (dir / "c.yaml").string()},
                                   dir);
    INFO("stderr: " << r.err);
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains((dir / "L" / "huge.png").string()) && Contains("40000x40000"));
    CHECK_FALSE(fs::exists(dir / "c.yaml"));
  }
}

TEST_CASE("a 10 MB name reaches the console shortened", "[apps][cli][issue12]") {
  const fs::path dir = FreshDir("long_name");
  const std::string huge(size_t{10} * 1024 * 1024, 'n');
  fs::path f = CupSmallScenario(dir, "huge.yaml");
  std::string text = ReadBytes(f);
  text.replace(text.find("name: cup_small"), 15, "name: " + huge);
  text.replace(text.find("name: top_across_rim"), 20, "name: g" + huge);
  WriteBytes(f, text);
  const CliResult r =
      RunTestbed({"run", f.string(), "--db", (dir / "h.sqlite").string(), "--no-report", "--stop-after", "1"}, dir);
  INFO("stderr starts: " << r.err.substr(0, 400));
  CHECK(r.code == 130);
  CHECK_THAT(r.err, Contains("starting campaign 1 'nnnn") && Contains("...(10485760 bytes)'"));
  CHECK(r.err.size() < 4096);
  const CliResult list = RunTestbed({"campaigns", "--db", (dir / "h.sqlite").string()}, dir);
  CHECK(list.code == 0);
  CHECK(list.out.size() < 4096);
}

namespace {

// report.md without the lines that legitimately differ between two runs (timestamps).
std::string WithoutTimingLines(const std::string& md) {
  std::istringstream in(md);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("created at") == std::string::npos) out += line + "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("shards merge into exactly the campaign one machine runs", "[apps][cli][shard]") {
  const fs::path dir = FreshDir("shards");
  const std::string file = (kData / "cup_resume.yaml").string();  // 5 layouts x 2 grasps
  auto run = [&](const std::vector<std::string>& args) {
    CliResult r = RunTestbed(args, dir);
    INFO("testbed " << args[0] << " stderr: " << r.err);
    REQUIRE(r.code == 0);
    return r;
  };
  run({"run", file, "--db", (dir / "single.sqlite").string(), "--report", (dir / "single_report").string(), "-q"});
  const std::string single_md = ReadBytes(dir / "single_report" / "report.md");
  REQUIRE_FALSE(single_md.empty());

  for (const int n : {2, 3}) {
    INFO(n << " shards");
    std::vector<std::string> merge_args{"merge"};
    for (int i = 0; i < n; ++i) {
      const fs::path db = dir / ("s" + std::to_string(n) + "_" + std::to_string(i) + ".sqlite");
      const CliResult r = run(
          {"run", file, "--db", db.string(), "--no-report", "--shard", std::to_string(i) + "/" + std::to_string(n)});
      CHECK_THAT(r.err, Contains("shard " + std::to_string(i) + "/" + std::to_string(n)));
      merge_args.push_back(db.string());
    }
    const fs::path merged = dir / ("merged" + std::to_string(n) + ".sqlite");
    merge_args.insert(merge_args.end(), {"--db", merged.string()});
    run(merge_args);
    // Idempotent: the same merge again writes nothing.
    CHECK_THAT(run(merge_args).err, Contains("already merged"));
    CHECK(Query(merged, "SELECT COUNT(*) FROM campaigns") == std::optional<std::string>("1"));

    {
      tb::ResultsStore a = tb::ResultsStore::OpenReadOnly((dir / "single.sqlite").string());
      tb::ResultsStore b = tb::ResultsStore::OpenReadOnly(merged.string());
      REQUIRE(b.Campaigns().size() == 1);
      CHECK(tb::testing::DiffCampaigns(a.Campaigns()[0], b.Campaigns()[0]) == "");
      CHECK(tb::testing::DiffTrialLists(a.Trials(a.Campaigns()[0].id), b.Trials(b.Campaigns()[0].id)) == "");
    }
    const fs::path rep = dir / ("merged_report" + std::to_string(n));
    run({"report", "--db", merged.string(), "--out", rep.string()});
    for (const auto& e : fs::directory_iterator(dir / "single_report")) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() == ".png") continue;  // drawn from the .dat compared here
      INFO(name);
      if (name == "report.md") {
        CHECK(WithoutTimingLines(ReadBytes(rep / name)) == WithoutTimingLines(single_md));
      } else {
        CHECK(ReadBytes(rep / name) == ReadBytes(e.path()));
      }
    }
  }

  // Bad sets are refused before the output is created.
  const std::string s0 = (dir / "s2_0.sqlite").string(), s1 = (dir / "s2_1.sqlite").string();
  const fs::path other = dir / "other.sqlite";
  run({"run", (kData / "cup_small.yaml").string(), "--db", other.string(), "--no-report", "-q", "--shard", "1/2"});
  const fs::path old_code = dir / "old_code.sqlite";
  fs::copy_file(s1, old_code);
  RawExec(old_code, "UPDATE campaigns SET code_version = 'v0.0.1-other'");
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{s0}, "gaps: 4 of 10 trials"},
      {{s0, s1, (dir / "s3_1.sqlite").string()}, "duplicate trials"},
      {{s0, other.string()}, "different scenarios"},
      {{s0, old_code.string()}, "different code"},
  };
  for (const auto& [inputs, needle] : bad) {
    INFO(needle);
    std::vector<std::string> args{"merge"};
    args.insert(args.end(), inputs.begin(), inputs.end());
    args.insert(args.end(), {"--db", (dir / "bad.sqlite").string()});
    const CliResult r = RunTestbed(args, dir);
    INFO("stderr: " << r.err);
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains(needle));
    CHECK_FALSE(fs::exists(dir / "bad.sqlite"));
  }
  const CliResult bad_shard = RunTestbed({"run", file, "--db", (dir / "x.sqlite").string(), "--shard", "2/2"}, dir);
  CHECK(bad_shard.code == 1);
  CHECK_THAT(bad_shard.err, Contains("--shard: expected I/N"));
  CHECK_FALSE(fs::exists(dir / "x.sqlite"));
}
