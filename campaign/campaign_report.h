// Stage 3 of the campaign stack (campaign_spec.h → campaign_run.h → campaign_report.h): stored campaigns →
// BuildReport → ReportTables (a plain struct) → WriteReport → report.md, CSV, PNG (formatting: reporting/).
//
// Campaign report: success tables with Wilson 95 % intervals, outcome distributions and the
// confusion of the robot's own verdict against ground truth; written as Markdown, CSV and a PNG.
//
// Counting rules (BuildReport)
//   - A slot the grasp source left without a grasp (IsEmptySlot: no grasp name or type, outcome
//     kUnreachable; e.g. an "ega" layout whose filter mode emitted fewer pairs than it has slots) is no
//     trial at all: it is only counted in `empty_slots` (and mentioned in report.md if there are any).
//   - A trial whose outcome is kSimError or kHardwareFault has no verdict (HasVerdict): it is counted
//     in `sim_errors` and left out of `tested`, of both success counts and of both confusion tables.
//     Everything else is tested. The outcome tables show the two apart.
//   - "Ground truth" success = TrialRecord::gt_success; "robot" success = outcome == kSuccess.
//   - Rows are sorted by scene, then grasp type (byte order). Rates of a group with nothing tested
//     are NaN (written as empty CSV cells / "n/a"), its interval {0, 1}.
//   - Confusion, positive = success: tp = robot success & gt success, fp = robot success & gt failure,
//     fn = robot failure & gt success, tn = both failure. precision = tp/(tp+fp), recall = tp/(tp+fn),
//     accuracy = (tp+tn)/total; NaN when the denominator is 0.
//
// Output (WriteReport), all in `out_dir`:
//   report.md, success_by_scene.csv, success_by_type.csv, success_by_scene_type.csv,
//   outcomes_by_type.csv, confusion.csv, scenario.yaml (info.scenario_yaml),
//   success_by_scene.dat + success_by_scene.gp (gnuplot input; rerun with `gnuplot success_by_scene.gp`
//   inside out_dir) and success_by_scene.png when gnuplot is on PATH (else a note on stderr).
//   CSV: comma-separated, one header line, RFC 4180 quoting, rates and bounds as fractions in [0, 1]
//   (reporting/csv.h, reporting/format.h).
//   Atomicity (reporting::StagedDirectory, reporting/output_files.h): everything is written into a
//   hidden temporary sibling directory which then replaces out_dir in one rename (an atomic exchange
//   where the file system supports it), so a failure leaves either the old report or none, never a
//   half-written one. An existing out_dir is replaced only if it is empty or holds a report.md (so a
//   mistyped path cannot wipe an unrelated directory). Temporaries left by a writer that was killed
//   (its process is gone) are removed first. The plot: reporting::RunGnuplot (reporting/gnuplot.h).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "campaign/results_store.h"
#include "campaign/trial_record.h"
#include "campaign/wilson.h"

namespace tb {

// Every Outcome in declaration order (the column order of the outcome tables).
constexpr int kOutcomeCount = 10;
const std::array<Outcome, kOutcomeCount>& AllOutcomes();
int OutcomeIndex(Outcome o);  // position in AllOutcomes()

struct SuccessRow {
  std::string scene;       // "" in the per-type table
  std::string grasp_type;  // "" in the per-scene table
  int trials = 0;          // all trials of the group
  int sim_errors = 0;      // no verdict (sim error or hardware fault): excluded from `tested`
  int tested = 0;          // trials - sim_errors
  int gt_successes = 0;
  Interval gt_ci;
  int robot_successes = 0;
  Interval robot_ci;
  double gt_rate() const;     // NaN if tested == 0
  double robot_rate() const;  // NaN if tested == 0
};

struct OutcomeRow {
  std::string grasp_type;
  int trials = 0;                           // all trials of this type, sim errors included
  std::array<int, kOutcomeCount> counts{};  // indexed by OutcomeIndex()
};

struct BinaryConfusion {
  int tp = 0, fp = 0, fn = 0, tn = 0;
  int total() const { return tp + fp + fn + tn; }
  double precision() const;
  double recall() const;
  double accuracy() const;
};

struct OutcomeConfusionRow {
  Outcome outcome = Outcome::kSuccess;
  int gt_success = 0;
  int gt_failure = 0;
};

// A stored slot without a grasp (see the counting rules above).
bool IsEmptySlot(const TrialRecord& r);

struct ReportTables {
  int empty_slots = 0;  // slots without a grasp, left out of every table
  SuccessRow overall;   // scene and grasp_type ""
  std::vector<SuccessRow> by_scene;
  std::vector<SuccessRow> by_type;
  std::vector<SuccessRow> by_scene_type;
  std::vector<OutcomeRow> outcomes_by_type;
  BinaryConfusion confusion;                           // robot verdict vs ground truth, sim errors excluded
  std::vector<OutcomeConfusionRow> outcome_confusion;  // every class but kSimError, AllOutcomes() order
};

ReportTables BuildReport(const std::vector<TrialRecord>& records);

// Writes the report files listed above; throws std::runtime_error naming the file on an I/O error.
void WriteReport(const ReportTables& tables, const CampaignInfo& info, const std::string& out_dir);
// The same over several campaigns (e.g. one per scene): the header lists each campaign, and the
// resolved scenarios go to scenarios/<id>_<name>.yaml instead of scenario.yaml.
void WriteReport(const ReportTables& tables, const std::vector<CampaignInfo>& infos, const std::string& out_dir);

// An extra report section (e.g. campaign/paper_tables.h): called with the temporary report directory,
// it writes its own files there and returns Markdown, inserted in report.md after the introduction
// and before "Success by scene". Sections returning "" add nothing; it may throw (nothing is published).
using ReportSection = std::function<std::string(const std::string& dir)>;
void WriteReport(const ReportTables& tables, const std::vector<CampaignInfo>& infos, const std::string& out_dir,
                 const std::vector<ReportSection>& sections);

}  // namespace tb
