// Paper Table I / II builders (campaign/paper_tables.h) on hand-built trials; every expected number
// below is counted by hand from the record set described in Records().
#include "campaign/paper_tables.h"

#include <catch2/catch.hpp>

#include "tests/test_files.h"
#include "tests/test_scratch.h"

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using tb::Outcome;

namespace {

// The EGA type of each of a pair's 8 slots (ega.h order).
const char* kTypes[8] = {"EGA1", "EGA1", "EGA2", "EGA3", "EGA3", "EGA4", "EGA4", "EGA5"};

std::string Plan(int primitives, const std::vector<std::pair<std::string, int>>& hyp, double capture, double perception,
                 double generation) {
  std::ostringstream o;
  o << "{\"primitives\":" << primitives << ",\"counts\":{";
  for (size_t k = 0; k < hyp.size(); ++k) {
    o << (k ? "," : "") << "\"" << hyp[k].first << "\":{\"hypotheses\":" << hyp[k].second
      << ",\"pairs_emitted\":" << hyp[k].second / 8 << "}";
  }
  o << "},\"ms\":{\"capture\":" << capture << ",\"perception\":" << perception << ",\"generation\":" << generation
    << "}}";
  return o.str();
}

tb::TrialRecord Slot(int64_t campaign, const std::string& scene, int layout, const std::string& plan,
                     const std::string& mode, int pair, int slot, Outcome o, bool gt) {
  tb::TrialRecord r;
  r.campaign_id = campaign;
  r.scene = scene;
  r.layout_index = layout;
  r.plan_info = plan;
  r.filter_mode = mode;
  r.pair_rank = pair;
  r.grasp_type = kTypes[slot];
  r.ega_variant = slot == 1 || slot == 4 || slot == 6;
  r.outcome = o;
  r.gt_success = gt;
  r.wall_time = 0.5;
  r.step_time = 0.25;
  return r;
}

// Campaign 1, scene "plate" (a paper scene), two layouts:
//   plan info  layout 0: N 20; none 800, pl 80, col 160, pl+col 40, gr 16, gr+pl 8, gr+col 16, gr+pl+col 0;
//                        ms 10 / 20 / 30
//              layout 1: N 30; none 1200, pl 120, col 240, pl+col 80, gr 8, gr+pl 8, gr+col 0, gr+pl+col 0;
//                        ms 30 / 40 / 50
//   gr, layout 0, pair 0: slot 3 (EGA3) success + GT; the other 7 early_contact
//   gr, layout 0, pair 1: slot 0 (EGA1) lost but GT success; the other 7 early_contact
//   gr, layout 1, pair 0: slot 7 (EGA5) unreachable; the other 7 sim_error
//   gr+pl, layout 0, pair 0: all 8 sim_error
//   two empty slots (plan info, no filter mode) in layout 1
// Campaign 2, scene "shelf" (no paper numbers), layout 0: N 5, gr+col 8 hypotheses;
//   gr+col pair 0: slot 0 success + GT, slot 1 closed_empty.
std::vector<tb::TrialRecord> Records() {
  const std::string p0 = Plan(20,
                              {{"none", 800},
                               {"pl", 80},
                               {"col", 160},
                               {"pl+col", 40},
                               {"gr", 16},
                               {"gr+pl", 8},
                               {"gr+col", 16},
                               {"gr+pl+col", 0}},
                              10, 20, 30);
  const std::string p1 = Plan(30,
                              {{"none", 1200},
                               {"pl", 120},
                               {"col", 240},
                               {"pl+col", 80},
                               {"gr", 8},
                               {"gr+pl", 8},
                               {"gr+col", 0},
                               {"gr+pl+col", 0}},
                              30, 40, 50);
  const std::string s0 = Plan(5, {{"gr+col", 8}}, 1, 2, 3);
  std::vector<tb::TrialRecord> v;
  for (int k = 0; k < 8; ++k) {
    // NOLINTNEXTLINE(performance-inefficient-vector-operation): a fixture filled in blocks of varying size
    v.push_back(Slot(1, "plate", 0, p0, "gr", 0, k, k == 3 ? Outcome::kSuccess : Outcome::kEarlyContact, k == 3));
  }
  for (int k = 0; k < 8; ++k) {
    v.push_back(Slot(1, "plate", 0, p0, "gr", 1, k, k == 0 ? Outcome::kLost : Outcome::kEarlyContact, k == 0));
  }
  for (int k = 0; k < 8; ++k) {
    v.push_back(Slot(1, "plate", 1, p1, "gr", 0, k, k == 7 ? Outcome::kUnreachable : Outcome::kSimError, false));
  }
  for (int k = 0; k < 8; ++k) v.push_back(Slot(1, "plate", 0, p0, "gr+pl", 0, k, Outcome::kSimError, false));
  for (int k = 0; k < 2; ++k) {
    tb::TrialRecord hole = Slot(1, "plate", 1, p1, "", -1, 0, Outcome::kUnreachable, false);
    hole.grasp_type = "";
    v.push_back(hole);
  }
  v.push_back(Slot(2, "shelf", 0, s0, "gr+col", 0, 0, Outcome::kSuccess, true));
  v.push_back(Slot(2, "shelf", 0, s0, "gr+col", 0, 1, Outcome::kClosedEmpty, false));

  // Campaign 3, scene "cup", one layout with a slot plan: max_pairs 2, all_eight_pairs 1, modes gr,
  // gr+pl: block 10 (slots 0–1 chosen, 2–9 all-8 of one pair), gr+pl from slot 10.
  //   gr chosen pair 0 (slot 0, EGA5): success + GT; pair 1 (slot 1, EGA1): early_contact;
  //   gr all-8 of pair 1 (slots 2–9): slot 5 (EGA3) success + GT, the other 7 early_contact;
  //   gr+pl chosen pair 0 (slot 10, EGA1): lost, GT success; slot 11 empty (no plan info);
  //   gr+pl all-8 of pair 0 (slots 12–19): closed_empty.
  // Campaign 4, the same scene with variant "oracle": gr chosen pairs 0, 1: both success + GT.
  const std::string slots =
      ",\"slots\":{\"max_pairs\":2,\"all_eight_pairs\":1,\"modes\":[\"gr\",\"gr+pl\"]},"
      "\"population\":{\"gr\":2,\"gr+pl\":1},\"infeasible\":{\"gr\":1,\"gr+pl\":0},\"large_groups\":3";
  std::string c0 = Plan(40, {{"gr", 16}, {"gr+pl", 8}}, 1, 1, 1);
  c0.insert(c0.size() - 1, slots);
  std::string c1 = c0;
  c1.insert(c1.size() - 1,
            ",\"variant\":\"oracle\",\"oracle\":{\"position_shift_mm_median\":4.0,"
            "\"direction_change_deg_median\":30.0}");
  auto cup = [&](int64_t campaign, const std::string& plan, const std::string& mode, int pair, int slot,
                 const char* type, Outcome o, bool gt) {
    tb::TrialRecord r = Slot(campaign, "cup", 0, plan, mode, pair, 0, o, gt);
    r.grasp_index = slot;
    r.pair_index = pair;
    r.grasp_type = type;
    v.push_back(r);
  };
  cup(3, c0, "gr", 0, 0, "EGA5", Outcome::kSuccess, true);
  cup(3, c0, "gr", 1, 1, "EGA1", Outcome::kEarlyContact, false);
  for (int k = 0; k < 8; ++k)
    cup(3, c0, "gr", 1, 2 + k, kTypes[k], k == 3 ? Outcome::kSuccess : Outcome::kEarlyContact, k == 3);
  cup(3, c0, "gr+pl", 0, 10, "EGA1", Outcome::kLost, true);
  tb::TrialRecord hole = Slot(3, "cup", 0, "", "", -1, 0, Outcome::kUnreachable, false);
  hole.grasp_type = "";
  hole.grasp_index = 11;
  v.push_back(hole);
  for (int k = 0; k < 8; ++k) cup(3, c0, "gr+pl", 0, 12 + k, kTypes[k], Outcome::kClosedEmpty, false);
  cup(4, c1, "gr", 0, 0, "EGA5", Outcome::kSuccess, true);
  cup(4, c1, "gr", 1, 1, "EGA1", Outcome::kSuccess, true);
  return v;
}

void CheckRate(const tb::Rate& r, int successes, int tested) {
  CHECK(r.successes == successes);
  CHECK(r.tested == tested);
  const tb::Interval w = tb::Wilson95(successes, tested);
  CHECK(r.ci.lo == w.lo);
  CHECK(r.ci.hi == w.hi);
}

const tb::TableOneCell& Cell(const tb::PaperTables& t, const std::string& scene, const std::string& mode) {
  for (const tb::TableOneCell& c : t.table1) {
    if (c.scene == scene && c.mode == mode) return c;
  }
  FAIL("no Table I cell " << scene << " / " << mode);
  throw std::logic_error("unreachable");
}

const tb::EgaTypeRow& TypeRow(const tb::PaperTables& t, const std::string& scene, const std::string& type) {
  for (const tb::EgaTypeRow& r : t.by_type) {
    if (r.scene == scene && r.type == type) return r;
  }
  FAIL("no EGA row " << scene << " / " << type);
  throw std::logic_error("unreachable");
}

int Count(const tb::EgaTypeRow& r, Outcome o) { return r.outcomes[static_cast<size_t>(tb::OutcomeIndex(o))]; }

}  // namespace

