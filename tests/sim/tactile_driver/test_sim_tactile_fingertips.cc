// The FSR fingertip driver (sim/sim_tactile_fingertips.h) on the tactile bench scene: MuJoCo contacts on
// the left pad → TipSensorModel → counts, checked against closed forms of the pad statics and the FSR
// chain, against MuJoCo's own contact forces, and for bad input (NaN, implausible, bad configuration).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "algorithms/haptics/touch_readout.h"
#include "devices/motion.h"
#include "sim/sim_rig.h"
#include "sim/sim_tactile_fingertips.h"
#include "sim/world.h"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr int kN = 0, kS = 1, kE = 2, kW = 3;
const double kPadZ = 0.2;  // world height of the fixtures' contact surface

std::string BenchPath() { return std::string(TB_SOURCE_DIR) + "/models/scenes/tactile_bench.xml"; }

// Nominal, noise-free units so readings have closed forms.
tb::SimTactileOptions Quiet(const std::string& preset) {
  tb::SimTactileOptions o = tb::MakeSimTactileOptions(preset);
  for (auto& c : o.tip) {
    c.noise.share_noise_std = 0.0;
    c.noise.gain_spread = 0.0;
    c.noise.break_spread = 0.0;
  }
  return o;
}

tb::Guard NoGuard() {
  tb::Guard g;
  g.max_force = 0;
  g.max_touch = 0;
  return g;
}

// Pressing into a surface never reaches the setpoint: the compliant arm stops at the contact.
tb::Guard Loose() {
  tb::Guard g = NoGuard();
  g.tolerance = 0.01;
  return g;
}

// World, arm, gripper and the FSR fingertips; the gripper in the bench pose: approach +x_W, closing
// +z_W, jaws fully open, so the left pad faces down with its face 1 mm above z = kPadZ.
struct Bench {
  explicit Bench(const tb::SimTactileOptions& options)
      : world(tb::SimWorld::Load(BenchPath())),
        clock(world.get()),
        arm(world.get(), tb::SafetyLimits{}),
        gripper(world.get(), tb::SafetyLimits{}),
        tips(world.get(), options) {
    for (tb::Component* c : std::initializer_list<tb::Component*>{&arm, &gripper, &tips}) {
      REQUIRE(c->Configure().ok());
      REQUIRE(c->Activate().ok());
    }
    robot.clock = &clock;
    robot.arm = &arm;
    robot.gripper = &gripper;
    robot.tactile = &tips;
    REQUIRE(tb::GripperMoveAndWait(robot, {0.1, 0.1, 20}).status.ok());
    const double half = 0.5 * gripper.Read().value.width;
    REQUIRE(tb::MakeToolPose(tb::Vec3(0, 0, kPadZ + 0.001 - half), tb::Vec3(1, 0, 0), tb::Vec3(0, 0, 1), &work));
    REQUIRE(tb::MoveLinear(robot, work, 0.15, NoGuard()).stop == tb::MoveStop::kReached);
  }

  // Puts a mocap fixture's frame at p (world) with identity orientation.
  void Place(const std::string& body, const tb::Vec3& p) {
    const int b = world->RequireId(mjOBJ_BODY, body);
    const int mc = world->model()->body_mocapid[b];
    REQUIRE(mc >= 0);
    mjData* d = world->mutable_data();
    for (int i = 0; i < 3; ++i) d->mocap_pos[3 * mc + i] = p[i];
    world->Forward();
  }

  // Presses `depth` metres past the first-contact pose and waits for the 10 Hz samples to settle.
  tb::TactileFrame Press(double depth) {
    tb::Pose target = work;
    target.translation().z() -= 0.001 + depth;
    REQUIRE(tb::MoveLinear(robot, target, 0.01, Loose()).stop == tb::MoveStop::kReached);
    REQUIRE(tb::Wait(robot, 0.35).ok());
    tb::Result<tb::TactileFrame> r = tips.Read();
    REQUIRE(r.ok());
    return r.value;
  }

