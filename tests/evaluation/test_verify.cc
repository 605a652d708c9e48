// Haptic verification in the simulator, through the device layer: single probes against the closed-form
// truth of the scene (the mat top is the plane z = 2 mm), and the paper's white-box experiment end to end.
#include <catch2/catch.hpp>
#include <cstddef>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "algorithms/haptics/touch_readout.h"
#include "algorithms/surfaces/haptic_verification.h"
#include "campaign/campaign_run.h"
#include "campaign/results_store.h"
#include "devices/motion.h"
#include "evaluation/verify_report.h"
#include "evaluation/verify_run.h"
#include "sim/sim_rig.h"
#include "sim/world.h"

#include "tests/test_scratch.h"

namespace {
constexpr double kMatTop = 0.002;  // models/scenes/white_box_mat.xml: mat at z = 1 mm, half-thickness 1 mm

struct Probe {
  tb::SimRig rig{TB_SOURCE_DIR "/models/scenes/white_box_mat.xml", [] {
                   tb::SimRigOptions o;
                   o.fingertips = "microjoystick";
                   return o;
                 }()};
  tb::surfaces::ProbeParams params;
  tb::surfaces::ProbeTip tip;
  tb::haptics::FsrTouchReadout readout{tip.readout, {tip.calibration, tip.calibration}};
  Probe() {
    params.X_ET.translation() = Eigen::Vector3d(0, 0, 0.065);
    tb::GripperCommand open;
    open.width = 0.03;
    REQUIRE(tb::GripperMoveAndWait(rig.robot(), open).status.ok());
  }
  tb::surfaces::ProbeRecord At(const Eigen::Vector3d& M, const Eigen::Vector3d& n) {
    tb::haptics::VisualMono vm;
    vm.M = M;
    vm.n = n;
    return tb::surfaces::ProbeMono(rig.robot(), readout, tip, vm, params);
  }
};
}  // namespace

TEST_CASE("ProbeMono: a mono on the mat is touched where the mat is", "[surfaces][sim]") {
  Probe p;
  // A mono 8 mm above the real mat (vision off by 8 mm): the contact is on the mat, not at M.
  const tb::surfaces::ProbeRecord r = p.At({0.12, 0.2, kMatTop + 0.008}, {0, 0, 1});
  REQUIRE(r.outcome == tb::surfaces::ProbeOutcome::kContact);
  REQUIRE(r.ms.tactile.has_value());
  REQUIRE(std::abs(r.ms.tactile->X.z() - kMatTop) < 0.002);
  REQUIRE(r.travelled == Approx(p.params.start_offset + 0.008).margin(0.003));
  REQUIRE(r.stop_force_n >= p.params.touch_threshold_n);
  REQUIRE(r.ms.verification == tb::haptics::Verification::kConfirmed);
  // The normal is within the MicroJoystick's dead zone: the pad axis, here the true normal (0, 0, 1).
  REQUIRE(r.ms.tactile->n.dot(Eigen::Vector3d::UnitZ()) > std::cos(0.05));
}

TEST_CASE("ProbeMono: a mono in the air beyond the overshoot gets no contact, an unreachable one is not 'no contact'",
          "[surfaces][sim]") {
  Probe p;
  // 30 mm above the mat: the line ends 15 mm past M, still 15 mm above the mat.
  const tb::surfaces::ProbeRecord air = p.At({0.12, 0.2, kMatTop + 0.030}, {0, 0, 1});
  REQUIRE(air.outcome == tb::surfaces::ProbeOutcome::kNoContact);
  REQUIRE(air.travelled == Approx(p.params.start_offset + p.params.overshoot).margin(0.002));
  // Outside the workspace (x = 0.7 m): unreachable, with a reason, and no motion towards it.
  const tb::surfaces::ProbeRecord far = p.At({0.7, 0.0, kMatTop}, {0, 0, 1});
  REQUIRE(far.outcome == tb::surfaces::ProbeOutcome::kUnreachable);
  REQUIRE(far.reason.find("workspace") != std::string::npos);
  // A mono on the mat under the box: the descent to the start point meets the box top first. The probe is
  // recorded as unreachable (the transfer was stopped), never as "no contact".
  const tb::surfaces::ProbeRecord under = p.At({0.0, 0.0, kMatTop}, {0, 0, 1});
  REQUIRE(under.outcome == tb::surfaces::ProbeOutcome::kUnreachable);
  REQUIRE(under.reason.find("transfer") != std::string::npos);
  // And the box was not shoved: it is still where the scene put it (within 3 mm).
  const int b = p.rig.world().RequireId(mjOBJ_BODY, "white_box");
  REQUIRE(std::hypot(p.rig.world().data()->xpos[3 * static_cast<std::ptrdiff_t>(b)],
                     p.rig.world().data()->xpos[3 * static_cast<std::ptrdiff_t>(b) + 1]) < 0.003);
}