TEST_CASE("the paper's numbers are its published tables", "[campaign][paper]") {
  const auto& p = tb::PaperScenes();
  REQUIRE(p.size() == 4);
  // Spec 1 §2.8: every grouped Table II count is 8 × Table I's tested count, and the "no gr" column is
  // 8·C(N, 2).
  for (const tb::PaperScene& s : p) {
    INFO(s.stem);
    for (int m = 0; m < 4; ++m)
      CHECK(s.table2[static_cast<size_t>(4 + m)] == 8 * s.table1_tested[static_cast<size_t>(m)]);
    CHECK(s.table2[0] == 8 * s.primitives * (s.primitives - 1) / 2);
  }
  CHECK(p[3].table1_successes[0] == 33);
  CHECK(p[3].table1_tested[0] == 434);
}

TEST_CASE("Table I: one chosen EGA per pair by the robot's verdict, all-8 readings beside it", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  CHECK(t.generated_trials == 55);  // 32 plate + 2 shelf + 19 cup + 2 cup oracle; empty slots are not generated
  REQUIRE(t.table1.size() == 16);   // 4 rows × 4 modes
  // Paper scenes first (each followed by its variants), then the others; modes in Table I order.
  CHECK(t.table1[0].scene == "plate");
  CHECK(t.table1[0].mode == "gr");
  CHECK(t.table1[3].mode == "gr+pl+col");
  CHECK(t.table1[4].scene == "cup");
  CHECK(t.table1[8].scene == "cup [oracle]");
  CHECK(t.table1[12].scene == "shelf");

  const tb::TableOneCell& cup = Cell(t, "cup", "gr");
  CHECK(cup.layouts == 1);
  CheckRate(cup.chosen_robot, 1, 2);  // pair 0 (EGA5) succeeded, pair 1 (EGA1) did not
  CheckRate(cup.chosen_gt, 1, 2);
  CheckRate(cup.any8_gt, 1, 1);  // pair 1's EGA3 worked
  CheckRate(cup.egas_robot, 1, 8);
  CHECK(cup.population == Approx(2.0));
  CHECK(cup.infeasible == 1);
  CHECK(cup.paper_tested == 66);
  const tb::TableOneCell& cup_pl = Cell(t, "cup", "gr+pl");
  CheckRate(cup_pl.chosen_robot, 0, 1);  // lost by the robot's verdict ...
  CheckRate(cup_pl.chosen_gt, 1, 1);     // ... though ground truth held it
  CheckRate(cup_pl.any8_gt, 0, 1);
  CheckRate(Cell(t, "cup [oracle]", "gr").chosen_robot, 2, 2);
  CHECK(Cell(t, "cup [oracle]", "gr").paper_tested == 66);  // a variant keeps its scene's paper numbers

  // Campaigns without a slot plan ran the all-8 sample only: no headline, the readings as before.
  const tb::TableOneCell& gr = Cell(t, "plate", "gr");
  CHECK(gr.layouts == 2);
  CheckRate(gr.chosen_robot, 0, 0);
  CheckRate(gr.any8_gt, 2, 3);     // L0P0 (EGA3) and L0P1 (EGA1, GT only); L1P0 tested (unreachable) and failed
  CheckRate(gr.any8_robot, 1, 3);  // only L0P0: the robot called L0P1's EGA1 lost
  CheckRate(gr.egas_gt, 2, 17);    // 8 + 8 + 1 EGAs with a verdict
  CheckRate(gr.egas_robot, 1, 17);
  CHECK(gr.sim_errors == 7);
  CHECK(gr.population == Approx(1.5));  // (16 + 8) / 8 / 2 layouts
  CHECK(gr.paper_successes == 7);
  CHECK(gr.paper_tested == 10);

  const tb::TableOneCell& pl = Cell(t, "plate", "gr+pl");
  CheckRate(pl.any8_gt, 0, 0);  // every EGA a sim error: the pair is not tested
  CheckRate(pl.egas_gt, 0, 0);
  CHECK(pl.sim_errors == 8);
  CHECK(std::isnan(pl.any8_gt.rate()));
  CHECK(pl.population == Approx(1.0));
  CHECK(pl.paper_tested == 6);
  CHECK(Cell(t, "plate", "gr+col").population == Approx(1.0));  // (16 + 0) / 8 / 2
  CHECK(Cell(t, "plate", "gr+pl+col").population == Approx(0.0));

  const tb::TableOneCell& shelf = Cell(t, "shelf", "gr+col");
  CheckRate(shelf.any8_gt, 1, 1);
  CheckRate(shelf.egas_gt, 1, 2);
  CHECK(shelf.paper_tested == -1);
  CHECK(shelf.population == Approx(1.0));
  CheckRate(Cell(t, "shelf", "gr").any8_gt, 0, 0);
  CHECK(Cell(t, "shelf", "gr").population == Approx(0.0));  // the layout's plan has no gr count
}

