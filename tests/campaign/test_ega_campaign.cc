// The "ega" grasp source end to end (campaign/ega_source.h): the robot's simulated stereo camera,
// the stereo front end, EGA hypotheses, execution and verdicts, stored with every hypothesis field.
//   - a one-layout plate campaign (seed 8: a layout where the reflex's rim pinches work), one pair
//     with its chosen EGA and all 8, succeeds at least once, by the robot's verdict and by ground truth;
//   - every hypothesis field is recorded, and checked against paper [A]'s formulas from the recorded
//     primitive positions (EGA1's TCP, EGA3's approach), the layout's ground truth and the counts;
//   - 1 and 2 workers store identical trials (perception in a GL context per worker thread);
//   - bad generator params name the file and the field; scripted campaigns get no camera;
//   - the explanation image of a layout's first EGA1 is written, one per EGA type;
//   - camera.realism reaches the robot's camera, and every runner perceives a layout identically.
// About 30 s: two GL contexts of ~0.5 s, perception ~0.1 s per layout, ~60 trials twice.
#include <catch2/catch.hpp>

#include "tests/test_scratch.h"

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "campaign/campaign_run.h"
#include "campaign/campaign_spec.h"
#include "campaign/ega_source.h"
#include "campaign/paper_tables.h"
#include "campaign/results_store.h"
#include "campaign/trial_runner.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/sim_rig.h"
#include "tests/apps/trial_compare.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "ega_campaign" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string PlateScenario(const std::string& params) {
  return "name: ega_plate_e2e\n"
         "scene: " +
         std::string(TB_SOURCE_DIR) +
         "/models/scenes/plate.xml\n"
         "seed: 8\n"
         "layouts: 1\n"
         "randomise:\n"
         "  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}\n"
         "generator:\n"
         "  name: ega\n"
         "  params: {" +
         params +
         "}\n"
         "execution: {transfer_speed: 0.25, lift_speed: 0.15, hold_time: 1.0, lift_height: 0.3}\n"
         "verdict: {empty_width: 0.0015}\n";
}

std::vector<tb::TrialRecord> Run(const tb::Scenario& s, const fs::path& db, int workers) {
  tb::CampaignOptions o;
  o.db_path = db.string();
  o.workers = workers;
  o.progress = false;
  const tb::CampaignSummary sum = tb::RunCampaign(s, o);
  REQUIRE(sum.finished);
  tb::ResultsStore store = tb::ResultsStore::Open(db.string());
  return store.Trials(sum.campaign_id);
}

Eigen::Matrix3d Rotation(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).toRotationMatrix();
}

}  // namespace

