// The executor's verdicts for opening grasps (docs/grasping.md §Executing and judging) on ideal mock devices,
// no simulator:
//   - EGA4 (GraspPlan::side_contact) without outer-side touch after opening is R_fc (no_side_contact),
//     also when the jaws open fully (R_fc is EGA4's test, not R_fh);
//   - an opening grasp that is not EGA4 and opens fully is R_fh (opened_no_contact);
//   - with outer-side touch on both fingers an opening grasp holds (success); on one only it is lost;
//   - without a tactile sensor the side test cannot pass (the paper requires the sensor);
//   - ToGraspPlan sets side_contact for EGA4 and only for it.
#include <catch2/catch.hpp>

#include "algorithms/grasping/ega.h"
#include "algorithms/grasping/grasp_execution.h"
#include "tests/devices/mock_devices.h"

namespace {

// Jaws that move at the commanded speed and stop opening at `open_stop` (a wall between them from
// the inside, as a cup's inner wall for EGA2 or an edge's underside for EGA4); 0 = nothing there.
class OpeningGripper : public tb::Gripper {
 public:
  OpeningGripper() : tb::Gripper("opening_gripper", tb::SafetyLimits{}) {}
  tb::GripperInfo info() const override { return {0.0, 0.1, 60.0, 0.15}; }
  double width = 0.0, open_stop = 0.0;
  void Tick(double dt) {
    const double step = cmd_.speed * dt;
    double next = std::abs(cmd_.width - width) <= step ? cmd_.width : width + (cmd_.width > width ? step : -step);
    if (open_stop > 0 && next > open_stop && width <= open_stop) next = open_stop;
    moving_ = next != width;
    width = next;
  }
  bool at_stop() const { return open_stop > 0 && width >= open_stop - 1e-9; }

 protected:
  tb::Status DoCommand(const tb::GripperCommand& c) override {
    cmd_ = c;
    moving_ = true;
    return tb::Status::Ok();
  }
  tb::Result<tb::GripperState> DoRead() override {
    tb::GripperState s;
    s.width = width;
    s.target_width = cmd_.width;
    s.moving = moving_;
    s.stalled = !moving_ && std::abs(width - cmd_.width) > 0.002;
    return {tb::Status::Ok(), s};
  }

 private:
  tb::GripperCommand cmd_{0.0, 0.05, 20};
  bool moving_ = false;
};

// Outer-side touch of each finger [N] while the jaws bear on the stop; pads never touch.
class SideTactile : public tb::FingertipSensor {
 public:
  explicit SideTactile(const OpeningGripper* g) : tb::FingertipSensor("side_tactile"), gripper_(g) {}
  std::vector<tb::TipInfo> tips() const override { return {{"left"}, {"right"}}; }
  std::array<double, 2> outer_at_stop{0.0, 0.0};

 protected:
  tb::Result<tb::TactileFrame> DoRead() override {
    tb::TactileFrame f;
    f.tips.assign(2, tb::QuadrantReading{});
    f.outer = {0.0, 0.0};
    if (gripper_->at_stop()) f.outer = {outer_at_stop[0], outer_at_stop[1]};
    return {tb::Status::Ok(), f};
  }

 private:
  const OpeningGripper* gripper_;
};

struct Rig {
  tb::testing::MockClock clock;
  tb::testing::MockArm arm;
  OpeningGripper gripper;
  SideTactile tactile{&gripper};
  tb::Robot robot;
  explicit Rig(bool with_tactile = true) {
    arm.X_.translation() = tb::Vec3(0, 0, 0.5);
    arm.clock = &clock;
    for (tb::Component* c : std::initializer_list<tb::Component*>{&arm, &gripper, &tactile}) {
      REQUIRE(c->Configure().ok());
      REQUIRE(c->Activate().ok());
    }
    clock.on_tick = [this](double dt) { gripper.Tick(dt); };
    robot.clock = &clock;
    robot.arm = &arm;
    robot.gripper = &gripper;
    robot.tactile = with_tactile ? &tactile : nullptr;
  }
};

// An opening grasp from above at (0, 0, 0.3), jaws closed.
tb::GraspPlan Opening(bool side_contact) {
  tb::GraspPlan p;
  REQUIRE(tb::MakeToolPose(tb::Vec3(0, 0, 0.3), tb::Vec3(0, 0, -1), tb::Vec3(0, 1, 0), &p.X_WE));
  p.opening = 0.0;
  p.close = false;
  p.side_contact = side_contact;
  return p;
}

tb::ExecutionParams Quick() {
  tb::ExecutionParams p;
  p.hold_time = 0.2;
  p.lift_height = 0.05;
  return p;
}

}  // namespace