TEST_CASE("the robot's verdict against ground truth, and the oracle attribution", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  const tb::VerdictRow* cup = nullptr;
  for (const tb::VerdictRow& v : t.verdict)
    if (v.scene == "cup") cup = &v;
  REQUIRE(cup != nullptr);
  // gr: slot 0 and the all-8 EGA3 are true positives, gr+pl slot 10 a false negative; 16 true negatives.
  CHECK(cup->tp == 2);
  CHECK(cup->fp == 0);
  CHECK(cup->fn == 1);
  CHECK(cup->tn == 16);
  CHECK(cup->precision() == Approx(1.0));
  CHECK(cup->recall() == Approx(2.0 / 3.0));
  CHECK(t.verdict.back().scene.empty());  // all rows last

  // Chosen EGAs of cup: success 1, early_contact 1, lost 1; oracle: success 2.
  int rows = 0;
  for (const tb::AttributionRow& a : t.attribution) {
    REQUIRE(a.scene == "cup");
    CHECK(a.perceived_total == 3);
    CHECK(a.oracle_total == 2);
    if (a.outcome == Outcome::kSuccess) CHECK((a.perceived == 1 && a.oracle == 2));
    if (a.outcome == Outcome::kEarlyContact) CHECK((a.perceived == 1 && a.oracle == 0));
    if (a.outcome == Outcome::kLost) CHECK((a.perceived == 1 && a.oracle == 0));
    ++rows;
  }
  CHECK(rows == 3);
  REQUIRE(t.oracle_errors.size() == 1);
  CHECK(t.oracle_errors[0].first == "cup [oracle]");
  CHECK(t.oracle_errors[0].second[0] == Approx(4.0));
}