TEST_CASE("an ega campaign on the plate succeeds and records every hypothesis field", "[campaign][ega]") {
  const fs::path dir = FreshDir("plate");
  const tb::Scenario s = tb::ParseScenario(
      PlateScenario("modes: gr, max_pairs: 200, all_eight_pairs: 1, grasp_depth: 0.005"), "plate_e2e.yaml", "");
  const std::vector<tb::TrialRecord> all = Run(s, dir / "one.sqlite", 1);
  REQUIRE(all.size() == 208);  // 1 layout × 1 mode × (200 chosen slots + 8 EGAs of one pair)
  // Every emitted pair is tested once with its chosen EGA (slots 0 … n−1, the rest empty), and the
  // reflex succeeds at least once, by both the robot and the simulator.
  const int population = nlohmann::json::parse(all[0].plan_info)["population"]["gr"].get<int>();
  REQUIRE(population >= 2);
  REQUIRE(population < 200);
  int both = 0;
  for (int k = 0; k < 200; ++k) {
    const tb::TrialRecord& r = all[static_cast<size_t>(k)];
    INFO("slot " << k << ": " << r.grasp_name);
    CHECK(r.filter_mode == (k < population ? "gr" : ""));
    if (k < population) CHECK(r.pair_index == k);
    if (k < population)
      CHECK(r.grasp_name == "gr:p" + std::to_string(k) + ":" + r.grasp_type + ":v" + std::to_string(r.ega_variant));
    both += r.outcome == tb::Outcome::kSuccess && r.gt_success;
  }
  CHECK(both >= 1);
  // The all-8 pair is one of the population, and its chosen EGA is one of its 8 (run once, reused).
  const std::vector<tb::TrialRecord> trials(all.begin() + 200, all.end());
  const tb::TrialRecord& chosen = all[static_cast<size_t>(trials[0].pair_index)];
  bool repeated = false;
  for (const tb::TrialRecord& r : trials)
    repeated |= r.grasp_type == chosen.grasp_type && r.ega_variant == chosen.ega_variant &&
                r.outcome == chosen.outcome && r.steps == chosen.steps;
  CHECK(repeated);

  // The pair's EGAs in ega.h order, from one pair of the gr mode.
  const char* types[8] = {"EGA1", "EGA1", "EGA2", "EGA3", "EGA3", "EGA4", "EGA4", "EGA5"};
  const int variants[8] = {0, 1, 0, 0, 1, 0, 1, 0};
  const tb::TrialRecord& first = trials[0];
  const nlohmann::json layout = nlohmann::json::parse(first.layout_json);
  const Eigen::Vector2d plate(layout["plate"][0].get<double>(), layout["plate"][1].get<double>());
  for (int k = 0; k < 8; ++k) {
    const tb::TrialRecord& r = trials[static_cast<size_t>(k)];
    INFO("slot " << k << ": " << r.grasp_name << " -> " << tb::ToString(r.outcome));
    CHECK(r.grasp_type == types[k]);
    CHECK(r.ega_variant == variants[k]);
    CHECK(r.filter_mode == "gr");
    CHECK(r.pair_rank == 0);  // the first (only) pair of the all-8 draw
    CHECK(r.grasp_name ==
          "gr:a" + std::to_string(first.pair_index) + ":" + std::string(types[k]) + ":v" + std::to_string(variants[k]));
    CHECK(r.pair_index == first.pair_index);
    CHECK(r.prim_i == first.prim_i);
    CHECK(r.prim_j == first.prim_j);
    CHECK(r.plan_info == first.plan_info);
    CHECK(r.outcome != tb::Outcome::kSimError);
    CHECK(r.target == "plate");  // the only object; "*" resolved by the referee
    if (r.gt_success) CHECK(r.gt_lift >= 0.1);
  }
  CHECK(first.prim_i != first.prim_j);
  CHECK(first.pair_index >= 0);
  // The robot saw the plate: both primitives lie on its rim (radius 100 mm, 22 mm high), by the
  // layout's ground truth, within stereo error.
  for (const Eigen::Vector3d& X : {first.prim_i_pos, first.prim_j_pos}) {
    CHECK((X.head<2>() - plate).norm() < 0.12);
    CHECK(X.z() > -0.01);
    CHECK(X.z() < 0.04);
  }

  // The hypotheses follow paper [A]'s formulas from the recorded positions (TCP = p + (grasp_depth −
  // tip_offset)·z = p − 10 mm·z here; EGA1(i) at Λ(Π_i), EGA3(i→j) approaching along d).
  const double shift = 0.005 - tb::EgaParams{}.tip_offset;
  for (int k : {0, 1}) {
    const tb::TrialRecord& r = trials[static_cast<size_t>(k)];
    const Eigen::Vector3d z = Rotation(r.grasp_quat).col(2);
    const Eigen::Vector3d p = k == 0 ? r.prim_i_pos : r.prim_j_pos;
    CHECK((r.grasp_position - (p + shift * z)).norm() < 1e-6);
    CHECK(r.opening == Approx(0.04));
  }
  {
    const tb::TrialRecord& r = trials[3];  // EGA3 (1→2)
    const Eigen::Vector3d d = (r.prim_j_pos - r.prim_i_pos).normalized();
    CHECK((Rotation(r.grasp_quat).col(2) - d).norm() < 1e-6);
    CHECK((r.grasp_position - (r.prim_i_pos + shift * d)).norm() < 1e-6);
  }
  CHECK(trials[2].opening == Approx(0.0));  // EGA2 starts closed
  CHECK(trials[7].opening == Approx(0.1));  // EGA5 fully open

  // Table II counts of all eight modes, consistent with the primitive count.
  const nlohmann::json plan = nlohmann::json::parse(first.plan_info);
  const int64_t n = plan["primitives"].get<int64_t>();
  CHECK(n > 20);
  CHECK(plan["primitives_3d"].get<int64_t>() >= n);
  for (const char* m : tb::TableTwoModeNames()) {
    INFO(m);
    REQUIRE(plan["counts"].contains(m));
    const nlohmann::json& c = plan["counts"][m];
    CHECK(c["hypotheses"].get<int64_t>() == 8 * c["pairs_emitted"].get<int64_t>());
  }
  const nlohmann::json& none = plan["counts"]["none"];
  CHECK(none["pairs_examined"].get<int64_t>() == n * (n - 1) / 2);
  CHECK(none["pairs_emitted"].get<int64_t>() + none["pairs_degenerate"].get<int64_t>() == n * (n - 1) / 2);
  CHECK(plan["counts"]["gr"]["pairs_emitted"].get<int64_t>() >= 1);
  CHECK(plan["ms"]["perception"].get<double>() > 0);

  // Two workers: the same trials (each worker renders and perceives in its own GL context).
  const std::vector<tb::TrialRecord> two = Run(s, dir / "two.sqlite", 2);
  CHECK(tb::testing::DiffTrialLists(all, two) == "");
}

