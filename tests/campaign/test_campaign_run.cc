// Campaign runner (campaign/campaign_run.h, campaign/trial_runner.h), in process:
//   - the same scenario and seed give the same results table with 1 or 2 workers, and in any order;
//   - stop_after (an interruption) followed by a resume loses and duplicates nothing;
//   - bad input is rejected with a message naming file and field, before anything is stored;
//   - a trial whose simulation diverges is stored as sim_error and the campaign goes on.
// The scenarios are small files under tests/data/ (2-8 trials, short holds) to keep this fast.
#include "campaign/campaign_run.h"

#include <sqlite3.h>

#include <catch2/catch.hpp>

#include "tests/test_scratch.h"

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <atomic>
#include <thread>

#include "campaign/campaign_report.h"
#include "campaign/campaign_spec.h"
#include "campaign/results_store.h"
#include "campaign/trial_budget.h"
#include "campaign/trial_recording.h"
#include "campaign/trial_runner.h"
#include "sim/sim_rig.h"
#include "sim/split_mix64.h"
#include "tests/apps/trial_compare.h"
#include "tests/test_files.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const fs::path kData = fs::path(TB_SOURCE_DIR) / "tests" / "data";

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "campaign_runner" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

tb::CampaignOptions Options(const fs::path& db, int workers) {
  tb::CampaignOptions o;
  o.db_path = db.string();
  o.workers = workers;
  o.progress = false;
  return o;
}

void WriteFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

// Every trial index 0..total-1 present exactly once (Trials() is ordered by index).
void RequireCompleteOnce(const std::vector<tb::TrialRecord>& trials, int total) {
  REQUIRE(static_cast<int>(trials.size()) == total);
  for (int i = 0; i < total; ++i) CHECK(trials[i].trial_index == i);
}

// The only campaign in a store, with its trials.
struct Stored {
  tb::CampaignInfo info;
  std::vector<tb::TrialRecord> trials;
};
Stored ReadOnlyCampaign(const fs::path& db) {
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const std::vector<tb::CampaignInfo> cs = store.Campaigns();
  REQUIRE(cs.size() == 1);
  return {cs[0], store.Trials(cs[0].id)};
}

}  // namespace

TEST_CASE("1 worker and 2 workers store identical trials and reports", "[campaign][runner]") {
  const fs::path dir = FreshDir("workers");
  const tb::Scenario s = tb::LoadScenario((kData / "cup_small.yaml").string());
  REQUIRE(s.total_trials() == 6);

  const tb::CampaignSummary one = tb::RunCampaign(s, Options(dir / "one.sqlite", 1));
  const tb::CampaignSummary two = tb::RunCampaign(s, Options(dir / "two.sqlite", 2));
  CHECK(one.finished);
  CHECK(two.finished);
  CHECK(one.ran == 6);
  CHECK(two.ran == 6);

  Stored a = ReadOnlyCampaign(dir / "one.sqlite");
  Stored b = ReadOnlyCampaign(dir / "two.sqlite");
  RequireCompleteOnce(a.trials, 6);
  RequireCompleteOnce(b.trials, 6);
  CHECK(tb::testing::DiffCampaigns(a.info, b.info).empty());
  CHECK(a.info.finished);
  CHECK(tb::testing::DiffTrialLists(a.trials, b.trials) == "");

  // The comparison must have something to compare: several outcomes, real layouts, and every slot
  // of a layout starting from the same settled state (what the plan cache relies on).
  std::set<tb::Outcome> outcomes;
  for (const tb::TrialRecord& r : a.trials) {
    outcomes.insert(r.outcome);
    CHECK(r.outcome != tb::Outcome::kSimError);
    CHECK(r.layout_json.find("\"cup\":[") != std::string::npos);
    CHECK(r.layout_json == a.trials[static_cast<size_t>(r.layout_index) * 3].layout_json);
  }
  CHECK(outcomes.size() >= 2);
  CHECK(a.trials[0].layout_json != a.trials[3].layout_json);

  // The summary counts agree with the stored rows.
  int gt = 0, robot = 0;
  for (const tb::TrialRecord& r : a.trials) gt += r.gt_success, robot += r.outcome == tb::Outcome::kSuccess;
  CHECK(one.gt_success == gt);
  CHECK(two.gt_success == gt);
  CHECK(one.robot_success == robot);
  CHECK(two.robot_success == robot);

  // Reports written from either database are byte-identical (id and created_at are the only
  // campaign fields that may differ; give both the same so report.md compares too).
  b.info.id = a.info.id;
  b.info.created_at = a.info.created_at;
  tb::WriteReport(tb::BuildReport(a.trials), a.info, (dir / "report_one").string());
  tb::WriteReport(tb::BuildReport(b.trials), b.info, (dir / "report_two").string());
  int compared = 0;
  for (const char* f : {"report.md", "success_by_scene.csv", "success_by_type.csv", "success_by_scene_type.csv",
                        "outcomes_by_type.csv", "confusion.csv", "scenario.yaml"}) {
    INFO(f);
    const std::string x = tb::testing::ReadBytes(dir / "report_one" / f);
    CHECK_FALSE(x.empty());
    CHECK(x == tb::testing::ReadBytes(dir / "report_two" / f));
    ++compared;
  }
  CHECK(compared == 7);
}

