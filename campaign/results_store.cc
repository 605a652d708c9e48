#include "campaign/results_store.h"

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace tb {
namespace {

const TrialRecord kBlank;  // for visits that only read the field descriptions

// The trials table's columns, in the order they are bound and read: VisitTrialFields's.
std::vector<std::string> TrialColumns() {
  std::vector<std::string> out;
  VisitTrialFields(
      [&](const TrialField& f, const auto&) {
        for (int i = 0; i < f.column_count(); ++i) out.push_back(f.column(i));
      },
      kBlank);
  return out;
}

// CREATE TABLE trials, from VisitTrialFields, laid out as it always was (the text SQLite keeps in
// sqlite_master).
std::string TrialsTableSql() {
  std::string sql = "CREATE TABLE trials (\n";
  VisitTrialFields(
      [&](const TrialField& f, const auto&) {
        std::string line = "  ";
        if (f.column_count() == 1) {
          line += f.name;
          line += std::string(static_cast<size_t>(std::max(1, 18 - static_cast<int>(std::strlen(f.name)))), ' ') +
                  f.sql + ",";
        } else {
          for (int i = 0; i < f.column_count(); ++i) line += std::string(i ? ", " : "") + f.column(i) + " " + f.sql;
          line += ",";
        }
        if (f.comment != nullptr)
          line += std::string(static_cast<size_t>(std::max(2, 36 - static_cast<int>(line.size()))), ' ') + "-- " +
                  f.comment;
        sql += line + "\n";
      },
      kBlank);
  return sql + "  UNIQUE (campaign_id, trial_index)\n);\n";
}

// The tables of `testbed verify` (schema 4; docs/haptics_surfaces.md): one row per run, per predicted
// surface and per probe, as schema 4 made them. Part of a new file's schema (kMigrate4To5 then adds
// verify_runs.probe_params), and the whole 3 -> 4 migration.
constexpr const char* kVerifyTables = R"sql(
CREATE TABLE verify_runs (
  id               INTEGER PRIMARY KEY AUTOINCREMENT,
  batch            TEXT NOT NULL,     -- one `testbed verify` invocation: its start, ISO 8601 UTC
  created_at       TEXT NOT NULL,     -- ISO 8601 UTC
  code_version     TEXT NOT NULL,
  scene            TEXT NOT NULL,
  scene_path       TEXT NOT NULL,
  seed             TEXT,              -- uint64 as decimal text; NULL: the scene as modelled
  held_out         INTEGER NOT NULL,
  fingertips       TEXT NOT NULL,
  agree_tolerance  REAL,              -- m
  predicted        INTEGER NOT NULL,
  predicted_true   INTEGER NOT NULL,
  accepted         INTEGER NOT NULL,
  accepted_true    INTEGER NOT NULL,
  probes           INTEGER NOT NULL,
  contacts         INTEGER NOT NULL,
  no_contacts      INTEGER NOT NULL,
  unreachable      INTEGER NOT NULL,
  faults           INTEGER NOT NULL,
  precision_before REAL,
  precision_after  REAL,              -- NULL: nothing accepted
  front_end_ms REAL, surfaces_ms REAL, probe_wall_ms REAL, probe_device_s REAL,
  p0_calibrated    INTEGER NOT NULL,
  p0x REAL, p0y REAL
);
CREATE TABLE verify_surfaces (
  run_id            INTEGER NOT NULL REFERENCES verify_runs(id),
  surface           INTEGER NOT NULL,
  monos             INTEGER NOT NULL,
  is_true           INTEGER NOT NULL,
  matches           TEXT NOT NULL,
  precision         REAL,
  verdict           TEXT NOT NULL,  -- validated / rejected / unverified / not probed
  accepted          INTEGER NOT NULL,
  probes            INTEGER NOT NULL,
  contacts          INTEGER NOT NULL,
  no_contacts       INTEGER NOT NULL,
  unreachable       INTEGER NOT NULL,
  planned_out       INTEGER NOT NULL,  -- candidate monos skipped without moving (no clear approach)
  visual_normal_deg REAL,
  tactile_normal_source TEXT NOT NULL,  -- contact_plane / p_vector / ''
  tnx REAL, tny REAL, tnz REAL,         -- the surface's tactile normal, world
  tactile_normal_deg       REAL,
  contact_plane_normal_deg REAL,
  p_vector_normal_deg      REAL,
  UNIQUE (run_id, surface)
);
CREATE TABLE verify_probes (
  run_id       INTEGER NOT NULL REFERENCES verify_runs(id),
  probe_index  INTEGER NOT NULL,
  surface      INTEGER NOT NULL,
  mono         INTEGER NOT NULL,
  outcome      TEXT NOT NULL,  -- contact / no_contact / unreachable / fault
  reason       TEXT NOT NULL,
  mx REAL, my REAL, mz REAL, nx REAL, ny REAL, nz REAL,  -- visual mono, world
  ax REAL, ay REAL, az REAL,                             -- approach direction, world
  tilt_deg REAL, roll_rad REAL,                          -- its tilt from -n, the tool's roll about it
  travelled_m REAL, offset_m REAL,  -- along the approach; contact beyond M
  agrees       INTEGER NOT NULL,
  stop_force_n REAL,
  cx REAL, cy REAL, cz REAL,     -- contact point, world (NULL: no contact)
  tnx REAL, tny REAL, tnz REAL,  -- tactile (P-vector) normal
  dead_zone    INTEGER NOT NULL,
  visual_normal_deg REAL, tactile_normal_deg REAL,
  duration_s   REAL,
  UNIQUE (run_id, probe_index)
);
)sql";

constexpr const char* kSchema = R"sql(
CREATE TABLE campaigns (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  name          TEXT NOT NULL,
  scenario_yaml TEXT NOT NULL,
  scenario_hash TEXT NOT NULL,
  code_version  TEXT NOT NULL,
  seed          TEXT NOT NULL,      -- uint64 as decimal text
  scene         TEXT NOT NULL,
  total_trials  INTEGER NOT NULL,
  created_at    TEXT NOT NULL,      -- ISO 8601 UTC
  finished      INTEGER NOT NULL DEFAULT 0,
  shard_index   INTEGER NOT NULL DEFAULT 0,
  shard_count   INTEGER NOT NULL DEFAULT 1
);
CREATE INDEX campaigns_by_hash ON campaigns(scenario_hash, finished);
)sql";

