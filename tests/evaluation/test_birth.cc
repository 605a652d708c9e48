// The birth-of-an-object evaluation: the analytic surface distance against closed forms, and the
// `testbed birth` run end to end on the scripted cup (a short turn), with its bad inputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "../sim/sim_test_util.h"
#include "evaluation/birth.h"
#include "sim/world.h"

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
}  // namespace

TEST_CASE("bad birth options are named errors and write nothing", "[birth]") {
  const fs::path out = fs::temp_directory_path() / ("tb_birth_bad_" + std::to_string(getpid()));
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
  const fs::path out = fs::temp_directory_path() / ("tb_birth_miss_" + std::to_string(getpid()));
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