TEST_CASE("ProbeOrder and ProbePose", "[surfaces]") {
  // Points on a line; clearance peaks at index 2: seed there, then the farthest, then the rest.
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(5);
  for (int i = 0; i < 5; ++i) pts.emplace_back(0.01 * i, 0, 0);
  const std::vector<int> order = tb::surfaces::ProbeOrder(pts, {1, 2, 3, 2, 1});
  REQUIRE(order.size() == 5);
  REQUIRE(order[0] == 2);
  REQUIRE(((order[1] == 1 && order[2] == 3) || (order[1] == 3 && order[2] == 1)));
  const Eigen::Isometry3d X_ET = Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.065));
  for (const Eigen::Vector3d& n :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0.3, -0.5, 0.8)}) {
    const Eigen::Isometry3d X_WE = tb::surfaces::ProbePose({0.1, 0.2, 0.3}, n, X_ET);
    const Eigen::Isometry3d X_WT = X_WE * X_ET;
    REQUIRE((X_WT.translation() - Eigen::Vector3d(0.1, 0.2, 0.3)).norm() < 1e-12);
    REQUIRE(X_WT.linear().col(2).dot(-n.normalized()) == Approx(1.0));
    REQUIRE(X_WT.linear().determinant() == Approx(1.0));
    if (std::abs(n.normalized().z()) < 0.99) REQUIRE(std::abs(X_WT.linear().col(1).z()) < 1e-12);
  }
}

TEST_CASE("White box on a black mat: the paper's verification outcome", "[surfaces][sim][gl]") {
  tb::SurfaceRunOptions o;
  o.scene = "white_box_mat";
  const tb::SurfaceRun run = tb::RunSurfaceVerification(o);
  // Vision predicts the top, the front side and a false surface behind the box (plus the mat and table).
  int top = -1, side = -1, fals = -1;
  for (const auto& s : run.before.surfaces) {
    const std::string name = run.SurfaceName(s.id);
    if (name == "white_box_shell/+z") top = s.id;
    if (name == "white_box_shell/-y") side = s.id;
    if (name == "false") fals = s.id;
  }
  REQUIRE(top >= 0);
  REQUIRE(side >= 0);
  REQUIRE(fals >= 0);
  for (const auto& v : run.verification.surfaces) {
    int contacts = 0, none = 0;
    for (int i : v.probes) {
      contacts += run.verification.probes[static_cast<size_t>(i)].outcome == tb::surfaces::ProbeOutcome::kContact;
      none += run.verification.probes[static_cast<size_t>(i)].outcome == tb::surfaces::ProbeOutcome::kNoContact;
    }
    if (v.surface == top) {
      // The paper: probed 3 times, 3 contacts, validated.
      REQUIRE(v.verdict == tb::surfaces::SurfaceVerdict::kValidated);
      REQUIRE(v.probes.size() == 3);
      REQUIRE(contacts == 3);
    }
    if (v.surface == fals) {
      // The paper: passed through without contact, rejected (the whole group).
      REQUIRE(v.verdict == tb::surfaces::SurfaceVerdict::kRejected);
      REQUIRE(none == 1);
      REQUIRE(contacts == 0);
      REQUIRE(run.accepted[static_cast<size_t>(fals)] == 0);
    }
  }
  // Every contact lies on the real surface under the mono (the truth), within 3 mm.
  for (const auto& n : run.normals) REQUIRE(n.contact_offset_mm < 3.0);
  REQUIRE(run.after.precision == 1.0);
  REQUIRE(run.before.precision < 1.0);
}

