// Scenario YAML: defaults, every field, resolved write-back round trip, hash, and the error messages.
#include "campaign/campaign_spec.h"

#include <catch2/catch.hpp>

#include "tests/test_scratch.h"

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A scratch directory with an (empty) scene file in it; the loader only checks the file exists.
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = tb::testing::ScratchRoot() / "scenario_yaml";
    fs::remove_all(dir);
    fs::create_directories(dir / "models");
    std::ofstream(dir / "models" / "table.xml") << "<mujoco/>\n";
  }
  std::string scene() const { return (dir / "models" / "table.xml").string(); }
};

void RequireSame(const tb::Scenario& a, const tb::Scenario& b, double angle_tol = 0.0) {
  CHECK(a.name == b.name);
  CHECK(a.source_path == b.source_path);
  CHECK(a.scene == b.scene);
  CHECK(a.seed == b.seed);
  CHECK(a.layouts == b.layouts);
  CHECK(a.settle_time == b.settle_time);
  CHECK(a.timestep == b.timestep);
  CHECK(a.fingertips == b.fingertips);
  CHECK(a.camera_calibration == b.camera_calibration);
  REQUIRE(a.randomise.size() == b.randomise.size());
  for (size_t i = 0; i < a.randomise.size(); ++i) {
    const auto &x = a.randomise[i], &y = b.randomise[i];
    CHECK(x.body == y.body);
    CHECK(x.xy == y.xy);
    if (angle_tol == 0.0)
      CHECK(x.yaw == y.yaw);
    else
      CHECK(std::abs(x.yaw - y.yaw) <= angle_tol * std::max(1.0, std::abs(y.yaw)));
    CHECK(x.colour == y.colour);
    CHECK(x.colour_lo == y.colour_lo);
    CHECK(x.colour_hi == y.colour_hi);
  }
  REQUIRE(a.grasps.size() == b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    const auto &x = a.grasps[i], &y = b.grasps[i];
    CHECK(x.name == y.name);
    CHECK(x.type == y.type);
    CHECK(x.frame == y.frame);
    CHECK(x.position == y.position);
    CHECK(x.approach == y.approach);
    CHECK(x.closing == y.closing);
    CHECK(x.opening == y.opening);
    CHECK(x.mode == y.mode);
    CHECK(x.target == y.target);
  }
  REQUIRE(a.generator.has_value() == b.generator.has_value());
  if (a.generator) {
    CHECK(a.generator->name == b.generator->name);
    CHECK(a.generator->params == b.generator->params);
  }
  const auto &e = a.execution, &f = b.execution;
  CHECK(e.pregrasp_distance == f.pregrasp_distance);
  CHECK(e.transfer_speed == f.transfer_speed);
  CHECK(e.approach_speed == f.approach_speed);
  CHECK(e.approach_max_force == f.approach_max_force);
  CHECK(e.approach_max_touch == f.approach_max_touch);
  CHECK(e.grip_force == f.grip_force);
  CHECK(e.close_speed == f.close_speed);
  CHECK(e.lift_height == f.lift_height);
  CHECK(e.lift_speed == f.lift_speed);
  CHECK(e.hold_time == f.hold_time);
  CHECK(e.shake == f.shake);
  CHECK(e.shake_amplitude == f.shake_amplitude);
  CHECK(e.shake_cycles == f.shake_cycles);
  CHECK(e.shake_speed == f.shake_speed);
  CHECK(a.success.min_lift == b.success.min_lift);
  CHECK(a.success.max_slip == b.success.max_slip);
  CHECK(e.transfer_height == f.transfer_height);
  CHECK(e.hold_touch == f.hold_touch);
  CHECK(e.side_touch == f.side_touch);
  CHECK(e.empty_width == f.empty_width);
  CHECK(e.max_pinch_width == f.max_pinch_width);
  CHECK(e.drop_width_delta == f.drop_width_delta);
  CHECK(a.camera.width == b.camera.width);
  CHECK(a.camera.height == b.camera.height);
  const tb::ImageRealism &q = a.camera.realism, &w = b.camera.realism;
  CHECK(q.enabled == w.enabled);
  CHECK(q.shadows == w.shadows);
  CHECK(q.msaa_samples == w.msaa_samples);
  CHECK(q.gain_jitter == w.gain_jitter);
  CHECK(q.gamma_jitter == w.gamma_jitter);
  CHECK(q.psf_sigma_px == w.psf_sigma_px);
  CHECK(q.full_well_e == w.full_well_e);
  CHECK(q.read_noise_dn == w.read_noise_dn);
  CHECK(q.seed == w.seed);
}