  // MuJoCo's summed normal force between the left pad and anything (the referee's number).
  double PadNormalForce() const {
    const mjModel* m = world->model();
    const mjData* d = world->data();
    const int pad = world->RequireId(mjOBJ_GEOM, "gripper_pad_left");
    double sum = 0;
    for (int i = 0; i < d->ncon; ++i) {
      if (d->contact[i].geom1 != pad && d->contact[i].geom2 != pad) continue;
      mjtNum f[6];
      mj_contactForce(m, d, i, f);
      sum += f[0];
    }
    return sum;
  }

  std::unique_ptr<tb::SimWorld> world;
  tb::SimClock clock;
  tb::SimEndEffector arm;
  tb::SimGripper gripper;
  tb::SimTactileFingertips tips;
  tb::Robot robot;
  tb::Pose work;
};

// The FSR chain by hand (sim/tactile/README.md): nominal quadrant under f N, linear range only.
double CountsByHand(double f) {
  if (f < 0.2) return 0.0;
  const double g = -3.9336e-6 / 4 + 100.5e-6 * f;
  const double v = 5.0 * g * 10e3 / (1.0 + g * 10e3);
  return std::round(v / 5.0 * 1023.0);
}

void CheckNonNegative(const tb::QuadrantReading& r) {
  for (double q : r.q) {
    CHECK(std::isfinite(q));
    CHECK(q >= 0.0);
  }
}

}  // namespace

TEST_CASE("FSR fingertips report raw counts at the model's 10 Hz", "[sim][tactile_driver]") {
  Bench b(Quiet("microjoystick"));
  const auto info = b.tips.tips();
  REQUIRE(info.size() == 2);
  CHECK(info[0].name == "left");
  CHECK(info[1].name == "right");
  for (const auto& t : info) {
    CHECK(t.unit == "counts");
    CHECK(t.sample_rate == 10.0);
  }
  // Unloaded: every quadrant reads 0 counts (below the break force), validly.
  const tb::Result<tb::TactileFrame> r = b.tips.Read();
  REQUIRE(r.ok());
  REQUIRE(r.value.tips.size() == 2);
  for (const auto& tip : r.value.tips) {
    CHECK(tip.valid);
    CHECK(tip.sum() == 0.0);
  }
}

TEST_CASE("a centred flat press: the sensed load is MuJoCo's contact force, quadrants follow the FSR law",
          "[sim][tactile_driver]") {
  Bench b(Quiet("microjoystick"));
  b.Place("tactile_scale", tb::Vec3(0, 0, kPadZ));
  const tb::TactileFrame f = b.Press(0.002);
  const tb::tactile::PadLoad& load = b.tips.model(0).last_load();
  const double referee = b.PadNormalForce();
  REQUIRE(referee > 2.0);  // the press is well above the 0.8 N break of the MicroJoystick
  CHECK_THAT(load.normal_n, WithinRel(referee, 0.01));
  // A flat press loads the four quadrants equally (u = 0), and each reads the chain's value for F/4.
  CHECK_THAT(load.u.norm(), WithinAbs(0.0, 1e-3));
  const tb::QuadrantReading& left = f.tips[0];
  CHECK(left.valid);
  CheckNonNegative(left);
  for (int i = 0; i < 4; ++i) {
    INFO("quadrant " << i);
    CHECK_THAT(left.q[i], WithinAbs(CountsByHand(referee / 4), 2.0));
  }
  // The right pad touches nothing.
  CHECK(f.tips[1].sum() == 0.0);
  CHECK(b.tips.last_contacts(1).empty());
}

TEST_CASE("several contacts: two studs give one resultant and their centre of pressure", "[sim][tactile_driver]") {
  Bench b(Quiet("micronav"));
  // Studs at x_T = +-6 mm on the pad's north-south axis, shifted 2 mm east (east = -y_W on the left pad).
  b.Place("tactile_studs", tb::Vec3(0, -0.002, kPadZ));
  const tb::TactileFrame f = b.Press(0.0015);
  REQUIRE(b.tips.last_contacts(0).size() == 2);
  const tb::tactile::PadLoad& load = b.tips.model(0).last_load();
  CHECK_THAT(load.normal_n, WithinRel(b.PadNormalForce(), 0.01));
  // Rigid cap on four supports at r = 8 mm (the gripper's cell sites): u = (x̄, ȳ)/r with the centre of
  // pressure at the studs' midpoint (0, +2 mm) by symmetry: N = S = F/4, E = F(1/4 + 1/8), W = F(1/4 − 1/8).
  const double F = load.normal_n;
  CHECK_THAT(load.q[kN], WithinAbs(F / 4, 0.02 * F));
  CHECK_THAT(load.q[kS], WithinAbs(F / 4, 0.02 * F));
  CHECK_THAT(load.q[kE], WithinAbs(F * 0.375, 0.02 * F));
  CHECK_THAT(load.q[kW], WithinAbs(F * 0.125, 0.02 * F));
  CheckNonNegative(f.tips[0]);
  CHECK(f.tips[0].q[kE] > f.tips[0].q[kW]);
}