TEST_CASE("testbed verify: an unknown scene or bad parameter is named, and nothing is written", "[surfaces]") {
  const std::string out = (tb::testing::ScratchRoot() / "test_verify_bad_input").string();
  std::filesystem::remove_all(out);
  tb::VerifyOptions o;
  o.scenes = {"white_box_mat", "no_such_scene"};
  o.out_dir = out;
  try {
    tb::RunVerify(o);
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    REQUIRE(std::string(e.what()).find("no_such_scene") != std::string::npos);
  }
  o.scenes = {"white_box_mat"};
  o.run.probe_params.overshoot = -1;
  REQUIRE_THROWS_WITH(tb::RunVerify(o), Catch::Contains("ProbeParams.overshoot"));
  REQUIRE_FALSE(std::filesystem::exists(out));
}

TEST_CASE("testbed verify --db: the rows in the results store are the report's runs, surfaces and probes",
          "[surfaces][sim][gl]") {
  const std::filesystem::path dir = tb::testing::ScratchRoot() / "test_verify_db";
  std::filesystem::remove_all(dir);
  tb::VerifyOptions o;
  o.scenes = {"white_box_mat"};
  o.out_dir = (dir / "out").string();
  o.db = (dir / "results.sqlite").string();
  o.overlays = false;
  REQUIRE(tb::RunVerify(o) == 0);
  nlohmann::json doc;
  {
    std::ifstream in(dir / "out" / "verify.json");
    REQUIRE(in.good());
    in >> doc;
  }
  REQUIRE(doc["runs"].size() == 1);
  const nlohmann::json& jr = doc["runs"][0];
  const tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(o.db);
  const std::vector<tb::VerifyRunRow> runs = store.VerifyRuns();
  REQUIRE(runs.size() == 1);
  const tb::VerifyRunRow& run = runs[0];
  // What produced the rows.
  CHECK(run.scene == "white_box_mat");
  CHECK_FALSE(run.seed.has_value());  // as modelled
  CHECK_FALSE(run.held_out);
  CHECK(run.code_version == tb::CodeVersion());
  CHECK(run.fingertips == "microjoystick");
  CHECK(run.agree_tolerance == o.run.probe_params.agree_tolerance);
  // The whole rule: the stored JSON is the report's, and its fields are the parameters the run used.
  CHECK(run.probe_params == tb::VerifyRuleJson(o.run));
  const nlohmann::json rule = nlohmann::json::parse(run.probe_params);
  CHECK(rule == doc["probe_params"]);
  CHECK(rule["min_friction"].get<double>() == o.run.probe_params.min_friction);
  CHECK(rule["first_no_contact_rejects"].get<bool>() == o.run.probe_params.first_no_contact_rejects);
  CHECK(rule["plan_probes"].get<bool>());
  CHECK(rule["tool"].size() == 5);  // planned: the probe gripper's boxes
  {
    std::ifstream in(dir / "out" / "verify.md");
    std::stringstream md;
    md << in.rdbuf();
    CHECK(md.str().find("\"min_friction\": " + nlohmann::json(o.run.probe_params.min_friction).dump()) !=
          std::string::npos);
  }
  CHECK(std::filesystem::path(run.scene_path).filename() == "white_box_mat.xml");
  // The run's counts are the report's.
  CHECK(run.predicted == jr["before_touch"]["predicted"].get<int>());
  CHECK(run.predicted_true == jr["before_touch"]["predicted_true"].get<int>());
  CHECK(run.accepted == jr["after_touch"]["predicted"].get<int>());
  CHECK(run.accepted_true == jr["after_touch"]["predicted_true"].get<int>());
  // Probes: one row per probe of the report, same order, outcome and contact point.
  const std::vector<tb::VerifyProbeRow> probes = store.VerifyProbes(run.id);
  REQUIRE(probes.size() == jr["probes"].size());
  REQUIRE(run.probes == static_cast<int>(probes.size()));
  int contacts = 0, none = 0, unreachable = 0;
  for (size_t i = 0; i < probes.size(); ++i) {
    const nlohmann::json& jp = jr["probes"][i];
    CHECK(probes[i].probe_index == static_cast<int>(i));
    CHECK(probes[i].outcome == jp["outcome"].get<std::string>());
    CHECK(probes[i].surface == jp["surface"].get<int>());
    CHECK(probes[i].mono == jp["mono"].get<int>());
    CHECK(probes[i].travelled == Approx(jp["travelled_m"].get<double>()).margin(1e-12));
    contacts += probes[i].outcome == "contact";
    none += probes[i].outcome == "no_contact";
    unreachable += probes[i].outcome == "unreachable";
    if (probes[i].outcome == "contact") {
      CHECK(probes[i].cx == Approx(jp["contact"][0].get<double>()).margin(1e-12));
      CHECK(probes[i].cz == Approx(jp["contact"][2].get<double>()).margin(1e-12));
    } else {
      CHECK(std::isnan(probes[i].cx));
    }
  }
  CHECK(run.contacts == contacts);
  CHECK(run.no_contacts == none);
  CHECK(run.unreachable == unreachable);
  // Surfaces: one row per predicted surface with the report's verdict; checked against the scene's truth.
  const std::vector<tb::VerifySurfaceRow> surfs = store.VerifySurfaces(run.id);
  REQUIRE(surfs.size() == jr["surfaces"].size());
  bool saw_top = false, saw_false = false;
  for (size_t i = 0; i < surfs.size(); ++i) {
    const tb::VerifySurfaceRow& s = surfs[i];
    const nlohmann::json& js = jr["surfaces"][i];
    CHECK(s.surface == js["id"].get<int>());
    CHECK(s.verdict == js["verdict"].get<std::string>());
    CHECK(s.matches == js["matches"].get<std::string>());
    CHECK(s.is_true == js["true"].get<bool>());
    CHECK(s.tactile_normal_source == js["tactile_normal_source"].get<std::string>());
    int sc = 0;
    for (const tb::VerifyProbeRow& p : probes) sc += p.surface == s.surface && p.outcome == "contact";
    CHECK(s.contacts == sc);
    if (s.matches == "white_box_shell/+z") {
      // The box top is horizontal in the scene as modelled: its tactile normal is world +z, and the
      // stored error is the angle to it. Its 3 contacts lie within a few mm of one line, too narrow a
      // spread for their plane (docs/haptics_surfaces.md), so the normal is the P vector's.
      saw_top = true;
      CHECK(s.verdict == "validated");
      CHECK(s.tactile_normal_source == "p_vector");
      const double deg = std::acos(std::min(1.0, std::abs(s.tnz))) * 180 / M_PI;
      CHECK(deg < 2.0);
      CHECK(s.tactile_normal_deg == Approx(deg).margin(0.5));
    }
    if (s.matches == "false") {
      saw_false = true;
      CHECK_FALSE(s.accepted);
    }
  }
  CHECK(saw_top);
  CHECK(saw_false);
  // A second invocation under another rule (--min-friction 0 --first-no-contact-rejects --no-plan, no
  // probing, to keep it short) adds its run with that rule; the first run's is unchanged.
  tb::VerifyOptions o2 = o;
  o2.out_dir = (dir / "out2").string();
  o2.run.probe_params.min_friction = 0;
  o2.run.probe_params.first_no_contact_rejects = true;
  o2.run.plan_probes = false;
  o2.run.probe = false;
  REQUIRE(tb::RunVerify(o2) == 0);
  const std::vector<tb::VerifyRunRow> both = tb::ResultsStore::OpenReadOnly(o.db).VerifyRuns();
  REQUIRE(both.size() == 2);
  CHECK(both[0].probe_params == run.probe_params);
  const nlohmann::json rule2 = nlohmann::json::parse(both[1].probe_params);
  CHECK(rule2["min_friction"].get<double>() == 0);
  CHECK(rule2["first_no_contact_rejects"].get<bool>());
  CHECK_FALSE(rule2["plan_probes"].get<bool>());
  CHECK_FALSE(rule2["probe"].get<bool>());
  CHECK(rule2["tool"].empty());
  CHECK(both[1].probes == 0);
}