const char* kFull = R"(
name: full test
scene: models/../models/./table.xml
seed: 18446744073709551615
layouts: 7
settle_time: 0.25
timestep: 0.001
randomise:
  cup:
    xy: [0.05, 0.03]
    yaw_deg: 30
    colour: true
    colour_range: [0.2, 0.8]
  box:
    xy: [0.01, 0]
grasps:
  - name: top_pinch
    type: pinch
    frame: cup
    position: [0, 0, 0.04]
    approach: [0, 0, -1]
    closing: [1, 0, 0]
    opening: 0.06
  - name: side
    type: wide
    position: [0.5, -0.1, 0.08]
    approach: [1, 0, 0]
    closing: [0, 1, 0.1]
    opening: 0.02
    mode: open
    target: box
generator:
  name: ega
  params:
    max_hypotheses: 40
    mode: fast
execution:
  pregrasp_distance: 0.12
  transfer_speed: 0.2
  approach_speed: 0.04
  approach_max_force: 5
  approach_max_touch: 0.25
  grip_force: 15
  close_speed: 0.03
  lift_height: 0.2
  lift_speed: 0.08
  hold_time: 1.5
  shake: true
  shake_amplitude: 0.02
  shake_cycles: 3
  shake_speed: 0.25
success:
  min_lift: 0.12
  max_slip: 0.015
verdict:
  empty_width: 0.003
  max_pinch_width: 0.05
  drop_width_delta: 0.005
camera:
  width: 1280
  height: 960
  realism:
    read_noise_dn: 2.5
    shadows: false
    seed: 9
)";

std::string ErrorOf(const std::string& yaml, const std::string& base) {
  try {
    tb::ParseScenario(yaml, "my.yaml", base);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  FAIL("expected ParseScenario to throw for:\n" << yaml);
  return "";
}

}  // namespace

TEST_CASE("minimal scenario gets every default", "[campaign][scenario]") {
  const Scratch s;
  const tb::Scenario sc = tb::ParseScenario(
      "scene: models/table.xml\ngrasps:\n  - {name: g, position: [0.4, 0, 0.1]}\n", "dir/minimal.yaml", s.dir.string());
  const tb::Scenario def;
  CHECK(sc.name == "minimal");  // file stem
  CHECK(sc.source_path == "dir/minimal.yaml");
  CHECK(sc.scene == s.scene());
  CHECK(fs::path(sc.scene).is_absolute());
  CHECK(sc.seed == def.seed);
  CHECK(sc.layouts == def.layouts);
  CHECK(sc.settle_time == def.settle_time);
  CHECK(sc.timestep == def.timestep);
  CHECK(sc.randomise.empty());
  CHECK_FALSE(sc.generator.has_value());
  REQUIRE(sc.grasps.size() == 1);
  const tb::ScriptedGrasp gdef;
  CHECK(sc.grasps[0].type == gdef.type);
  CHECK(sc.grasps[0].frame == "world");
  CHECK(sc.grasps[0].position == Eigen::Vector3d(0.4, 0, 0.1));
  CHECK(sc.grasps[0].approach == gdef.approach);
  CHECK(sc.grasps[0].closing == gdef.closing);
  CHECK(sc.grasps[0].opening == gdef.opening);
  CHECK(sc.grasps[0].mode == "close");
  CHECK(sc.grasps[0].target == "");
  CHECK(sc.execution.grip_force == tb::ExecutionParams{}.grip_force);
  CHECK(sc.success.min_lift == tb::SuccessCriteria{}.min_lift);
  CHECK(sc.execution.empty_width == tb::ExecutionParams{}.empty_width);
  CHECK(sc.camera.width == 640);
  CHECK(sc.camera.height == 480);
  CHECK_FALSE(sc.camera.realism.enabled);                                    // off unless asked for
  CHECK(tb::ResolvedScenarioYaml(sc).find("realism") == std::string::npos);  // old hashes are kept
  CHECK(sc.total_trials() == def.layouts);
}