TEST_CASE("Table II is the mean hypothesis count per layout beside the paper", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  REQUIRE(t.table2.size() == 4);
  const tb::TableTwoRow& plate = t.table2[0];
  CHECK(plate.scene == "plate");
  CHECK(plate.layouts == 2);
  CHECK(plate.primitives == Approx(25.0));
  const std::array<double, 8> want{1000, 100, 200, 60, 12, 8, 8, 0};  // none, pl, col, pl+col, gr, ...
  for (size_t m = 0; m < 8; ++m) {
    INFO(tb::TableTwoModeNames()[m]);
    CHECK(plate.hypotheses[m] == Approx(want[m]));
    CHECK(plate.pairs[m] == Approx(want[m] / 8.0));
    CHECK(plate.paper[m] == tb::PaperScenes()[0].table2[m]);
  }
  CHECK(plate.paper_primitives == 108);
  CHECK(t.table2[1].large_groups == Approx(3.0));
  const tb::TableTwoRow& shelf = t.table2[3];
  CHECK(shelf.layouts == 1);
  CHECK(shelf.hypotheses[6] == Approx(8.0));
  CHECK(shelf.hypotheses[0] == Approx(0.0));
  CHECK(shelf.paper[0] == -1);
}

TEST_CASE("success per EGA type and its outcome classes", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  const tb::EgaTypeRow& e1 = TypeRow(t, "plate", "EGA1");
  CHECK(e1.trials == 8);
  CheckRate(e1.gt, 1, 4);
  CheckRate(e1.robot, 0, 4);
  CHECK(Count(e1, Outcome::kEarlyContact) == 3);
  CHECK(Count(e1, Outcome::kLost) == 1);
  CHECK(Count(e1, Outcome::kSimError) == 4);
  const tb::EgaTypeRow& e3 = TypeRow(t, "plate", "EGA3");
  CheckRate(e3.gt, 1, 4);
  CheckRate(e3.robot, 1, 4);
  CHECK(Count(e3, Outcome::kSuccess) == 1);
  const tb::EgaTypeRow& e5 = TypeRow(t, "plate", "EGA5");
  CHECK(e5.trials == 4);
  CheckRate(e5.gt, 0, 3);
  CHECK(Count(e5, Outcome::kUnreachable) == 1);
  CHECK(Count(e5, Outcome::kSimError) == 1);
  // The cup's chosen EGAs are not in the all-8 table, only in `chosen`.
  const tb::EgaTypeRow& c5 = TypeRow(t, "cup", "EGA5");
  CHECK(c5.trials == 2);  // one per all-8 pair
  CheckRate(c5.chosen_robot, 1, 1);
  CheckRate(TypeRow(t, "cup", "EGA1").chosen_robot, 0, 2);
  // All rows: the shelf's two EGA1 trials and the cup's four all-8 EGA1s join the plate's eight.
  const tb::EgaTypeRow& all1 = TypeRow(t, "", "EGA1");
  CHECK(all1.trials == 14);
  CheckRate(all1.gt, 2, 10);
  CHECK(Count(all1, Outcome::kClosedEmpty) == 3);
  CHECK(t.by_type.back().scene.empty());  // all-scene rows last
}