TEST_CASE("partial contact: a block under the south part of the pad loads south, nothing goes negative",
          "[sim][tactile_driver]") {
  Bench b(Quiet("micronav"));
  // The block fills x_W < its origin; the pad spans x_T = x_W in [-15, 15] mm. Edge at x = +5 mm: the
  // block covers x_T in [-15, 5] mm, so the centre of pressure lies in that strip, south of the centre
  // on average (-5 mm if the pressure were uniform).
  b.Place("tactile_block", tb::Vec3(0.005, 0, kPadZ));
  const tb::TactileFrame f = b.Press(0.0015);
  const tb::tactile::PadLoad& load = b.tips.model(0).last_load();
  CHECK_THAT(load.normal_n, WithinRel(b.PadNormalForce(), 0.01));
  double m = 0, F = 0;
  for (const auto& c : b.tips.last_contacts(0)) {
    CHECK(c.x <= 0.005 + 1e-4);
    CHECK(c.x >= -0.015 - 1e-4);
    m += c.fz * c.x;
    F += c.fz;
  }
  const double x_cop = m / F;
  CHECK(x_cop < 0.0);
  CHECK(x_cop > -0.015);
  CHECK(load.q[kS] > load.q[kN]);
  for (double q : load.q) CHECK(q >= 0.0);
  CHECK_THAT(load.q[0] + load.q[1] + load.q[2] + load.q[3], WithinRel(load.normal_n, 1e-9));
  CheckNonNegative(f.tips[0]);
  CHECK(f.tips[0].q[kS] > f.tips[0].q[kN]);
}

TEST_CASE("edge contact: a rod near the north end tips the cap onto the north support", "[sim][tactile_driver]") {
  Bench b(Quiet("micronav"));
  b.Place("tactile_ridge", tb::Vec3(0.012, 0, kPadZ));  // x_T = +12 mm > r = 8 mm
  const tb::TactileFrame f = b.Press(0.0015);
  const tb::tactile::PadLoad& load = b.tips.model(0).last_load();
  REQUIRE(load.normal_n > 0.5);
  // u_N = 12/8 > 1: outside the support diamond, so the cap rests on N alone; the rest lift off.
  for (const auto& c : b.tips.last_contacts(0)) {
    INFO("contact at " << c.x << ", " << c.y << " fz " << c.fz);
    CHECK_THAT(c.x, WithinAbs(0.012, 5e-4));
  }
  CHECK(load.tipped);
  // MuJoCo's capsule-box contacts need not sit symmetrically east-west: allow a small E/W share.
  CHECK(load.q[kN] > 0.97 * load.normal_n);
  CHECK(load.q[kS] == 0.0);
  CHECK(load.q[kE] + load.q[kW] < 0.03 * load.normal_n);
  CHECK(f.tips[0].q[kN] > 0.0);
  CHECK(f.tips[0].q[kS] == 0.0);
  CHECK(f.tips[0].q[kN] > 20 * (f.tips[0].q[kE] + f.tips[0].q[kW]));
  CHECK(f.tips[0].valid);
}

TEST_CASE("the MicroJoystick stick takes the force at its tip wherever it lands (paper assumption 3)",
          "[sim][tactile_driver]") {
  Bench b(Quiet("microjoystick"));
  b.Place("tactile_ridge", tb::Vec3(0.012, 0, kPadZ));
  const tb::TactileFrame f = b.Press(0.003);
  const tb::tactile::PadLoad& load = b.tips.model(0).last_load();
  REQUIRE(load.normal_n > 1.0);
  for (int i = 0; i < 4; ++i) CHECK_THAT(load.q[i], WithinRel(load.normal_n / 4, 1e-3));
  CHECK_THAT(f.tips[0].q[kN], WithinAbs(f.tips[0].q[kS], 1.0));
}