TEST_CASE("full scenario reads every field", "[campaign][scenario]") {
  const Scratch s;
  const tb::Scenario sc = tb::ParseScenario(kFull, "full.yaml", s.dir.string());
  CHECK(sc.name == "full test");
  CHECK(sc.scene == s.scene());  // "models/../models/./" normalised away
  CHECK(sc.seed == 18446744073709551615ULL);
  CHECK(sc.layouts == 7);
  CHECK(sc.settle_time == 0.25);
  CHECK(sc.timestep == 0.001);
  REQUIRE(sc.randomise.size() == 2);
  CHECK(sc.randomise[0].body == "cup");  // file order is kept
  CHECK(sc.randomise[0].xy == Eigen::Vector2d(0.05, 0.03));
  CHECK(sc.randomise[0].yaw == Approx(kPi / 6).epsilon(1e-15));
  CHECK(sc.randomise[0].colour);
  CHECK(sc.randomise[0].colour_lo == 0.2);
  CHECK(sc.randomise[0].colour_hi == 0.8);
  CHECK(sc.randomise[1].body == "box");
  CHECK(sc.randomise[1].yaw == 0.0);
  CHECK_FALSE(sc.randomise[1].colour);
  REQUIRE(sc.grasps.size() == 2);
  CHECK(sc.grasps[0].frame == "cup");
  CHECK(sc.grasps[0].target == "cup");  // defaults to the object frame
  CHECK(sc.grasps[0].closing == Eigen::Vector3d(1, 0, 0));
  CHECK(sc.grasps[1].type == "wide");
  CHECK(sc.grasps[1].target == "box");
  CHECK(sc.grasps[1].opening == 0.02);
  CHECK(sc.grasps[0].mode == "close");
  CHECK(sc.grasps[1].mode == "open");
  REQUIRE(sc.generator.has_value());
  CHECK(sc.generator->name == "ega");
  CHECK(sc.generator->params.at("max_hypotheses") == "40");
  CHECK(sc.generator->params.at("mode") == "fast");
  CHECK(sc.execution.pregrasp_distance == 0.12);
  CHECK(sc.execution.shake);
  CHECK(sc.execution.shake_cycles == 3);
  CHECK(sc.execution.hold_time == 1.5);
  CHECK(sc.success.max_slip == 0.015);
  CHECK(sc.execution.max_pinch_width == 0.05);
  CHECK(sc.execution.drop_width_delta == 0.005);
  CHECK(sc.camera.width == 1280);
  CHECK(sc.camera.height == 960);
  // A realism map: the realistic preset with the given numbers replaced.
  const tb::ImageRealism preset = tb::ImageRealismPreset("realistic");
  CHECK(sc.camera.realism.enabled);
  CHECK(sc.camera.realism.read_noise_dn == 2.5);
  CHECK_FALSE(sc.camera.realism.shadows);
  CHECK(sc.camera.realism.seed == 9);
  CHECK(sc.camera.realism.psf_sigma_px == preset.psf_sigma_px);
  CHECK(sc.camera.realism.full_well_e == preset.full_well_e);
  CHECK(sc.camera.realism.gain_jitter == preset.gain_jitter);
  CHECK(sc.total_trials() == 14);
}

