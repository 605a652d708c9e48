// The simulated devices against the simulator's own ground truth.
#include <catch2/catch.hpp>
#include <cstddef>

#include "devices/motion.h"
#include "sim/sim_rig.h"
#include "sim_test_util.h"

using Catch::Matchers::WithinAbs;
using tb::testing::ScenePath;

namespace {

tb::Pose TopDown(const tb::Vec3& p, const tb::Vec3& closing) {
  tb::Pose X;
  REQUIRE(tb::MakeToolPose(p, tb::Vec3(0, 0, -1), closing, &X));
  return X;
}

tb::Guard NoGuard() {
  tb::Guard g;
  g.max_force = 0;
  g.max_touch = 0;
  return g;
}

// Sum of contact normal forces between two sets of bodies, straight from MuJoCo (the referee).
double ContactNormalForce(const tb::SimWorld& w, const std::function<bool(int geom)>& side_a,
                          const std::function<bool(int geom)>& side_b) {
  const mjModel* m = w.model();
  const mjData* d = w.data();
  double total = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
    if ((side_a(g1) && side_b(g2)) || (side_a(g2) && side_b(g1))) {
      mjtNum f[6];
      mj_contactForce(m, d, i, f);
      total += f[0];
    }
  }
  return total;
}

struct LiftResult {
  double width = 0, rise = 0, slip = 0;
};

// Scripted top-down grasp of `body` at height z_grasp above its base, closing along `closing`;
// lifts 15 cm, holds 2 s. Rise and slip come from ground truth.
LiftResult LiftAndHold(tb::SimRig& rig, const std::string& body, double z_grasp, const tb::Vec3& closing_O,
                       double opening) {
  tb::Robot& r = rig.robot();
  const tb::Pose X_WO = rig.truth().BodyPose(body);
  const tb::Vec3 closing = X_WO.linear() * closing_O;
  const tb::Pose grasp = TopDown(X_WO.translation() + tb::Vec3(0, 0, z_grasp), closing);
  tb::Pose pre = grasp;
  pre.translation().z() += 0.10;
  REQUIRE(tb::GripperMoveAndWait(r, {opening, 0.1, 20}).status.ok());
  REQUIRE(tb::MoveLinear(r, pre, 0.2, NoGuard()).stop == tb::MoveStop::kReached);
  const tb::MoveResult appr = tb::MoveLinear(r, grasp, 0.05, tb::Guard{});
  REQUIRE(appr.stop == tb::MoveStop::kReached);
  const tb::GripResult g = tb::GripperMoveAndWait(r, {0.0, 0.05, 20});
  REQUIRE(g.status.ok());
  tb::Pose lift = grasp;
  lift.translation().z() += 0.15;
  REQUIRE(tb::MoveLinear(r, lift, 0.1, NoGuard()).stop == tb::MoveStop::kReached);
  const tb::Vec3 p_EO0 = rig.truth().TcpPose().inverse() * rig.truth().BodyPose(body).translation();
  REQUIRE(tb::Wait(r, 2.0).ok());
  const tb::Pose X_WO1 = rig.truth().BodyPose(body);
  const tb::Vec3 p_EO1 = rig.truth().TcpPose().inverse() * X_WO1.translation();
  LiftResult out;
  out.width = g.state.width;
  out.rise = X_WO1.translation().z() - X_WO.translation().z();
  out.slip = (p_EO1 - p_EO0).norm();
  return out;
}

}  // namespace

TEST_CASE("the gripper lifts the 150 g hollow cup and holds it 2 s with under 2 mm slip", "[sim][slow]") {
  tb::SimRig rig(ScenePath("cup.xml"));
  const mjModel* m = rig.world().model();
  const int cup = rig.world().RequireId(mjOBJ_BODY, "cup");
  REQUIRE_THAT(m->body_subtreemass[cup], WithinAbs(0.150, 0.003));
  // Across the rim, away from the handle (+x): close along the cup's y axis, pads 2 cm below the rim.
  const LiftResult r = LiftAndHold(rig, "cup", 0.075, tb::Vec3(0, 1, 0), 0.095);
  CHECK_THAT(r.width, WithinAbs(0.080, 0.003));  // outer diameter 80 mm
  CHECK(r.rise > 0.14);
  CHECK(r.slip < 0.002);
}

TEST_CASE("the gripper lifts the box and holds it 2 s with under 2 mm slip", "[sim][slow]") {
  tb::SimRig rig(ScenePath("box_cup_bottle.xml"));
  // The box's 60 mm side is its x axis; grasp it 4 cm below its 120 mm top.
  const LiftResult r = LiftAndHold(rig, "box", 0.08, tb::Vec3(1, 0, 0), 0.09);
  CHECK_THAT(r.width, WithinAbs(0.060, 0.003));
  CHECK(r.rise > 0.14);
  CHECK(r.slip < 0.002);
}

