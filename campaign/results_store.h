// The results store: one SQLite file holding campaigns and their trials (one row per trial, every
// TrialRecord field its own column), so a campaign can be resumed and reported after the fact.
//
// Contract
//   - Open() creates the file (and its parent directories) if missing, sets WAL journalling, a 10 s
//     busy timeout and foreign keys, and creates or checks the schema (PRAGMA user_version =
//     kSchemaVersion). A file that is not SQLite, or has a newer schema, is an error. Version 1 to 4
//     files are migrated in place (the generated-hypothesis columns are added with scripted
//     defaults; the shard columns as 0/1; the verify tables, empty; verify_runs.probe_params as '',
//     "not recorded"). OpenReadOnly reads a version 2 file as is (shard 0/1), a version 2 or 3 one
//     without verify tables (VerifyRuns() is empty) and a version 4 one without probe_params ('').
//     Before writing anything (schema, WAL switch) it runs PRAGMA quick_check and refuses a corrupt
//     file; after creating/migrating it checks that every table and column it uses exists, so a
//     damaged schema fails on open, not half-way through a campaign.
//   - OpenReadOnly() is for read paths (report, campaigns): SQLITE_OPEN_READONLY, no pragma that
//     writes, no schema creation or migration; an empty, foreign, corrupt, old or damaged file is an
//     error and is left byte-for-byte unchanged.
//   - Every error throws std::runtime_error "<db path>: <what was being done>: <sqlite message>".
//   - Threads: one ResultsStore object must be used from one thread at a time (the runner serialises
//     inserts). Several processes or objects may open the same file: WAL lets readers run during a
//     write and the busy timeout makes concurrent writers wait instead of failing.
//   - Durability: synchronous=NORMAL (WAL): a committed trial survives a crash of the process; a power
//     loss may lose the last few commits but never corrupts the file.
//   - Representation: uint64 seeds are stored as decimal TEXT (SQLite integers are signed); Outcome as
//     its ToString() name; bools as 0/1; NaN doubles as NULL (SQLite cannot store NaN) and read back
//     as NaN; Eigen vectors as one column per component (gx, gy, gz; qw, qx, qy, qz).
//   - created_at is ISO 8601 UTC ("2024-05-01T12:34:56Z"); CreateCampaign fills it in when empty.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "campaign/trial_record.h"
#include "campaign/verify_rows.h"

struct sqlite3;

namespace tb {

struct CampaignInfo {
  int64_t id = 0;  // assigned by CreateCampaign
  std::string name;
  std::string scenario_yaml;  // ResolvedScenarioYaml()
  std::string scenario_hash;  // ScenarioHash()
  std::string code_version;
  uint64_t seed = 0;
  std::string scene;
  int total_trials = 0;
  std::string created_at;  // ISO 8601 UTC
  bool finished = false;
  // A shard (testbed run --shard I/N) holds the trials of layouts L with L % shard_count ==
  // shard_index; total_trials is still the whole campaign's. 0/1 = the whole campaign.
  int shard_index = 0;
  int shard_count = 1;
};

// The current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string NowIso8601Utc();

class ResultsStore {
 public:
  // 2: the generated-hypothesis columns (filter_mode … plan_info). 3: campaigns.shard_index/count.
  // 4: the verify tables (verify_runs, verify_surfaces, verify_probes: `testbed verify`).
  // 5: verify_runs.probe_params (the verification rule of the run, JSON; '' on runs stored before).
  static constexpr int kSchemaVersion = 5;

  static ResultsStore Open(const std::string& path);
  static ResultsStore OpenReadOnly(const std::string& path);

  ResultsStore(ResultsStore&& other) noexcept;
  ResultsStore& operator=(ResultsStore&& other) noexcept;
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;
  ~ResultsStore();

  const std::string& path() const { return path_; }
  bool read_only() const { return read_only_; }

  // Inserts a campaign (info.id is ignored) and returns its id.
  int64_t CreateCampaign(const CampaignInfo& info);
  std::optional<CampaignInfo> FindCampaign(int64_t id) const;
  // The most recently created campaign (highest id), finished or not.
  std::optional<CampaignInfo> LatestCampaign() const;
  // The most recent unfinished campaign with this scenario hash (and shard).
  std::optional<CampaignInfo> FindResumable(const std::string& scenario_hash, int shard_index = 0,
                                            int shard_count = 1) const;
  // The most recent finished campaign with this scenario hash (and shard).
  std::optional<CampaignInfo> FindFinished(const std::string& scenario_hash, int shard_index = 0,
                                           int shard_count = 1) const;
  // All campaigns, by id.
  std::vector<CampaignInfo> Campaigns() const;
  void MarkFinished(int64_t campaign_id);

  // trial_index values already stored for the campaign.
  std::set<int> CompletedTrials(int64_t campaign_id) const;
  // Inserts one trial in its own transaction. A second trial with the same (campaign_id, trial_index),
  // or one for a campaign that does not exist, throws and stores nothing.
  void InsertTrial(const TrialRecord& record);
  // Inserts several trials in one transaction: all or none.
  void InsertTrials(const std::vector<TrialRecord>& records);
  // A campaign and its trials (their campaign_id is set to the new id) in one transaction.
  int64_t InsertCampaignWithTrials(const CampaignInfo& info, std::vector<TrialRecord>* trials);
  // The campaign's trials ordered by trial_index.
  std::vector<TrialRecord> Trials(int64_t campaign_id) const;

  // `testbed verify` (docs/haptics_surfaces.md): one run with its surfaces and probes (their run_id is
  // set to the new id) in one transaction; returns the run's id.
  int64_t InsertVerifyRun(const VerifyRunRow& run, const std::vector<VerifySurfaceRow>& surfaces,
                          const std::vector<VerifyProbeRow>& probes);
  // All verify runs by id; a run's surfaces by surface id; its probes in probing order.
  std::vector<VerifyRunRow> VerifyRuns() const;
  std::vector<VerifySurfaceRow> VerifySurfaces(int64_t run_id) const;
  std::vector<VerifyProbeRow> VerifyProbes(int64_t run_id) const;

 private:
  ResultsStore(std::string path, sqlite3* db) : path_(std::move(path)), db_(db) {}
  void Exec(const char* sql, const char* what) const;
  [[noreturn]] void Fail(const std::string& what) const;
  // `sql` follows "SELECT <columns> FROM campaigns"; ?1 is bound to text_arg or int_arg if given.
  std::vector<CampaignInfo> QueryCampaigns(const char* sql, const std::string* text_arg,
                                           std::optional<int64_t> int_arg) const;
  void InsertTrialsLocked(const std::vector<TrialRecord>& records);

  std::string path_;
  sqlite3* db_ = nullptr;
  bool read_only_ = false;
  bool has_shard_columns_ = true;  // false: a version 2 file opened read-only
  bool has_verify_tables_ = true;  // false: a version 2 or 3 file opened read-only
  bool has_probe_params_ = true;   // false: a version 2, 3 or 4 file opened read-only
};

}  // namespace tb