TEST_CASE("resolved YAML parses back to the same scenario", "[campaign][scenario]") {
  const Scratch s;
  SECTION("from a file: exact") {
    const tb::Scenario a = tb::ParseScenario(kFull, "full.yaml", s.dir.string());
    const std::string text = tb::ResolvedScenarioYaml(a);
    const tb::Scenario b = tb::ParseScenario(text, "full.yaml", "/nonexistent-dir");  // scene is absolute
    RequireSame(b, a);
    CHECK(tb::ResolvedScenarioYaml(b) == text);
    CHECK(tb::ScenarioHash(b) == tb::ScenarioHash(a));
  }
  SECTION("built in code, awkward values and strings") {
    tb::Scenario a;
    a.name = "quote \" back\\slash: #hash\ttab";
    a.source_path = "code";
    a.scene = s.scene();
    a.seed = 0;
    a.layouts = 3;
    a.settle_time = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
    a.randomise.push_back({"true", Eigen::Vector2d(1e-7, 1.0 / 3.0), 1.0, true, 0.0, 1.0});
    tb::ScriptedGrasp g;
    g.name = "null";
    g.type = "123";
    g.position = Eigen::Vector3d(-0.0, 2.5e-300, -1.0 / 7.0);
    g.approach = Eigen::Vector3d(0.1, 0.2, -0.97);
    g.mode = "open";
    a.grasps.push_back(g);
    a.generator = tb::GeneratorSpec{"", {{"key: with colon", "yes"}, {"empty", ""}}};
    a.generator->name = "scripted";
    a.execution.shake_cycles = 0;
    const std::string text = tb::ResolvedScenarioYaml(a);
    INFO(text);
    const tb::Scenario b = tb::ParseScenario(text, "code", "");
    RequireSame(b, a, 1e-12);                    // 1 rad went through degrees
    CHECK(tb::ResolvedScenarioYaml(b) == text);  // fixed point, so the hash is stable
  }
}

TEST_CASE("execution: hold_touch and side_touch are written only when set, so old hashes stay",
          "[campaign][scenario]") {
  const Scratch s;
  const std::string head = "scene: " + s.scene() + "\ngrasps: [{name: g, position: [0.4, 0, 0.1]}]\n";
  const tb::Scenario plain = tb::ParseScenario(head, "p.yaml", s.dir.string());
  const std::string text = tb::ResolvedScenarioYaml(plain);
  CHECK(text.find("hold_touch") == std::string::npos);
  CHECK(text.find("side_touch") == std::string::npos);
  CHECK_THAT(text, Contains("  shake_speed: 0.2\nsuccess:\n"));
  // Set to their defaults: the same scenario, the same text and hash.
  const tb::Scenario same =
      tb::ParseScenario(head + "execution: {hold_touch: 0.2, side_touch: 0.2}\n", "p.yaml", s.dir.string());
  CHECK(tb::ResolvedScenarioYaml(same) == text);
  const tb::Scenario set =
      tb::ParseScenario(head + "execution: {side_touch: 0.5, hold_touch: 0.25}\n", "p.yaml", s.dir.string());
  CHECK(set.execution.hold_touch == 0.25);
  CHECK(set.execution.side_touch == 0.5);
  const std::string set_text = tb::ResolvedScenarioYaml(set);
  CHECK_THAT(set_text, Contains("  shake_speed: 0.2\n  hold_touch: 0.25\n  side_touch: 0.5\nsuccess:\n"));
  RequireSame(set, tb::ParseScenario(set_text, "p.yaml", s.dir.string()));
  CHECK(tb::ScenarioHash(set) != tb::ScenarioHash(plain));
  CHECK_THROWS_WITH(tb::ParseScenario(head + "execution:\n  hold_touch: 0\n", "p.yaml", s.dir.string()),
                    Contains("p.yaml:4: execution.hold_touch: expected a number > 0, got 0"));
  CHECK_THROWS_WITH(tb::ParseScenario(head + "execution:\n  side_touch: -1\n", "p.yaml", s.dir.string()),
                    Contains("p.yaml:4: execution.side_touch: expected a number > 0, got -1"));
}