TEST_CASE("a guarded move down onto the table stops on contact at the fingertip height", "[sim]") {
  tb::SimRig rig(ScenePath("white_box_black.xml"));
  tb::Robot& r = rig.robot();
  // Open wide, away from the box (which is at the origin).
  REQUIRE(tb::GripperMoveAndWait(r, {0.05, 0.1, 20}).status.ok());
  const tb::Pose above = TopDown(tb::Vec3(0.3, -0.25, 0.2), tb::Vec3(0, 1, 0));
  REQUIRE(tb::MoveLinear(r, above, 0.2, NoGuard()).stop == tb::MoveStop::kReached);
  tb::Guard g;
  g.max_force = 3.0;
  const tb::MoveResult m = tb::MoveLinear(r, TopDown(tb::Vec3(0.3, -0.25, 0.0), tb::Vec3(0, 1, 0)), 0.03, g);
  CHECK(m.stop == tb::MoveStop::kForce);
  // Pads reach 15 mm past the TCP along the approach: contact when the TCP is 15 mm above the top.
  CHECK_THAT(m.X_WE.translation().z(), WithinAbs(0.015, 0.002));
  CHECK(m.peak_force > 3.0);
  CHECK(m.peak_force < 20.0);
}

TEST_CASE("the wrist wrench matches the contact force the table exerts on the gripper", "[sim]") {
  tb::SimRig rig(ScenePath("white_box_black.xml"));
  tb::Robot& r = rig.robot();
  const tb::Pose above = TopDown(tb::Vec3(0.3, -0.25, 0.1), tb::Vec3(0, 1, 0));
  REQUIRE(tb::MoveLinear(r, above, 0.2, NoGuard()).stop == tb::MoveStop::kReached);
  REQUIRE(tb::Wait(r, 0.3).ok());
  // Free space, at rest: tool compensation leaves (almost) nothing.
  tb::Result<tb::EndEffectorState> free = r.arm->Read();
  REQUIRE(free.ok());
  CHECK(free.value.wrench.force.norm() < 0.05);
  // Press: the setpoint 3 mm into the table.
  tb::Guard g = NoGuard();
  g.settle_timeout = 0.2;
  tb::MoveLinear(r, TopDown(tb::Vec3(0.3, -0.25, 0.012), tb::Vec3(0, 1, 0)), 0.03, g);
  REQUIRE(tb::Wait(r, 0.3).ok());
  const tb::Result<tb::EndEffectorState> s = r.arm->Read();
  REQUIRE(s.ok());
  const mjModel* m = rig.world().model();
  const int mount = rig.world().RequireId(mjOBJ_BODY, "gripper_mount");
  auto is_gripper = [&](int geom) {
    for (int b = m->geom_bodyid[geom]; b > 0; b = m->body_parentid[b]) {
      if (b == mount) return true;
    }
    return false;
  };
  auto is_world = [&](int geom) { return m->geom_bodyid[geom] == 0; };
  const double truth = ContactNormalForce(rig.world(), is_gripper, is_world);
  REQUIRE(truth > 1.0);
  // The environment pushes the tool up (+z); magnitude within 5 % of the summed contact forces.
  CHECK(s.value.wrench.force.z() > 0);
  CHECK_THAT(s.value.wrench.force.z(), WithinAbs(truth, 0.05 * truth));
}

TEST_CASE("finger width proprioception matches the pad geometry", "[sim]") {
  tb::SimRig rig(ScenePath("white_box_black.xml"));
  tb::Robot& r = rig.robot();
  for (double w : {0.02, 0.065, 0.1}) {
    const tb::GripResult g = tb::GripperMoveAndWait(r, {w, 0.1, 20});
    REQUIRE(g.status.ok());
    CHECK_FALSE(g.state.stalled);
    // Ground truth: distance between the inner pad faces from the geoms' world poses.
    const mjModel* m = rig.world().model();
    const mjData* d = rig.world().data();
    const int pl = rig.world().RequireId(mjOBJ_GEOM, "gripper_pad_left");
    const int pr = rig.world().RequireId(mjOBJ_GEOM, "gripper_pad_right");
    const Eigen::Map<const tb::Vec3> cl(d->geom_xpos + 3 * static_cast<std::ptrdiff_t>(pl)),
        cr(d->geom_xpos + 3 * static_cast<std::ptrdiff_t>(pr));
    const double gap = (cl - cr).norm() - m->geom_size[3 * pl + 1] - m->geom_size[3 * pr + 1];
    CHECK_THAT(g.state.width, WithinAbs(gap, 1e-4));
    CHECK_THAT(g.state.width, WithinAbs(std::min(w, 0.1), 0.0025));
  }
}

