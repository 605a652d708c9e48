// Simulated implementations of the device interfaces on a SimWorld (MuJoCo 2.2.2).
// They read only what the corresponding real sensor would measure; ground truth is in
// sim/ground_truth.h. All devices share one SimWorld; SimClock::SleepFor() is what advances it.
#pragma once

#include <array>

#include "devices/clock.h"
#include "devices/end_effector.h"
#include "devices/fingertip_sensor.h"
#include "devices/gripper.h"
#include "sim/gripper_names.h"
#include "sim/world.h"

namespace tb {

class SimClock : public Clock {
 public:
  explicit SimClock(SimWorld* world) : world_(world) {}
  Timestamp now() const override { return world_->time(); }
  Status SleepFor(double seconds) override;
  double period() const override { return world_->timestep(); }

 private:
  SimWorld* world_;
};

// TCP pose from the mount body; wrench from the flange F/T sensor with the tool's weight removed.
// The "arm" is the mocap weld (a compliant, impedance-like Cartesian controller) plus gravity
// compensation of the whole gripper applied on the arm side of the F/T sensor, as an arm carries
// its tool: the weld is unloaded in free space, so the TCP does not sag.
class SimEndEffector : public EndEffector {
 public:
  SimEndEffector(SimWorld* world, SafetyLimits limits, GripperNames names = {});
  ~SimEndEffector() override;
  double period() const override { return world_->timestep(); }

 protected:
  Status OnConfigure() override;
  Status OnActivate() override;
  Status OnDeactivate() override;
  void OnRecover() override;
  Status DoWriteSetpoint(const Pose& X_WE) override;
  Result<EndEffectorState> DoRead() override;

 private:
  SimWorld* world_;
  GripperNames names_;
  int mocap_ = -1, mount_ = -1, palm_ = -1, ft_force_adr_ = -1, ft_torque_adr_ = -1, ft_site_ = -1;
  double tool_mass_ = 0.0;  // kg below the F/T sensor (palm, fingers, pads)
  int controller_id_ = -1;
};

struct SimGripperGains {
  double kp = 2000.0;          // N/m (explicit; with the joint damping ~0.7 critical at dt 2 ms)
  double kd = 5.0;             // N·s/m, on top of the implicit finger joint damping
  double still_speed = 0.002;  // m/s: slower than this counts as not moving
  double still_time = 0.03;    // s of stillness before "not moving"
  double stall_gap = 0.002;    // m: stopped this far from the target = stalled
};

// Gripper "firmware": a width trajectory at the commanded speed tracked by a PD loop whose force is
// clamped to the commanded limit; stall detection as on an industrial gripper.
class SimGripper : public Gripper {
 public:
  SimGripper(SimWorld* world, SafetyLimits limits, GripperNames names = {}, SimGripperGains gains = {});
  ~SimGripper() override;
  GripperInfo info() const override { return info_; }

 protected:
  Status OnConfigure() override;
  Status OnActivate() override;
  Status OnDeactivate() override;
  void OnRecover() override;
  Status DoCommand(const GripperCommand& cmd) override;
  Result<GripperState> DoRead() override;

 private:
  void Control(const mjModel* m, mjData* d);
  SimWorld* world_;
  GripperNames names_;
  SimGripperGains gains_;
  GripperInfo info_;
  int tendon_ = -1, actuator_ = -1, controller_id_ = -1;
  GripperCommand cmd_;
  double ref_ = 0.0;          // current reference width, m
  double still_since_ = 0.0;  // sim time the jaws became still
  bool still_ = false;
};

// First, simple fingertip model: each pad rests on four load cells (N, S, E, W at distance r from
// the pad centre, r taken from the model's cell sites). A contact's normal force F at (x, y) in the
// tip frame is shared by lever rule within each axis pair: N,S = F/4 (1 ± x/r), E,W = F/4 (1 ± y/r),
// with x/r and y/r clamped to [-1, 1] (a contact beyond a cell loads only that cell). So the sum is F
// (newtons), no cell reads negative, and (N−S)/sum = x/(2r) is linear in the contact position.
// The FSR model of the paper's sensors is SimTactileFingertips (sim/sim_tactile_fingertips.h).
class SimFingertips : public FingertipSensor {
 public:
  SimFingertips(SimWorld* world, GripperNames names = {});
  std::vector<TipInfo> tips() const override;

 protected:
  Status OnConfigure() override;
  Result<TactileFrame> DoRead() override;

 private:
  SimWorld* world_;
  GripperNames names_;
  std::array<int, 2> pad_geom_{-1, -1}, pad_site_{-1, -1}, finger_geom_{-1, -1};
  std::array<double, 2> cell_r_{0.008, 0.008};
};

}  // namespace tb
