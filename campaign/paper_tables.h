// Paper [A]'s Table I and Table II regenerated from campaign trials of the "ega" grasp source
// (campaign/ega_source.h), with the paper's numbers side by side (spec 1 §2.8), plus what the paper
// never published: success per EGA type, the outcome classes (R_fe … R_g), and where the time went.
//
// Input: TrialRecords; only generated ones (filter_mode non-empty) count. Scenes are named by the
// scene file stem: plate, cup, cup_knife, box_cup_bottle are the paper's "Plane", "Cup", "Cup/Knife"
// and "3 objects"; any other scene gets rows without paper numbers. A layout is (campaign_id,
// layout_index).
//
// Counting (the paper's tested unit is a primitive pair: every grouped Table II count is 8 × Table
// I's tested count):
//   - Table I, per scene × filter mode (gr, gr+pl, gr+col, gr+pl+col): a PAIR is (layout, filter
//     mode, pair_rank). It is tested if at least one of its EGAs has a verdict (outcome other than
//     sim_error), and successful if at least one of its EGAs succeeded ("any of 8": the reflex tries
//     the pair's hypotheses and a pair yields a grasp if one of them works). Ground truth
//     (gt_success) and robot verdict (outcome success) are counted separately. Beside it, the
//     per-EGA rate: successful EGAs / EGAs with a verdict = the success of ONE EGA drawn uniformly
//     from a pair. Wilson 95 % intervals on both. `population` = the mean number of pairs the mode
//     emitted per layout (Table II / 8), i.e. the paper's "tested" count, which tested every pair.
//   - Unreachable counts as a tested failure (the hypothesis cannot be executed by this arm);
//     sim_error trials are left out everywhere but the sim_errors column.
//   - Table II, per scene × the 8 modes: the mean over layouts of the generator's hypothesis count
//     (plan_info "counts.<mode>.hypotheses"), and the mean number of 3D primitives N.
//   - Per EGA type (EGA1 … EGA5, per scene and over all scenes): trials with a verdict, successes,
//     and the outcome classes, named as the paper's signals (R_fe early_contact, R_fl closed_empty,
//     R_ft too_wide, R_fh opened_no_contact, R_fc no_side_contact, R_g success; lost and unreachable
//     have no paper signal).
//   Rates with nothing tested are NaN (CSV: empty cell, Markdown: n/a).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "campaign/report.h"
#include "campaign/trial_record.h"
#include "campaign/wilson.h"

namespace tb {

// The paper's numbers (spec 1 §2.8). Scenes in the paper's row order.
struct PaperScene {
  const char* stem;   // our scene file stem
  const char* label;  // the paper's row label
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
  std::string scene, mode;
  int layouts = 0;        // layouts of the scene with plan info
  int sim_errors = 0;     // EGA trials without a verdict
  Rate pairs_gt, pairs_robot;  // per pair, any of its EGAs
  Rate egas_gt, egas_robot;    // per EGA
  double population = 0;  // mean pairs emitted per layout (NaN without plan info)
  int paper_successes = -1, paper_tested = -1;  // -1: no paper number
};

struct TableTwoRow {
  std::string scene;
  int layouts = 0;
  double primitives = 0;               // mean N per layout
  std::array<double, 8> hypotheses{};  // mean per layout, TableTwoModeNames() order
  std::array<double, 8> pairs{};       // mean pairs emitted per layout
  std::array<int, 8> paper{};          // -1 without paper numbers
  int paper_primitives = -1;
};

struct EgaTypeRow {
  std::string scene;  // "" = all scenes
  std::string type;   // EGA1 … EGA5
  int trials = 0;     // including sim errors
  Rate gt, robot;
  std::array<int, kOutcomeCount> outcomes{};  // AllOutcomes() order
};

struct TimingRow {
  std::string scene;
  int layouts = 0;  // with plan info
  double capture_ms = 0, perception_ms = 0, generation_ms = 0;  // mean per layout plan
  int trials = 0;                  // generated trials (slots with a grasp)
  int empty_slots = 0;             // slots the source left without a grasp
  double trial_wall_s = 0, trial_step_s = 0;  // sums over the scene's trials
};

struct PaperTables {
  std::vector<TableOneCell> table1;  // scene-major (paper order, then others by name), TableOneModes()
  std::vector<TableTwoRow> table2;
  std::vector<EgaTypeRow> by_type;   // per scene, then the all-scene rows (scene "")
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

// A report section for WriteReport (campaign/report.h) built from these records; an empty section
// (no Markdown) if none of them is generated.
ReportSection PaperTablesSection(const std::vector<TrialRecord>& records);

}  // namespace tb