TEST_CASE("scenario hash is FNV-1a 64 of the resolved text", "[campaign][scenario]") {
  // Reference values of FNV-1a 64 (from the algorithm's published test vectors).
  CHECK(tb::Fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(tb::Fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(tb::Fnv1a64("foobar") == 0x85944171f73967e8ULL);

  const Scratch s;
  tb::Scenario a = tb::ParseScenario(kFull, "full.yaml", s.dir.string());
  const std::string h = tb::ScenarioHash(a);
  REQUIRE(h.size() == 16);
  CHECK(h.find_first_not_of("0123456789abcdef") == std::string::npos);
  char expect[17];
  std::snprintf(expect, sizeof(expect), "%016llx",
                static_cast<unsigned long long>(tb::Fnv1a64(tb::ResolvedScenarioYaml(a))));
  CHECK(h == expect);
  a.execution.grip_force += 1.0;
  CHECK(tb::ScenarioHash(a) != h);
}

TEST_CASE("LoadScenario resolves the scene against the file's directory", "[campaign][scenario]") {
  const Scratch s;
  fs::create_directories(s.dir / "scen");
  const fs::path file = s.dir / "scen" / "pick.yaml";
  std::ofstream(file) << "scene: ../models/table.xml\ngrasps:\n  - {name: g, position: [0, 0, 0]}\n";
  const tb::Scenario sc = tb::LoadScenario(file.string());
  CHECK(sc.source_path == file.string());
  CHECK(sc.scene == s.scene());
  CHECK(sc.name == "pick");

  CHECK_THROWS_WITH(tb::LoadScenario((s.dir / "nope.yaml").string()), Contains("nope.yaml") && Contains("cannot open"));
}

TEST_CASE("TB_MODELS_ROOT is the fallback for relative scene paths", "[campaign][scenario]") {
  const Scratch s;
  const std::string yaml = "scene: table.xml\ngrasps:\n  - {name: g, position: [0, 0, 0]}\n";
  ::unsetenv("TB_MODELS_ROOT");
  CHECK_THROWS_WITH(
      tb::ParseScenario(yaml, "x.yaml", s.dir.string()),
      Contains("x.yaml:1: scene: expected an existing MJCF file, got 'table.xml'") && Contains("TB_MODELS_ROOT"));
  ::setenv("TB_MODELS_ROOT", (s.dir / "models").c_str(), 1);
  const tb::Scenario sc = tb::ParseScenario(yaml, "x.yaml", s.dir.string());
  ::unsetenv("TB_MODELS_ROOT");
  CHECK(sc.scene == s.scene());
}

TEST_CASE("layouts: the former key name trials is read with a warning", "[campaign][scenario]") {
  const Scratch s;
  const std::string base = s.dir.string();
  const std::string head = "scene: models/table.xml\ngrasps:\n  - {name: g, position: [0, 0, 0]}\n";
  const tb::Scenario now = tb::ParseScenario(head + "layouts: 6\n", "cup.yaml", base);
  CHECK(now.layouts == 6);
  CHECK(now.total_trials() == 6);
  CHECK(now.warnings.empty());

  const tb::Scenario old = tb::ParseScenario(head + "trials: 6\n", "cup.yaml", base);
  CHECK(old.layouts == 6);
  REQUIRE(old.warnings.size() == 1);
  CHECK_THAT(old.warnings[0], Contains("cup.yaml:4: trials: deprecated") && Contains("write 'layouts: 6'"));
  // The same campaign whichever name was used: the resolved text (and so the hash) says layouts.
  CHECK(tb::ResolvedScenarioYaml(old) == tb::ResolvedScenarioYaml(now));
  CHECK(tb::ScenarioHash(old) == tb::ScenarioHash(now));
  CHECK_THAT(tb::ResolvedScenarioYaml(old), Contains("\nlayouts: 6\n"));
  CHECK(tb::ParseScenario(tb::ResolvedScenarioYaml(old), "resolved.yaml", base).warnings.empty());

  CHECK_THAT(ErrorOf(head + "layouts: 6\ntrials: 6\n", base),
             Contains("my.yaml:5: trials: give 'layouts' or its deprecated name 'trials', not both"));
  CHECK_THAT(ErrorOf(head + "trials: 0\n", base), Contains("my.yaml:4: trials: expected an integer >= 1, got 0"));
}

TEST_CASE("bad scenarios give file, line, path and what was expected", "[campaign][scenario]") {
  const Scratch s;
  const std::string base = s.dir.string();
  const std::string head = "scene: models/table.xml\n";
  const std::string one_grasp = "grasps:\n  - {name: g, position: [0, 0, 0]}\n";

  SECTION("unknown top-level key") {
    const std::string e = ErrorOf(head + one_grasp + "layuots: 5\n", base);
    CHECK_THAT(e, Contains("my.yaml:4: layuots: unknown key 'layuots' (did you mean 'layouts'?)"));
    CHECK_THAT(e, Contains("allowed keys: name, scene, seed, layouts"));
  }
  SECTION("camera size out of range") {
    const std::string e = ErrorOf(head + one_grasp + "camera:\n  width: 8\n", base);
    CHECK_THAT(e, Contains("my.yaml:5: camera.width: expected an image width in pixels in [32, 4096], got 8"));
  }
  SECTION("unknown nested key") {
    const std::string e = ErrorOf(head + one_grasp + "execution:\n  grip_forse: 3\n", base);
    CHECK_THAT(e, Contains("my.yaml:5: execution.grip_forse: unknown key 'grip_forse' (did you mean 'grip_force'?)"));
    CHECK_THAT(e, Contains("pregrasp_distance"));
  }
  SECTION("unknown key inside a grasp") {
    const std::string e =
        ErrorOf(head + "grasps:\n  - name: g\n    position: [0, 0, 0]\n    aproach: [0, 0, -1]\n", base);
    CHECK_THAT(e, Contains("my.yaml:5: grasps[0].aproach: unknown key 'aproach' (did you mean 'approach'?)"));
  }
  SECTION("duplicate key") {
    CHECK_THAT(ErrorOf(head + one_grasp + "seed: 1\nseed: 2\n", base), Contains("my.yaml:5: seed: duplicate key"));
  }
  SECTION("wrong scalar type") {
    CHECK_THAT(ErrorOf(head + one_grasp + "settle_time: soon\n", base),
               Contains("my.yaml:4: settle_time: expected a finite number, got 'soon'"));
    CHECK_THAT(ErrorOf(head + one_grasp + "layouts: 2.5\n", base),
               Contains("my.yaml:4: layouts: expected an integer, got '2.5'"));
    CHECK_THAT(ErrorOf(head + one_grasp + "seed: -3\n", base),
               Contains("my.yaml:4: seed: expected an unsigned 64-bit integer, got '-3'"));
    CHECK_THAT(ErrorOf(head + one_grasp + "execution:\n  shake: maybe\n", base),
               Contains("my.yaml:5: execution.shake: expected a boolean (true/false), got 'maybe'"));
    CHECK_THAT(ErrorOf(head + one_grasp + "name: [a, b]\n", base),
               Contains("my.yaml:4: name: expected a string, got a list of 2 items"));
    CHECK_THAT(ErrorOf(head + one_grasp + "execution: 3\n", base),
               Contains("my.yaml:4: execution: expected a map, got '3'"));
  }
  SECTION("vector of the wrong length") {
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0]}\n", base),
               Contains("my.yaml:3: grasps[0].position: expected a list of 3 numbers, got a list of 2 items"));
    CHECK_THAT(ErrorOf(head + one_grasp + "randomise:\n  cup: {xy: 0.1}\n", base),
               Contains("randomise.cup.xy: expected a list of 2 numbers, got '0.1'"));
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, x, 0]}\n", base),
               Contains("grasps[0].position[1]: expected a finite number, got 'x'"));
  }
  SECTION("missing required fields") {
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g}\n", base),
               Contains("my.yaml:3: grasps[0].position: expected a list of 3 numbers, got nothing"));
    CHECK_THAT(ErrorOf(one_grasp, base), Contains("my.yaml:1: scene: expected a string, got nothing"));
  }
  SECTION("out-of-range numbers") {
    CHECK_THAT(ErrorOf(head + one_grasp + "layouts: 0\n", base),
               Contains("my.yaml:4: layouts: expected an integer >= 1, got 0"));
    CHECK_THAT(ErrorOf(head + one_grasp + "settle_time: -0.1\n", base),
               Contains("settle_time: expected a number >= 0, got -0.1"));
    CHECK_THAT(ErrorOf(head + one_grasp + "execution:\n  grip_force: 0\n", base),
               Contains("my.yaml:5: execution.grip_force: expected a number > 0, got 0"));
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0, 0], opening: -0.01}\n", base),
               Contains("grasps[0].opening: expected a number > 0, got -0.01"));
    CHECK_THAT(ErrorOf(head + one_grasp + "randomise:\n  cup: {yaw_deg: 200}\n", base),
               Contains("randomise.cup.yaw_deg: expected a half-range in [0, 180] degrees, got 200"));
    CHECK_THAT(ErrorOf(head + one_grasp + "randomise:\n  cup: {colour_range: [0.8, 0.2]}\n", base),
               Contains("randomise.cup.colour_range: expected [lo, hi] with 0 <= lo <= hi <= 1"));
  }
  SECTION("grasp mode") {
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0, 0], mode: squeeze}\n", base),
               Contains("my.yaml:3: grasps[0].mode: expected 'close' or 'open', got 'squeeze'"));
  }
  SECTION("degenerate grasp directions") {
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0, 0], approach: [0, 0, 0]}\n", base),
               Contains("my.yaml:3: grasps[0].approach: expected a non-zero direction"));
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0, 0], closing: [0, 0, 0]}\n", base),
               Contains("grasps[0].closing: expected a non-zero direction"));
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0, 0], closing: [0, 0, 2]}\n", base),
               Contains("grasps[0].closing: expected a direction not parallel to approach"));
    CHECK_THAT(ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0, 0], closing: [0.05, 0, 1]}\n", base),
               Contains("not parallel to approach"));
  }
  SECTION("duplicate grasp names") {
    CHECK_THAT(
        ErrorOf(head + "grasps:\n  - {name: g, position: [0, 0, 0]}\n  - {name: g, position: [1, 0, 0]}\n", base),
        Contains("my.yaml:4: grasps[1].name: expected a unique grasp name, got 'g' a second time"));
  }
  SECTION("nothing to grasp") {
    CHECK_THAT(ErrorOf(head, base), Contains("grasps: expected at least one grasp (or a `generator`), got none"));
    CHECK_THAT(ErrorOf(head + "grasps: []\n", base), Contains("expected at least one grasp"));
    // A typo elsewhere is reported first: it may be the reason there is nothing to grasp.
    CHECK_THAT(ErrorOf(head + "verdict: {empty_widht: 1}\n", base), Contains("unknown key 'empty_widht'"));
    // A generator alone is enough.
    CHECK(tb::ParseScenario(head + "generator: {name: ega}\n", "my.yaml", base).generator->name == "ega");
  }
  SECTION("not a map, or not YAML") {
    CHECK_THAT(ErrorOf("", base), Contains("my.yaml: (top level): expected a map, got null"));
    CHECK_THAT(ErrorOf("- a\n- b\n", base), Contains("expected a map, got a list of 2 items"));
    CHECK_THAT(ErrorOf(head + "grasps: [\n", base), Contains("my.yaml:") && Contains("YAML syntax error"));
  }
}