// Schema 1 -> 2: the columns TrialRecord gained for generated grasps, with scripted defaults.
constexpr const char* kMigrate1To2 = R"sql(
ALTER TABLE trials ADD COLUMN filter_mode TEXT NOT NULL DEFAULT '';
ALTER TABLE trials ADD COLUMN ega_variant INTEGER NOT NULL DEFAULT -1;
ALTER TABLE trials ADD COLUMN pair_rank INTEGER NOT NULL DEFAULT -1;
ALTER TABLE trials ADD COLUMN pair_index INTEGER NOT NULL DEFAULT -1;
ALTER TABLE trials ADD COLUMN prim_i INTEGER NOT NULL DEFAULT -1;
ALTER TABLE trials ADD COLUMN prim_j INTEGER NOT NULL DEFAULT -1;
ALTER TABLE trials ADD COLUMN pix REAL DEFAULT 0;
ALTER TABLE trials ADD COLUMN piy REAL DEFAULT 0;
ALTER TABLE trials ADD COLUMN piz REAL DEFAULT 0;
ALTER TABLE trials ADD COLUMN pjx REAL DEFAULT 0;
ALTER TABLE trials ADD COLUMN pjy REAL DEFAULT 0;
ALTER TABLE trials ADD COLUMN pjz REAL DEFAULT 0;
ALTER TABLE trials ADD COLUMN plan_info TEXT NOT NULL DEFAULT '';
)sql";

// Schema 2 -> 3: shards (testbed run --shard); existing campaigns are whole ones.
constexpr const char* kMigrate2To3 = R"sql(
ALTER TABLE campaigns ADD COLUMN shard_index INTEGER NOT NULL DEFAULT 0;
ALTER TABLE campaigns ADD COLUMN shard_count INTEGER NOT NULL DEFAULT 1;
)sql";

// Schema 4 -> 5: the rule a verify run was verified by (a JSON object of every ProbeParams field and the
// run options that change the outcome; evaluation/verify_report.h VerifyRuleJson). Runs stored before
// get '': not recorded. A new file's verify_runs gets it the same way, after kVerifyTables, so a new and a
// migrated file have the same schema.
constexpr const char* kMigrate4To5 = R"sql(
ALTER TABLE verify_runs ADD COLUMN probe_params TEXT NOT NULL DEFAULT '';
)sql";

// The verify tables' columns, in the order they are bound and read (verify_runs.id first: assigned).
constexpr const char* kVerifyRunColumns =
    "id, batch, created_at, code_version, scene, scene_path, seed, held_out, fingertips, agree_tolerance, "
    "predicted, predicted_true, accepted, accepted_true, probes, contacts, no_contacts, unreachable, faults, "
    "precision_before, precision_after, front_end_ms, surfaces_ms, probe_wall_ms, probe_device_s, p0_calibrated, "
    "p0x, p0y, probe_params";
// What VerifyRuns selects: kVerifyRunColumns, or for a version 4 file read as is (no rule recorded) the
// same with '' in place of its last column, probe_params.
std::string VerifyRunSelectColumns(bool has_probe_params) {
  const std::string all = kVerifyRunColumns;
  return has_probe_params ? all : all.substr(0, all.rfind(", ")) + ", ''";
}
constexpr const char* kVerifySurfaceColumns =
    "run_id, surface, monos, is_true, matches, precision, verdict, accepted, probes, contacts, no_contacts, "
    "unreachable, planned_out, visual_normal_deg, tactile_normal_source, tnx, tny, tnz, tactile_normal_deg, "
    "contact_plane_normal_deg, p_vector_normal_deg";
constexpr const char* kVerifyProbeColumns =
    "run_id, probe_index, surface, mono, outcome, reason, mx, my, mz, nx, ny, nz, ax, ay, az, tilt_deg, roll_rad, "
    "travelled_m, "
    "offset_m, agrees, stop_force_n, cx, cy, cz, tnx, tny, tnz, dead_zone, visual_normal_deg, tactile_normal_deg, "
    "duration_s";

// "a, b, c" -> {"a", "b", "c"}.
std::vector<std::string> ColumnList(const std::string& list) {
  std::vector<std::string> out;
  size_t at = 0;
  while (at < list.size()) {
    size_t comma = list.find(',', at);
    if (comma == std::string::npos) comma = list.size();
    std::string c = list.substr(at, comma - at);
    c.erase(0, c.find_first_not_of(' '));
    out.push_back(c);
    at = comma + 1;
  }
  return out;
}