TEST_CASE("fingertip quadrants sum to the pad's contact force and centre on a centred press", "[sim]") {
  tb::SimRig rig(ScenePath("box_cup_bottle.xml"));
  tb::Robot& r = rig.robot();
  const tb::Pose X_WO = rig.truth().BodyPose("box");
  // Pads (30 mm tall) fully on the 120 mm box face; the palm stays 15 mm above its top.
  const tb::Pose grasp = TopDown(X_WO.translation() + tb::Vec3(0, 0, 0.09), X_WO.linear() * tb::Vec3(1, 0, 0));
  tb::Pose pre = grasp;
  pre.translation().z() += 0.1;
  REQUIRE(tb::GripperMoveAndWait(r, {0.09, 0.1, 20}).status.ok());
  REQUIRE(tb::MoveLinear(r, pre, 0.2, NoGuard()).stop == tb::MoveStop::kReached);
  REQUIRE(tb::MoveLinear(r, grasp, 0.05, tb::Guard{}).stop == tb::MoveStop::kReached);
  REQUIRE(tb::GripperMoveAndWait(r, {0.0, 0.05, 15}).status.ok());
  REQUIRE(tb::Wait(r, 0.2).ok());
  const tb::Result<tb::TactileFrame> t = r.tactile->Read();
  REQUIRE(t.ok());
  REQUIRE(t.value.tips.size() == 2);
  const mjModel* m = rig.world().model();
  for (int k = 0; k < 2; ++k) {
    const int pad = rig.world().RequireId(mjOBJ_GEOM, k == 0 ? "gripper_pad_left" : "gripper_pad_right");
    const double truth = ContactNormalForce(
        rig.world(), [&](int g) { return g == pad; }, [&](int g) { return m->geom_bodyid[g] != m->geom_bodyid[pad]; });
    const tb::QuadrantReading& q = t.value.tips[k];
    CHECK_THAT(q.sum(), WithinAbs(truth, 1e-6));
    // Grip force 15 N per jaw.
    CHECK_THAT(q.sum(), WithinAbs(15.0, 1.5));
    // The pad is fully on the box face, centred: opposite cells balance.
    CHECK_THAT(q.q[0] - q.q[1], WithinAbs(0.0, 0.1 * q.sum()));
    CHECK_THAT(q.q[2] - q.q[3], WithinAbs(0.0, 0.1 * q.sum()));
    for (double v : q.q) CHECK(v >= 0.0);
  }
}

TEST_CASE("after a divergence the devices fault, and a reset restores them exactly once", "[sim]") {
  tb::SimRig rig(ScenePath("white_box_black.xml"));
  tb::Robot& r = rig.robot();
  // Reference: jaw speed on a fresh rig.
  auto close_rate = [&]() {
    REQUIRE(tb::GripperMoveAndWait(r, {0.09, 0.1, 20}).status.ok());
    const double t0 = r.clock->now();
    const tb::GripResult g = tb::GripperMoveAndWait(r, {0.04, 0.05, 20});
    REQUIRE(g.status.ok());
    return 0.05 / (g.duration > 0 ? g.duration : (r.clock->now() - t0));
  };
  const double fresh = close_rate();
  CHECK_THAT(fresh, WithinAbs(0.05, 0.01));

  rig.world().mutable_data()->qvel[0] = std::nan("");
  CHECK(r.clock->SleepFor(0.01).code() == tb::StatusCode::kFault);
  CHECK(r.arm->Read().status.code() == tb::StatusCode::kFault);
  CHECK(r.gripper->Read().status.code() == tb::StatusCode::kFault);
  CHECK(r.arm->state() == tb::LifecycleState::kError);
  CHECK(r.gripper->state() == tb::LifecycleState::kError);

  REQUIRE(rig.Reset().ok());
  CHECK(r.arm->active());
  CHECK(r.gripper->active());
  // The jaws move at the commanded speed again: no controller left over from before the fault.
  CHECK_THAT(close_rate(), WithinAbs(fresh, 0.002));
  // And the arm still tracks a move.
  tb::Pose X = rig.truth().TcpPose();
  X.translation().z() -= 0.05;
  CHECK(tb::MoveLinear(r, X, 0.1, NoGuard()).stop == tb::MoveStop::kReached);
}