TEST_CASE("VerifyRuleJson: every ProbeParams field and the run options that change the outcome", "[surfaces]") {
  tb::SurfaceRunOptions o;
  tb::surfaces::ProbeParams& p = o.probe_params;
  // Every field off its default (X_ET and tool are the probe gripper's: EffectiveProbeParams).
  p.start_offset = 0.031;
  p.overshoot = 0.017;
  p.approach_speed = 0.0045;
  p.transfer_speed = 0.12;
  p.clearance = 0.085;
  p.touch_threshold_n = 1.3;
  p.max_wrist_force_n = 7.5;
  p.max_transfer_force_n = 2.5;
  p.safe_height = 0.36;
  p.hold_s = 0.25;
  p.tip = 1;
  p.probes_per_surface = 4;
  p.max_candidates = 9;
  p.min_probe_spacing = 0.021;
  p.agree_tolerance = 0.012;
  p.first_no_contact_rejects = true;
  p.min_friction = 0;
  p.plan_margin = 0.006;
  p.plan_min_points = 3;
  p.max_tilt_deg = 15;
  o.max_surfaces = 5;
  o.plan_with_monos = false;
  o.zero_calibration = false;
  o.calibration_point = Eigen::Vector3d(0.31, -0.24, 0.001);
  o.settle_time = 0.4;
  const tb::surfaces::ProbeParams used = tb::EffectiveProbeParams(o);
  const nlohmann::json j = nlohmann::json::parse(tb::VerifyRuleJson(o));
  // Exactly these keys: the 22 fields of ProbeParams, then the run options.
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  std::vector<std::string> want = {"start_offset",
                                   "overshoot",
                                   "approach_speed",
                                   "transfer_speed",
                                   "clearance",
                                   "touch_threshold_n",
                                   "max_wrist_force_n",
                                   "max_transfer_force_n",
                                   "safe_height",
                                   "hold_s",
                                   "tip",
                                   "X_ET",
                                   "probes_per_surface",
                                   "max_candidates",
                                   "min_probe_spacing",
                                   "agree_tolerance",
                                   "first_no_contact_rejects",
                                   "min_friction",
                                   "tool",
                                   "plan_margin",
                                   "plan_min_points",
                                   "max_tilt_deg",
                                   "probe",
                                   "max_surfaces",
                                   "plan_probes",
                                   "plan_with_monos",
                                   "zero_calibration",
                                   "calibration_point",
                                   "settle_time"};
  std::sort(want.begin(), want.end());
  CHECK(keys == want);  // nlohmann::json iterates in key order
  CHECK(j["start_offset"].get<double>() == p.start_offset);
  CHECK(j["overshoot"].get<double>() == p.overshoot);
  CHECK(j["approach_speed"].get<double>() == p.approach_speed);
  CHECK(j["transfer_speed"].get<double>() == p.transfer_speed);
  CHECK(j["clearance"].get<double>() == p.clearance);
  CHECK(j["touch_threshold_n"].get<double>() == p.touch_threshold_n);
  CHECK(j["max_wrist_force_n"].get<double>() == p.max_wrist_force_n);
  CHECK(j["max_transfer_force_n"].get<double>() == p.max_transfer_force_n);
  CHECK(j["safe_height"].get<double>() == p.safe_height);
  CHECK(j["hold_s"].get<double>() == p.hold_s);
  CHECK(j["tip"].get<int>() == p.tip);
  for (int r = 0; r < 3; ++r) {
    CHECK(j["X_ET"]["translation"][r].get<double>() == used.X_ET.translation()[r]);
    for (int c = 0; c < 3; ++c) CHECK(j["X_ET"]["rotation"][r][c].get<double>() == used.X_ET.linear()(r, c));
  }
  CHECK(used.X_ET.translation().z() > 0);  // the probe cap, not the default identity
  CHECK(j["probes_per_surface"].get<int>() == p.probes_per_surface);
  CHECK(j["max_candidates"].get<int>() == p.max_candidates);
  CHECK(j["min_probe_spacing"].get<double>() == p.min_probe_spacing);
  CHECK(j["agree_tolerance"].get<double>() == p.agree_tolerance);
  CHECK(j["first_no_contact_rejects"].get<bool>() == true);
  CHECK(j["min_friction"].get<double>() == 0);
  REQUIRE(j["tool"].size() == used.tool.size());
  REQUIRE_FALSE(used.tool.empty());
  for (size_t i = 0; i < used.tool.size(); ++i) {
    const nlohmann::json& b = j["tool"][i];
    CHECK(b["name"].get<std::string>() == used.tool[i].name);
    CHECK(b["sensor"].get<bool>() == used.tool[i].sensor);
    for (int k = 0; k < 3; ++k) {
      CHECK(b["centre"][k].get<double>() == used.tool[i].centre[k]);
      CHECK(b["half"][k].get<double>() == used.tool[i].half[k]);
    }
  }
  CHECK(j["plan_margin"].get<double>() == p.plan_margin);
  CHECK(j["plan_min_points"].get<int>() == p.plan_min_points);
  CHECK(j["max_tilt_deg"].get<double>() == p.max_tilt_deg);
  CHECK(j["probe"].get<bool>());
  CHECK(j["max_surfaces"].get<int>() == 5);
  CHECK(j["plan_probes"].get<bool>());
  CHECK_FALSE(j["plan_with_monos"].get<bool>());
  CHECK_FALSE(j["zero_calibration"].get<bool>());
  for (int k = 0; k < 3; ++k) CHECK(j["calibration_point"][k].get<double>() == o.calibration_point[k]);
  CHECK(j["settle_time"].get<double>() == o.settle_time);
  // --no-plan: no tool to check, recorded as such.
  o.plan_probes = false;
  const nlohmann::json unplanned = nlohmann::json::parse(tb::VerifyRuleJson(o));
  CHECK_FALSE(unplanned["plan_probes"].get<bool>());
  CHECK(unplanned["tool"].empty());
  // The same options give the same text.
  CHECK(tb::VerifyRuleJson(o) == tb::VerifyRuleJson(o));
}

