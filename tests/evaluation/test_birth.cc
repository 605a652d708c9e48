// The birth-of-an-object evaluation: the analytic surface distance against closed forms, and the
// `testbed birth` run end to end on the scripted cup (a short turn), with its bad inputs, and the referee's
// true edges against the box's closed-form edges.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "../sim/sim_test_util.h"
#include "evaluation/birth_report.h"
#include "evaluation/birth_run.h"
#include "sim/world.h"

#include "tests/test_scratch.h"

namespace fs = std::filesystem;

TEST_CASE("body surface distance matches the closed forms of box, cylinder, capsule and sphere", "[birth]") {
  tb::testing::TempMjcf xml(R"(<mujoco><worldbody>
    <body name="b" pos="0.1 0 0" euler="0 0 90">
      <geom type="box" size="0.02 0.03 0.04"/>
    </body>
    <body name="c" pos="0 0.3 0"><geom type="cylinder" size="0.05 0.1"/></body>
    <body name="k" pos="0 -0.3 0"><geom type="capsule" size="0.01 0.05"/></body>
    <body name="s" pos="0.5 0 0"><geom type="sphere" size="0.03"/><geom type="sphere" size="0.5" group="3"/></body>
  </worldbody></mujoco>)");
  auto w = tb::SimWorld::Load(xml.path());
  w->Forward();
  const mjModel* m = w->model();
  const mjData* d = w->data();
  auto id = [&](const char* n) { return mj_name2id(m, mjOBJ_BODY, n); };
  // The box is yawed 90°: its 0.03 half-size runs along world x.
  CHECK(tb::BodySurfaceDistance(m, d, id("b"), {0.1 + 0.05, 0, 0}) == Approx(0.02));
  CHECK(tb::BodySurfaceDistance(m, d, id("b"), {0.1, 0.03, 0}) == Approx(0.01));  // inside, 1 cm from a face
  CHECK(tb::BodySurfaceDistance(m, d, id("b"), {0.1 + 0.03 + 0.003, 0.02 + 0.004, 0}) == Approx(0.005));
  CHECK(tb::BodySurfaceDistance(m, d, id("c"), {0.08, 0.3, 0}) == Approx(0.03));
  CHECK(tb::BodySurfaceDistance(m, d, id("c"), {0.0, 0.3, 0.09}) == Approx(0.01));
  CHECK(tb::BodySurfaceDistance(m, d, id("c"), {0.08, 0.3, 0.14}) == Approx(0.05));  // 3-4-5 from the rim
  CHECK(tb::BodySurfaceDistance(m, d, id("k"), {0, -0.3, 0.07}) == Approx(0.01));
  // Invisible (group 3) geoms do not count.
  CHECK(tb::BodySurfaceDistance(m, d, id("s"), {0.5, 0, 0.1}) == Approx(0.07));
}