TEST_CASE("NaN contact data make the reading invalid and the device fault; recovery restores it",
          "[sim][tactile_driver]") {
  Bench b(Quiet("micronav"));
  b.Place("tactile_scale", tb::Vec3(0, 0, kPadZ));
  b.Press(0.001);
  REQUIRE(b.tips.Read().ok());
  // A controller registered after the driver's runs after it, so corrupt the data *before* the step
  // through a controller that runs first: remove the driver's and re-add it after the corrupter.
  bool corrupt = true;
  const int pad = b.world->RequireId(mjOBJ_GEOM, "gripper_pad_left");
  b.tips.Deactivate();
  const int id = b.world->AddController([&](const mjModel*, mjData* d) {
    if (!corrupt) return;
    for (int i = 0; i < d->ncon; ++i) {
      if (d->contact[i].geom1 == pad || d->contact[i].geom2 == pad) {
        d->contact[i].pos[0] = std::numeric_limits<double>::quiet_NaN();
      }
    }
  });
  REQUIRE(b.tips.Activate().ok());
  REQUIRE(tb::Wait(b.robot, 0.25).ok());  // the corrupted contacts are re-computed by each mj_step
  // Read() itself re-reads the clean contacts of the last step, so the invalid samples come from the
  // steps the corrupter saw: at least two 10 Hz samples were taken in them.
  const tb::Result<tb::TactileFrame> bad = b.tips.Read();
  CHECK(bad.status.code() == tb::StatusCode::kFault);
  CHECK(b.tips.state() == tb::LifecycleState::kError);
  REQUIRE(bad.value.tips.size() == 2);
  CHECK_FALSE(bad.value.tips[0].valid);
  CHECK(bad.value.tips[0].sum() == 0.0);
  CHECK(bad.value.tips[1].valid);  // the other tip is unaffected

  corrupt = false;
  b.world->RemoveController(id);
  REQUIRE(b.tips.Recover().ok());
  REQUIRE(b.tips.Configure().ok());
  REQUIRE(b.tips.Activate().ok());
  REQUIRE(tb::Wait(b.robot, 0.25).ok());
  const tb::Result<tb::TactileFrame> good = b.tips.Read();
  REQUIRE(good.ok());
  CHECK(good.value.tips[0].valid);
  CHECK(good.value.tips[0].sum() > 0.0);
  INFO("load " << b.tips.model(0).last_load().normal_n << " referee " << b.PadNormalForce());
  CHECK(b.tips.model(0).last_load().normal_n > 0.1);
}

TEST_CASE("an implausible contact force (above mechanics.max_force_n) is a device fault", "[sim][tactile_driver]") {
  tb::SimTactileOptions o = Quiet("microjoystick");
  o.tip[0].mechanics.max_force_n = 1.0;  // a 1 N sensor pressed with several N
  Bench b(o);
  b.Place("tactile_scale", tb::Vec3(0, 0, kPadZ));
  tb::Pose target = b.work;
  target.translation().z() -= 0.004;
  REQUIRE(tb::MoveLinear(b.robot, target, 0.01, Loose()).stop == tb::MoveStop::kReached);
  REQUIRE(tb::Wait(b.robot, 0.25).ok());
  REQUIRE(b.PadNormalForce() > 1.5);
  const tb::Result<tb::TactileFrame> r = b.tips.Read();
  CHECK(r.status.code() == tb::StatusCode::kFault);
  CHECK_FALSE(r.value.tips[0].valid);
  // A guarded motion reading the tips stops on the fault.
  REQUIRE(b.tips.Recover().ok());
  REQUIRE(b.tips.Configure().ok());
  REQUIRE(b.tips.Activate().ok());
  tb::Guard g = Loose();
  g.max_touch = 1e9;  // never trips on touch; only Read() faults can stop the motion
  tb::Pose deeper = target;
  deeper.translation().z() -= 0.002;
  CHECK(tb::MoveLinear(b.robot, deeper, 0.01, g).stop == tb::MoveStop::kFault);
}