// "INSERT INTO table (cols) VALUES (?, ...)" for the columns of `list` from `first` on.
std::string InsertSql(const char* table, const char* list, size_t first) {
  const std::vector<std::string> cols = ColumnList(list);
  std::string names, marks;
  for (size_t i = first; i < cols.size(); ++i) {
    names += (i > first ? ", " : "") + cols[i];
    marks += i > first ? ", ?" : "?";
  }
  return std::string("INSERT INTO ") + table + " (" + names + ") VALUES (" + marks + ")";
}

constexpr const char* kCampaignColumns =
    "id, name, scenario_yaml, scenario_hash, code_version, seed, scene, total_trials, created_at, finished, "
    "shard_index, shard_count";
// The same for a version 2 file read as is.
constexpr const char* kCampaignColumnsV2 =
    "id, name, scenario_yaml, scenario_hash, code_version, seed, scene, total_trials, created_at, finished, "
    "0, 1";

// RAII prepared statement with 1-based binders and 0-based readers.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql, const std::string& db_path) : db_(db), path_(db_path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(path_ + ": preparing query: " + sqlite3_errmsg(db));
  }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt() { sqlite3_finalize(s_); }

  void Bind(int i, int64_t v) { Check(sqlite3_bind_int64(s_, i, v)); }
  void Bind(int i, int v) { Check(sqlite3_bind_int64(s_, i, v)); }
  void Bind(int i, bool v) { Check(sqlite3_bind_int(s_, i, v ? 1 : 0)); }
  void Bind(int i, double v) { Check(std::isnan(v) ? sqlite3_bind_null(s_, i) : sqlite3_bind_double(s_, i, v)); }
  void Bind(int i, const std::string& v) {
    Check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  void BindU64(int i, uint64_t v) { Bind(i, std::to_string(v)); }
  void BindNull(int i) { Check(sqlite3_bind_null(s_, i)); }

  // Returns true while there is a row; throws on error. The caller turns `rc` into a message.
  bool Step(int* rc) {
    *rc = sqlite3_step(s_);
    return *rc == SQLITE_ROW;
  }

  int64_t Int(int c) const { return sqlite3_column_int64(s_, c); }
  bool IsNull(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  double Real(int c) const {
    return sqlite3_column_type(s_, c) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                     : sqlite3_column_double(s_, c);
  }
  std::string Text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_, c));
    return p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(s_, c))) : std::string();
  }
  uint64_t U64(int c) const {
    const std::string t = Text(c);
    uint64_t v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
      throw std::runtime_error(path_ + ": reading an unsigned 64-bit value: expected decimal digits, got '" + t + "'");
    return v;
  }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) throw std::runtime_error(path_ + ": binding a value: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* s_ = nullptr;
};

CampaignInfo ReadCampaign(const Stmt& st) {
  CampaignInfo c;
  c.id = st.Int(0);
  c.name = st.Text(1);
  c.scenario_yaml = st.Text(2);
  c.scenario_hash = st.Text(3);
  c.code_version = st.Text(4);
  c.seed = st.U64(5);
  c.scene = st.Text(6);
  c.total_trials = static_cast<int>(st.Int(7));
  c.created_at = st.Text(8);
  c.finished = st.Int(9) != 0;
  c.shard_index = static_cast<int>(st.Int(10));
  c.shard_count = static_cast<int>(st.Int(11));
  return c;
}

}  // namespace

std::string NowIso8601Utc() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

namespace {

// An SQLite error code that means the file is damaged or is not a database at all.
bool IsCorruptCode(int rc) { return (rc & 0xff) == SQLITE_CORRUPT || (rc & 0xff) == SQLITE_NOTADB; }

// The first integer of `sql`'s first row. Throws naming the file; a damaged file is reported as such.
int64_t QueryInt(sqlite3* db, const std::string& path, const char* sql, const char* what) {
  sqlite3_stmt* st = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &st, nullptr);
  int64_t v = 0;
  if (rc == SQLITE_OK) {
    rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
  }
  const std::string msg = sqlite3_errmsg(db);
  sqlite3_finalize(st);
  if (rc == SQLITE_ROW || rc == SQLITE_DONE) return v;
  if ((rc & 0xff) == SQLITE_NOTADB) throw std::runtime_error(path + ": not an SQLite results database (" + msg + ")");
  if (IsCorruptCode(rc))
    throw std::runtime_error(path + ": the results database is corrupt (" + msg + "); restore it from a backup");
  throw std::runtime_error(path + ": " + what + ": " + msg);
}

// PRAGMA quick_check: O(pages), catches garbage pages and broken b-trees before anything trusts them.
void QuickCheck(sqlite3* db, const std::string& path) {
  sqlite3_stmt* st = nullptr;
  int rc = sqlite3_prepare_v2(db, "PRAGMA quick_check(5)", -1, &st, nullptr);
  std::string problems;
  if (rc == SQLITE_OK) {
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
      const std::string line = t ? t : "";
      if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
    }
  }
  const std::string msg = sqlite3_errmsg(db);
  sqlite3_finalize(st);
  if (rc != SQLITE_DONE) {
    if ((rc & 0xff) == SQLITE_NOTADB) throw std::runtime_error(path + ": not an SQLite results database (" + msg + ")");
    throw std::runtime_error(path + ": the results database is corrupt (integrity check failed: " + msg +
                             "); restore it from a backup");
  }
  if (!problems.empty()) {
    if (problems.size() > 300) problems = problems.substr(0, 300) + "...";
    throw std::runtime_error(path + ": the results database is corrupt (integrity check: " + problems +
                             "); restore it from a backup");
  }
}