namespace {
std::string CupScenario() { return std::string(TB_SOURCE_DIR) + "/scenarios/scripted/cup.yaml"; }
// The referee's true edge points of one run (truth_edges.ply: x y z frames round, object frame) and
// their round flags.
struct TruthEdges {
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> round;
};
TruthEdges ReadTruthPly(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE(in.good());
  std::string line;
  size_t n = 0;
  while (std::getline(in, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) n = std::stoul(line.substr(15));
  TruthEdges out;
  double x = 0, y = 0, z = 0;
  int frames = 0, round = 0;
  while (in >> x >> y >> z >> frames >> round) {
    out.points.emplace_back(x, y, z);
    out.round.push_back(round != 0);
  }
  REQUIRE(out.points.size() == n);
  return out;
}
}  // namespace

TEST_CASE("bad birth options are named errors and write nothing", "[birth]") {
  const fs::path out = tb::testing::ScratchRoot() / "tb_birth_bad";
  tb::BirthOptions o;
  o.scenario = CupScenario();
  o.out_dir = out.string();
  o.params.axis = Eigen::Vector3d::Zero();
  CHECK_THROWS_WITH(tb::RunBirth(o), Catch::Contains("BirthParams.axis"));
  o.params.axis = Eigen::Vector3d::UnitZ();
  o.grasps = {"no_such_grasp"};
  CHECK_THROWS_WITH(tb::RunBirth(o), Catch::Contains("no_such_grasp"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("a failed grasp is a recorded outcome without a birth phase", "[birth][gl]") {
  const fs::path out = tb::testing::ScratchRoot() / "tb_birth_miss";
  tb::BirthOptions o;
  o.scenario = CupScenario();
  o.out_dir = out.string();
  o.grasps = {"miss_beside"};
  o.params.frames = 3;
  REQUIRE(tb::RunBirth(o) == 0);
  std::ifstream in(out / "birth.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  REQUIRE(j.size() == 1);
  CHECK(j[0]["outcome"] != "success");
  CHECK_FALSE(j[0].contains("scores"));
  fs::remove_all(out);
}

namespace {
nlohmann::json RunCup(const fs::path& out, const std::string& calibration, int frames) {
  tb::BirthOptions o;
  o.scenario = CupScenario();
  o.out_dir = out.string();
  o.grasps = {"top_across_rim"};
  o.params.frames = frames;
  o.calibration = calibration;
  REQUIRE(tb::RunBirth(o) == 0);
  std::ifstream in(out / "birth.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  REQUIRE(j.size() == 1);
  return j[0];
}
}  // namespace

TEST_CASE("turning the grasped cup 160 degrees: the model is the cup, the background is rejected", "[birth][gl]") {
  const fs::path out = tb::testing::ScratchRoot() / "tb_birth_cup";
  const nlohmann::json r = RunCup(out, "model", 32);
  REQUIRE(r["outcome"] == "success");
  CHECK(r["turned_deg"].get<double>() == Approx(160).margin(1.0));  // measured TCP rotation
  // The disparity range reaches 15 cm in front of the TCP (BirthParams::hand_reach): f B / d_max is the
  // nearest depth matched; f = (480 / 2) / tan(22.5°) px, B = 0.12 m (models/common/cameras.xml), the
  // TCP presented about 0.38 m from the rig.
  const double fB = 240.0 / std::tan(22.5 * M_PI / 180) * 0.12;
  CHECK(fB / r["max_disparity_px"].get<double>() == Approx(0.38 - 0.15).margin(0.03));
  const nlohmann::json& last = r["scores"].back();
  const nlohmann::json& base = r["scores_no_pruning"].back();
  INFO(last.dump());
  CHECK(last["model"].get<int>() >= 60);
  CHECK(last["precision"].get<double>() >= 0.85);
  CHECK(last["background_rejection"].get<double>() >= 0.95);
  // The Bayes pruning is what makes the model precise: it removes at least 90 % of what is off the
  // object (without it, 46 % of the accumulation is; with it, 0.5 %).
  CHECK(1 - base["precision"].get<double>() > 10 * (1 - last["precision"].get<double>()));
  CHECK(base["precision"].get<double>() < 0.75);
  CHECK(last["gripper_residue"].get<int>() <= 2);
  // The outputs exist: one picture per frame, the model and a video.
  const fs::path dir = out / "cup_top_across_rim";
  CHECK(fs::exists(dir / "model.ply"));
  CHECK(fs::exists(dir / "frames" / "frame_32.png"));
  CHECK((fs::exists(dir / "accumulation.mp4") || fs::exists(dir / "accumulation.avi")));
  std::ifstream ply(dir / "model.ply");
  std::string line;
  std::getline(ply, line);
  CHECK(line == "ply");
  // The paper's limitation, as the referee counts it: the silhouettes of the cup's 32-segment wall sweep
  // over it as it turns about its axis (round contours); its rim and its handle are fixed
  // edges. The cup (models/objects/cup/cup.xml): wall between the 36 mm inner and the 40 mm outer
  // apothem (41 mm at the segments' corners), 95 mm tall; the handle beyond x = 46 mm.
  const nlohmann::json& truth = r["truth_edges"];
  INFO(truth.dump());
  CHECK(truth["method"] == "refined");
  int round = 0, round_off_wall = 0, round_at_rim = 0, round_on_handle = 0;
  const TruthEdges t = ReadTruthPly(dir / "truth_edges.ply");
  for (size_t i = 0; i < t.points.size(); ++i) {
    if (!t.round[i]) continue;
    ++round;
    const double x = t.points[i].x(), y = t.points[i].y(), z = t.points[i].z();
    const double radius = std::hypot(x, y);
    if (z > 0.006 && (radius < 0.0355 || radius > 0.0415)) ++round_off_wall;  // above the foot ring
    if (z > 0.0945) ++round_at_rim;
    if (x > 0.046) ++round_on_handle;
  }
  CHECK(round > 0.2 * truth["points"].get<double>());
  CHECK(round_off_wall == 0);
  CHECK(round_at_rim == 0);
  CHECK(round_on_handle == 0);
  fs::remove_all(out);
}

TEST_CASE("two grasps of the cup merged: the union covers more, the gripper hole fills in, ICP stays aligned",
          "[birth][gl]") {
  const fs::path out = tb::testing::ScratchRoot() / "tb_birth_merge";
  tb::BirthOptions o;
  o.scenario = CupScenario();
  o.out_dir = out.string();
  o.grasps = {"top_across_rim", "side_wall"};
  o.images = false;
  o.merge = true;
  REQUIRE(tb::RunBirth(o) == 0);
  std::ifstream in(out / "birth.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  REQUIRE(j.size() == 2);
  REQUIRE(j[0]["outcome"] == "success");
  REQUIRE(j[1]["outcome"] == "success");
  CHECK_FALSE(j[0].contains("merge"));  // the first grasp of an object is the base
  REQUIRE(j[1].contains("merge"));
  const nlohmann::json& m = j[1]["merge"];
  INFO(m.dump());
  CHECK(m["with"] == "top_across_rim");
  CHECK(m["model"].get<int>() == m["model_first"].get<int>() + m["model_this"].get<int>());
  // The cup sits still in the jaws: the robot's TCP poses place the second model within a few mm of
  // where the truth puts it.
  CHECK(m["alignment_error_mm"].get<double>() < 3.0);
  CHECK(m["alignment_error_deg"].get<double>() < 0.5);
  // The union covers more of the union of true edges than either model, and the side grasp's fingers
  // sit elsewhere, so the first grasp's gripper hole fills in.
  CHECK(m["coverage"].get<double>() > m["coverage_first"].get<double>() + 0.05);
  CHECK(m["coverage"].get<double>() > m["coverage_this"].get<double>() + 0.05);
  CHECK(m["hole_coverage"].get<double>() > m["hole_coverage_first"].get<double>() + 0.1);
  CHECK(m["precision"].get<double>() >= 0.9);
  // The refinement by the models' own primitives keeps the alignment (truth: within 2 mm, 1.5°).
  const nlohmann::json& icp = m["icp"];
  CHECK(icp["pairs"].get<int>() >= 30);
  CHECK(icp["alignment_error_mm"].get<double>() < 2.0);
  CHECK(icp["alignment_error_deg"].get<double>() < 1.5);
  CHECK(icp["precision"].get<double>() >= 0.9);
  fs::remove_all(out);
}

TEST_CASE("the robot's own hand-eye calibration is within 2 mm and 0.5 degrees of the truth", "[birth][gl]") {
  const fs::path out = tb::testing::ScratchRoot() / "tb_birth_he";
  const nlohmann::json r = RunCup(out, "estimated", 2);
  REQUIRE(r["outcome"] == "success");
  const nlohmann::json& he = r["hand_eye"];
  INFO(he.dump());
  CHECK(he["corners_seen"].get<int>() == 8);
  CHECK(he["error_mm"].get<double>() < 2.0);
  CHECK(he["error_deg"].get<double>() < 0.5);
  fs::remove_all(out);
}

TEST_CASE("a calibration that sees too few corners is a named error and writes nothing", "[birth][gl]") {
  const fs::path out = tb::testing::ScratchRoot() / "tb_birth_he_bad";
  tb::BirthOptions o;
  o.scenario = CupScenario();
  o.out_dir = out.string();
  o.grasps = {"top_across_rim"};
  o.params.frames = 2;
  o.calibration = "estimated";
  o.hand_eye.centre = Eigen::Vector3d(0.0, 0.3, 0.6);  // behind and above the cameras' view
  CHECK_THROWS_WITH(tb::RunBirth(o), Catch::Contains("too few corners seen"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("camera_calibration: estimated in the scenario: the trial runner calibrates, perception uses it",
          "[birth][gl]") {
  const fs::path dir = tb::testing::ScratchRoot() / "tb_birth_key";
  fs::create_directories(dir);
  const fs::path yaml = dir / "cup_estimated.yaml";
  std::ofstream(yaml)
      << "name: cup_estimated\nscene: " << TB_SOURCE_DIR << "/models/scenes/cup.xml\nseed: 11\n"
      << "layouts: 1\ncamera_calibration: estimated\nverdict: {empty_width: 0.002}\n"
      << "grasps:\n  - {name: top, type: top, frame: cup, position: [0, 0, 0.075], approach: [0, 0, -1],"
      << " closing: [0, 1, 0], opening: 0.095}\n";
  tb::BirthOptions o;
  o.scenario = yaml.string();
  o.out_dir = (dir / "out").string();
  o.params.frames = 2;
  o.images = false;
  REQUIRE(tb::RunBirth(o) == 0);
  std::ifstream in(dir / "out" / "birth.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  REQUIRE(j.size() == 1);
  const nlohmann::json& he = j[0]["hand_eye"];
  INFO(he.dump());
  CHECK(he["corners_seen"].get<int>() == 8);
  // The believed pose is the estimate (not the model's: a nonzero error), within the targets.
  CHECK(he["error_mm"].get<double>() > 0.0);
  CHECK(he["error_mm"].get<double>() < 2.0);
  CHECK(he["error_deg"].get<double>() < 0.5);
  fs::remove_all(dir);
}

TEST_CASE("a parameter-study variant changes only the keys it names, bad specs are named errors", "[birth]") {
  tb::objectbirth::AccumulatorParams base;
  const tb::BirthVariant v = tb::ParseBirthVariant("wide:r2d=8,t_theta=25,keep=0.3,margin=0.006", base);
  CHECK(v.name == "wide");
  CHECK(v.params.confirm.r2d_px == 8.0);
  CHECK(v.params.confirm.t_theta_deg == 25.0);
  CHECK(v.params.bayes.keep == 0.3);
  CHECK(v.params.gripper.margin == 0.006);
  CHECK(v.params.bayes.alpha == base.bayes.alpha);
  CHECK(v.params.skip_unreliable_depth == base.skip_unreliable_depth);
  const tb::BirthVariant u = tb::ParseBirthVariant("u:keep_unreliable=1,explain_nearest=1", base);
  CHECK_FALSE(u.params.skip_unreliable_depth);
  CHECK(u.params.explain_nearest_only);
  const tb::BirthVariant d =
      tb::ParseBirthVariant("d:disparity=4,compete=1,depth_agree=2,siblings=0,rescue=3,all_hypotheses=1,prune=0", base);
  CHECK(d.params.confirm.disparity_px == 4.0);
  CHECK(d.params.compete_hypotheses);
  CHECK(d.params.depth_agree_px == 2.0);
  CHECK_FALSE(d.params.explain_siblings);
  CHECK(d.params.depth_rescue == 3);
  CHECK(d.params.all_hypotheses);
  CHECK_FALSE(d.params.prune);
  const tb::BirthVariant g = tb::ParseBirthVariant("g:generator=4,generator_ray_tol=0.002,sweep=0", base);
  CHECK(g.params.generator_min == 4);
  CHECK(g.params.generator_ray_tol == 0.002);
  CHECK_FALSE(g.params.generator_sweep);
  CHECK(g.params.confirm.r2d_px == base.confirm.r2d_px);
  CHECK_THROWS_WITH(tb::ParseBirthVariant("x:generator=6", base), Catch::Contains("generator_min"));
  CHECK_THROWS_WITH(tb::ParseBirthVariant("x:disparity=-1", base), Catch::Contains("disparity_px"));
  CHECK_THROWS_WITH(tb::ParseBirthVariant("x:rescue=6", base), Catch::Contains("depth_rescue"));
  CHECK(tb::ParseBirthVariant("same", base).params.confirm.r2d_px == base.confirm.r2d_px);
  CHECK_THROWS_WITH(tb::ParseBirthVariant(":r2d=3", base), Catch::Contains("NAME"));
  CHECK_THROWS_WITH(tb::ParseBirthVariant("x:r2d", base), Catch::Contains("key=value"));
  CHECK_THROWS_WITH(tb::ParseBirthVariant("x:r2d=abc", base), Catch::Contains("r2d"));
  CHECK_THROWS_WITH(tb::ParseBirthVariant("x:colour=1", base), Catch::Contains("unknown key 'colour'"));
  CHECK_THROWS_WITH(tb::ParseBirthVariant("x:r2d=-1", base), Catch::Contains("r2d_px"));
}

namespace {
// Distance [m] from p (on or near the surface) to the nearest of the 12 edges of the box of half sizes h
// centred at c: the distance to the line where two of its face planes meet, the third coordinate clamped.
double BoxEdgeDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = (p - c).cwiseAbs();
  double best = std::numeric_limits<double>::infinity();
  for (int free_axis = 0; free_axis < 3; ++free_axis) {
    const int a = (free_axis + 1) % 3, b = (free_axis + 2) % 3;
    const double along = std::max(q[free_axis] - h[free_axis], 0.0);
    best = std::min(best, std::sqrt(std::pow(q[a] - h[a], 2) + std::pow(q[b] - h[b], 2) + along * along));
  }
  return best;
}
}  // namespace

TEST_CASE("the referee's true edges of the held box lie on the box's edges, not on its faces", "[birth][gl]") {
  // The tea box (models/objects/box/box.xml): one box geom, 60 x 90 x 120 mm, its bottom face centred
  // on the body origin. Every true visible edge of it is one of its 12 edges.
  const Eigen::Vector3d centre(0, 0, 0.060), half(0.030, 0.045, 0.060);
  auto run = [&](bool pixel_truth) {
    const fs::path out = tb::testing::ScratchRoot() / (pixel_truth ? "tb_birth_truth_px" : "tb_birth_truth");
    tb::BirthOptions o;
    o.scenario = std::string(TB_SOURCE_DIR) + "/scenarios/scripted/box_cup_bottle.yaml";
    o.out_dir = out.string();
    o.grasps = {"box_top"};
    o.params.frames = 4;
    o.images = false;
    o.pixel_truth_edges = pixel_truth;
    REQUIRE(tb::RunBirth(o) == 0);
    std::ifstream in(out / "birth.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    REQUIRE(j.size() == 1);
    REQUIRE(j[0]["outcome"] == "success");
    const std::vector<Eigen::Vector3d> pts = ReadTruthPly(out / "box_cup_bottle_box_top" / "truth_edges.ply").points;
    size_t on_edge = 0, far = 0;
    for (const Eigen::Vector3d& p : pts) {
      const double e = BoxEdgeDistance(p, centre, half);
      on_edge += e <= 0.0005 ? 1 : 0;
      far += e > 0.003 ? 1 : 0;
    }
    fs::remove_all(out);
    return std::make_tuple(j[0]["truth_edges"], pts.size(), on_edge, far);
  };
  const auto [summary, n, on_edge, far] = run(false);
  INFO(summary.dump());
  REQUIRE(n >= 100);
  CHECK(summary["method"] == "refined");
  CHECK(summary["refined_fraction"].get<double>() >= 0.95);
  // The fingers' outline on the box's side faces is not an edge of the box.
  CHECK(summary["left_out_gripper_contact"].get<int>() > 0);
  CHECK(static_cast<double>(on_edge) / n >= 0.97);
  CHECK(static_cast<double>(far) / n <= 0.01);
  // The reading before: pixel-centre points at their pixel's depth, the contact outline kept. A large
  // share lies more than the 3 mm tolerance off every edge of the box, where no model primitive can be.
  const auto [summary_px, n_px, on_edge_px, far_px] = run(true);
  INFO(summary_px.dump());
  CHECK(summary_px["method"] == "pixel-centre");
  CHECK(static_cast<double>(far_px) / n_px >= 0.1);
  CHECK(n_px > n);
}