TEST_CASE("an ega layout with fewer pairs than slots leaves the last slots empty", "[campaign][ega]") {
  // max_pairs 200 is more than the plate's gr mode emits: every pair is tested, in emitted order.
  const tb::Scenario s =
      tb::ParseScenario(PlateScenario("modes: gr, max_pairs: 200, all_eight_pairs: 0"), "plate_holes.yaml", "");
  tb::TrialRunner runner(s);
  REQUIRE(runner.slots() == 200);
  const tb::TrialRecord r0 = runner.Run(0);
  const nlohmann::json plan = nlohmann::json::parse(r0.plan_info);
  const int pairs = plan["population"]["gr"].get<int>();
  REQUIRE(pairs >= 1);
  REQUIRE(pairs < 200);
  CHECK(plan["counts"]["gr"]["pairs_emitted"].get<int>() == pairs);
  CHECK(plan["sampled"]["gr"].get<bool>() == false);
  const tb::TrialRecord last = runner.Run(pairs - 1);  // the last pair's chosen EGA
  CHECK(last.filter_mode == "gr");
  CHECK(last.pair_index == pairs - 1);
  const tb::TrialRecord empty = runner.Run(pairs);
  CHECK(empty.filter_mode.empty());
  CHECK(empty.outcome == tb::Outcome::kUnreachable);
  CHECK_THAT(empty.error, Contains("no grasp for this slot"));
  CHECK(empty.plan_info.empty());  // no trial: the same record whichever worker planned the layout
  CHECK(empty.steps == 0);
}

TEST_CASE("bad ega generator params name the file and the field", "[campaign][ega]") {
  const auto fails = [](const std::string& params, const std::string& field, const std::string& what) {
    INFO(params);
    const tb::Scenario s = tb::ParseScenario(PlateScenario(params), "bad_ega.yaml", "");
    CHECK_THROWS_WITH(tb::TrialRunner(s),
                      Contains("bad_ega.yaml") && Contains("generator.params." + field) && Contains(what));
  };
  fails("modes: \"gr,sideways\"", "modes", "filter modes");
  fails("modes: \"gr,gr\"", "modes", "each filter mode once");
  fails("max_pairs: 0", "max_pairs", "an integer in [1,");
  fails("all_eight_pairs: -1", "all_eight_pairs", "an integer in [0,");
  fails("choice: best", "choice", "fit or first");
  fails("normal_sign: up", "normal_sign", "camera or as_computed");
  fails("scale: 4", "scale", "an integer in [1, 3]");
  fails("max_pinch_width: 0.05", "max_pinch_width", "a number in");
  fails("one_per_group_pair: maybe", "one_per_group_pair", "true or false");
  fails("pairs_per_mode: 2", "pairs_per_mode", "unknown parameter");
}