// Every table and column this build reads and writes must be there, before anything is written.
void ValidateSchema(sqlite3* db, const std::string& path, bool shard_columns = true, bool verify_tables = true,
                    bool probe_params_column = true) {
  auto columns = [&](const std::string& table) {
    std::set<std::string> out;
    sqlite3_stmt* st = nullptr;
    const std::string sql = "PRAGMA table_info(" + table + ")";
    int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
    if (rc == SQLITE_OK) {
      while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
        if (t) out.insert(t);
      }
    }
    const std::string msg = sqlite3_errmsg(db);
    sqlite3_finalize(st);
    if (rc != SQLITE_DONE) throw std::runtime_error(path + ": reading the schema of table '" + table + "': " + msg);
    return out;
  };
  auto require = [&](const std::string& table, const std::vector<std::string>& want) {
    const std::set<std::string> have = columns(table);
    if (have.empty())
      throw std::runtime_error(path + ": damaged results database schema: table '" + table +
                               "' is missing; nothing was written");
    for (const std::string& c : want) {
      if (!have.count(c))
        throw std::runtime_error(path + ": damaged results database schema: table '" + table + "' has no column '" + c +
                                 "'; nothing was written");
    }
  };
  std::vector<std::string> campaign_cols = ColumnList(kCampaignColumns);
  if (!shard_columns) campaign_cols.resize(campaign_cols.size() - 2);
  require("campaigns", campaign_cols);
  require("trials", TrialColumns());
  if (verify_tables) {
    std::vector<std::string> run_cols = ColumnList(kVerifyRunColumns);
    if (!probe_params_column) run_cols.pop_back();
    require("verify_runs", run_cols);
    require("verify_surfaces", ColumnList(kVerifySurfaceColumns));
    require("verify_probes", ColumnList(kVerifyProbeColumns));
  }
}

sqlite3* OpenHandle(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close_v2(db);
    throw std::runtime_error(path + ": opening results database: " + msg);
  }
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, 10000);
  return db;
}

}  // namespace

ResultsStore ResultsStore::OpenReadOnly(const std::string& path) {
  if (path.empty()) throw std::runtime_error("results store: expected a database path, got ''");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(path + ": no results database (not a regular file)");
  // SQLITE_OPEN_READONLY: a read path must never change the file, even one it then rejects.
  ResultsStore store(path, OpenHandle(path, SQLITE_OPEN_READONLY));
  sqlite3* db = store.db_;
  const int64_t tables =
      QueryInt(db, path, "SELECT count(*) FROM sqlite_master WHERE type = 'table'", "listing tables");
  const int64_t version = QueryInt(db, path, "PRAGMA user_version", "reading schema version");
  QuickCheck(db, path);
  if (version == 0 && tables == 0) throw std::runtime_error(path + ": not a results database: it is empty (no tables)");
  if (version == 0)
    throw std::runtime_error(path + ": not a results database: it has " + std::to_string(tables) +
                             " table(s) but no schema version (PRAGMA user_version = 0)");
  if (version == 1)
    throw std::runtime_error(path +
                             ": results database schema version 1; `testbed run` with this database "
                             "migrates it to version " +
                             std::to_string(kSchemaVersion) + " (read-only commands do not)");
  if (version != kSchemaVersion && version != 2 && version != 3 && version != 4)
    throw std::runtime_error(path + ": results database schema version " + std::to_string(version) +
                             ", this build reads version " + std::to_string(kSchemaVersion));
  store.has_shard_columns_ = version != 2;
  store.has_verify_tables_ = version >= 4;
  store.has_probe_params_ = version >= 5;
  ValidateSchema(db, path, store.has_shard_columns_, store.has_verify_tables_, store.has_probe_params_);
  store.read_only_ = true;
  return store;
}

