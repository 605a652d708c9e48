// ExecuteGrasp (algorithms/grasping) on the simulated robot: the robot's own verdict in scripted
// situations, checked against what the simulator says happened.
#include <catch2/catch.hpp>

#include "algorithms/grasping/grasp_execution.h"
#include "sim/sim_rig.h"

namespace {

std::string Scene(const std::string& name) { return std::string(TB_SOURCE_DIR) + "/models/scenes/" + name; }

tb::GraspPlan TopDown(const tb::Vec3& p, const tb::Vec3& closing, double opening) {
  tb::GraspPlan plan;
  REQUIRE(tb::MakeToolPose(p, tb::Vec3(0, 0, -1), closing, &plan.X_WE));
  plan.opening = opening;
  return plan;
}

// Records the target's height at each phase, as the campaign's referee does.
struct HeightLog : tb::ExecutionObserver {
  HeightLog(const tb::GroundTruth& t, std::string b) : truth(t), body(std::move(b)) {}
  void OnPhase(tb::Phase p) override { z[static_cast<int>(p)] = truth.BodyPose(body).translation().z(); }
  const tb::GroundTruth& truth;
  std::string body;
  std::array<double, 7> z{};
};

}  // namespace

TEST_CASE("closing on nothing is closed_empty and nothing moved", "[integration]") {
  tb::SimRig rig(Scene("cup.xml"));
  const tb::Vec3 cup = rig.truth().BodyPose("cup").translation();
  const tb::GraspPlan plan = TopDown(cup + tb::Vec3(0, -0.12, 0.05), tb::Vec3(0, 1, 0), 0.06);
  HeightLog log(rig.truth(), "cup");
  const tb::ExecutionLog r = tb::ExecuteGrasp(rig.robot(), plan, tb::ExecutionParams{}, &log);
  CHECK(r.outcome == tb::Outcome::kClosedEmpty);
  CHECK(r.width_after_close < 0.004);
  CHECK_THAT(rig.truth().BodyPose("cup").translation().z(), Catch::Matchers::WithinAbs(cup.z(), 0.001));
}

TEST_CASE("touching the object on the way in is early_contact", "[integration]") {
  tb::SimRig rig(Scene("cup.xml"));
  const tb::Pose X_WO = rig.truth().BodyPose("cup");
  // Jaws nearly closed, aimed at the cup's wall from above: a fingertip lands on the rim.
  tb::GraspPlan plan = TopDown(X_WO * tb::Vec3(-0.038, 0, 0.06), X_WO.linear() * tb::Vec3(0, 1, 0), 0.01);
  const tb::ExecutionLog r = tb::ExecuteGrasp(rig.robot(), plan, tb::ExecutionParams{});
  CHECK(r.outcome == tb::Outcome::kEarlyContact);
  CHECK((r.stop_reason == "force" || r.stop_reason == "touch"));
  CHECK(r.approach_travel < 0.1);  // stopped before the full 10 cm approach
}

TEST_CASE("a pinch that stops wider than allowed is too_wide", "[integration]") {
  tb::SimRig rig(Scene("box_cup_bottle.xml"));
  const tb::Pose X_WO = rig.truth().BodyPose("box");
  tb::GraspPlan plan = TopDown(X_WO * tb::Vec3(0, 0, 0.09), X_WO.linear() * tb::Vec3(1, 0, 0), 0.09);
  plan.pinch = true;
  tb::ExecutionParams p;
  p.max_pinch_width = 0.03;  // a pinch is for edges thinner than 3 cm; the box is 6 cm
  const tb::ExecutionLog r = tb::ExecuteGrasp(rig.robot(), plan, p);
  CHECK(r.outcome == tb::Outcome::kTooWide);
  CHECK_THAT(r.width_after_close, Catch::Matchers::WithinAbs(0.06, 0.003));
}

TEST_CASE("a held box survives lift, hold and shake, and the robot says success", "[integration]") {
  tb::SimRig rig(Scene("box_cup_bottle.xml"));
  const tb::Pose X_WO = rig.truth().BodyPose("box");
  const tb::GraspPlan plan = TopDown(X_WO * tb::Vec3(0, 0, 0.09), X_WO.linear() * tb::Vec3(1, 0, 0), 0.09);
  tb::ExecutionParams p;
  p.shake = true;
  HeightLog log(rig.truth(), "box");
  const tb::ExecutionLog r = tb::ExecuteGrasp(rig.robot(), plan, p, &log);
  CHECK(r.outcome == tb::Outcome::kSuccess);
  const double z0 = log.z[static_cast<int>(tb::Phase::kStart)];
  CHECK(log.z[static_cast<int>(tb::Phase::kHeld)] - z0 > 0.14);
  CHECK(log.z[static_cast<int>(tb::Phase::kDone)] - z0 > 0.14);  // still up after the shake
}

TEST_CASE("an opening grasp with nothing to open against is opened_no_contact", "[integration]") {
  tb::SimRig rig(Scene("cup.xml"));
  const tb::Vec3 cup = rig.truth().BodyPose("cup").translation();
  tb::GraspPlan plan = TopDown(cup + tb::Vec3(0, -0.15, 0.05), tb::Vec3(0, 1, 0), 0.01);
  plan.close = false;
  const tb::ExecutionLog r = tb::ExecuteGrasp(rig.robot(), plan, tb::ExecutionParams{});
  CHECK(r.outcome == tb::Outcome::kOpenedNoContact);
  CHECK(r.width_after_close > 0.095);
}

TEST_CASE("a waypoint outside the workspace is unreachable and the arm does not move", "[integration]") {
  tb::SimRig rig(Scene("cup.xml"));
  const tb::Vec3 start = rig.truth().TcpPose().translation();
  const tb::GraspPlan plan = TopDown(tb::Vec3(2.0, 0, 0.05), tb::Vec3(0, 1, 0), 0.05);
  const tb::ExecutionLog r = tb::ExecuteGrasp(rig.robot(), plan, tb::ExecutionParams{});
  CHECK(r.outcome == tb::Outcome::kUnreachable);
  CHECK((rig.truth().TcpPose().translation() - start).norm() < 1e-6);
}