TEST_CASE("a scripted campaign's robot has no camera, an ega one has", "[campaign][ega]") {
  const tb::Scenario scripted = tb::LoadScenario(std::string(TB_SOURCE_DIR) + "/tests/data/cup_small.yaml");
  tb::TrialRunner a(scripted);
  CHECK_FALSE(a.source().needs_camera());
  a.Run(0);
  CHECK(a.rig().robot().camera == nullptr);

  const tb::Scenario ega =
      tb::ParseScenario(PlateScenario("modes: gr, max_pairs: 1, all_eight_pairs: 1"), "cam.yaml", "");
  tb::TrialRunner b(ega);
  CHECK(b.source().needs_camera());
  CHECK(b.rig().robot().camera == nullptr);  // the GL context comes with the first trial
  const fs::path explain = FreshDir("explain");
  b.set_explain_dir(explain.string());
  const tb::TrialRecord r = b.Run(0);
  REQUIRE(b.rig().robot().camera != nullptr);
  const tb::StereoCalibration& calib = b.rig().robot().camera->calibration();
  CHECK(calib.rectified());

  // Slot 0 is the layout's first grasp: it gets an explanation image, the plan view beside the end
  // frame (two camera images side by side under a caption strip).
  REQUIRE(!r.filter_mode.empty());
  const fs::path png = explain / ("plate_t0_" + r.grasp_type + ".png");
  REQUIRE(fs::exists(png));
  const cv::Mat img = cv::imread(png.string());
  CHECK(img.cols == 2 * calib.image_size.width);
  CHECK(img.rows > calib.image_size.height);
  // Slot 2 (the all-8 pair's second EGA1) does not: one image per EGA type, and slot 0 or 1 had EGA1's.
  b.Run(2);
  CHECK_FALSE(fs::exists(explain / "plate_t2_EGA1.png"));
}

TEST_CASE("an ega campaign with camera.realism plans from the realistic images, the same on every runner",
          "[campaign][ega]") {
  const std::string params = "modes: gr, max_pairs: 1, all_eight_pairs: 0";
  const tb::Scenario clean = tb::ParseScenario(PlateScenario(params), "clean.yaml", "");
  const tb::Scenario real =
      tb::ParseScenario(PlateScenario(params) + "camera: {realism: realistic}\n", "real.yaml", "");
  REQUIRE(real.camera.realism.enabled);
  tb::TrialRunner c(clean), a(real), b(real);
  const tb::TrialRecord rc = c.Run(0), ra = a.Run(0), rb = b.Run(0);
  // The robot's camera is the realistic one (shadows and MSAA on for its colour images) ...
  const auto* cam = dynamic_cast<const tb::SimStereoCamera*>(a.rig().robot().camera);
  REQUIRE(cam != nullptr);
  CHECK(cam->options().realism.enabled);
  CHECK(cam->options().render.shadows);
  CHECK(cam->options().render.msaa_samples == 4);
  const auto* clean_cam = dynamic_cast<const tb::SimStereoCamera*>(c.rig().robot().camera);
  REQUIRE(clean_cam != nullptr);
  CHECK_FALSE(clean_cam->options().realism.enabled);
  // ... two runners (two workers) perceive the layout identically: the realism is seeded by the layout ...
  {
    nlohmann::json ja = nlohmann::json::parse(ra.plan_info), jb = nlohmann::json::parse(rb.plan_info);
    ja.erase("ms");  // wall-clock timings
    jb.erase("ms");
    INFO(nlohmann::json::diff(ja, jb).dump());
    CHECK(ja == jb);
  }
  CHECK(ra.outcome == rb.outcome);
  // ... and the perception saw other images than the clean camera's (other primitive counts).
  nlohmann::json pc = nlohmann::json::parse(rc.plan_info), pa = nlohmann::json::parse(ra.plan_info);
  pc.erase("ms");
  pa.erase("ms");
  INFO("clean plan: " << pc.dump().substr(0, 400) << "\nrealistic plan: " << pa.dump().substr(0, 400));
  CHECK(pc != pa);
}