ResultsStore ResultsStore::Open(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw std::runtime_error("results store: expected a database path, got ''");
  const fs::path parent = fs::absolute(fs::path(path)).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error(path + ": creating directory " + parent.string() + ": " + ec.message());

  ResultsStore store(path, OpenHandle(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE));  // owns db
  sqlite3* db = store.db_;

  // Read-only checks first: a foreign, corrupt or damaged file is refused before anything is written
  // to it (not even the WAL switch, which rewrites the header).
  QueryInt(db, path, "SELECT count(*) FROM sqlite_master WHERE type = 'table'", "listing tables");
  QuickCheck(db, path);

  // Create or check the schema inside a write transaction, so two processes creating the same new
  // file do not both create it.
  store.Exec("BEGIN IMMEDIATE", "starting schema transaction");
  try {
    const int64_t version = QueryInt(db, path, "PRAGMA user_version", "reading schema version");
    const int64_t tables =
        QueryInt(db, path, "SELECT count(*) FROM sqlite_master WHERE type = 'table'", "listing tables");
    if (version == 0 && tables == 0) {
      store.Exec((kSchema + TrialsTableSql()).c_str(), "creating schema");
      store.Exec(kVerifyTables, "creating the verify tables");
      store.Exec(kMigrate4To5, "adding verify_runs.probe_params");
      store.Exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str(), "setting schema version");
    } else if (version == 0) {
      throw std::runtime_error(path + ": not a results database: it has " + std::to_string(tables) +
                               " table(s) but no schema version (PRAGMA user_version = 0)");
    } else if (version >= 1 && version <= 4) {
      // Version 1 had no generated-hypothesis columns: add them with the values a scripted trial has.
      if (version == 1) store.Exec(kMigrate1To2, "migrating schema version 1 to 2");
      if (version <= 2) store.Exec(kMigrate2To3, "migrating schema version 2 to 3");
      // 3 -> 4: the verify tables, empty; nothing else changes.
      if (version <= 3) store.Exec(kVerifyTables, "migrating schema version 3 to 4");
      // 4 -> 5: verify_runs.probe_params; the runs already there get '' (not recorded).
      store.Exec(kMigrate4To5, "migrating schema version 4 to 5");
      store.Exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str(), "setting schema version");
    } else if (version != kSchemaVersion) {
      throw std::runtime_error(path + ": results database schema version " + std::to_string(version) +
                               ", this build reads version " + std::to_string(kSchemaVersion));
    }
    ValidateSchema(db, path);  // inside the transaction: a failed migration is rolled back
    store.Exec("COMMIT", "committing schema");
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  {
    char* err = nullptr;
    const int wal_rc = sqlite3_exec(db, "PRAGMA journal_mode=WAL", nullptr, nullptr, &err);
    const std::string msg = err ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    if (wal_rc != SQLITE_OK) throw std::runtime_error(path + ": setting WAL journal mode: " + msg);
  }
  store.Exec("PRAGMA synchronous=NORMAL", "setting synchronous mode");
  store.Exec("PRAGMA foreign_keys=ON", "enabling foreign keys");
  return store;
}

ResultsStore::ResultsStore(ResultsStore&& other) noexcept
    : path_(std::move(other.path_)),
      db_(other.db_),
      read_only_(other.read_only_),
      has_shard_columns_(other.has_shard_columns_),
      has_verify_tables_(other.has_verify_tables_),
      has_probe_params_(other.has_probe_params_) {
  other.db_ = nullptr;
}

ResultsStore& ResultsStore::operator=(ResultsStore&& other) noexcept {
  if (this != &other) {
    sqlite3_close_v2(db_);
    path_ = std::move(other.path_);
    db_ = other.db_;
    read_only_ = other.read_only_;
    has_shard_columns_ = other.has_shard_columns_;
    has_verify_tables_ = other.has_verify_tables_;
    has_probe_params_ = other.has_probe_params_;
    other.db_ = nullptr;
  }
  return *this;
}

ResultsStore::~ResultsStore() { sqlite3_close_v2(db_); }

void ResultsStore::Fail(const std::string& what) const {
  throw std::runtime_error(path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void ResultsStore::Exec(const char* sql, const char* what) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": " + what + ": " + msg);
  }
}

int64_t ResultsStore::CreateCampaign(const CampaignInfo& info) {
  Stmt st(db_,
          "INSERT INTO campaigns (name, scenario_yaml, scenario_hash, code_version, seed, scene, total_trials,"
          " created_at, finished, shard_index, shard_count) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
          path_);
  st.Bind(1, info.name);
  st.Bind(2, info.scenario_yaml);
  st.Bind(3, info.scenario_hash);
  st.Bind(4, info.code_version);
  st.BindU64(5, info.seed);
  st.Bind(6, info.scene);
  st.Bind(7, info.total_trials);
  st.Bind(8, info.created_at.empty() ? NowIso8601Utc() : info.created_at);
  st.Bind(9, info.finished);
  st.Bind(10, info.shard_index);
  st.Bind(11, info.shard_count);
  int rc = 0;
  st.Step(&rc);
  if (rc != SQLITE_DONE) Fail("creating campaign '" + info.name + "'");
  return sqlite3_last_insert_rowid(db_);
}

std::vector<CampaignInfo> ResultsStore::QueryCampaigns(const char* sql, const std::string* text_arg,
                                                       std::optional<int64_t> int_arg) const {
  Stmt st(
      db_,
      std::string("SELECT ") + (has_shard_columns_ ? kCampaignColumns : kCampaignColumnsV2) + " FROM campaigns " + sql,
      path_);
  if (text_arg) st.Bind(1, *text_arg);
  if (int_arg) st.Bind(1, *int_arg);
  std::vector<CampaignInfo> out;
  int rc = 0;
  while (st.Step(&rc)) out.push_back(ReadCampaign(st));
  if (rc != SQLITE_DONE) Fail("reading campaigns");
  return out;
}

std::optional<CampaignInfo> ResultsStore::FindCampaign(int64_t id) const {
  auto v = QueryCampaigns("WHERE id = ?1", nullptr, id);
  if (v.empty()) return std::nullopt;
  return v.front();
}

std::optional<CampaignInfo> ResultsStore::LatestCampaign() const {
  auto v = QueryCampaigns("ORDER BY id DESC LIMIT 1", nullptr, std::nullopt);
  if (v.empty()) return std::nullopt;
  return v.front();
}

