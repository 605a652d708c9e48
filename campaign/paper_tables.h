// Paper [A]'s Table I and Table II regenerated from campaign trials of the "ega" grasp source
// (campaign/ega_source.h), with the paper's numbers side by side (docs/grasping.md), plus what the
// paper never published: success per EGA type, the outcome classes (R_fe … R_g), the robot's verdict
// against ground truth, the oracle ablation and where the time went.
//
// Input: TrialRecords; only generated ones (filter_mode non-empty) count. Scenes are named by the
// scene file stem: plate, cup, cup_knife, box_cup_bottle are the paper's "Plane", "Cup", "Cup/Knife"
// and "3 objects"; any other scene gets rows without paper numbers. A row is a scene plus the
// layout's plan-info "variant" (e.g. "oracle", "normal=as_computed"): "cup [oracle]". A layout is
// (campaign_id, layout_index). The role of a trial comes from its slot and the layout's plan info
// "slots" (max_pairs P, all_eight_pairs K, modes): block B = P + 8K per mode; slot r < P of a block is
// the chosen EGA of a pair, the rest the all-8 sample.
//
// Counting, as the paper did (its tested unit is a primitive pair, every emitted pair was tested
// once; its judge was the robot's signal R_g):
//   - Table I headline, per row × grouped mode: tested = emitted pairs whose chosen EGA got a
//     verdict (outcome other than sim_error), success = the robot's verdict R_g; ground truth beside.
//     Totals over layouts, Wilson 95 % intervals. population = mean pairs emitted per layout.
//   - Readings beside it, from the all-8 sample: "any of 8" (a pair succeeds if one of its 8 EGAs did)
//     and "random EGA" (successful EGAs / EGAs with a verdict).
//   - Unreachable counts as a tested failure; sim_error trials are left out but counted.
//   - Table II, per row × the 8 modes: mean hypotheses per layout, mean N, mean large groups.
//   - Per EGA type: the all-8 sample (each type as often as the EGA set has it) and how often the rule
//     chose the type with what robot success.
//   - Robot verdict vs ground truth over every generated trial with a verdict: precision, recall.
//   - Oracle ablation (rows with variant "oracle" beside the same scene without variant): per outcome
//     class of the chosen EGAs, perceived vs oracle rates; the drop is what perception error causes.
//   Rates with nothing tested are NaN (CSV: empty cell, Markdown: n/a).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "campaign/campaign_report.h"
#include "campaign/trial_record.h"
#include "campaign/wilson.h"