TEST_CASE(
    "Probe planning: straight approaches first, tilts within max_tilt, seen points in the tool's path and the "
    "table block an approach, the surface's own points do not",
    "[surfaces]") {
  namespace s = tb::surfaces;
  s::ProbeParams p;
  p.X_ET.translation() = Eigen::Vector3d(0, 0, 0.065);
  auto box = [](const char* name, const Eigen::Vector3d& c, const Eigen::Vector3d& h, bool sensor) {
    s::ToolBox b;
    b.name = name;
    b.centre = c;
    b.half = h;
    b.sensor = sensor;
    return b;
  };
  // models/gripper/gripper_probe.xml with the jaws 30 mm open.
  p.tool = {box("palm", {0, 0, -0.065}, {0.03, 0.075, 0.02}, false),
            box("left finger", {0, 0.024, -0.015}, {0.01, 0.009, 0.03}, false),
            box("right finger", {0, -0.024, -0.015}, {0.01, 0.009, 0.03}, false),
            box("probe stalk", {0, 0, 0.007}, {0.004, 0.004, 0.052}, true),
            box("probe cap", {0, 0, 0.062}, {0.01, 0.01, 0.003}, true)};
  const Eigen::Vector3d n(0, -1, 0);  // a vertical face looking at −y
  const std::vector<s::Approach> cands = s::CandidateApproaches(n, p);
  REQUIRE(cands.size() == 2 + 2 * 8 * 2);
  REQUIRE(cands[0].direction.dot(-n) == Approx(1.0));
  REQUIRE(cands[0].roll == 0);
  REQUIRE(cands[1].direction.dot(-n) == Approx(1.0));
  REQUIRE(cands[1].roll == Approx(M_PI / 2));
  for (size_t i = 0; i < cands.size(); ++i) {
    const double deg = std::acos(std::min(1.0, cands[i].direction.dot(-n))) * 180 / M_PI;
    REQUIRE(deg == Approx(cands[i].tilt_deg).margin(1e-6));
    REQUIRE(deg <= p.max_tilt_deg + 1e-9);
    REQUIRE(cands[i].direction.norm() == Approx(1.0));
    // Within a tilt level, the approaches that come more from above (tip moving down) come first.
    if (i > 2 && cands[i].tilt_deg == cands[i - 1].tilt_deg)
      REQUIRE(cands[i].direction.z() >= cands[i - 1].direction.z() - 1e-9);
  }
  tb::haptics::VisualMono m;
  m.M = Eigen::Vector3d(0, 0, 0.06);
  m.n = n;
  s::ProbeScene scene;
  REQUIRE(s::ApproachClear(m, cands[0], scene, p));
  // The table: straight on, the palm (±30 mm + margin, vertical) of a probe 20 mm above the table hits it.
  scene.floor_z = 0;
  REQUIRE(s::ApproachClear(m, cands[0], scene, p));
  tb::haptics::VisualMono low = m;
  low.M.z() = 0.02;
  std::string why;
  REQUIRE_FALSE(s::ApproachClear(low, cands[0], scene, p, &why));
  REQUIRE(why.find("support plane") != std::string::npos);
  // Two seen points 60 and 65 mm in front of M, on the approach line: the stalk passes there.
  scene.points = {m.M + 0.060 * n, m.M + 0.065 * n};
  REQUIRE_FALSE(s::ApproachClear(m, cands[0], scene, p, &why));
  REQUIRE(why.find("seen points") != std::string::npos);
  REQUIRE_FALSE(s::ApproachClear(m, cands[1], scene, p));  // turning the tool does not move the stalk
  int clear_tilted = 0;
  for (const s::Approach& a : cands)
    if (s::ApproachClear(m, a, scene, p)) {
      REQUIRE(a.tilt_deg > 0);
      ++clear_tilted;
    }
  REQUIRE(clear_tilted > 0);
  // One point does not block (plan_min_points = 2), unless asked to.
  scene.points.pop_back();
  REQUIRE(s::ApproachClear(m, cands[0], scene, p));
  p.plan_min_points = 1;
  REQUIRE_FALSE(s::ApproachClear(m, cands[0], scene, p));
  // Points of the probed surface itself never block it.
  scene.point_surface = {3};
  REQUIRE(s::ApproachClear(m, cands[0], scene, p, nullptr, 3));
  REQUIRE_FALSE(s::ApproachClear(m, cands[0], scene, p, nullptr, 4));
}

