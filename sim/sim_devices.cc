#include "sim/sim_devices.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "sim/mujoco_errors.h"

namespace tb {
namespace {

// Runs a lookup that throws MujocoError and turns it into a configure failure.
template <class F>
Status Lookup(F&& f) {
  try {
    f();
  } catch (const MujocoError& e) {
    return {StatusCode::kInvalidArgument, e.what()};
  }
  return Status::Ok();
}

Eigen::Matrix3d XMat(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat +
                                                                        9 * static_cast<std::ptrdiff_t>(body));
}

}  // namespace

Status SimClock::SleepFor(double seconds) {
  if (!(seconds >= 0.0)) return {StatusCode::kInvalidArgument, "sleep_for needs seconds >= 0"};
  // Round to whole steps; a request shorter than half a step still advances one step.
  const int n = std::max(1, static_cast<int>(std::lround(seconds / world_->timestep())));
  return world_->Step(n);
}

// ---------------------------------------------------------------------------------------------
SimEndEffector::SimEndEffector(SimWorld* world, SafetyLimits limits, GripperNames names)
    : EndEffector("sim_end_effector", std::move(limits)), world_(world), names_(std::move(names)) {}

Status SimEndEffector::OnConfigure() {
  return Lookup([&] {
    const mjModel* m = world_->model();
    const int target = world_->RequireId(mjOBJ_BODY, names_.target_mocap);
    mocap_ = m->body_mocapid[target];
    if (mocap_ < 0) throw MujocoError(world_->path() + ": body '" + names_.target_mocap + "' is not mocap");
    mount_ = world_->RequireId(mjOBJ_BODY, names_.mount);
    palm_ = world_->RequireId(mjOBJ_BODY, names_.palm);
    const int fs = world_->RequireId(mjOBJ_SENSOR, names_.ft_force);
    const int ts = world_->RequireId(mjOBJ_SENSOR, names_.ft_torque);
    ft_force_adr_ = m->sensor_adr[fs];
    ft_torque_adr_ = m->sensor_adr[ts];
    ft_site_ = m->sensor_objid[fs];
    tool_mass_ = m->body_subtreemass[palm_];
  });
}

SimEndEffector::~SimEndEffector() {
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
}