std::optional<CampaignInfo> ResultsStore::FindResumable(const std::string& scenario_hash, int shard_index,
                                                        int shard_count) const {
  const std::string shard = has_shard_columns_ ? " AND shard_index = " + std::to_string(shard_index) +
                                                     " AND shard_count = " + std::to_string(shard_count)
                                               : std::string(shard_count == 1 ? "" : " AND 0");
  auto v = QueryCampaigns(("WHERE scenario_hash = ?1 AND finished = 0" + shard + " ORDER BY id DESC LIMIT 1").c_str(),
                          &scenario_hash, std::nullopt);
  if (v.empty()) return std::nullopt;
  return v.front();
}

std::optional<CampaignInfo> ResultsStore::FindFinished(const std::string& scenario_hash, int shard_index,
                                                       int shard_count) const {
  const std::string shard = has_shard_columns_ ? " AND shard_index = " + std::to_string(shard_index) +
                                                     " AND shard_count = " + std::to_string(shard_count)
                                               : std::string(shard_count == 1 ? "" : " AND 0");
  auto v = QueryCampaigns(("WHERE scenario_hash = ?1 AND finished = 1" + shard + " ORDER BY id DESC LIMIT 1").c_str(),
                          &scenario_hash, std::nullopt);
  if (v.empty()) return std::nullopt;
  return v.front();
}

std::vector<CampaignInfo> ResultsStore::Campaigns() const {
  return QueryCampaigns("ORDER BY id", nullptr, std::nullopt);
}

void ResultsStore::MarkFinished(int64_t campaign_id) {
  Stmt st(db_, "UPDATE campaigns SET finished = 1 WHERE id = ?", path_);
  st.Bind(1, campaign_id);
  int rc = 0;
  st.Step(&rc);
  if (rc != SQLITE_DONE) Fail("marking campaign " + std::to_string(campaign_id) + " finished");
  if (sqlite3_changes(db_) == 0)
    throw std::runtime_error(path_ + ": marking campaign " + std::to_string(campaign_id) +
                             " finished: no such campaign");
}

std::set<int> ResultsStore::CompletedTrials(int64_t campaign_id) const {
  Stmt st(db_, "SELECT trial_index FROM trials WHERE campaign_id = ?", path_);
  st.Bind(1, campaign_id);
  std::set<int> out;
  int rc = 0;
  while (st.Step(&rc)) out.insert(static_cast<int>(st.Int(0)));
  if (rc != SQLITE_DONE) Fail("reading completed trials of campaign " + std::to_string(campaign_id));
  return out;
}

void ResultsStore::InsertTrial(const TrialRecord& record) { InsertTrials({record}); }

void ResultsStore::InsertTrials(const std::vector<TrialRecord>& records) {
  Exec("BEGIN IMMEDIATE", "starting trial insert");
  try {
    InsertTrialsLocked(records);
    Exec("COMMIT", "committing trials");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

int64_t ResultsStore::InsertCampaignWithTrials(const CampaignInfo& info, std::vector<TrialRecord>* trials) {
  Exec("BEGIN IMMEDIATE", "starting campaign insert");
  try {
    const int64_t id = CreateCampaign(info);
    for (TrialRecord& r : *trials) r.campaign_id = id;
    InsertTrialsLocked(*trials);
    Exec("COMMIT", "committing campaign");
    return id;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void ResultsStore::InsertTrialsLocked(const std::vector<TrialRecord>& records) {
  const std::vector<std::string> columns = TrialColumns();
  std::string sql = "INSERT INTO trials (";
  for (size_t i = 0; i < columns.size(); ++i) sql += (i ? ", " : "") + columns[i];
  sql += ") VALUES (";
  for (size_t i = 0; i < columns.size(); ++i) sql += i ? ", ?" : "?";
  sql += ")";
  for (const TrialRecord& r : records) {
    Stmt st(db_, sql, path_);
    int c = 0;
    VisitTrialFields(
        [&](const TrialField&, const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, uint64_t>) {
            st.BindU64(++c, v);
          } else if constexpr (std::is_same_v<T, Outcome>) {
            st.Bind(++c, std::string(ToString(v)));
          } else if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Vector4d>) {
            for (int k = 0; k < v.size(); ++k) st.Bind(++c, v[k]);
          } else {
            st.Bind(++c, v);
          }
        },
        r);
    if (c != static_cast<int>(columns.size())) throw std::logic_error("ResultsStore: trial column count mismatch");
    int rc = 0;
    st.Step(&rc);
    if (rc == SQLITE_DONE) continue;
    const std::string what =
        "inserting trial " + std::to_string(r.trial_index) + " of campaign " + std::to_string(r.campaign_id);
    if (rc == SQLITE_CONSTRAINT_UNIQUE || rc == SQLITE_CONSTRAINT_PRIMARYKEY)
      throw std::runtime_error(path_ + ": " + what + ": that trial is already stored (" + sqlite3_errmsg(db_) + ")");
    if (rc == SQLITE_CONSTRAINT_FOREIGNKEY)
      throw std::runtime_error(path_ + ": " + what + ": no such campaign (" + sqlite3_errmsg(db_) + ")");
    Fail(what);
  }
}

std::vector<TrialRecord> ResultsStore::Trials(int64_t campaign_id) const {
  const std::vector<std::string> columns = TrialColumns();
  std::string sql = "SELECT ";
  for (size_t i = 0; i < columns.size(); ++i) sql += (i ? ", " : "") + columns[i];
  sql += " FROM trials WHERE campaign_id = ? ORDER BY trial_index";
  Stmt st(db_, sql, path_);
  st.Bind(1, campaign_id);
  std::vector<TrialRecord> out;
  int rc = 0;
  while (st.Step(&rc)) {
    TrialRecord r;
    int c = 0;
    VisitTrialFields(
        [&](const TrialField&, auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, uint64_t>) {
            v = st.U64(c++);
          } else if constexpr (std::is_same_v<T, std::string>) {
            v = st.Text(c++);
          } else if constexpr (std::is_same_v<T, double>) {
            v = st.Real(c++);
          } else if constexpr (std::is_same_v<T, bool>) {
            v = st.Int(c++) != 0;
          } else if constexpr (std::is_same_v<T, Outcome>) {
            const std::string outcome = st.Text(c++);
            if (!ParseOutcome(outcome, &v))
              throw std::runtime_error(path_ + ": trial " + std::to_string(r.trial_index) + " of campaign " +
                                       std::to_string(campaign_id) + ": outcome: expected an outcome name, got '" +
                                       outcome + "'");
          } else if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Vector4d>) {
            for (int k = 0; k < v.size(); ++k) v[k] = st.Real(c++);
          } else {
            static_assert(std::is_integral_v<T>, "a TrialRecord field type the store cannot read");
            v = static_cast<T>(st.Int(c++));
          }
        },
        r);
    out.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) Fail("reading trials of campaign " + std::to_string(campaign_id));
  return out;
}