TEST_CASE(
    "VerifySurfaces with a plan: a mono under the box is planned out without moving, one on the open mat is "
    "probed",
    "[surfaces][sim]") {
  Probe p;
  p.params.tool = {[] {
    tb::surfaces::ToolBox b;  // the probe stalk and cap as one box
    b.name = "probe";
    b.centre = Eigen::Vector3d(0, 0, 0.01);
    b.half = Eigen::Vector3d(0.01, 0.01, 0.055);
    b.sensor = true;
    return b;
  }()};
  // What vision would have seen of the box top (80 mm high on the 2 mm mat, 150 x 100 mm, centred at the
  // origin): a grid of points within 40 mm of its centre, inside it whatever its turn.
  tb::surfaces::ProbeScene scene;
  scene.floor_z = 0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) scene.points.emplace_back(0.01 * i, 0.01 * j, kMatTop + 0.08);
  tb::surfaces::SurfaceToProbe under, open;
  under.id = 0;
  under.mono_ids = {0};
  under.monos.resize(1);
  under.monos[0].M = Eigen::Vector3d(0, 0, kMatTop);
  under.monos[0].n = Eigen::Vector3d::UnitZ();
  open.id = 1;
  open.mono_ids = {1};
  open.monos.resize(1);
  open.monos[0].M = Eigen::Vector3d(0.12, 0.2, kMatTop + 0.005);
  open.monos[0].n = Eigen::Vector3d::UnitZ();
  const int b = p.rig.world().RequireId(mjOBJ_BODY, "white_box");
  const Eigen::Vector2d box0(p.rig.world().data()->xpos[3 * static_cast<std::ptrdiff_t>(b)],
                             p.rig.world().data()->xpos[3 * static_cast<std::ptrdiff_t>(b) + 1]);
  const tb::surfaces::VerificationResult r =
      tb::surfaces::VerifySurfaces(p.rig.robot(), p.readout, p.tip, {under, open}, p.params, &scene);
  REQUIRE(r.surfaces.size() == 2);
  // Under the box: every approach (straight or tilted by up to 20 deg) passes through the box top.
  CHECK(r.surfaces[0].probes.empty());
  CHECK(r.surfaces[0].planned_out == 1);
  CHECK(r.surfaces[0].verdict == tb::surfaces::SurfaceVerdict::kUnverified);
  // The open mat: probed straight down and found where the mat is.
  REQUIRE(r.surfaces[1].probes.size() == 1);
  const tb::surfaces::ProbeRecord& q = r.probes[static_cast<size_t>(r.surfaces[1].probes[0])];
  REQUIRE(q.outcome == tb::surfaces::ProbeOutcome::kContact);
  CHECK(q.approach.tilt_deg == 0);
  CHECK(std::abs(q.ms.tactile->X.z() - kMatTop) < 0.002);
  CHECK(r.surfaces[1].verdict == tb::surfaces::SurfaceVerdict::kValidated);
  // Nothing moved the box.
  const Eigen::Vector2d box1(p.rig.world().data()->xpos[3 * static_cast<std::ptrdiff_t>(b)],
                             p.rig.world().data()->xpos[3 * static_cast<std::ptrdiff_t>(b) + 1]);
  CHECK((box1 - box0).norm() < 0.001);
}