Status SimEndEffector::OnActivate() {
  // Gravity compensation of mount + tool, applied to the mount (arm side of the F/T sensor).
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
  controller_id_ = world_->AddController([this](const mjModel* m, mjData* d) {
    const double mass = m->body_subtreemass[mount_];
    const Vec3 f = -mass * Vec3(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
    const Vec3 c_all(d->subtree_com[3 * static_cast<std::ptrdiff_t>(mount_)],
                     d->subtree_com[3 * static_cast<std::ptrdiff_t>(mount_) + 1],
                     d->subtree_com[3 * static_cast<std::ptrdiff_t>(mount_) + 2]);
    const Vec3 c_mount(d->xipos[3 * static_cast<std::ptrdiff_t>(mount_)],
                       d->xipos[3 * static_cast<std::ptrdiff_t>(mount_) + 1],
                       d->xipos[3 * static_cast<std::ptrdiff_t>(mount_) + 2]);
    const Vec3 t = (c_all - c_mount).cross(f);
    for (int i = 0; i < 3; ++i) {
      d->xfrc_applied[6 * mount_ + i] = f[i];
      d->xfrc_applied[6 * mount_ + 3 + i] = t[i];
    }
  });
  return EndEffector::OnActivate();
}

Status SimEndEffector::OnDeactivate() {
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
  controller_id_ = -1;
  for (int i = 0; i < 6; ++i) world_->mutable_data()->xfrc_applied[6 * mount_ + i] = 0.0;
  return Status::Ok();
}

void SimEndEffector::OnRecover() { OnDeactivate(); }

Status SimEndEffector::DoWriteSetpoint(const Pose& X_WE) {
  mjData* d = world_->mutable_data();
  const Vec3 p = X_WE.translation();
  const Quat q(X_WE.linear());
  for (int i = 0; i < 3; ++i) d->mocap_pos[3 * mocap_ + i] = p[i];
  d->mocap_quat[4 * mocap_ + 0] = q.w();
  d->mocap_quat[4 * mocap_ + 1] = q.x();
  d->mocap_quat[4 * mocap_ + 2] = q.y();
  d->mocap_quat[4 * mocap_ + 3] = q.z();
  return Status::Ok();
}

Result<EndEffectorState> SimEndEffector::DoRead() {
  // After a divergence MuJoCo has reset the state: nothing read now would be a measurement.
  if (world_->diverged()) return {Fault("simulation diverged: " + world_->divergence()), {}};
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  EndEffectorState s;
  s.stamp = d->time;
  s.X_WE.setIdentity();
  s.X_WE.linear() = XMat(d, mount_);
  s.X_WE.translation() =
      Vec3(d->xpos[3 * static_cast<std::ptrdiff_t>(mount_)], d->xpos[3 * static_cast<std::ptrdiff_t>(mount_) + 1],
           d->xpos[3 * static_cast<std::ptrdiff_t>(mount_) + 2]);
  const double* mq = d->mocap_quat + 4 * static_cast<std::ptrdiff_t>(mocap_);
  s.setpoint.setIdentity();
  s.setpoint.linear() = Quat(mq[0], mq[1], mq[2], mq[3]).normalized().toRotationMatrix();
  s.setpoint.translation() = Vec3(d->mocap_pos[3 * static_cast<std::ptrdiff_t>(mocap_)],
                                  d->mocap_pos[3 * static_cast<std::ptrdiff_t>(mocap_) + 1],
                                  d->mocap_pos[3 * static_cast<std::ptrdiff_t>(mocap_) + 2]);

  // The sensor gives the force/torque the mount exerts on the tool, in the site frame. Quasi-static
  // balance: F_env = -F_mount - m g (tool compensation, as a real F/T driver does with a known load).
  const Eigen::Matrix3d R_WS = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      d->site_xmat + 9 * static_cast<std::ptrdiff_t>(ft_site_));
  const Vec3 p_site(d->site_xpos[3 * static_cast<std::ptrdiff_t>(ft_site_)],
                    d->site_xpos[3 * static_cast<std::ptrdiff_t>(ft_site_) + 1],
                    d->site_xpos[3 * static_cast<std::ptrdiff_t>(ft_site_) + 2]);
  const Vec3 f_mount =
      R_WS * Vec3(d->sensordata[ft_force_adr_], d->sensordata[ft_force_adr_ + 1], d->sensordata[ft_force_adr_ + 2]);
  const Vec3 t_mount =
      R_WS * Vec3(d->sensordata[ft_torque_adr_], d->sensordata[ft_torque_adr_ + 1], d->sensordata[ft_torque_adr_ + 2]);
  const Vec3 g(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  const Vec3 com(d->subtree_com[3 * static_cast<std::ptrdiff_t>(palm_)],
                 d->subtree_com[3 * static_cast<std::ptrdiff_t>(palm_) + 1],
                 d->subtree_com[3 * static_cast<std::ptrdiff_t>(palm_) + 2]);
  const Vec3 weight = tool_mass_ * g;
  s.wrench.force = -f_mount - weight;
  const Vec3 t_env_site = -t_mount - (com - p_site).cross(weight);
  // Moment about the TCP: M_tcp = M_site + (p_site - p_tcp) x F.
  s.wrench.torque = t_env_site + (p_site - s.X_WE.translation()).cross(s.wrench.force);
  return {Status::Ok(), s};
}

// ---------------------------------------------------------------------------------------------
SimGripper::SimGripper(SimWorld* world, SafetyLimits limits, GripperNames names, SimGripperGains gains)
    : Gripper("sim_gripper", std::move(limits)), world_(world), names_(std::move(names)), gains_(gains) {}

SimGripper::~SimGripper() {
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
}

Status SimGripper::OnConfigure() {
  return Lookup([&] {
    const mjModel* m = world_->model();
    tendon_ = world_->RequireId(mjOBJ_TENDON, names_.width_tendon);
    actuator_ = world_->RequireId(mjOBJ_ACTUATOR, names_.jaw_actuator);
    // The jaw range follows from the joints the width tendon spans.
    double lo = 0.0, hi = 0.0;
    for (int w = m->tendon_adr[tendon_]; w < m->tendon_adr[tendon_] + m->tendon_num[tendon_]; ++w) {
      if (m->wrap_type[w] != mjWRAP_JOINT) continue;
      const int j = m->wrap_objid[w];
      const double c = m->wrap_prm[w];
      lo += c * m->jnt_range[2 * static_cast<std::ptrdiff_t>(j)];
      hi += c * m->jnt_range[2 * j + 1];
    }
    info_.min_width = std::min(lo, hi);
    info_.max_width = std::max(lo, hi);
    info_.max_force =
        m->actuator_ctrlrange[2 * actuator_ + 1] * m->actuator_gear[6 * static_cast<std::ptrdiff_t>(actuator_)];
    if (!(info_.max_width > info_.min_width)) {
      throw MujocoError(world_->path() + ": tendon '" + names_.width_tendon + "' spans no limited joints");
    }
  });
}

Status SimGripper::OnActivate() {
  const mjData* d = world_->data();
  ref_ = d->ten_length[tendon_];
  cmd_ = GripperCommand{};  // hold the current width with the default speed and force
  cmd_.width = ref_;
  still_ = true;
  still_since_ = d->time - gains_.still_time;
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
  controller_id_ = world_->AddController([this](const mjModel* m, mjData* dd) { Control(m, dd); });
  return Status::Ok();
}

Status SimGripper::OnDeactivate() {
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
  controller_id_ = -1;
  world_->mutable_data()->ctrl[actuator_] = 0.0;
  return Status::Ok();
}

void SimGripper::OnRecover() { OnDeactivate(); }

Status SimGripper::DoCommand(const GripperCommand& cmd) {
  cmd_ = cmd;
  // Start the reference from the measured width so a new command never jumps.
  ref_ = world_->data()->ten_length[tendon_];
  still_ = false;
  return Status::Ok();
}

void SimGripper::Control(const mjModel* m, mjData* d) {
  const double dt = m->opt.timestep;
  const double w = d->ten_length[tendon_];
  const double wdot = d->ten_velocity[tendon_];
  double vref = 0.0;
  const double step = cmd_.speed * dt;
  if (std::abs(cmd_.width - ref_) > step) {
    vref = cmd_.width > ref_ ? cmd_.speed : -cmd_.speed;
    ref_ += vref * dt;
  } else {
    ref_ = cmd_.width;
  }
  const double f = gains_.kp * (ref_ - w) + gains_.kd * (vref - wdot);
  d->ctrl[actuator_] = std::clamp(f, -cmd_.force, cmd_.force);

  const bool slow = std::abs(wdot) < gains_.still_speed && ref_ == cmd_.width;
  if (!slow) {
    still_ = false;
  } else if (!still_) {
    still_ = true;
    still_since_ = d->time;
  }
}

Result<GripperState> SimGripper::DoRead() {
  if (world_->diverged()) return {Fault("simulation diverged: " + world_->divergence()), {}};
  const mjData* d = world_->data();
  GripperState s;
  s.stamp = d->time;
  s.width = d->ten_length[tendon_];
  s.width_rate = d->ten_velocity[tendon_];
  s.target_width = cmd_.width;
  s.moving = !(still_ && d->time - still_since_ >= gains_.still_time);
  s.stalled = !s.moving && std::abs(s.width - cmd_.width) > gains_.stall_gap;
  return {Status::Ok(), s};
}

// ---------------------------------------------------------------------------------------------
SimFingertips::SimFingertips(SimWorld* world, GripperNames names)
    : FingertipSensor("sim_fingertips"), world_(world), names_(std::move(names)) {}

std::vector<TipInfo> SimFingertips::tips() const {
  const double rate = 1.0 / world_->timestep();
  return {TipInfo{"left", "N", rate}, TipInfo{"right", "N", rate}};
}

Status SimFingertips::OnConfigure() {
  return Lookup([&] {
    const mjModel* m = world_->model();
    const std::array<const std::string*, 2> pads{&names_.pad_left, &names_.pad_right};
    const std::array<const std::string*, 2> fingers{&names_.finger_left, &names_.finger_right};
    for (int k = 0; k < 2; ++k) {
      pad_geom_[k] = world_->RequireId(mjOBJ_GEOM, *pads[k]);
      pad_site_[k] = world_->RequireId(mjOBJ_SITE, *pads[k]);
      finger_geom_[k] = world_->RequireId(mjOBJ_GEOM, *fingers[k]);
      // Cell radius from the north cell site, if the model has one.
      const int n = mj_name2id(m, mjOBJ_SITE, (*pads[k] + "_n").c_str());
      if (n >= 0) {
        const Eigen::Map<const Vec3> pn(m->site_pos + 3 * static_cast<std::ptrdiff_t>(n)),
            pc(m->site_pos + 3 * static_cast<std::ptrdiff_t>(pad_site_[k]));
        cell_r_[k] = std::max(1e-4, (pn - pc).norm());
      }
    }
  });
}

Result<TactileFrame> SimFingertips::DoRead() {
  if (world_->diverged()) return {Fault("simulation diverged: " + world_->divergence()), {}};
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  TactileFrame f;
  f.stamp = d->time;
  f.tips.assign(2, QuadrantReading{});
  f.outer.assign(2, 0.0);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    for (int k = 0; k < 2; ++k) {
      const bool on_pad = c.geom1 == pad_geom_[k] || c.geom2 == pad_geom_[k];
      const bool on_finger = c.geom1 == finger_geom_[k] || c.geom2 == finger_geom_[k];
      if (!on_pad && !on_finger) continue;
      mjtNum force[6];
      mj_contactForce(m, d, i, force);
      const double fn = std::max(0.0, force[0]);
      if (on_finger) {
        f.outer[k] += fn;
        continue;
      }
      const int s = pad_site_[k];
      const Eigen::Matrix3d R_WT = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
          d->site_xmat + 9 * static_cast<std::ptrdiff_t>(s));
      const Vec3 p_T = R_WT.transpose() * (Vec3(c.pos[0], c.pos[1], c.pos[2]) -
                                           Vec3(d->site_xpos[3 * static_cast<std::ptrdiff_t>(s)],
                                                d->site_xpos[3 * static_cast<std::ptrdiff_t>(s) + 1],
                                                d->site_xpos[3 * static_cast<std::ptrdiff_t>(s) + 2]));
      // Lever rule on each axis pair; a contact beyond the cells loads only the nearer one.
      const double r = cell_r_[k];
      const double x = std::clamp(p_T.x() / r, -1.0, 1.0);
      const double y = std::clamp(p_T.y() / r, -1.0, 1.0);
      auto& q = f.tips[k].q;
      q[static_cast<int>(Quadrant::kNorth)] += 0.25 * fn * (1.0 + x);
      q[static_cast<int>(Quadrant::kSouth)] += 0.25 * fn * (1.0 - x);
      q[static_cast<int>(Quadrant::kEast)] += 0.25 * fn * (1.0 + y);
      q[static_cast<int>(Quadrant::kWest)] += 0.25 * fn * (1.0 - y);
    }
  }
  return {Status::Ok(), f};
}

}  // namespace tb