TEST_CASE("timing per scene: plan stages per layout, trial sums, empty slots", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  REQUIRE(t.timing.size() == 4);
  CHECK(t.timing[1].empty_slots == 1);  // the cup's slot 11 (no plan info: its layout's plan counts it)
  const tb::TimingRow& plate = t.timing[0];
  CHECK(plate.layouts == 2);
  CHECK(plate.capture_ms == Approx(20.0));
  CHECK(plate.perception_ms == Approx(30.0));
  CHECK(plate.generation_ms == Approx(40.0));
  CHECK(plate.trials == 32);
  CHECK(plate.empty_slots == 2);
  CHECK(plate.trial_wall_s == Approx(16.0));
  CHECK(plate.trial_step_s == Approx(8.0));
}

TEST_CASE("scripted trials give no paper section, bad plan info names the trial", "[campaign][paper]") {
  tb::TrialRecord scripted;
  scripted.scene = "cup";
  scripted.grasp_type = "pinch";
  const tb::PaperTables t = tb::BuildPaperTables({scripted});
  CHECK(t.empty());
  CHECK(tb::WritePaperTables(t, "/nonexistent-dir").empty());  // nothing written, no error

  tb::TrialRecord bad = Records().front();
  bad.trial_index = 42;
  bad.plan_info = "{not json";
  CHECK_THROWS_WITH(tb::BuildPaperTables({bad}),
                    Catch::Matchers::Contains("trial 42") && Catch::Matchers::Contains("plan_info"));
}