int64_t ResultsStore::InsertVerifyRun(const VerifyRunRow& run, const std::vector<VerifySurfaceRow>& surfaces,
                                      const std::vector<VerifyProbeRow>& probes) {
  if (!has_verify_tables_) throw std::runtime_error(path_ + ": inserting a verify run: no verify tables (schema < 4)");
  Exec("BEGIN IMMEDIATE", "starting verify run insert");
  try {
    int64_t id = 0;
    {
      Stmt st(db_, InsertSql("verify_runs", kVerifyRunColumns, 1), path_);
      int c = 0;
      st.Bind(++c, run.batch);
      st.Bind(++c, run.created_at.empty() ? NowIso8601Utc() : run.created_at);
      st.Bind(++c, run.code_version);
      st.Bind(++c, run.scene);
      st.Bind(++c, run.scene_path);
      if (run.seed) {
        st.BindU64(++c, *run.seed);
      } else {
        st.BindNull(++c);
      }
      st.Bind(++c, run.held_out);
      st.Bind(++c, run.fingertips);
      st.Bind(++c, run.agree_tolerance);
      for (int v : {run.predicted, run.predicted_true, run.accepted, run.accepted_true, run.probes, run.contacts,
                    run.no_contacts, run.unreachable, run.faults})
        st.Bind(++c, v);
      for (double v : {run.precision_before, run.precision_after, run.front_end_ms, run.surfaces_ms, run.probe_wall_ms,
                       run.probe_device_s})
        st.Bind(++c, v);
      st.Bind(++c, run.p0_calibrated);
      st.Bind(++c, run.p0x);
      st.Bind(++c, run.p0y);
      st.Bind(++c, run.probe_params);
      int rc = 0;
      st.Step(&rc);
      if (rc != SQLITE_DONE) Fail("inserting verify run of scene '" + run.scene + "'");
      id = sqlite3_last_insert_rowid(db_);
    }
    for (const VerifySurfaceRow& r : surfaces) {
      Stmt st(db_, InsertSql("verify_surfaces", kVerifySurfaceColumns, 0), path_);
      int c = 0;
      st.Bind(++c, id);
      st.Bind(++c, r.surface);
      st.Bind(++c, r.monos);
      st.Bind(++c, r.is_true);
      st.Bind(++c, r.matches);
      st.Bind(++c, r.precision);
      st.Bind(++c, r.verdict);
      st.Bind(++c, r.accepted);
      for (int v : {r.probes, r.contacts, r.no_contacts, r.unreachable, r.planned_out}) st.Bind(++c, v);
      st.Bind(++c, r.visual_normal_deg);
      st.Bind(++c, r.tactile_normal_source);
      for (double v : {r.tnx, r.tny, r.tnz, r.tactile_normal_deg, r.contact_plane_normal_deg, r.p_vector_normal_deg})
        st.Bind(++c, v);
      int rc = 0;
      st.Step(&rc);
      if (rc != SQLITE_DONE) Fail("inserting surface " + std::to_string(r.surface) + " of verify run");
    }
    for (const VerifyProbeRow& r : probes) {
      Stmt st(db_, InsertSql("verify_probes", kVerifyProbeColumns, 0), path_);
      int c = 0;
      st.Bind(++c, id);
      st.Bind(++c, r.probe_index);
      st.Bind(++c, r.surface);
      st.Bind(++c, r.mono);
      st.Bind(++c, r.outcome);
      st.Bind(++c, r.reason);
      for (double v :
           {r.mx, r.my, r.mz, r.nx, r.ny, r.nz, r.ax, r.ay, r.az, r.tilt_deg, r.roll_rad, r.travelled, r.offset})
        st.Bind(++c, v);
      st.Bind(++c, r.agrees);
      for (double v : {r.stop_force_n, r.cx, r.cy, r.cz, r.tnx, r.tny, r.tnz}) st.Bind(++c, v);
      st.Bind(++c, r.dead_zone);
      for (double v : {r.visual_normal_deg, r.tactile_normal_deg, r.duration_s}) st.Bind(++c, v);
      int rc = 0;
      st.Step(&rc);
      if (rc != SQLITE_DONE) Fail("inserting probe " + std::to_string(r.probe_index) + " of verify run");
    }
    Exec("COMMIT", "committing verify run");
    return id;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<VerifyRunRow> ResultsStore::VerifyRuns() const {
  std::vector<VerifyRunRow> out;
  if (!has_verify_tables_) return out;
  Stmt st(db_, "SELECT " + VerifyRunSelectColumns(has_probe_params_) + " FROM verify_runs ORDER BY id", path_);
  int rc = 0;
  while (st.Step(&rc)) {
    VerifyRunRow r;
    int c = 0;
    r.id = st.Int(c++);
    r.batch = st.Text(c++);
    r.created_at = st.Text(c++);
    r.code_version = st.Text(c++);
    r.scene = st.Text(c++);
    r.scene_path = st.Text(c++);
    if (st.IsNull(c)) {
      ++c;
    } else {
      r.seed = st.U64(c++);
    }
    r.held_out = st.Int(c++) != 0;
    r.fingertips = st.Text(c++);
    r.agree_tolerance = st.Real(c++);
    for (int* v : {&r.predicted, &r.predicted_true, &r.accepted, &r.accepted_true, &r.probes, &r.contacts,
                   &r.no_contacts, &r.unreachable, &r.faults})
      *v = static_cast<int>(st.Int(c++));
    for (double* v : {&r.precision_before, &r.precision_after, &r.front_end_ms, &r.surfaces_ms, &r.probe_wall_ms,
                      &r.probe_device_s})
      *v = st.Real(c++);
    r.p0_calibrated = st.Int(c++) != 0;
    r.p0x = st.Real(c++);
    r.p0y = st.Real(c++);
    r.probe_params = st.Text(c++);
    out.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) Fail("reading verify runs");
  return out;
}

std::vector<VerifySurfaceRow> ResultsStore::VerifySurfaces(int64_t run_id) const {
  std::vector<VerifySurfaceRow> out;
  if (!has_verify_tables_) return out;
  Stmt st(db_,
          std::string("SELECT ") + kVerifySurfaceColumns + " FROM verify_surfaces WHERE run_id = ? ORDER BY surface",
          path_);
  st.Bind(1, run_id);
  int rc = 0;
  while (st.Step(&rc)) {
    VerifySurfaceRow r;
    int c = 0;
    r.run_id = st.Int(c++);
    r.surface = static_cast<int>(st.Int(c++));
    r.monos = static_cast<int>(st.Int(c++));
    r.is_true = st.Int(c++) != 0;
    r.matches = st.Text(c++);
    r.precision = st.Real(c++);
    r.verdict = st.Text(c++);
    r.accepted = st.Int(c++) != 0;
    for (int* v : {&r.probes, &r.contacts, &r.no_contacts, &r.unreachable, &r.planned_out})
      *v = static_cast<int>(st.Int(c++));
    r.visual_normal_deg = st.Real(c++);
    r.tactile_normal_source = st.Text(c++);
    for (double* v :
         {&r.tnx, &r.tny, &r.tnz, &r.tactile_normal_deg, &r.contact_plane_normal_deg, &r.p_vector_normal_deg})
      *v = st.Real(c++);
    out.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) Fail("reading surfaces of verify run " + std::to_string(run_id));
  return out;
}

std::vector<VerifyProbeRow> ResultsStore::VerifyProbes(int64_t run_id) const {
  std::vector<VerifyProbeRow> out;
  if (!has_verify_tables_) return out;
  Stmt st(db_,
          std::string("SELECT ") + kVerifyProbeColumns + " FROM verify_probes WHERE run_id = ? ORDER BY probe_index",
          path_);
  st.Bind(1, run_id);
  int rc = 0;
  while (st.Step(&rc)) {
    VerifyProbeRow r;
    int c = 0;
    r.run_id = st.Int(c++);
    r.probe_index = static_cast<int>(st.Int(c++));
    r.surface = static_cast<int>(st.Int(c++));
    r.mono = static_cast<int>(st.Int(c++));
    r.outcome = st.Text(c++);
    r.reason = st.Text(c++);
    for (double* v : {&r.mx, &r.my, &r.mz, &r.nx, &r.ny, &r.nz, &r.ax, &r.ay, &r.az, &r.tilt_deg, &r.roll_rad,
                      &r.travelled, &r.offset})
      *v = st.Real(c++);
    r.agrees = st.Int(c++) != 0;
    for (double* v : {&r.stop_force_n, &r.cx, &r.cy, &r.cz, &r.tnx, &r.tny, &r.tnz}) *v = st.Real(c++);
    r.dead_zone = st.Int(c++) != 0;
    for (double* v : {&r.visual_normal_deg, &r.tactile_normal_deg, &r.duration_s}) *v = st.Real(c++);
    out.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) Fail("reading probes of verify run " + std::to_string(run_id));
  return out;
}

}  // namespace tb