TEST_CASE("a trial's result does not depend on the order trials are run in", "[campaign][runner]") {
  const tb::Scenario s = tb::LoadScenario((kData / "cup_small.yaml").string());
  tb::TrialRunner forward(s);
  tb::TrialRunner backward(s);
  REQUIRE(forward.total_trials() == 6);
  std::vector<tb::TrialRecord> f, b(6);
  for (int i = 0; i < 6; ++i) f.push_back(forward.Run(i));
  // Backwards and interleaved across layouts: every trial starts from a different previous state.
  for (int i : {5, 1, 3, 0, 4, 2}) b[i] = backward.Run(i);
  CHECK(tb::testing::DiffTrialLists(f, b) == "");
}

TEST_CASE("stop_after then resume stores every trial once, as an uninterrupted run", "[campaign][runner]") {
  const fs::path dir = FreshDir("stop_after");
  const tb::Scenario s = tb::LoadScenario((kData / "cup_small.yaml").string());
  const int workers = GENERATE(1, 2);
  INFO("workers " << workers);
  const fs::path db = dir / ("resumed" + std::to_string(workers) + ".sqlite");

  tb::CampaignOptions stop = Options(db, workers);
  stop.stop_after = 2;
  const tb::CampaignSummary first = tb::RunCampaign(s, stop);
  CHECK_FALSE(first.resumed);
  CHECK_FALSE(first.finished);
  CHECK(first.ran == 2);
  CHECK(first.total == 6);
  {
    tb::ResultsStore store = tb::ResultsStore::Open(db.string());
    const auto c = store.FindCampaign(first.campaign_id);
    REQUIRE(c.has_value());
    CHECK_FALSE(c->finished);
    CHECK(store.CompletedTrials(first.campaign_id).size() == 2);
    CHECK(store.FindResumable(tb::ScenarioHash(s)).has_value());
  }

  const tb::CampaignSummary second = tb::RunCampaign(s, Options(db, workers));
  CHECK(second.resumed);
  CHECK(second.campaign_id == first.campaign_id);
  CHECK(second.already_done == 2);
  CHECK(second.ran == 4);
  CHECK(second.finished);

  const Stored resumed = ReadOnlyCampaign(db);  // exactly one campaign: the resume made no new one
  RequireCompleteOnce(resumed.trials, 6);
  CHECK(resumed.info.finished);

  const fs::path ref_db = dir / ("reference" + std::to_string(workers) + ".sqlite");
  tb::RunCampaign(s, Options(ref_db, 1));
  const Stored ref = ReadOnlyCampaign(ref_db);
  CHECK(tb::testing::DiffCampaigns(ref.info, resumed.info) == "");
  CHECK(tb::testing::DiffTrialLists(ref.trials, resumed.trials) == "");
}