TEST_CASE("the paper section's files and Markdown", "[campaign][paper]") {
  const fs::path dir = tb::testing::ScratchRoot() / "paper_tables";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string md = tb::WritePaperTables(tb::BuildPaperTables(Records()), dir.string());
  for (const char* f : {"paper_table1.csv", "paper_table2.csv", "ega_types.csv", "paper_timing.csv",
                        "paper_success.dat", "paper_success.gp"}) {
    CHECK(fs::exists(dir / f));
  }
  // Table I: the columns first; cup / gr: 2 pairs tested, 1 success by robot and GT, beside 66/17.
  const std::string t1 = tb::testing::ReadBytes(dir / "paper_table1.csv");
  CHECK(t1.rfind("scene,mode,layouts,population_pairs,tested,success_robot,success_gt,any8_success_gt,"
                 "per_ega_success_robot,per_ega_trials,paper_tested,paper_success,",
                 0) == 0);
  CHECK_THAT(t1, Catch::Matchers::Contains("\ncup,gr,1,2.000000,2,1,1,1,1,8,66,17,Cup,0.500000,"));
  CHECK_THAT(t1, Catch::Matchers::Contains("\nshelf,gr+col,1,1.000000,0,0,0,1,1,2,,,,"));
  const std::string t2 = tb::testing::ReadBytes(dir / "paper_table2.csv");
  CHECK(t2.rfind("scene,mode,hypotheses_mean,paper_hypotheses,groups_mean,", 0) == 0);
  CHECK_THAT(t2, Catch::Matchers::Contains("\nplate,none,1000.000,46224,0.000,125.000,25.000,108,2\n"));
  CHECK_THAT(t2, Catch::Matchers::Contains("\ncup,gr,16.000,528,3.000,"));
  CHECK(fs::exists(dir / "paper_verdict.csv"));
  CHECK(fs::exists(dir / "paper_attribution.csv"));
  // The plot data: the cup row, gr = 50 % ours (robot, chosen), 25.758 % paper.
  const std::string dat = tb::testing::ReadBytes(dir / "paper_success.dat");
  CHECK_THAT(dat, Catch::Matchers::Contains("\"Cup\" 50.000"));
  // The Markdown states the counting rule and shows the tables.
  CHECK_THAT(md, Catch::Matchers::Contains("How we count"));
  CHECK_THAT(md, Catch::Matchers::Contains("one EGA chosen by the reflex's rule"));
  CHECK_THAT(md, Catch::Matchers::Contains("1/2 (50.0 %) · paper 17/66 (26 %)"));
  CHECK_THAT(md, Catch::Matchers::Contains("### Table II"));
  CHECK_THAT(md, Catch::Matchers::Contains("1000 (46224)"));
  CHECK_THAT(md, Catch::Matchers::Contains("oracle ablation"));
  // EGA2 and EGA4 never succeeded in these records (all-8 trials only): the report says how they ended.
  CHECK_THAT(md, Catch::Matchers::Contains("**EGA4 never succeeded**"));
  CHECK_THAT(md, Catch::Matchers::Contains("**EGA2 never succeeded**"));
  CHECK_THAT(md, !Catch::Matchers::Contains("**EGA3 never succeeded**"));  // the plate's EGA3 did
  CHECK_THAT(md, !Catch::Matchers::Contains("**EGA5 never succeeded**"));  // the cup's chosen EGA5 did
  fs::remove_all(dir);
}

TEST_CASE("the generic report leaves empty slots out of every table", "[campaign][paper]") {
  const tb::ReportTables t = tb::BuildReport(Records());
  CHECK(t.empty_slots == 3);
  CHECK(t.overall.trials == 55);      // 32 plate + 2 shelf + 21 cup trials with a grasp
  CHECK(t.overall.sim_errors == 15);  // 7 (gr, layout 1) + 8 (gr+pl)
  CHECK(t.overall.tested == 40);
  CHECK(t.overall.gt_successes == 8);     // plate 2, shelf 1, cup 3, oracle 2
  CHECK(t.overall.robot_successes == 6);  // plate 1, shelf 1, cup 2, oracle 2
  CHECK(t.confusion.total() == 40);
  for (const tb::OutcomeRow& r : t.outcomes_by_type) CHECK_FALSE(r.grasp_type.empty());
}