TEST_CASE(
    "VerifySurfaces min_friction: a no-contact after straight-down contacts rejects, with the rule off it is "
    "one vote",
    "[surfaces][sim]") {
  // One predicted surface on the open mat (the plane z = 2 mm): a mono 5 mm above it (a contact within the
  // 10 mm agreement tolerance), one 30 mm above it (the line ends 15 mm above the mat: no contact), and a
  // third 5 mm above it. Every probe goes straight down, which cannot slide anything resting on the mat.
  tb::surfaces::SurfaceToProbe s;
  s.id = 0;
  s.mono_ids = {0, 1, 2};
  s.monos.resize(3);
  s.monos[0].M = Eigen::Vector3d(0.12, 0.20, kMatTop + 0.005);
  s.monos[1].M = Eigen::Vector3d(0.08, 0.18, kMatTop + 0.030);
  s.monos[2].M = Eigen::Vector3d(0.10, 0.23, kMatTop + 0.005);
  for (auto& m : s.monos) m.n = Eigen::Vector3d::UnitZ();
  auto outcomes = [](const tb::surfaces::VerificationResult& r) {
    std::string o;
    for (int i : r.surfaces[0].probes)
      o += tb::surfaces::ToString(r.probes[static_cast<size_t>(i)].outcome) + std::string(" ");
    return o;
  };
  {
    Probe p;  // the default rule: min_friction 0.3
    REQUIRE(p.params.min_friction > 0);
    const tb::surfaces::VerificationResult r =
        tb::surfaces::VerifySurfaces(p.rig.robot(), p.readout, p.tip, {s}, p.params);
    CHECK(outcomes(r) == "contact no_contact ");
    CHECK(r.surfaces[0].verdict == tb::surfaces::SurfaceVerdict::kRejected);
  }
  {
    Probe p;  // off: the no-contact is one vote against, two confirming contacts outvote it
    p.params.min_friction = 0;
    const tb::surfaces::VerificationResult r =
        tb::surfaces::VerifySurfaces(p.rig.robot(), p.readout, p.tip, {s}, p.params);
    CHECK(outcomes(r) == "contact no_contact contact ");
    CHECK(r.surfaces[0].verdict == tb::surfaces::SurfaceVerdict::kValidated);
  }
}