namespace tb {

// The paper's numbers (docs/grasping.md, "Results"). Scenes in the paper's row order.
struct PaperScene {
  const char* stem;                                    // our scene file stem
  const char* label;                                   // the paper's row label
  std::array<int, 4> table1_successes, table1_tested;  // gr, gr+pl, gr+col, gr+pl+col
  std::array<int, 8> table2;                           // TableTwoModes() order
  int primitives;                                      // N with 8·C(N, 2) = Table II "no gr"
};
const std::array<PaperScene, 4>& PaperScenes();
// Table I's columns as filter-mode names: gr, gr+pl, gr+col, gr+pl+col.
const std::array<const char*, 4>& TableOneModes();
// Table II's columns: none, pl, col, pl+col, gr, gr+pl, gr+col, gr+pl+col.
const std::array<const char*, 8>& TableTwoModeNames();

struct Rate {
  int successes = 0, tested = 0;
  Interval ci;
  double rate() const;  // NaN if tested == 0
};

struct TableOneCell {
  std::string scene, mode;                      // scene = row key ("cup", "cup [oracle]")
  int layouts = 0;                              // layouts of the row with plan info
  int sim_errors = 0;                           // generated trials without a verdict
  double population = 0;                        // mean pairs emitted per layout (NaN without plan info)
  int sampled_layouts = 0;                      // layouts whose population exceeded max_pairs (chosen pairs sampled)
  int infeasible = 0;                           // chosen EGAs that failed the embodiment check (still tested)
  Rate chosen_robot, chosen_gt;                 // headline: per pair, its chosen EGA
  Rate any8_gt, any8_robot;                     // all-8 sample: per pair, any of its EGAs
  Rate egas_gt, egas_robot;                     // all-8 sample: per EGA ("random EGA")
  int paper_successes = -1, paper_tested = -1;  // -1: no paper number
};

struct TableTwoRow {
  std::string scene;
  int layouts = 0;
  double primitives = 0;               // mean N per layout
  double large_groups = 0;             // mean large groups per layout
  std::array<double, 8> hypotheses{};  // mean per layout, TableTwoModeNames() order
  std::array<double, 8> pairs{};       // mean pairs emitted per layout
  std::array<int, 8> paper{};          // -1 without paper numbers
  int paper_primitives = -1;
};

struct EgaTypeRow {
  std::string scene;                          // "" = all rows
  std::string type;                           // EGA1 … EGA5
  int trials = 0;                             // all-8 sample, including sim errors
  Rate gt, robot;                             // all-8 sample
  std::array<int, kOutcomeCount> outcomes{};  // all-8 sample, AllOutcomes() order
  Rate chosen_robot;                          // pairs whose chosen EGA is of this type
};

// The robot's verdict (R_g) against ground truth over generated trials with a verdict.
struct VerdictRow {
  std::string scene;  // "" = all rows
  int tp = 0, fp = 0, fn = 0, tn = 0;
  double precision() const;  // NaN if the robot never said success
  double recall() const;     // NaN if nothing succeeded by ground truth
};

// One outcome class of the chosen EGAs, perceived ("ega") vs the oracle ablation on the same scene.
struct AttributionRow {
  std::string scene;
  Outcome outcome = Outcome::kSuccess;
  int perceived = 0, perceived_total = 0, oracle = 0, oracle_total = 0;
};

struct TimingRow {
  std::string scene;
  int layouts = 0;                                              // with plan info
  double capture_ms = 0, perception_ms = 0, generation_ms = 0;  // mean per layout plan
  int trials = 0;                                               // generated trials (slots with a grasp)
  int empty_slots = 0;                                          // slots the source left without a grasp
  double trial_wall_s = 0, trial_step_s = 0;                    // sums over the scene's trials
};

struct PaperTables {
  std::vector<TableOneCell> table1;  // scene-major (paper order, then others by name), TableOneModes()
  std::vector<TableTwoRow> table2;
  std::vector<EgaTypeRow> by_type;          // per scene, then the all-scene rows (scene "")
  std::vector<VerdictRow> verdict;          // per row, then all (scene "")
  std::vector<AttributionRow> attribution;  // scenes with both a perceived and an oracle row
  // Oracle plan info, per oracle row: median shift of X and turn of Θ perception had, over layouts.
  std::vector<std::pair<std::string, std::array<double, 2>>> oracle_errors;
  std::vector<TimingRow> timing;
  int generated_trials = 0;
  bool empty() const { return generated_trials == 0; }
};

// Throws std::runtime_error naming the trial if a plan_info is not valid JSON.
PaperTables BuildPaperTables(const std::vector<TrialRecord>& records);

// Writes paper_table1.csv, paper_table2.csv, ega_types.csv, paper_timing.csv,
// paper_success.dat/.gp and (with gnuplot) paper_success.png into `dir`; returns the Markdown
// section (Table I and II beside the paper, the counting rules, per-EGA success, outcome classes,
// timing). Throws std::runtime_error naming the file on an I/O error.
std::string WritePaperTables(const PaperTables& tables, const std::string& dir);

// A report section for WriteReport (campaign/campaign_report.h) built from these records; an empty section
// (no Markdown) if none of them is generated.
ReportSection PaperTablesSection(const std::vector<TrialRecord>& records);

}  // namespace tb