TEST_CASE("EGA4 opened against nothing is no_side_contact (R_fc), not opened_no_contact", "[grasping][verdict]") {
  Rig r;  // open_stop = 0: the jaws open to the full 100 mm
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, Opening(true), Quick());
  CHECK(log.outcome == tb::Outcome::kNoSideContact);
  CHECK(log.width_after_close == Approx(0.1).margin(1e-9));  // fully open: the stroke
}

TEST_CASE("EGA4 blocked with no outer-side touch is no_side_contact (R_fc)", "[grasping][verdict]") {
  Rig r;
  r.gripper.open_stop = 0.03;  // stopped by something the sensor does not feel on the finger sides
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, Opening(true), Quick());
  CHECK(log.outcome == tb::Outcome::kNoSideContact);
  CHECK(log.width_after_close == Approx(0.03).margin(1e-9));
}

TEST_CASE("an opening grasp that is not EGA4 and opens fully is opened_no_contact (R_fh)", "[grasping][verdict]") {
  Rig r;
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, Opening(false), Quick());
  CHECK(log.outcome == tb::Outcome::kOpenedNoContact);
}

TEST_CASE("an opening grasp bearing on both finger sides holds; on one side it is lost", "[grasping][verdict]") {
  SECTION("both sides: success (EGA4 passes R_fc, then holds)") {
    Rig r;
    r.gripper.open_stop = 0.04;
    r.tactile.outer_at_stop = {5.0, 5.0};
    const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, Opening(true), Quick());
    CHECK(log.outcome == tb::Outcome::kSuccess);
    CHECK(log.width_final == Approx(0.04).margin(1e-9));
  }
  SECTION("one side (above hold_touch on one finger only): R_fc passes, the hold does not") {
    Rig r;
    r.gripper.open_stop = 0.04;
    r.tactile.outer_at_stop = {5.0, 0.0};
    tb::ExecutionParams p = Quick();
    const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, Opening(true), p);
    CHECK(log.outcome == tb::Outcome::kLost);
  }
  SECTION("touch below side_touch counts as no side contact") {
    Rig r;
    r.gripper.open_stop = 0.04;
    tb::ExecutionParams p = Quick();
    r.tactile.outer_at_stop = {0.5 * p.side_touch, 0.5 * p.side_touch};
    CHECK(tb::ExecuteGrasp(r.robot, Opening(true), p).outcome == tb::Outcome::kNoSideContact);
  }
}

TEST_CASE("without a tactile sensor EGA4's side test cannot pass", "[grasping][verdict]") {
  Rig r(false);
  r.gripper.open_stop = 0.04;
  const tb::ExecutionLog log = tb::ExecuteGrasp(r.robot, Opening(true), Quick());
  CHECK(log.outcome == tb::Outcome::kNoSideContact);
  CHECK(log.detail.find("no tactile sensor") != std::string::npos);
}

TEST_CASE("ToGraspPlan asks for side contact exactly for EGA4", "[grasping][verdict]") {
  tb::GraspPrimitive a, b;
  a.X = tb::Vec3(0, 0, 0.1);
  a.t = tb::Vec3(1, 0, 0);
  b.X = tb::Vec3(0, 0.06, 0.1);
  b.t = tb::Vec3(-1, 0, 0);
  std::array<tb::GraspHypothesis, tb::kEgasPerPair> h;
  REQUIRE(tb::GenerateEgas(a, b, tb::EgaParams{}, &h) == tb::kEgasPerPair);
  int below = 0;
  for (const tb::GraspHypothesis& x : h) {
    const tb::GraspPlan p = tb::ToGraspPlan(x);
    CHECK(p.side_contact == (x.type == tb::EgaType::kBelow));
    CHECK(p.close == x.close);
    below += p.side_contact;
  }
  CHECK(below == 2);  // EGA4 (1→2) and (2→1)
}
