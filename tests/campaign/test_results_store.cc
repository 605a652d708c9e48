// Results store: every field round-trips, uniqueness, resume queries, transactions, bad files.
#include "campaign/results_store.h"

#include <sqlite3.h>

#include <catch2/catch.hpp>

#include "tests/test_scratch.h"

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "results_store" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

tb::CampaignInfo Info(const std::string& name, const std::string& hash) {
  tb::CampaignInfo c;
  c.name = name;
  c.scenario_yaml = "name: \"" + name + "\"\n";
  c.scenario_hash = hash;
  c.code_version = "v0.1.0-3-gabcdef+dirty";
  c.seed = 18446744073709551557ULL;  // > 2^63: must survive SQLite's signed integers
  c.scene = "/abs/models/table.xml";
  c.total_trials = 12;
  c.created_at = "2024-05-01T12:34:56Z";
  return c;
}

// A record with every field set to a distinct, non-default value.
tb::TrialRecord Record(int64_t campaign, int index) {
  tb::TrialRecord r;
  r.campaign_id = campaign;
  r.trial_index = index;
  r.layout_index = index / 3;
  r.grasp_index = index % 3;
  r.trial_seed = 0xfedcba9876543210ULL + static_cast<uint64_t>(index);
  r.scene = "table";
  r.grasp_name = "g" + std::to_string(index);
  r.grasp_type = "pinch";
  r.target = "cup";
  r.layout_json = R"({"cup":[0.5,0.1,0.02,1,0,0,0]})";
  r.grasp_position = Eigen::Vector3d(0.1 + index, -0.2, 1.0 / 3.0);
  r.grasp_quat = Eigen::Vector4d(0.5, -0.5, 0.5, 0.5);
  r.opening = 0.081;
  r.filter_mode = "gr+pl+col";
  r.ega_variant = 1;
  r.pair_rank = 2 + index;
  r.pair_index = 17 + index;
  r.prim_i = 101 + index;
  r.prim_j = 202 + index;
  r.prim_i_pos = Eigen::Vector3d(0.011, -0.022, 1.0 / 7.0);
  r.prim_j_pos = Eigen::Vector3d(-0.033, 0.044 + index, 0.055);
  r.plan_info = R"({"primitives":123,"counts":{"gr":{"hypotheses":80}}})";
  r.outcome = tb::Outcome::kNoSideContact;
  r.stop_reason = "touch";
  r.width_after_close = 0.0321;
  r.width_final = 0.0319;
  r.approach_travel = 0.0987;
  r.peak_force = 3.25;
  r.gt_lifted = true;
  r.gt_held = false;
  r.gt_success = true;
  r.gt_lift = 0.1234;
  r.gt_slip = 0.0042;
  r.sim_time = 12.5;
  r.wall_time = 0.75;
  r.steps = 6250000000LL;  // > 2^32
  r.step_time = 0.5;
  r.error = "unreachable: joint 3 limit";
  return r;
}

// Every field, as campaign/trial_record.h's VisitTrialFields lists them.
void RequireSameRecord(const tb::TrialRecord& a, const tb::TrialRecord& b) {
  tb::VisitTrialFields(
      [](const tb::TrialField& f, const auto& x, const auto& y) {
        INFO(f.name);
        CHECK(x == y);
      },
      a, b);
}

}  // namespace

TEST_CASE("the round-trip record sets every field the field table lists", "[campaign][store]") {
  // A field added to VisitTrialFields is stored and read back from then on; this makes the round
  // trip below cover it too.
  const tb::TrialRecord defaults;
  const tb::TrialRecord r = Record(1, 4);  // layout 1, grasp 1
  int fields = 0;
  tb::VisitTrialFields(
      [&](const tb::TrialField& f, const auto& x, const auto& d) {
        ++fields;
        // The three booleans are set mixed (true, false, true), to catch swapped columns.
        if (std::string(f.name) == "gt_held") return;
        INFO(f.name);
        CHECK_FALSE(x == d);
      },
      r, defaults);
  CHECK(fields == 38);
}

TEST_CASE("outcome names round-trip", "[campaign][store]") {
  for (int i = 0; i <= static_cast<int>(tb::Outcome::kHardwareFault); ++i) {
    const auto o = static_cast<tb::Outcome>(i);
    tb::Outcome back = tb::Outcome::kSuccess;
    REQUIRE(tb::ParseOutcome(tb::ToString(o), &back));
    CHECK(back == o);
  }
  tb::Outcome o;
  CHECK_FALSE(tb::ParseOutcome("succes", &o));
  CHECK(std::string(tb::ToString(tb::Outcome::kSimError)) == "sim_error");
  CHECK(std::string(tb::ToString(tb::Outcome::kHardwareFault)) == "hardware_fault");
}