TEST_CASE("an out-of-range sensor configuration is refused with the tip and field named", "[sim][tactile_driver]") {
  auto world = tb::SimWorld::Load(BenchPath());
  tb::SimTactileOptions o = tb::MakeSimTactileOptions("micronav");
  o.tip[1].fsr.adc_bits = 0;
  try {
    tb::SimTactileFingertips tips(world.get(), o);
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find("right tip") != std::string::npos);
    CHECK(what.find("fsr.adc_bits") != std::string::npos);
  }
  o = tb::MakeSimTactileOptions("micronav");
  o.tip[0].dynamics.sample_rate_hz = -10;
  CHECK_THROWS_WITH(tb::SimTactileFingertips(world.get(), o),
                    Catch::Contains("left tip") && Catch::Contains("dynamics.sample_rate_hz"));
  CHECK_THROWS_WITH(tb::MakeSimTactileOptions("piezo"), Catch::Contains("piezo") && Catch::Contains("micronav"));
}

TEST_CASE("SimRig builds the chosen fingertip model; the default stays the load-cell model", "[sim][tactile_driver]") {
  {
    tb::SimRig rig(BenchPath());
    REQUIRE(rig.robot().tactile != nullptr);
    CHECK(rig.robot().tactile->tips()[0].unit == "N");
  }
  {
    tb::SimRigOptions o;
    o.fingertips = "micronav";
    tb::SimRig rig(BenchPath(), o);
    const auto info = rig.robot().tactile->tips();
    CHECK(info[0].unit == "counts");
    CHECK(info[0].sample_rate == 10.0);
    REQUIRE(tb::Wait(rig.robot(), 0.2).ok());
    CHECK(rig.robot().tactile->Read().ok());
    // Reset (time back to 0) restarts the sensor models instead of failing on decreasing time.
    REQUIRE(rig.Reset().ok());
    REQUIRE(tb::Wait(rig.robot(), 0.2).ok());
    CHECK(rig.robot().tactile->Read().ok());
  }
  tb::SimRigOptions bad;
  bad.fingertips = "piezo";
  CHECK_THROWS_WITH(tb::SimRig(BenchPath(), bad),
                    Catch::Contains("fingertips") && Catch::Contains("piezo") && Catch::Contains("load_cell"));
}

TEST_CASE("the two tips are different units with different noise", "[sim][tactile_driver]") {
  auto world = tb::SimWorld::Load(BenchPath());
  tb::SimTactileFingertips tips(world.get(), tb::MakeSimTactileOptions("micronav", 7));
  REQUIRE(tips.Configure().ok());
  CHECK(tips.model(0).config().noise.part_seed != tips.model(1).config().noise.part_seed);
  CHECK(tips.model(0).config().noise.noise_seed != tips.model(1).config().noise.noise_seed);
  CHECK(tips.model(0).part().gain != tips.model(1).part().gain);
  // Geometry from the gripper MJCF: cell sites at 8 mm, the pad's 30 x 20 mm face is all plausible.
  CHECK_THAT(tips.model(0).config().mechanics.support_radius_m, WithinAbs(0.008, 1e-9));
  CHECK(tips.model(0).config().mechanics.max_contact_offset_m >= std::hypot(0.015, 0.010));
}