TEST_CASE("an unfinished campaign from other code is not resumed silently", "[campaign][runner]") {
  const fs::path dir = FreshDir("other_code");
  const fs::path db = dir / "results.sqlite";
  const tb::Scenario s = tb::LoadScenario((kData / "cup_small.yaml").string());
  tb::CampaignOptions stop = Options(db, 1);
  stop.stop_after = 1;
  const tb::CampaignSummary first = tb::RunCampaign(s, stop);
  REQUIRE_FALSE(first.finished);
  {
    sqlite3* h = nullptr;
    REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
    REQUIRE(sqlite3_exec(h, "UPDATE campaigns SET code_version = 'v0.0.1-other'", nullptr, nullptr, nullptr) ==
            SQLITE_OK);
    sqlite3_close(h);
  }
  // Mixing trials of two code versions in one campaign would make its table meaningless.
  CHECK_THROWS_WITH(tb::RunCampaign(s, Options(db, 1)),
                    Contains(db.string()) && Contains("v0.0.1-other") && Contains("--fresh"));
  {
    tb::ResultsStore store = tb::ResultsStore::Open(db.string());
    CHECK(store.Campaigns().size() == 1);
    CHECK(store.CompletedTrials(first.campaign_id).size() == 1);
  }
  // --fresh starts a new campaign beside it and leaves the old one alone.
  tb::CampaignOptions fresh = Options(db, 1);
  fresh.fresh = true;
  fresh.stop_after = 1;
  const tb::CampaignSummary second = tb::RunCampaign(s, fresh);
  CHECK_FALSE(second.resumed);
  CHECK(second.campaign_id != first.campaign_id);
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  CHECK(store.Campaigns().size() == 2);
  CHECK(store.CompletedTrials(first.campaign_id).size() == 1);
  CHECK(store.CompletedTrials(second.campaign_id).size() == 1);
}