TEST_CASE("a schema version 1 file is migrated and keeps its trials", "[campaign][store]") {
  const fs::path f = FreshDir("migrate") / "v1.sqlite";
  {
    // The version 1 schema as it was shipped, with one campaign and one scripted trial.
    sqlite3* raw = nullptr;
    REQUIRE(sqlite3_open(f.c_str(), &raw) == SQLITE_OK);
    const char* v1 = R"sql(
CREATE TABLE campaigns (id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL, scenario_yaml TEXT NOT NULL,
  scenario_hash TEXT NOT NULL, code_version TEXT NOT NULL, seed TEXT NOT NULL, scene TEXT NOT NULL,
  total_trials INTEGER NOT NULL, created_at TEXT NOT NULL, finished INTEGER NOT NULL DEFAULT 0);
CREATE INDEX campaigns_by_hash ON campaigns(scenario_hash, finished);
CREATE TABLE trials (campaign_id INTEGER NOT NULL REFERENCES campaigns(id), trial_index INTEGER NOT NULL,
  layout_index INTEGER NOT NULL, grasp_index INTEGER NOT NULL, trial_seed TEXT NOT NULL, scene TEXT NOT NULL,
  grasp_name TEXT NOT NULL, grasp_type TEXT NOT NULL, target TEXT NOT NULL, layout_json TEXT NOT NULL,
  gx REAL, gy REAL, gz REAL, qw REAL, qx REAL, qy REAL, qz REAL, opening REAL, outcome TEXT NOT NULL,
  stop_reason TEXT NOT NULL, width_after_close REAL, width_final REAL, approach_travel REAL, peak_force REAL,
  gt_lifted INTEGER NOT NULL, gt_held INTEGER NOT NULL, gt_success INTEGER NOT NULL, gt_lift REAL, gt_slip REAL,
  sim_time REAL, wall_time REAL, steps INTEGER NOT NULL, step_time REAL, error TEXT NOT NULL,
  UNIQUE (campaign_id, trial_index));
INSERT INTO campaigns (name, scenario_yaml, scenario_hash, code_version, seed, scene, total_trials, created_at)
  VALUES ('old', 'name: old', 'h0', 'v0', '7', '/s.xml', 1, '2024-01-01T00:00:00Z');
INSERT INTO trials VALUES (1, 0, 0, 0, '99', 'cup', 'rim_pinch', 'pinch', 'cup', '{}', 0.1, 0.2, 0.3, 1, 0, 0, 0,
  0.03, 'success', 'reached', 0.004, 0.004, 0.1, 0.5, 1, 1, 1, 0.15, 0.001, 4.5, 0.1, 2250, 0.08, '');
PRAGMA user_version=1;
)sql";
    REQUIRE(sqlite3_exec(raw, v1, nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(raw);
  }
  tb::ResultsStore store = tb::ResultsStore::Open(f.string());
  const std::vector<tb::TrialRecord> old = store.Trials(1);
  REQUIRE(old.size() == 1);
  CHECK(old[0].grasp_name == "rim_pinch");
  CHECK(old[0].outcome == tb::Outcome::kSuccess);
  CHECK(old[0].steps == 2250);
  const tb::TrialRecord scripted;  // the new fields read back as a scripted trial's defaults
  CHECK(old[0].filter_mode == scripted.filter_mode);
  CHECK(old[0].ega_variant == scripted.ega_variant);
  CHECK(old[0].pair_rank == scripted.pair_rank);
  CHECK(old[0].prim_i == scripted.prim_i);
  CHECK(old[0].prim_j_pos == scripted.prim_j_pos);
  CHECK(old[0].plan_info == scripted.plan_info);
  // The file is version 2 now: a generated trial round-trips, and reopening does not migrate again.
  tb::TrialRecord r = Record(1, 1);
  store.InsertTrial(r);
  tb::ResultsStore again = tb::ResultsStore::Open(f.string());
  const std::vector<tb::TrialRecord> both = again.Trials(1);
  REQUIRE(both.size() == 2);
  RequireSameRecord(both[1], r);
}

TEST_CASE("campaign and trial round trip of every field", "[campaign][store]") {
  const fs::path db = FreshDir("roundtrip") / "sub" / "results.sqlite";  // parent created on open
  int64_t id = 0;
  {
    tb::ResultsStore store = tb::ResultsStore::Open(db.string());
    id = store.CreateCampaign(Info("alpha", "h1"));
    CHECK(id >= 1);
    for (int i = 5; i >= 0; --i) {
      tb::TrialRecord r = Record(id, i);
      r.outcome = static_cast<tb::Outcome>(i);  // several classes
      store.InsertTrial(r);
    }
  }
  // Reopen: everything came from the file.
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const auto c = store.FindCampaign(id);
  REQUIRE(c.has_value());
  const tb::CampaignInfo want = Info("alpha", "h1");
  CHECK(c->id == id);
  CHECK(c->name == want.name);
  CHECK(c->scenario_yaml == want.scenario_yaml);
  CHECK(c->scenario_hash == want.scenario_hash);
  CHECK(c->code_version == want.code_version);
  CHECK(c->seed == want.seed);
  CHECK(c->scene == want.scene);
  CHECK(c->total_trials == want.total_trials);
  CHECK(c->created_at == want.created_at);
  CHECK_FALSE(c->finished);
  CHECK_FALSE(store.FindCampaign(id + 100).has_value());

  const auto trials = store.Trials(id);
  REQUIRE(trials.size() == 6);
  for (int i = 0; i < 6; ++i) {
    INFO("trial " << i);
    tb::TrialRecord expect = Record(id, i);
    expect.outcome = static_cast<tb::Outcome>(i);
    RequireSameRecord(trials[static_cast<size_t>(i)], expect);  // also checks the ordering
  }
  CHECK(store.CompletedTrials(id) == std::set<int>{0, 1, 2, 3, 4, 5});
}

TEST_CASE("NaN values are stored as NULL and read back as NaN", "[campaign][store]") {
  const fs::path db = FreshDir("nan") / "r.sqlite";
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const int64_t id = store.CreateCampaign(Info("nan", "h"));
  tb::TrialRecord r = Record(id, 0);
  r.outcome = tb::Outcome::kSimError;
  r.peak_force = std::numeric_limits<double>::quiet_NaN();
  r.grasp_position.x() = std::numeric_limits<double>::quiet_NaN();
  r.gt_lift = std::numeric_limits<double>::infinity();
  store.InsertTrial(r);
  const auto back = store.Trials(id);
  REQUIRE(back.size() == 1);
  CHECK(std::isnan(back[0].peak_force));
  CHECK(std::isnan(back[0].grasp_position.x()));
  CHECK(back[0].grasp_position.y() == r.grasp_position.y());
  CHECK(back[0].gt_lift == std::numeric_limits<double>::infinity());
  CHECK(back[0].outcome == tb::Outcome::kSimError);
}

TEST_CASE("a duplicate trial is rejected and the original kept", "[campaign][store]") {
  const fs::path db = FreshDir("dup") / "r.sqlite";
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const int64_t id = store.CreateCampaign(Info("dup", "h"));
  store.InsertTrial(Record(id, 3));
  tb::TrialRecord again = Record(id, 3);
  again.grasp_name = "other";
  CHECK_THROWS_WITH(store.InsertTrial(again), Contains(db.string()) && Contains("trial 3 of campaign") &&
                                                  Contains("already stored") && Contains("UNIQUE"));
  const auto trials = store.Trials(id);
  REQUIRE(trials.size() == 1);
  CHECK(trials[0].grasp_name == "g3");
  // The same index in another campaign is fine.
  const int64_t id2 = store.CreateCampaign(Info("dup2", "h"));
  store.InsertTrial(Record(id2, 3));
  CHECK(store.Trials(id2).size() == 1);
}

TEST_CASE("a failed transaction leaves no row", "[campaign][store]") {
  const fs::path db = FreshDir("tx") / "r.sqlite";
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const int64_t id = store.CreateCampaign(Info("tx", "h"));
  store.InsertTrial(Record(id, 0));
  SECTION("batch whose last row collides") {
    const std::vector<tb::TrialRecord> batch = {Record(id, 1), Record(id, 2), Record(id, 0)};
    CHECK_THROWS_WITH(store.InsertTrials(batch), Contains("trial 0 of campaign"));
    CHECK(store.CompletedTrials(id) == std::set<int>{0});  // 1 and 2 rolled back
  }
  SECTION("trial of a campaign that does not exist") {
    CHECK_THROWS_WITH(store.InsertTrial(Record(id + 7, 0)), Contains("no such campaign"));
    CHECK(store.CompletedTrials(id + 7).empty());
  }
  // The store still works after the rollback.
  store.InsertTrial(Record(id, 9));
  CHECK(store.CompletedTrials(id).count(9) == 1);
}

TEST_CASE("resume and latest queries", "[campaign][store]") {
  const fs::path db = FreshDir("resume") / "r.sqlite";
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  CHECK_FALSE(store.LatestCampaign().has_value());
  CHECK_FALSE(store.FindResumable("A").has_value());
  const int64_t a1 = store.CreateCampaign(Info("a1", "A"));
  const int64_t a2 = store.CreateCampaign(Info("a2", "A"));
  const int64_t b1 = store.CreateCampaign(Info("b1", "B"));
  CHECK(store.LatestCampaign()->id == b1);
  CHECK(store.FindResumable("A")->id == a2);  // the latest unfinished one
  store.MarkFinished(a2);
  CHECK(store.FindCampaign(a2)->finished);
  CHECK(store.FindResumable("A")->id == a1);
  store.MarkFinished(a1);
  CHECK_FALSE(store.FindResumable("A").has_value());
  CHECK(store.FindResumable("B")->id == b1);
  CHECK_THROWS_WITH(store.MarkFinished(b1 + 1), Contains("no such campaign"));

  const auto all = store.Campaigns();
  REQUIRE(all.size() == 3);
  CHECK(all[0].id == a1);
  CHECK(all[1].id == a2);
  CHECK(all[2].id == b1);
  CHECK(all[2].name == "b1");
}

TEST_CASE("two stores on one file see each other's commits", "[campaign][store]") {
  const fs::path db = FreshDir("shared") / "r.sqlite";
  tb::ResultsStore writer = tb::ResultsStore::Open(db.string());
  tb::ResultsStore reader = tb::ResultsStore::Open(db.string());
  const int64_t id = writer.CreateCampaign(Info("s", "h"));
  writer.InsertTrial(Record(id, 4));
  REQUIRE(reader.FindCampaign(id).has_value());
  CHECK(reader.CompletedTrials(id) == std::set<int>{4});
  reader.InsertTrial(Record(id, 5));
  CHECK(writer.CompletedTrials(id) == std::set<int>{4, 5});
}

TEST_CASE("created_at is filled in when empty", "[campaign][store]") {
  const fs::path db = FreshDir("time") / "r.sqlite";
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  tb::CampaignInfo info = Info("t", "h");
  info.created_at.clear();
  const auto c = store.FindCampaign(store.CreateCampaign(info));
  REQUIRE(c.has_value());
  // YYYY-MM-DDTHH:MM:SSZ
  REQUIRE(c->created_at.size() == 20);
  CHECK(c->created_at[4] == '-');
  CHECK(c->created_at[10] == 'T');
  CHECK(c->created_at[19] == 'Z');
}

TEST_CASE("the store is movable and a moved-from store is inert", "[campaign][store]") {
  const fs::path db = FreshDir("move") / "r.sqlite";
  tb::ResultsStore a = tb::ResultsStore::Open(db.string());
  const int64_t id = a.CreateCampaign(Info("m", "h"));
  tb::ResultsStore b = std::move(a);
  b.InsertTrial(Record(id, 0));
  tb::ResultsStore c = tb::ResultsStore::Open(db.string());
  c = std::move(b);
  CHECK(c.Trials(id).size() == 1);
  CHECK(c.path() == db.string());
}

TEST_CASE("opening something that is not a results database fails clearly", "[campaign][store]") {
  const fs::path dir = FreshDir("bad");
  SECTION("a text file") {
    const fs::path f = dir / "notes.sqlite";
    std::ofstream(f) << "this is not a database, just some text that is long enough to fill a header page\n";
    CHECK_THROWS_WITH(tb::ResultsStore::Open(f.string()),
                      Contains(f.string()) && Contains("not an SQLite results database"));
  }
  SECTION("a directory") { CHECK_THROWS_WITH(tb::ResultsStore::Open(dir.string()), Contains(dir.string())); }
  SECTION("a newer schema") {
    const fs::path f = dir / "newer.sqlite";
    { tb::ResultsStore::Open(f.string()); }
    sqlite3* raw = nullptr;
    REQUIRE(sqlite3_open(f.c_str(), &raw) == SQLITE_OK);
    REQUIRE(sqlite3_exec(raw, "PRAGMA user_version=99", nullptr, nullptr, nullptr) == SQLITE_OK);
    sqlite3_close(raw);
    CHECK_THROWS_WITH(tb::ResultsStore::Open(f.string()), Contains("schema version 99"));
  }
}

namespace {

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void RawExec(const fs::path& db, const char* sql) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  REQUIRE(sqlite3_exec(h, sql, nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(h);
}

// A results database with one campaign and `n` trials, closed (WAL checkpointed into the file).
fs::path GoodDb(const fs::path& dir, int n) {
  fs::path db = dir / "good.sqlite";
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  const int64_t id = store.CreateCampaign(Info("good", "h"));
  for (int i = 0; i < n; ++i) store.InsertTrial(Record(id, i));
  return db;
}

}  // namespace

TEST_CASE("OpenReadOnly refuses foreign, empty and damaged files and changes none of them", "[campaign][store]") {
  const fs::path dir = FreshDir("read_only");
  SECTION("a foreign SQLite file keeps its journal mode and bytes") {
    const fs::path f = dir / "foreign.sqlite";
    RawExec(f, "CREATE TABLE notes (t TEXT); INSERT INTO notes VALUES ('hello');");
    const std::string before = Bytes(f);
    CHECK_THROWS_WITH(tb::ResultsStore::OpenReadOnly(f.string()),
                      Contains(f.string()) && Contains("not a results database"));
    CHECK(Bytes(f) == before);
    CHECK_FALSE(fs::exists(f.string() + "-wal"));
  }
  SECTION("an empty file stays empty (no schema is created)") {
    const fs::path f = dir / "empty.sqlite";
    std::ofstream(f).close();
    CHECK_THROWS_WITH(tb::ResultsStore::OpenReadOnly(f.string()), Contains(f.string()) && Contains("empty"));
    CHECK(fs::file_size(f) == 0);
  }
  SECTION("a missing file is not created") {
    CHECK_THROWS_WITH(tb::ResultsStore::OpenReadOnly((dir / "none.sqlite").string()), Contains("none.sqlite"));
    CHECK_FALSE(fs::exists(dir / "none.sqlite"));
  }
  SECTION("a version 1 file is not migrated by a reader") {
    const fs::path f = dir / "v1.sqlite";
    RawExec(f, "CREATE TABLE campaigns (id INTEGER); PRAGMA user_version=1;");
    const std::string before = Bytes(f);
    CHECK_THROWS_WITH(tb::ResultsStore::OpenReadOnly(f.string()), Contains("schema version 1"));
    CHECK(Bytes(f) == before);
  }
  SECTION("a good file is read and left byte-for-byte unchanged") {
    const fs::path db = GoodDb(dir, 3);
    const std::string before = Bytes(db);
    tb::ResultsStore ro = tb::ResultsStore::OpenReadOnly(db.string());
    CHECK(ro.read_only());
    REQUIRE(ro.Campaigns().size() == 1);
    CHECK(ro.Trials(ro.Campaigns()[0].id).size() == 3);
    CHECK_THROWS(ro.CreateCampaign(Info("x", "y")));  // SQLite itself refuses writes
    CHECK(Bytes(db) == before);
  }
}

TEST_CASE("a corrupt database is refused on open, read-only or not, and left unchanged", "[campaign][store]") {
  const fs::path dir = FreshDir("corrupt");
  const fs::path db = GoodDb(dir, 40);  // several pages of trials
  std::string bytes = Bytes(db);
  const size_t page = 4096;
  REQUIRE(bytes.size() >= 4 * page);
  // Garbage over every page but the first (which holds the schema), as a torn disk would leave.
  for (size_t i = page; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xA5 ^ (i * 31));
  { std::ofstream(db, std::ios::binary | std::ios::trunc) << bytes; }
  CHECK_THROWS_WITH(tb::ResultsStore::OpenReadOnly(db.string()), Contains(db.string()) && Contains("corrupt"));
  CHECK_THROWS_WITH(tb::ResultsStore::Open(db.string()), Contains(db.string()) && Contains("corrupt"));
  CHECK(Bytes(db) == bytes);
}

TEST_CASE("a damaged schema is refused on open before anything is written", "[campaign][store]") {
  const fs::path dir = FreshDir("damaged");
  const fs::path db = GoodDb(dir, 2);
  SECTION("the trials table dropped") {
    RawExec(db, "DROP TABLE trials");
    const std::string before = Bytes(db);
    CHECK_THROWS_WITH(tb::ResultsStore::Open(db.string()),
                      Contains(db.string()) && Contains("table 'trials' is missing"));
    CHECK_THROWS_WITH(tb::ResultsStore::OpenReadOnly(db.string()), Contains("table 'trials' is missing"));
    CHECK(Bytes(db) == before);
  }
  SECTION("a column missing") {
    RawExec(db, "DROP INDEX campaigns_by_hash; ALTER TABLE campaigns DROP COLUMN finished");
    const std::string before = Bytes(db);
    CHECK_THROWS_WITH(tb::ResultsStore::Open(db.string()), Contains("table 'campaigns' has no column 'finished'"));
    CHECK(Bytes(db) == before);
  }
}

TEST_CASE("a version 2 file is read as is by readers and migrated to shards by writers", "[campaign][store]") {
  const fs::path dir = FreshDir("v2");
  const fs::path db = GoodDb(dir, 2);
  RawExec(db,
          "ALTER TABLE campaigns DROP COLUMN shard_index; ALTER TABLE campaigns DROP COLUMN shard_count; "
          "DROP TABLE verify_probes; DROP TABLE verify_surfaces; DROP TABLE verify_runs; PRAGMA user_version=2;");
  const std::string before = Bytes(db);
  {
    tb::ResultsStore ro = tb::ResultsStore::OpenReadOnly(db.string());
    REQUIRE(ro.Campaigns().size() == 1);
    CHECK(ro.Campaigns()[0].shard_index == 0);
    CHECK(ro.Campaigns()[0].shard_count == 1);
    CHECK(ro.FindResumable("h").has_value());
    CHECK_FALSE(ro.FindResumable("h", 1, 2).has_value());
  }
  CHECK(Bytes(db) == before);
  tb::ResultsStore rw = tb::ResultsStore::Open(db.string());
  CHECK(rw.Campaigns()[0].shard_count == 1);
  tb::CampaignInfo shard = Info("s", "h");
  shard.shard_index = 1;
  shard.shard_count = 2;
  const int64_t id = rw.CreateCampaign(shard);
  CHECK(rw.FindResumable("h", 1, 2)->id == id);
  CHECK(rw.FindResumable("h")->id != id);
  CHECK(rw.FindCampaign(id)->shard_index == 1);
}

namespace {

tb::VerifyRunRow VerifyRun(std::optional<uint64_t> seed) {
  tb::VerifyRunRow r;
  r.batch = "2026-01-02T03:04:05Z";
  r.created_at = "2026-01-02T03:04:06Z";
  r.code_version = "v0.1.0-3-gabcdef";
  r.scene = "verify_box_cup_bottle";
  r.scene_path = "/abs/models/scenes/verify_box_cup_bottle.xml";
  r.seed = seed;
  r.held_out = true;
  r.fingertips = "microjoystick";
  r.agree_tolerance = 0.01;
  r.predicted = 7;
  r.predicted_true = 3;
  r.accepted = 2;
  r.accepted_true = 2;
  r.probes = 11;
  r.contacts = 5;
  r.no_contacts = 2;
  r.unreachable = 3;
  r.faults = 1;
  r.precision_before = 3.0 / 7.0;
  r.precision_after = std::numeric_limits<double>::quiet_NaN();
  r.front_end_ms = 15.5;
  r.surfaces_ms = 27.25;
  r.probe_wall_ms = 1234.5;
  r.probe_device_s = 81.5;
  r.p0_calibrated = true;
  r.p0x = 0.012;
  r.p0y = -0.034;
  r.probe_params = R"({"first_no_contact_rejects":true,"min_friction":0.0,"plan_probes":false})";
  return r;
}

// PRAGMA user_version of the file, read with a raw handle.
int UserVersion(const fs::path& db) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  REQUIRE(sqlite3_prepare_v2(h, "PRAGMA user_version", -1, &st, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(st) == SQLITE_ROW);
  const int v = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(h);
  return v;
}

// PRAGMA table_info of `table`: one "name type notnull default" line per column, in order.
std::string TableInfo(const fs::path& db, const std::string& table) {
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &h) == SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  REQUIRE(sqlite3_prepare_v2(h, ("PRAGMA table_info(" + table + ")").c_str(), -1, &st, nullptr) == SQLITE_OK);
  std::string out;
  while (sqlite3_step(st) == SQLITE_ROW) {
    for (int c = 1; c <= 4; ++c) {
      const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(st, c));
      out += std::string(t ? t : "NULL") + (c < 4 ? " " : "\n");
    }
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

}  // namespace

TEST_CASE("verify runs, surfaces and probes round-trip, NaN as NULL, a missing seed as NULL", "[campaign][store]") {
  const fs::path db = FreshDir("verify") / "results.sqlite";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  tb::VerifySurfaceRow s;
  s.surface = 4;
  s.monos = 37;
  s.is_true = true;
  s.matches = "box_shell/+z";
  s.precision = 0.97;
  s.verdict = "validated";
  s.accepted = true;
  s.probes = 4;
  s.contacts = 3;
  s.no_contacts = 0;
  s.unreachable = 1;
  s.planned_out = 6;
  s.visual_normal_deg = 1.5;
  s.tactile_normal_source = "contact_plane";
  s.tnx = 0.01;
  s.tny = -0.02;
  s.tnz = 0.9997;
  s.tactile_normal_deg = 0.4;
  s.contact_plane_normal_deg = 0.4;
  s.p_vector_normal_deg = 1.8;
  tb::VerifySurfaceRow s2 = s;
  s2.surface = 5;
  s2.tactile_normal_source = "";
  s2.tnx = s2.tny = s2.tnz = s2.tactile_normal_deg = s2.contact_plane_normal_deg = s2.p_vector_normal_deg = nan;
  tb::VerifyProbeRow p;
  p.probe_index = 0;
  p.surface = 4;
  p.mono = 99;
  p.outcome = "contact";
  p.reason = "";
  p.mx = 0.1;
  p.my = -0.2;
  p.mz = 0.12;
  p.nx = 0;
  p.ny = 0;
  p.nz = 1;
  p.ax = 0.05;
  p.ay = 0;
  p.az = -0.99875;
  p.tilt_deg = 10;
  p.roll_rad = 1.5707963267948966;
  p.travelled = 0.031;
  p.offset = 0.001;
  p.agrees = true;
  p.stop_force_n = 1.4;
  p.cx = 0.1;
  p.cy = -0.2;
  p.cz = 0.119;
  p.tnx = 0;
  p.tny = 0.01;
  p.tnz = 0.99995;
  p.dead_zone = true;
  p.visual_normal_deg = 1.1;
  p.tactile_normal_deg = 1.3;
  p.duration_s = 7.5;
  tb::VerifyProbeRow q = p;
  q.probe_index = 1;
  q.outcome = "unreachable";
  q.reason = "transfer to the start pose stopped";
  q.cx = q.cy = q.cz = q.tnx = q.tny = q.tnz = q.visual_normal_deg = q.tactile_normal_deg = nan;
  int64_t a = 0, b = 0;
  {
    tb::ResultsStore store = tb::ResultsStore::Open(db.string());
    a = store.InsertVerifyRun(VerifyRun(std::nullopt), {s, s2}, {p, q});
    b = store.InsertVerifyRun(VerifyRun(18446744073709551557ULL), {}, {});
    CHECK(b > a);
  }
  const tb::ResultsStore ro = tb::ResultsStore::OpenReadOnly(db.string());
  const std::vector<tb::VerifyRunRow> runs = ro.VerifyRuns();
  REQUIRE(runs.size() == 2);
  const tb::VerifyRunRow want = VerifyRun(std::nullopt);
  CHECK(runs[0].id == a);
  CHECK_FALSE(runs[0].seed.has_value());
  CHECK(runs[1].seed == std::optional<uint64_t>(18446744073709551557ULL));
  CHECK(runs[0].batch == want.batch);
  CHECK(runs[0].created_at == want.created_at);
  CHECK(runs[0].code_version == want.code_version);
  CHECK(runs[0].scene == want.scene);
  CHECK(runs[0].scene_path == want.scene_path);
  CHECK(runs[0].held_out == want.held_out);
  CHECK(runs[0].fingertips == want.fingertips);
  CHECK(runs[0].agree_tolerance == want.agree_tolerance);
  CHECK(runs[0].predicted == want.predicted);
  CHECK(runs[0].predicted_true == want.predicted_true);
  CHECK(runs[0].accepted == want.accepted);
  CHECK(runs[0].accepted_true == want.accepted_true);
  CHECK(runs[0].probes == want.probes);
  CHECK(runs[0].contacts == want.contacts);
  CHECK(runs[0].no_contacts == want.no_contacts);
  CHECK(runs[0].unreachable == want.unreachable);
  CHECK(runs[0].faults == want.faults);
  CHECK(runs[0].precision_before == want.precision_before);
  CHECK(std::isnan(runs[0].precision_after));
  CHECK(runs[0].front_end_ms == want.front_end_ms);
  CHECK(runs[0].surfaces_ms == want.surfaces_ms);
  CHECK(runs[0].probe_wall_ms == want.probe_wall_ms);
  CHECK(runs[0].probe_device_s == want.probe_device_s);
  CHECK(runs[0].p0_calibrated == want.p0_calibrated);
  CHECK(runs[0].p0x == want.p0x);
  CHECK(runs[0].p0y == want.p0y);
  CHECK(runs[0].probe_params == want.probe_params);
  const std::vector<tb::VerifySurfaceRow> ss = ro.VerifySurfaces(a);
  REQUIRE(ss.size() == 2);
  CHECK(ss[0].run_id == a);
  CHECK(ss[0].surface == s.surface);
  CHECK(ss[0].monos == s.monos);
  CHECK(ss[0].is_true == s.is_true);
  CHECK(ss[0].matches == s.matches);
  CHECK(ss[0].precision == s.precision);
  CHECK(ss[0].verdict == s.verdict);
  CHECK(ss[0].accepted == s.accepted);
  CHECK(ss[0].probes == s.probes);
  CHECK(ss[0].contacts == s.contacts);
  CHECK(ss[0].no_contacts == s.no_contacts);
  CHECK(ss[0].unreachable == s.unreachable);
  CHECK(ss[0].planned_out == s.planned_out);
  CHECK(ss[0].visual_normal_deg == s.visual_normal_deg);
  CHECK(ss[0].tactile_normal_source == s.tactile_normal_source);
  CHECK(ss[0].tnx == s.tnx);
  CHECK(ss[0].tny == s.tny);
  CHECK(ss[0].tnz == s.tnz);
  CHECK(ss[0].tactile_normal_deg == s.tactile_normal_deg);
  CHECK(ss[0].contact_plane_normal_deg == s.contact_plane_normal_deg);
  CHECK(ss[0].p_vector_normal_deg == s.p_vector_normal_deg);
  CHECK(ss[1].tactile_normal_source.empty());
  CHECK(std::isnan(ss[1].tnz));
  CHECK(std::isnan(ss[1].tactile_normal_deg));
  const std::vector<tb::VerifyProbeRow> ps = ro.VerifyProbes(a);
  REQUIRE(ps.size() == 2);
  CHECK(ps[0].run_id == a);
  CHECK(ps[0].probe_index == 0);
  CHECK(ps[0].surface == p.surface);
  CHECK(ps[0].mono == p.mono);
  CHECK(ps[0].outcome == p.outcome);
  CHECK(ps[0].reason == p.reason);
  CHECK(Eigen::Vector3d(ps[0].mx, ps[0].my, ps[0].mz) == Eigen::Vector3d(p.mx, p.my, p.mz));
  CHECK(Eigen::Vector3d(ps[0].nx, ps[0].ny, ps[0].nz) == Eigen::Vector3d(p.nx, p.ny, p.nz));
  CHECK(Eigen::Vector3d(ps[0].ax, ps[0].ay, ps[0].az) == Eigen::Vector3d(p.ax, p.ay, p.az));
  CHECK(ps[0].tilt_deg == p.tilt_deg);
  CHECK(ps[0].roll_rad == p.roll_rad);
  CHECK(ps[0].travelled == p.travelled);
  CHECK(ps[0].offset == p.offset);
  CHECK(ps[0].agrees == p.agrees);
  CHECK(ps[0].stop_force_n == p.stop_force_n);
  CHECK(Eigen::Vector3d(ps[0].cx, ps[0].cy, ps[0].cz) == Eigen::Vector3d(p.cx, p.cy, p.cz));
  CHECK(Eigen::Vector3d(ps[0].tnx, ps[0].tny, ps[0].tnz) == Eigen::Vector3d(p.tnx, p.tny, p.tnz));
  CHECK(ps[0].dead_zone == p.dead_zone);
  CHECK(ps[0].visual_normal_deg == p.visual_normal_deg);
  CHECK(ps[0].tactile_normal_deg == p.tactile_normal_deg);
  CHECK(ps[0].duration_s == p.duration_s);
  CHECK(ps[1].outcome == "unreachable");
  CHECK(ps[1].reason == q.reason);
  CHECK(std::isnan(ps[1].cx));
  CHECK(std::isnan(ps[1].tactile_normal_deg));
  CHECK(ro.VerifyProbes(b).empty());
}

TEST_CASE("a version 3 file is read as is (no verify rows) and migrated to the verify tables by writers",
          "[campaign][store]") {
  const fs::path dir = FreshDir("v3");
  const fs::path db = GoodDb(dir, 2);
  RawExec(db, "DROP TABLE verify_probes; DROP TABLE verify_surfaces; DROP TABLE verify_runs; PRAGMA user_version=3;");
  const std::string before = Bytes(db);
  {
    const tb::ResultsStore ro = tb::ResultsStore::OpenReadOnly(db.string());
    REQUIRE(ro.Campaigns().size() == 1);
    CHECK(ro.Trials(ro.Campaigns()[0].id).size() == 2);
    CHECK(ro.VerifyRuns().empty());
  }
  CHECK(Bytes(db) == before);
  {
    tb::ResultsStore rw = tb::ResultsStore::Open(db.string());
    CHECK(rw.Trials(rw.Campaigns()[0].id).size() == 2);  // the campaigns are untouched
    const int64_t id = rw.InsertVerifyRun(VerifyRun(7), {}, {});
    REQUIRE(rw.VerifyRuns().size() == 1);
    CHECK(rw.VerifyRuns()[0].id == id);
    CHECK(rw.VerifyRuns()[0].probe_params == VerifyRun(7).probe_params);  // 3 -> 4 -> 5 in one open
  }
  CHECK(UserVersion(db) == tb::ResultsStore::kSchemaVersion);
  // A damaged verify table is refused like any other.
  RawExec(db, "DROP TABLE verify_probes");
  CHECK_THROWS_WITH(tb::ResultsStore::Open(db.string()), Contains("table 'verify_probes' is missing"));
}

TEST_CASE("a version 4 file keeps its verify runs with probe_params '' and is migrated to version 5 by writers",
          "[campaign][store]") {
  CHECK(tb::ResultsStore::kSchemaVersion == 5);
  const fs::path dir = FreshDir("v4");
  // A fresh file's verify_runs, for the migrated one to match.
  const fs::path fresh = dir / "fresh.sqlite";
  { const tb::ResultsStore created = tb::ResultsStore::Open(fresh.string()); }
  const std::string fresh_runs = TableInfo(fresh, "verify_runs");
  REQUIRE(fresh_runs.find("probe_params TEXT 1 ''") != std::string::npos);
  // A version 4 file with a campaign and one verify run with a surface and a probe: the version 5 file
  // less its probe_params column (what 3 -> 4 created), user_version 4.
  const fs::path db = GoodDb(dir, 2);
  tb::VerifySurfaceRow s;
  s.surface = 0;
  s.monos = 12;
  s.verdict = "validated";
  s.matches = "box/+z";
  tb::VerifyProbeRow p;
  p.outcome = "contact";
  p.surface = 0;
  p.mono = 3;
  {
    tb::ResultsStore store = tb::ResultsStore::Open(db.string());
    store.InsertVerifyRun(VerifyRun(42), {s}, {p});
  }
  RawExec(db, "ALTER TABLE verify_runs DROP COLUMN probe_params; PRAGMA user_version=4;");
  REQUIRE(UserVersion(db) == 4);
  REQUIRE(TableInfo(db, "verify_runs").find("probe_params") == std::string::npos);
  const std::string before = Bytes(db);
  {
    // A reader takes it as is: the run, its rule not recorded; the file is not touched.
    const tb::ResultsStore ro = tb::ResultsStore::OpenReadOnly(db.string());
    const std::vector<tb::VerifyRunRow> runs = ro.VerifyRuns();
    REQUIRE(runs.size() == 1);
    CHECK(runs[0].scene == VerifyRun(42).scene);
    CHECK(runs[0].seed == std::optional<uint64_t>(42));
    CHECK(runs[0].probe_params.empty());
    CHECK(ro.VerifySurfaces(runs[0].id).size() == 1);
  }
  CHECK(Bytes(db) == before);
  CHECK(UserVersion(db) == 4);
  int64_t old_id = 0, new_id = 0;
  {
    // A writer migrates it: the old run keeps every value and gets probe_params '' (not recorded).
    tb::ResultsStore rw = tb::ResultsStore::Open(db.string());
    const std::vector<tb::VerifyRunRow> runs = rw.VerifyRuns();
    REQUIRE(runs.size() == 1);
    old_id = runs[0].id;
    const tb::VerifyRunRow want = VerifyRun(42);
    CHECK(runs[0].batch == want.batch);
    CHECK(runs[0].scene == want.scene);
    CHECK(runs[0].seed == want.seed);
    CHECK(runs[0].agree_tolerance == want.agree_tolerance);
    CHECK(runs[0].predicted == want.predicted);
    CHECK(runs[0].probe_device_s == want.probe_device_s);
    CHECK(runs[0].p0y == want.p0y);
    CHECK(runs[0].probe_params.empty());
    const std::vector<tb::VerifySurfaceRow> ss = rw.VerifySurfaces(old_id);
    REQUIRE(ss.size() == 1);
    CHECK(ss[0].matches == "box/+z");
    const std::vector<tb::VerifyProbeRow> ps = rw.VerifyProbes(old_id);
    REQUIRE(ps.size() == 1);
    CHECK(ps[0].mono == 3);
    CHECK(rw.Trials(rw.Campaigns()[0].id).size() == 2);  // the campaigns are untouched
    // A new run records its rule.
    new_id = rw.InsertVerifyRun(VerifyRun(43), {}, {});
  }
  CHECK(UserVersion(db) == 5);
  CHECK(TableInfo(db, "verify_runs") == fresh_runs);  // the same columns as a new file's
  const tb::ResultsStore ro = tb::ResultsStore::OpenReadOnly(db.string());
  const std::vector<tb::VerifyRunRow> runs = ro.VerifyRuns();
  REQUIRE(runs.size() == 2);
  CHECK(runs[0].id == old_id);
  CHECK(runs[0].probe_params.empty());
  CHECK(runs[1].id == new_id);
  CHECK(runs[1].probe_params == VerifyRun(43).probe_params);
  // Reopening a version 5 file migrates nothing again.
  { const tb::ResultsStore again = tb::ResultsStore::Open(db.string()); }
  CHECK(UserVersion(db) == 5);
  CHECK(TableInfo(db, "verify_runs") == fresh_runs);
}