TEST_CASE("camera_calibration: model by default, estimated round-trips, anything else is named",
          "[campaign][scenario]") {
  const Scratch s;
  const std::string base = s.dir.string();
  const std::string head = "scene: models/table.xml\ngrasps:\n  - {name: g, position: [0.4, 0, 0.1]}\n";
  const tb::Scenario def = tb::ParseScenario(head, "a.yaml", base);
  CHECK(def.camera_calibration == "model");
  // The default is not written, so older scenarios keep their resolved text and hash.
  CHECK(tb::ResolvedScenarioYaml(def).find("camera_calibration") == std::string::npos);
  const tb::Scenario est = tb::ParseScenario(head + "camera_calibration: estimated\n", "a.yaml", base);
  CHECK(est.camera_calibration == "estimated");
  const tb::Scenario back = tb::ParseScenario(tb::ResolvedScenarioYaml(est), "a.yaml", "/nonexistent-dir");
  CHECK(back.camera_calibration == "estimated");
  CHECK(tb::ScenarioHash(est) != tb::ScenarioHash(def));
  CHECK_THAT(ErrorOf(head + "camera_calibration: perfect\n", base),
             Contains("camera_calibration: expected model or estimated, got 'perfect'"));
}

TEST_CASE("camera.realism: presets, round trip and errors naming the field", "[campaign][scenario]") {
  const Scratch s;
  const std::string head = "scene: models/table.xml\ngrasps:\n  - {name: g, position: [0, 0, 0]}\ncamera:\n";
  const tb::Scenario clean = tb::ParseScenario(head + "  realism: clean\n", "c.yaml", s.dir.string());
  CHECK_FALSE(clean.camera.realism.enabled);
  const tb::Scenario real = tb::ParseScenario(head + "  realism: realistic\n", "r.yaml", s.dir.string());
  const tb::ImageRealism preset = tb::ImageRealismPreset("realistic");
  CHECK(real.camera.realism.enabled);
  CHECK(real.camera.realism.psf_sigma_px == preset.psf_sigma_px);
  CHECK(real.camera.realism.read_noise_dn == preset.read_noise_dn);
  CHECK(real.camera.realism.full_well_e == preset.full_well_e);
  CHECK(real.camera.realism.msaa_samples == preset.msaa_samples);
  // Resolved text: the full block, which reads back to the same settings and the same text.
  const std::string text = tb::ResolvedScenarioYaml(real);
  INFO(text);
  CHECK_THAT(text, Contains("  realism:\n    shadows: true\n"));
  const tb::Scenario back = tb::ParseScenario(text, "r.yaml", "");
  RequireSame(back, real);
  CHECK(tb::ResolvedScenarioYaml(back) == text);
  CHECK(tb::ScenarioHash(real) != tb::ScenarioHash(clean));

  CHECK_THAT(ErrorOf(head + "  realism: photoreal\n", s.dir.string()),
             Contains("my.yaml:5: camera.realism: expected clean, realistic or a map") && Contains("'photoreal'"));
  CHECK_THAT(ErrorOf(head + "  realism:\n    read_noise_dn: -2\n", s.dir.string()),
             Contains("my.yaml:6: camera.realism.read_noise_dn: expected a number of DN in [0, 64], got -2"));
  CHECK_THAT(ErrorOf(head + "  realism:\n    psf_sigma: 0.5\n", s.dir.string()),
             Contains("camera.realism.psf_sigma: unknown key") && Contains("did you mean 'psf_sigma_px'"));
  CHECK_THAT(ErrorOf(head + "  realism:\n    msaa_samples: 32\n", s.dir.string()),
             Contains("camera.realism.msaa_samples: expected an integer in [0, 16], got 32"));
  CHECK_THAT(ErrorOf(head + "  realism:\n    gain_jitter: lots\n", s.dir.string()),
             Contains("camera.realism.gain_jitter: expected a finite number, got 'lots'"));
}
