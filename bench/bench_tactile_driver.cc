// Cost of the FSR fingertip driver (SimTactileFingertips) per physics step, as a percentage of mj_step,
// on a gripper scene while the gripper holds an object (so both pads carry contacts every step).
// Method: the same deterministic hold is simulated twice, without and with the driver; the driver's cost
// is the difference of the controller time per step (SimWorld::Step wall time minus the time inside
// mj_step), and mj_step's own time comes from SimWorld::step_seconds(). Median of several repeats.
// Usage: bench_tactile_driver [scene.xml] [steps]   (defaults: models/scenes/cup.xml, 20000)
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "devices/motion.h"
#include "sim/sim_devices.h"
#include "sim/sim_tactile_fingertips.h"
#include "sim/world.h"

#ifndef TB_SOURCE_DIR_BENCH
#define TB_SOURCE_DIR_BENCH "."
#endif

namespace {

struct Sample {
  double step_us = 0;         // inside mj_step, per step
  double controllers_us = 0;  // the rest of SimWorld::Step, per step
  int pad_contacts = 0;
};

// Grasps the first free object of the scene from above at its origin + (0, 0, z) and holds it; then times
// `steps` steps. preset "" = no fingertip driver.
Sample RunOnce(const std::string& scene, const std::string& preset, int steps) {
  auto world = tb::SimWorld::Load(scene);
  tb::SimClock clock(world.get());
  tb::SimEndEffector arm(world.get(), tb::SafetyLimits{});
  tb::SimGripper gripper(world.get(), tb::SafetyLimits{});
  std::unique_ptr<tb::SimTactileFingertips> tips;
  if (!preset.empty())
    tips = std::make_unique<tb::SimTactileFingertips>(world.get(), tb::MakeSimTactileOptions(preset));
  std::vector<tb::Component*> devices{&arm, &gripper};
  if (tips) devices.push_back(tips.get());
  for (tb::Component* c : devices) {
    if (!c->Configure().ok() || !c->Activate().ok()) {
      std::fprintf(stderr, "bench_tactile_driver: %s failed to start\n", c->name().c_str());
      std::exit(1);
    }
  }
  tb::Robot robot;
  robot.clock = &clock;
  robot.arm = &arm;
  robot.gripper = &gripper;
  // The object: the first free body that is not the gripper.
  const mjModel* m = world->model();
  int body = -1;
  for (int j = 0; j < m->njnt && body < 0; ++j) {
    const int b = m->jnt_bodyid[j];
    if (m->jnt_type[j] == mjJNT_FREE && std::string(mj_id2name(m, mjOBJ_BODY, b)) != "gripper_mount") body = b;
  }
  const mjData* d = world->data();
  const mjtNum* xpos = d->xpos + 3 * static_cast<std::ptrdiff_t>(body);
  const tb::Vec3 p(xpos[0], xpos[1], xpos[2] + 0.05);
  tb::Guard free;
  free.max_force = 0;
  free.max_touch = 0;
  free.tolerance = 0.005;
  tb::Pose X;
  tb::MakeToolPose(p + tb::Vec3(0, 0, 0.1), tb::Vec3(0, 0, -1), tb::Vec3(0, 1, 0), &X);
  tb::GripperMoveAndWait(robot, {0.1, 0.1, 20});
  tb::MoveLinear(robot, X, 0.2, free);
  X.translation() = p;
  tb::MoveLinear(robot, X, 0.05, free);
  tb::GripperMoveAndWait(robot, {0.0, 0.05, 20});
  if (world->diverged()) {
    std::fprintf(stderr, "bench_tactile_driver: %s: the grasp diverged: %s\n", scene.c_str(),
                 world->divergence().c_str());
    std::exit(1);
  }
  // Count the pad contacts of the held state.
  Sample s;
  const int pl = mj_name2id(m, mjOBJ_GEOM, "gripper_pad_left"), pr = mj_name2id(m, mjOBJ_GEOM, "gripper_pad_right");
  for (int i = 0; i < d->ncon; ++i) {
    const int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
    s.pad_contacts += (g1 == pl || g2 == pl || g1 == pr || g2 == pr) ? 1 : 0;
  }
  const double step0 = world->step_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    if (tb::Status st = world->Step(1); !st.ok()) {
      std::fprintf(stderr, "bench_tactile_driver: %s: simulation failed: %s\n", scene.c_str(), st.message().c_str());
      std::exit(1);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double inside = world->step_seconds() - step0;
  s.step_us = 1e6 * inside / steps;
  s.controllers_us = 1e6 * (wall - inside) / steps;
  return s;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scene = argc > 1 ? argv[1] : std::string(TB_SOURCE_DIR_BENCH) + "/models/scenes/cup.xml";
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20000;
  if (steps <= 0) {
    std::fprintf(stderr, "bench_tactile_driver: steps must be a positive integer\n");
    return 2;
  }
  const int repeats = 5;
  std::printf("scene %s, %d steps x %d repeats, holding the scene's first object\n", scene.c_str(), steps, repeats);
  std::printf("%-14s %12s %16s %14s %12s %8s\n", "fingertips", "mj_step_us", "controllers_us", "driver_us", "driver_%",
              "pad_con");
  std::vector<double> base_step, base_ctrl;
  for (int r = 0; r < repeats; ++r) {
    const Sample s = RunOnce(scene, "", steps);
    base_step.push_back(s.step_us);
    base_ctrl.push_back(s.controllers_us);
  }
  std::printf("%-14s %12.2f %16.3f %14s %12s %8s\n", "none", Median(base_step), Median(base_ctrl), "-", "-", "-");
  for (const char* preset : {"microjoystick", "micronav"}) {
    std::vector<double> step, ctrl;
    int contacts = 0;
    for (int r = 0; r < repeats; ++r) {
      const Sample s = RunOnce(scene, preset, steps);
      step.push_back(s.step_us);
      ctrl.push_back(s.controllers_us);
      contacts = s.pad_contacts;
    }
    const double driver = Median(ctrl) - Median(base_ctrl);
    std::printf("%-14s %12.2f %16.3f %14.3f %11.2f%% %8d\n", preset, Median(step), Median(ctrl), driver,
                100.0 * driver / Median(step), contacts);
  }
  return 0;
}
