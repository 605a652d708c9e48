#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "sim/mujoco_errors.h"
#include "sim/world.h"
#include "sim_test_util.h"

using tb::testing::TempMjcf;

namespace {
constexpr const char* kFallingBox = R"(
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom type="plane" size="1 1 0.1"/>
    <body name="box" pos="0 0 0.3" euler="10 20 30"><freejoint/><geom type="box" size="0.05 0.04 0.03" mass="0.2"/></body>
  </worldbody>
</mujoco>)";
}  // namespace

TEST_CASE("a missing or broken MJCF is a MujocoError naming the file", "[sim]") {
  CHECK_THROWS_WITH(tb::SimWorld::Load("/nonexistent/scene.xml"), Catch::Contains("/nonexistent/scene.xml"));
  TempMjcf broken("<mujoco><worldbody><body><geom type='sphere'/></body></worldbody>");
  CHECK_THROWS_AS(tb::SimWorld::Load(broken.path()), tb::MujocoError);
  CHECK_THROWS_WITH(tb::SimWorld::Load(broken.path()), Catch::Contains(broken.path()));
  TempMjcf bad_ref("<mujoco><worldbody><geom type='box' size='1 1 1' material='nope'/></worldbody></mujoco>");
  CHECK_THROWS_WITH(tb::SimWorld::Load(bad_ref.path()), Catch::Contains("nope"));
}

TEST_CASE("mju_error throws instead of waiting on stdin", "[sim]") {
  tb::InstallMujocoHandlers();
  CHECK_THROWS_AS(mju_error("deliberate"), tb::MujocoError);
  tb::ClearMujocoWarnings();
  mju_warning("deliberate warning");
  REQUIRE(tb::MujocoWarnings().size() == 1);
  CHECK_THAT(tb::MujocoWarnings()[0], Catch::Contains("deliberate warning"));
  tb::ClearMujocoWarnings();
}

TEST_CASE("unknown names are errors naming the model file and the name", "[sim]") {
  TempMjcf f(kFallingBox);
  auto w = tb::SimWorld::Load(f.path());
  CHECK(w->RequireId(mjOBJ_BODY, "box") > 0);
  CHECK_THROWS_WITH(w->RequireId(mjOBJ_BODY, "cupp"), Catch::Contains("cupp") && Catch::Contains(f.path()));
}

TEST_CASE("stepping is deterministic: identical runs give bit-identical states", "[sim]") {
  TempMjcf f(kFallingBox);
  auto a = tb::SimWorld::Load(f.path());
  auto b = tb::SimWorld::Load(f.path());
  // Step b once first and reset, so any hidden state left by a previous run would show.
  REQUIRE(b->Step(50).ok());
  b->Reset();
  REQUIRE(a->Step(500).ok());
  REQUIRE(b->Step(500).ok());
  const int nq = a->model()->nq;
  CHECK(std::memcmp(a->data()->qpos, b->data()->qpos, sizeof(mjtNum) * nq) == 0);
  CHECK(std::memcmp(a->data()->qvel, b->data()->qvel, sizeof(mjtNum) * a->model()->nv) == 0);
  // And the box actually moved (fell and settled), so the comparison is not trivial.
  CHECK(a->data()->qpos[2] < 0.1);
}

TEST_CASE("a diverging simulation is reported as a fault and refuses to step until reset", "[sim]") {
  TempMjcf f(kFallingBox);
  auto w = tb::SimWorld::Load(f.path());
  // An absurd velocity makes the integrator produce non-finite accelerations.
  w->mutable_data()->qvel[0] = std::nan("");
  const tb::Status s = w->Step(5);
  CHECK(s.code() == tb::StatusCode::kFault);
  CHECK(w->diverged());
  CHECK_FALSE(w->divergence().empty());
  CHECK(w->Step(1).code() == tb::StatusCode::kFault);
  w->Reset();
  CHECK_FALSE(w->diverged());
  CHECK(w->Step(10).ok());
}

TEST_CASE("step accounting counts calls and time inside mj_step", "[sim]") {
  TempMjcf f(kFallingBox);
  auto w = tb::SimWorld::Load(f.path());
  int calls = 0;
  w->AddController([&](const mjModel*, mjData*) { ++calls; });
  REQUIRE(w->Step(123).ok());
  CHECK(w->step_count() == 123);
  CHECK(calls == 123);
  CHECK(w->step_seconds() > 0.0);
  CHECK_THAT(w->time(), Catch::Matchers::WithinAbs(123 * 0.002, 1e-12));
}