TEST_CASE("a long hold gives a new noisy sample every 100 ms; the sensor's clock never restarts",
          "[sim][tactile_driver]") {
  Bench b(tb::MakeSimTactileOptions("microjoystick"));  // with the preset's noise
  b.Place("tactile_scale", tb::Vec3(0, 0, kPadZ));
  b.Press(0.002);
  std::vector<std::array<double, 4>> seen;
  double last_t = b.tips.model(0).last_sample_time();
  int zero_reads = 0;
  // Read every physics step for 10 s: the simulation's summed time lands a hair before some sampling
  // instants, which must neither restart the sensor (an unloaded reading, a replayed noise stream) nor fail.
  const int steps = static_cast<int>(std::lround(10.0 / b.world->timestep()));
  for (int i = 0; i < steps; ++i) {
    REQUIRE(b.world->Step(1).ok());
    const tb::Result<tb::TactileFrame> r = b.tips.Read();
    REQUIRE(r.ok());
    zero_reads += r.value.tips[0].sum() == 0.0 ? 1 : 0;
    const double t = b.tips.model(0).last_sample_time();
    if (t != last_t) {
      CHECK_THAT(t - last_t, WithinAbs(0.1, 1e-6));  // one 10 Hz sample per 0.1 s, none lost or repeated
      last_t = t;
      seen.push_back(r.value.tips[0].q);
    }
  }
  CHECK(zero_reads == 0);
  REQUIRE(seen.size() >= 99);
  // Relative noise 4 % on ~400 counts: two identical four-quadrant readings are very unlikely; a restarted
  // noise stream would repeat them.
  std::sort(seen.begin(), seen.end());
  const auto distinct = std::unique(seen.begin(), seen.end()) - seen.begin();
  CHECK(distinct >= static_cast<long>(seen.size()) - 2);
}

TEST_CASE("a push on the pad's end face (not its sensing face) is not sensed and is no fault",
          "[sim][tactile_driver]") {
  Bench b(Quiet("micronav"));
  // The rod lies across the north end of the pad box at mid-thickness (the pad is 6 mm thick above its face
  // at kPadZ + 1 mm), 0.5 mm beyond its end face at x = +15 mm; the gripper then moves 2 mm north.
  b.Place("tactile_ridge", tb::Vec3(0.017, 0, kPadZ + 0.001 + 0.003 + 0.0015));
  tb::Pose target = b.work;
  target.translation().x() += 0.002;
  REQUIRE(tb::MoveLinear(b.robot, target, 0.01, Loose()).stop == tb::MoveStop::kReached);
  REQUIRE(tb::Wait(b.robot, 0.3).ok());
  REQUIRE(b.PadNormalForce() > 0.5);  // MuJoCo does see a contact on the pad geom
  const tb::Result<tb::TactileFrame> r = b.tips.Read();
  REQUIRE(r.ok());
  CHECK(r.value.tips[0].valid);
  CHECK(r.value.tips[0].sum() == 0.0);
  CHECK(b.tips.last_contacts(0).empty());
}

TEST_CASE("MoveLinear's touch guard compares newtons through the FSR tips' calibrated inverse",
          "[sim][tactile_driver]") {
  // Pressing the left pad down onto the scale at 5 mm/s with a 3 N touch guard: through the readout
  // the guard trips once the pad carries about 3 N (the referee's contact force), whereas comparing
  // raw counts as if they were newtons trips on the first sample that conducts (the FSRs' break
  // force and the 10 Hz sampling put that near 1.4 N here), at a fraction of it.
  const tb::haptics::FsrTouchReadout readout;
  double force_at_stop[2] = {0, 0};
  for (int with_readout = 0; with_readout < 2; ++with_readout) {
    Bench b(Quiet("microjoystick"));
    b.Place("tactile_scale", tb::Vec3(0, 0, kPadZ));
    tb::Pose target = b.work;
    target.translation().z() -= 0.006;
    tb::Guard g = NoGuard();
    g.max_touch = 3.0;
    g.readout = with_readout ? &readout : nullptr;
    const tb::MoveResult r = tb::MoveLinear(b.robot, target, 0.005, g);
    REQUIRE(r.stop == tb::MoveStop::kTouch);
    force_at_stop[with_readout] = b.PadNormalForce();
    if (with_readout) {
      const tb::Result<tb::TactileFrame> f = b.tips.Read();
      REQUIRE(f.ok());
      CHECK(readout.TipNewtons(f.value.tips[0], 0) > 3.0);
      CHECK(f.value.tips[0].sum() > 50.0);  // counts, not newtons
    }
  }
  INFO("pad force at the stop: counts " << force_at_stop[0] << " N, newtons " << force_at_stop[1] << " N");
  // 10 Hz samples at 5 mm/s: the pad sinks ≤ 0.5 mm per sample, so the stop lands within a few N.
  CHECK(force_at_stop[1] > 2.4);
  CHECK(force_at_stop[1] < 8.0);
  CHECK(force_at_stop[0] < 0.7 * force_at_stop[1]);
}
