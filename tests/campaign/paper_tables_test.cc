// Paper Table I / II builders (campaign/paper_tables.h) on hand-built trials; every expected number
// below is counted by hand from the record set described in Records().
#include "campaign/paper_tables.h"

#include <catch2/catch.hpp>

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

std::string Plan(int primitives, const std::vector<std::pair<std::string, int>>& hyp, double capture,
                 double perception, double generation) {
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
  const std::string p0 = Plan(20, {{"none", 800}, {"pl", 80}, {"col", 160}, {"pl+col", 40}, {"gr", 16},
                                   {"gr+pl", 8}, {"gr+col", 16}, {"gr+pl+col", 0}},
                              10, 20, 30);
  const std::string p1 = Plan(30, {{"none", 1200}, {"pl", 120}, {"col", 240}, {"pl+col", 80}, {"gr", 8},
                                   {"gr+pl", 8}, {"gr+col", 0}, {"gr+pl+col", 0}},
                              30, 40, 50);
  const std::string s0 = Plan(5, {{"gr+col", 8}}, 1, 2, 3);
  std::vector<tb::TrialRecord> v;
  for (int k = 0; k < 8; ++k) {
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

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in.good());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("the paper's numbers are the spec's tables", "[campaign][paper]") {
  const auto& p = tb::PaperScenes();
  REQUIRE(p.size() == 4);
  // Spec 1 §2.8: every grouped Table II count is 8 × Table I's tested count, and the "no gr" column is
  // 8·C(N, 2).
  for (const tb::PaperScene& s : p) {
    INFO(s.stem);
    for (int m = 0; m < 4; ++m) CHECK(s.table2[static_cast<size_t>(4 + m)] == 8 * s.table1_tested[static_cast<size_t>(m)]);
    CHECK(s.table2[0] == 8 * s.primitives * (s.primitives - 1) / 2);
  }
  CHECK(p[3].table1_successes[0] == 33);
  CHECK(p[3].table1_tested[0] == 434);
}

TEST_CASE("Table I counts pairs (any of 8 EGAs) and EGAs, sim errors left out", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  CHECK(t.generated_trials == 34);  // 32 plate + 2 shelf; the empty slots are not generated
  REQUIRE(t.table1.size() == 8);    // 2 scenes × 4 modes
  // Paper scenes first, then the others; modes in Table I order.
  CHECK(t.table1[0].scene == "plate");
  CHECK(t.table1[0].mode == "gr");
  CHECK(t.table1[3].mode == "gr+pl+col");
  CHECK(t.table1[4].scene == "shelf");

  const tb::TableOneCell& gr = Cell(t, "plate", "gr");
  CHECK(gr.layouts == 2);
  CheckRate(gr.pairs_gt, 2, 3);     // L0P0 (EGA3) and L0P1 (EGA1, GT only); L1P0 tested (unreachable) and failed
  CheckRate(gr.pairs_robot, 1, 3);  // only L0P0: the robot called L0P1's EGA1 lost
  CheckRate(gr.egas_gt, 2, 17);     // 8 + 8 + 1 EGAs with a verdict
  CheckRate(gr.egas_robot, 1, 17);
  CHECK(gr.sim_errors == 7);
  CHECK(gr.population == Approx(1.5));  // (16 + 8) / 8 / 2 layouts
  CHECK(gr.paper_successes == 7);
  CHECK(gr.paper_tested == 10);

  const tb::TableOneCell& pl = Cell(t, "plate", "gr+pl");
  CheckRate(pl.pairs_gt, 0, 0);  // every EGA a sim error: the pair is not tested
  CheckRate(pl.egas_gt, 0, 0);
  CHECK(pl.sim_errors == 8);
  CHECK(std::isnan(pl.pairs_gt.rate()));
  CHECK(pl.population == Approx(1.0));
  CHECK(pl.paper_tested == 6);
  CHECK(Cell(t, "plate", "gr+col").population == Approx(1.0));     // (16 + 0) / 8 / 2
  CHECK(Cell(t, "plate", "gr+pl+col").population == Approx(0.0));

  const tb::TableOneCell& shelf = Cell(t, "shelf", "gr+col");
  CheckRate(shelf.pairs_gt, 1, 1);
  CheckRate(shelf.egas_gt, 1, 2);
  CHECK(shelf.paper_tested == -1);
  CHECK(shelf.population == Approx(1.0));
  CheckRate(Cell(t, "shelf", "gr").pairs_gt, 0, 0);
  CHECK(Cell(t, "shelf", "gr").population == Approx(0.0));  // the layout's plan has no gr count
}

TEST_CASE("Table II is the mean hypothesis count per layout beside the paper", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  REQUIRE(t.table2.size() == 2);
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
  const tb::TableTwoRow& shelf = t.table2[1];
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
  // All scenes: the shelf's two EGA1 trials join the plate's eight.
  const tb::EgaTypeRow& all1 = TypeRow(t, "", "EGA1");
  CHECK(all1.trials == 10);
  CheckRate(all1.gt, 2, 6);
  CHECK(Count(all1, Outcome::kClosedEmpty) == 1);
  CHECK(t.by_type.back().scene.empty());  // all-scene rows last
}

TEST_CASE("timing per scene: plan stages per layout, trial sums, empty slots", "[campaign][paper]") {
  const tb::PaperTables t = tb::BuildPaperTables(Records());
  REQUIRE(t.timing.size() == 2);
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

TEST_CASE("scripted trials give no paper section; bad plan info names the trial", "[campaign][paper]") {
  tb::TrialRecord scripted;
  scripted.scene = "cup";
  scripted.grasp_type = "pinch";
  const tb::PaperTables t = tb::BuildPaperTables({scripted});
  CHECK(t.empty());
  CHECK(tb::WritePaperTables(t, "/nonexistent-dir").empty());  // nothing written, no error

  tb::TrialRecord bad = Records().front();
  bad.trial_index = 42;
  bad.plan_info = "{not json";
  CHECK_THROWS_WITH(tb::BuildPaperTables({bad}), Catch::Matchers::Contains("trial 42") &&
                                                     Catch::Matchers::Contains("plan_info"));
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
  // Table I, plate / gr: ours 2/3 beside the paper's 7/10.
  const std::string t1 = ReadFile(dir / "paper_table1.csv");
  CHECK(t1.rfind("scene,paper_label,mode,layouts,population_pairs_per_layout,paper_successes", 0) == 0);
  CHECK_THAT(t1, Catch::Matchers::Contains("plate,Plane,gr,2,1.500000,7,10,0.700000,2,3,0.666667,"));
  CHECK_THAT(t1, Catch::Matchers::Contains("shelf,,gr+col,1,1.000000,,,,1,1,1.000000,"));
  const std::string t2 = ReadFile(dir / "paper_table2.csv");
  CHECK_THAT(t2, Catch::Matchers::Contains("plate,Plane,2,25.000,108,1000.000,46224,100.000,35608"));
  // The plot data: plate row, gr = 66.667 % ours, 70 % paper.
  const std::string dat = ReadFile(dir / "paper_success.dat");
  CHECK_THAT(dat, Catch::Matchers::Contains("\"Plane\" 66.667"));
  // The Markdown states the counting rule and shows both tables.
  CHECK_THAT(md, Catch::Matchers::Contains("How we count"));
  CHECK_THAT(md, Catch::Matchers::Contains("at least one"));
  CHECK_THAT(md, Catch::Matchers::Contains("2/3 (66.7 %) · paper 7/10 (70 %)"));
  CHECK_THAT(md, Catch::Matchers::Contains("### Table II"));
  CHECK_THAT(md, Catch::Matchers::Contains("1000 (46224)"));
  fs::remove_all(dir);
}

TEST_CASE("the generic report leaves empty slots out of every table", "[campaign][paper]") {
  const tb::ReportTables t = tb::BuildReport(Records());
  CHECK(t.empty_slots == 2);
  CHECK(t.overall.trials == 34);  // 32 plate + 2 shelf trials with a grasp
  CHECK(t.overall.sim_errors == 15);  // 7 (gr, layout 1) + 8 (gr+pl)
  CHECK(t.overall.tested == 19);
  CHECK(t.overall.gt_successes == 3);     // plate EGA3, plate EGA1 (lost), shelf EGA1
  CHECK(t.overall.robot_successes == 2);  // plate EGA3, shelf EGA1
  CHECK(t.confusion.total() == 19);
  for (const tb::OutcomeRow& r : t.outcomes_by_type) CHECK_FALSE(r.grasp_type.empty());
}