namespace {

// An existing store with one small campaign (no simulation needed), to check a failed run adds nothing.
void MakeExistingStore(const fs::path& db) {
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  tb::CampaignInfo c;
  c.name = "earlier";
  c.scenario_yaml = "name: earlier\n";
  c.scenario_hash = "0123456789abcdef";
  c.code_version = tb::CodeVersion();
  c.scene = "/nowhere/scene.xml";
  c.total_trials = 3;
  const int64_t id = store.CreateCampaign(c);
  tb::TrialRecord r;
  r.campaign_id = id;
  r.trial_index = 1;
  r.outcome = tb::Outcome::kClosedEmpty;
  store.InsertTrial(r);
}

void RequireStoreUnchanged(const fs::path& db) {
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const std::vector<tb::CampaignInfo> cs = store.Campaigns();
  REQUIRE(cs.size() == 1);
  CHECK(cs[0].name == "earlier");
  CHECK(store.CompletedTrials(cs[0].id) == std::set<int>{1});
}

// Loads `scenario_file` and runs it into a missing and into an existing store; both must throw a
// message containing every one of `needles`, the first must not create the file, the second must not
// change it.
void RequireRejected(const fs::path& scenario_file, const std::vector<std::string>& needles, const fs::path& dir) {
  const fs::path missing_db = dir / (scenario_file.stem().string() + "_new.sqlite");
  const fs::path existing_db = dir / (scenario_file.stem().string() + "_old.sqlite");
  MakeExistingStore(existing_db);
  for (const fs::path& db : {missing_db, existing_db}) {
    INFO("db " << db);
    std::string message;
    try {
      const tb::Scenario s = tb::LoadScenario(scenario_file.string());
      tb::RunCampaign(s, Options(db, 2));
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    INFO("message: " << message);
    REQUIRE_FALSE(message.empty());
    for (const std::string& n : needles) CHECK_THAT(message, Contains(n));
  }
  CHECK_FALSE(fs::exists(missing_db));
  CHECK_FALSE(fs::exists(missing_db.string() + "-wal"));
  RequireStoreUnchanged(existing_db);
}

}  // namespace

TEST_CASE("bad scenario files are rejected, naming file and field, before anything is stored",
          "[campaign][runner][errors]") {
  const fs::path dir = FreshDir("bad_input");
  const fs::path bad = kData / "bad";
  SECTION("YAML syntax error") {
    RequireRejected(bad / "syntax.yaml", {(bad / "syntax.yaml").string() + ":4:", "YAML syntax error"}, dir);
  }
  SECTION("misspelt key") {
    RequireRejected(bad / "typo.yaml",
                    {(bad / "typo.yaml").string() + ":5:", "execution.grip_forse", "unknown key", "grip_force"}, dir);
  }
  SECTION("wrong type") {
    RequireRejected(bad / "wrong_type.yaml",
                    {(bad / "wrong_type.yaml").string() + ":4:", "layouts", "expected an integer", "many"}, dir);
  }
  SECTION("missing scene file") {
    RequireRejected(bad / "missing_scene.yaml",
                    {(bad / "missing_scene.yaml").string(), "scene", "no_such_scene.xml", "expected an existing"}, dir);
  }
  SECTION("unknown body in randomise") {
    RequireRejected(bad / "unknown_body.yaml",
                    {(bad / "unknown_body.yaml").string(), "randomise.mug", "'mug'", "objects: cup"}, dir);
  }
  SECTION("unknown body as a grasp frame") {
    RequireRejected(bad / "unknown_frame.yaml",
                    {(bad / "unknown_frame.yaml").string(), "on_bottle", "frame", "'bottle'"}, dir);
  }
  SECTION("closing parallel to approach") {
    RequireRejected(bad / "parallel.yaml",
                    {(bad / "parallel.yaml").string() + ":8:", "grasps[0].closing", "parallel to approach"}, dir);
  }
}

TEST_CASE("a broken scene file is rejected, naming scenario, field and MJCF", "[campaign][runner][errors]") {
  const fs::path dir = FreshDir("bad_scene");
  const std::string grasps = "grasps:\n  - {name: g, position: [0, 0, 0.1]}\n";
  SECTION("XML syntax error") {
    WriteFile(dir / "broken.xml",
              "<mujoco>\n  <worldbody>\n    <geom type=\"sphere\" size=\"0.1\"\n  </worldbody>\n</mujoco>\n");
    WriteFile(dir / "broken.yaml", "scene: broken.xml\n" + grasps);
    RequireRejected(dir / "broken.yaml",
                    {(dir / "broken.yaml").string() + ": scene: ", (dir / "broken.xml").string(), "XML"}, dir);
  }
  SECTION("unknown MJCF attribute") {
    WriteFile(dir / "badattr.xml",
              "<mujoco>\n  <worldbody>\n    <geom type=\"sphere\" size=\"0.1\" frobnicate=\"2\"/>\n  "
              "</worldbody>\n</mujoco>\n");
    WriteFile(dir / "badattr.yaml", "scene: badattr.xml\n" + grasps);
    RequireRejected(dir / "badattr.yaml",
                    {(dir / "badattr.yaml").string() + ": scene: ", (dir / "badattr.xml").string(), "frobnicate"}, dir);
  }
  SECTION("valid MJCF without the gripper") {
    WriteFile(dir / "nogripper.xml",
              "<mujoco>\n  <worldbody>\n    <geom type=\"plane\" size=\"1 1 0.1\"/>\n  </worldbody>\n</mujoco>\n");
    WriteFile(dir / "nogripper.yaml", "scene: nogripper.xml\n" + grasps);
    RequireRejected(dir / "nogripper.yaml",
                    {(dir / "nogripper.yaml").string() + ": scene: ", (dir / "nogripper.xml").string(), "gripper"},
                    dir);
  }
  // MuJoCo's default handlers would have written a log file into the working directory.
  CHECK_FALSE(fs::exists(fs::path(TB_BINARY_DIR) / "MUJOCO_LOG.TXT"));
}

TEST_CASE("zero workers is rejected before the store is opened", "[campaign][runner][errors]") {
  const fs::path dir = FreshDir("workers0");
  const tb::Scenario s = tb::LoadScenario((kData / "cup_small.yaml").string());
  CHECK_THROWS_WITH(tb::RunCampaign(s, Options(dir / "w0.sqlite", 0)), Contains("--workers"));
  CHECK_FALSE(fs::exists(dir / "w0.sqlite"));
}

namespace {

// Geometry of tests/data/cup_trap.xml (see the comments there).
constexpr double kCupX = 0.02, kCupY = 0.03;  // nominal cup position
constexpr double kSettleTrapX = -0.05, kSettleTrapY = 0.03;
constexpr double kCupOuterRadius = 0.040, kTrapRadius = 0.01;
// The "beside" grasp sits at cup + (0, -0.10); the palm (half-width 0.03 along x) reaches
// trap_reach (at nominal cup + 0.05 in x) when the cup moved more than 0.05 - 0.03 - 0.01 in +x.
constexpr double kReachShift = 0.01;

enum class Expect { kClean, kSettleDiverges, kReachDiverges };

// What layout `index` of cup_trap.yaml should do, from the layout seed and the randomiser's documented
// draw order (per object: x, y, yaw). Layouts within a few mm of a threshold are refused, so the
// expectation never hangs on contact details.
Expect Predict(const tb::Scenario& s, int index) {
  REQUIRE(s.randomise.size() == 1);
  const tb::ObjectRandomisation& r = s.randomise[0];
  tb::SplitMix64 g(tb::LayoutSeed(s.seed, index));
  const double dx = g.uniform(-r.xy.x(), r.xy.x());
  const double dy = g.uniform(-r.xy.y(), r.xy.y());
  const double d = std::hypot(kCupX + dx - kSettleTrapX, kCupY + dy - kSettleTrapY);
  const double touch = kCupOuterRadius + kTrapRadius;
  INFO("layout " << index << ": dx " << dx << ", dy " << dy << ", cup axis to trap_settle " << d);
  REQUIRE(std::abs(d - touch) > 0.004);
  if (d < touch) return Expect::kSettleDiverges;
  REQUIRE(std::abs(dx - kReachShift) > 0.004);
  return dx > kReachShift ? Expect::kReachDiverges : Expect::kClean;
}

// cup_trap.xml without its two trap geoms, written to `dir` under the same file name (so the
// scene stem in the records matches), its include paths rewritten to reach models/ from there; and
// the scenario `s` pointing at it.
tb::Scenario PlainScenario(const tb::Scenario& s, const fs::path& dir) {
  std::string xml = tb::testing::ReadBytes(kData / "cup_trap.xml");
  for (const char* name : {"<geom name=\"trap_settle\"", "<geom name=\"trap_reach\""}) {
    const size_t b = xml.find(name);
    REQUIRE(b != std::string::npos);
    const size_t e = xml.find("/>", b);
    REQUIRE(e != std::string::npos);
    xml.erase(b, e + 2 - b);
  }
  // MuJoCo 2.2.2 prefixes every include with the main file's directory, absolute paths too.
  const fs::path out_dir = dir / "plain";
  fs::create_directories(out_dir);
  const std::string models = fs::relative(fs::path(TB_SOURCE_DIR) / "models", fs::canonical(out_dir)).string();
  for (size_t at = xml.find("\"../../models"); at != std::string::npos; at = xml.find("\"../../models", at + 1))
    xml.replace(at + 1, 12, models);
  REQUIRE(xml.find("trap_") != std::string::npos);  // only the comments still mention them
  REQUIRE(xml.find("<geom") == std::string::npos);
  WriteFile(out_dir / "cup_trap.xml", xml);
  tb::Scenario p = s;
  p.scene = (out_dir / "cup_trap.xml").string();
  return p;
}

bool IsDivergenceText(const std::string& e) {
  // World's prefix plus MuJoCo's own warning text for mjWARN_BADQACC.
  return e.find("MuJoCo warning") != std::string::npos && e.find("QACC") != std::string::npos &&
         e.find("unstable") != std::string::npos;
}

}  // namespace

TEST_CASE("a diverging trial is stored as sim_error and the campaign goes on", "[campaign][runner][sim_error]") {
  const fs::path dir = FreshDir("sim_error");
  const tb::Scenario s = tb::LoadScenario((kData / "cup_trap.yaml").string());
  REQUIRE(s.total_trials() == 8);
  std::map<Expect, int> layouts;
  std::vector<Expect> expect;
  for (int i = 0; i < s.layouts; ++i) {
    expect.push_back(Predict(s, i));
    ++layouts[expect.back()];
  }
  // The fixture must exercise all three cases, with a clean layout after a diverged one (same rig,
  // one worker: the reset after a divergence must give a normal trial).
  REQUIRE(layouts[Expect::kClean] >= 1);
  REQUIRE(layouts[Expect::kSettleDiverges] >= 1);
  REQUIRE(layouts[Expect::kReachDiverges] >= 1);
  REQUIRE(expect.back() == Expect::kClean);

  const tb::CampaignSummary sum = tb::RunCampaign(s, Options(dir / "trap.sqlite", 1));
  CHECK(sum.finished);
  CHECK(sum.ran == 8);
  const int expected_errors = 2 * layouts[Expect::kSettleDiverges] + layouts[Expect::kReachDiverges];
  CHECK(sum.sim_errors == expected_errors);

  const Stored st = ReadOnlyCampaign(dir / "trap.sqlite");
  RequireCompleteOnce(st.trials, 8);
  std::vector<tb::TrialRecord> clean;
  CHECK(st.info.finished);
  const double dt = 0.002;  // options.xml
  const int settle_steps = static_cast<int>(std::lround(s.settle_time / dt));
  for (const tb::TrialRecord& r : st.trials) {
    const Expect e = expect[r.layout_index];
    INFO("trial " << r.trial_index << " (layout " << r.layout_index << ", grasp " << r.grasp_index << "): outcome "
                  << tb::ToString(r.outcome) << ", error '" << r.error << "'");
    const bool diverges = e == Expect::kSettleDiverges || (e == Expect::kReachDiverges && r.grasp_index == 1);
    if (diverges) {
      CHECK(r.outcome == tb::Outcome::kSimError);
      CHECK(IsDivergenceText(r.error));
      CHECK_FALSE(r.gt_lifted);
      CHECK_FALSE(r.gt_held);
      CHECK_FALSE(r.gt_success);
      CHECK(r.sim_time == Approx(r.steps * dt).margin(1e-9));
      if (e == Expect::kSettleDiverges) {
        CHECK_THAT(r.error, Contains("settling"));
        CHECK(r.layout_json.empty());
        CHECK(r.steps <= settle_steps);
      } else {
        // Diverged during execution: the layout had settled and the grasp was planned.
        CHECK(r.layout_json.find("\"cup\":[") != std::string::npos);
        CHECK(r.grasp_name == "beside");
        CHECK(r.steps > settle_steps);
        CHECK(r.sim_time > s.settle_time);
      }
    } else {
      CHECK(r.outcome != tb::Outcome::kSimError);
      CHECK(r.error.find("diverged") == std::string::npos);
      CHECK(r.sim_time == Approx(r.steps * dt).epsilon(1e-9));
      clean.push_back(r);
    }
  }

  // The clean trials are exactly what the same scene without the traps gives: a trap that is never
  // touched changes nothing, and a diverged trial leaves nothing behind on the rig.
  REQUIRE(static_cast<int>(clean.size()) == 8 - expected_errors);
  const tb::Scenario plain_s = PlainScenario(s, dir);
  tb::TrialRunner plain(plain_s);
  std::set<std::string> outcomes;
  for (const tb::TrialRecord& r : clean) {
    CHECK(tb::testing::DiffTrials(r, plain.Run(r.trial_index)) == "");
    outcomes.insert(tb::ToString(r.outcome));
  }
  CHECK(outcomes.size() >= 2);  // the top grasp and the one beside the cup do not end alike

  // The report leaves sim errors out of the tested counts.
  const tb::ReportTables t = tb::BuildReport(st.trials);
  CHECK(t.overall.trials == 8);
  CHECK(t.overall.sim_errors == expected_errors);
  CHECK(t.overall.tested == 8 - expected_errors);
}

namespace {

// cup_small.yaml with `extra` YAML lines appended at the top level (later keys would be duplicates,
// so `extra` must only use keys cup_small.yaml does not set) and `hold` as its hold time.
tb::Scenario Variant(const std::string& extra, const std::string& execution = "{hold_time: 0.3}") {
  std::string text = tb::testing::ReadBytes(kData / "cup_small.yaml");
  const std::string exec_line = "execution: {hold_time: 0.3}\n";
  const size_t at = text.find(exec_line);
  REQUIRE(at != std::string::npos);
  text.replace(at, exec_line.size(), "execution: " + execution + "\n" + extra);
  return tb::ParseScenario(text, (kData / "variant.yaml").string(), kData.string());
}

}  // namespace

TEST_CASE("trial counts are 64-bit and bounded: no wrap-around", "[campaign][runner][errors]") {
  // 1073741825 layouts x 3 grasps wraps a 32-bit int to 3221225475 - 2^32 < 0; x 4 would give 4.
  const tb::Scenario s = Variant("", "{hold_time: 0.3}");
  tb::Scenario big = s;
  big.layouts = 1073741825;
  CHECK_THROWS_WITH(tb::TrialRunner(big), Contains("variant.yaml") && Contains("layouts: 1073741825 x 3") &&
                                              Contains("3221225475 trials") && Contains("at most 10000000"));
  big.layouts = 1000000000;
  CHECK_THROWS_WITH(tb::TrialRunner(big), Contains("3000000000 trials"));
  big.layouts = static_cast<int>(tb::kMaxCampaignTrials / 3);  // at the bound: accepted, and counted right
  const tb::TrialRunner ok(big);
  CHECK(ok.total_trials() == 3 * static_cast<int64_t>(big.layouts));
}

TEST_CASE("every execution parameter is a scenario key and reaches the executor", "[campaign][runner]") {
  // hold_touch and side_touch were the executor's own constants before the scenario held its
  // ExecutionParams; the verdict thresholds come from `verdict:`.
  const tb::Scenario plain_s = Variant("");
  const tb::Scenario strict_s = Variant("", "{hold_time: 0.3, hold_touch: 500, side_touch: 0.35}");
  CHECK(tb::ExecutionParamsFor(plain_s).hold_touch == tb::ExecutionParams{}.hold_touch);
  CHECK(tb::ExecutionParamsFor(strict_s).hold_touch == 500);
  CHECK(tb::ExecutionParamsFor(strict_s).side_touch == 0.35);
  CHECK(tb::ExecutionParamsFor(strict_s).hold_time == 0.3);
  CHECK(tb::ExecutionParamsFor(strict_s).empty_width == 0.002);  // cup_small.yaml's verdict: block
  CHECK(tb::ScenarioHash(plain_s) != tb::ScenarioHash(strict_s));
  // No fingertip reads 500 N: a trial held with the default threshold is not held with this one.
  tb::TrialRunner plain(plain_s);
  tb::TrialRunner strict(strict_s);
  bool compared = false;
  for (int i = 0; i < plain.total_trials() && !compared; ++i) {
    const tb::TrialRecord a = plain.Run(i);
    if (a.outcome != tb::Outcome::kSuccess) continue;
    const tb::TrialRecord b = strict.Run(i);
    CHECK(b.outcome == tb::Outcome::kLost);
    compared = true;
  }
  CHECK(compared);
}

TEST_CASE("time and step budgets are checked up front, naming file and field", "[campaign][runner][errors]") {
  CHECK_THROWS_WITH(tb::TrialRunner(Variant("timestep: 1e-300\n")),
                    Contains("variant.yaml: timestep: expected at least 1e-06 s") && Contains("1e-300"));
  const std::vector<std::pair<tb::Scenario, std::string>> cases = {
      {Variant("settle_time: 1e12\n"), "settle_time: makes one trial last"},
      {Variant("", "{hold_time: 1e9}"), "execution.hold_time: makes one trial last"},
      {Variant("", "{hold_time: 0.3, shake: true, shake_cycles: 2000000000}"), "execution.shake_cycles"},
      {Variant("", "{hold_time: 0.3, approach_speed: 1e-9}"), "execution.approach_speed"},
      // 4.99M steps of hold alone, over 5M with the rest of the trial.
      {Variant("", "{hold_time: 9990}"), "execution: one trial lasts up to"},
  };
  for (const auto& [s, needle] : cases) {
    INFO(needle);
    CHECK_THROWS_WITH(tb::TrialRunner(s),
                      Contains("variant.yaml: ") && Contains(needle) && Contains("5000000 steps per trial"));
  }
  // A budget the default settings fit in comfortably, and the runner's own limit above the estimate.
  const tb::Scenario s = Variant("");
  const tb::TrialBudget b = tb::EstimateTrialBudget(s, 0.002, tb::SafetyLimits{});
  CHECK(b.steps > 2500);  // a real trial of cup_small: ~2,500 steps
  CHECK(b.steps < 100000);
  CHECK(tb::TrialStepLimit(b) > b.steps);
}

TEST_CASE("a stop request ends the running trial within a step, and it is not stored",
          "[campaign][runner][interrupt]") {
  const fs::path dir = FreshDir("interrupt");
  // A long hold (500k steps): without the in-trial check the stop would wait for all of it.
  const tb::Scenario s = Variant("", "{hold_time: 1000}");
  std::atomic<bool> stop{false};
  constexpr int64_t kStopAt = 500;  // steps into the first trial: past settling (150), in the transfer
  {
    tb::TrialRunner runner(s);
    runner.set_interrupt(&stop);
    tb::SimWorld& w = runner.rig().world();
    const int64_t start = w.step_count();
    w.AddController([&](const mjModel*, const mjData*) {
      if (w.step_count() - start >= kStopAt) stop.store(true);
    });
    const tb::TrialRecord rec = runner.Run(0);
    CHECK(runner.interrupted());
    CHECK(rec.outcome == tb::Outcome::kSimError);
    CHECK(rec.steps >= kStopAt);
    CHECK(rec.steps <= kStopAt + 1);  // the step that saw the flag was the last
    // The next trial with the flag still set does not step at all; cleared, trials run normally.
    CHECK(runner.Run(1).steps == 0);
    CHECK(runner.interrupted());
  }
  // Through the campaign runner: nothing stored, not finished; the resume runs every trial.
  stop.store(false);
  tb::CampaignOptions o = Options(dir / "i.sqlite", 1);
  o.interrupt = &stop;
  // The flag goes up from another thread while trial 0 is in its hold.
  std::thread flipper([&] {
    while (!fs::exists(dir / "i.sqlite")) std::this_thread::yield();
    stop.store(true);
  });
  tb::CampaignSummary sum;
  try {
    sum = tb::RunCampaign(s, o);
  } catch (...) {
    stop.store(true);
    WriteFile(dir / "i.sqlite", "");  // let the flipper end
    flipper.join();
    throw;
  }
  flipper.join();
  CHECK(sum.ran == 0);
  CHECK_FALSE(sum.finished);
  tb::ResultsStore store = tb::ResultsStore::OpenReadOnly((dir / "i.sqlite").string());
  REQUIRE(store.Campaigns().size() == 1);
  CHECK(store.CompletedTrials(store.Campaigns()[0].id).empty());
}

TEST_CASE("a finished campaign is resumed with nothing to run, --fresh starts a new one", "[campaign][runner]") {
  const fs::path dir = FreshDir("finished_resume");
  const fs::path db = dir / "r.sqlite";
  const tb::Scenario s = tb::LoadScenario((kData / "cup_small.yaml").string());
  const tb::CampaignSummary first = tb::RunCampaign(s, Options(db, 1));
  REQUIRE(first.finished);
  const tb::CampaignSummary again = tb::RunCampaign(s, Options(db, 1));
  CHECK(again.resumed);
  CHECK(again.finished);
  CHECK(again.campaign_id == first.campaign_id);
  CHECK(again.already_done == 6);
  CHECK(again.ran == 0);
  tb::CampaignOptions fresh = Options(db, 1);
  fresh.fresh = true;
  fresh.stop_after = 0;
  const tb::CampaignSummary third = tb::RunCampaign(s, fresh);
  CHECK_FALSE(third.resumed);
  CHECK(third.campaign_id != first.campaign_id);
}
