#include "experiments/tactile_rig.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "sim/mujoco_errors.h"

namespace tb::experiments {

SimTactileOptions MakeTactileOptions(const SensorSpec& s) {
  SimTactileOptions o = MakeSimTactileOptions(s.preset, s.seed, "sensor.preset");
  for (auto& c : o.tip) {
    if (s.nominal_part) {
      c.noise.gain_spread = 0.0;
      c.noise.break_spread = 0.0;
    }
    if (s.share_noise_std >= 0) c.noise.share_noise_std = s.share_noise_std;
    if (s.dead_zone_rad >= 0) {
      c.mechanics.dead_zone_rad = s.dead_zone_rad;
      c.mechanics.knee_rad = std::max(c.mechanics.knee_rad, s.dead_zone_rad + 1e-6);
    }
    if (s.position_gain >= 0) c.mechanics.position_gain = s.position_gain;
    c.dynamics.creep_frac = s.creep_frac;
    c.dynamics.hysteresis_frac = s.hysteresis_frac;
    if (s.sample_rate_hz > 0) c.dynamics.sample_rate_hz = s.sample_rate_hz;
  }
  return o;
}

TactileRig::TactileRig(const std::string& scene_path, const SimTactileOptions& tactile) {
  const SafetyLimits limits;
  world_ = SimWorld::Load(scene_path);
  clock_ = std::make_unique<SimClock>(world_.get());
  arm_ = std::make_unique<SimEndEffector>(world_.get(), limits);
  gripper_ = std::make_unique<SimGripper>(world_.get(), limits);
  tips_ = std::make_unique<SimTactileFingertips>(world_.get(), tactile);
  for (Component* c : std::initializer_list<Component*>{arm_.get(), gripper_.get(), tips_.get()}) {
    if (Status s = c->Configure(); !s.ok()) {
      throw std::runtime_error(scene_path + ": cannot configure " + c->name() + ": " + s.message());
    }
    if (Status s = c->Activate(); !s.ok()) {
      throw std::runtime_error(scene_path + ": cannot activate " + c->name() + ": " + s.message());
    }
  }
  robot_.clock = clock_.get();
  robot_.arm = arm_.get();
  robot_.gripper = gripper_.get();
  robot_.tactile = tips_.get();
}

void TactileRig::PlaceFixture(const std::string& body, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  const int b = world_->RequireId(mjOBJ_BODY, body);
  const int mc = world_->model()->body_mocapid[b];
  if (mc < 0) throw std::runtime_error(world_->path() + ": body '" + body + "' is not a mocap fixture");
  mjData* d = world_->mutable_data();
  const Eigen::Quaterniond q(R);
  for (int i = 0; i < 3; ++i) d->mocap_pos[3 * mc + i] = p[i];
  d->mocap_quat[4 * mc + 0] = q.w();
  d->mocap_quat[4 * mc + 1] = q.x();
  d->mocap_quat[4 * mc + 2] = q.y();
  d->mocap_quat[4 * mc + 3] = q.z();
  world_->Forward();
}

void TactileRig::SetPairFriction(const std::string& geom, double mu) {
  const int g = world_->RequireId(mjOBJ_GEOM, geom);
  mjModel* m = world_->mutable_model();
  int n = 0;
  for (int p = 0; p < m->npair; ++p) {
    if (m->pair_geom1[p] != g && m->pair_geom2[p] != g) continue;
    m->pair_dim[p] = mu > 0.0 ? 3 : 1;
    m->pair_friction[5 * static_cast<std::ptrdiff_t>(p)] = mu;
    m->pair_friction[5 * p + 1] = mu;
    ++n;
  }
  if (n == 0) throw std::runtime_error(world_->path() + ": no contact pair involves geom '" + geom + "'");
}

void TactileRig::SetBodyMass(const std::string& body, double mass_kg) {
  const int b = world_->RequireId(mjOBJ_BODY, body);
  mjModel* m = world_->mutable_model();
  if (!(m->body_mass[b] > 0.0) || !(mass_kg > 0.0)) {
    throw std::runtime_error(world_->path() + ": body '" + body + "': mass " + std::to_string(mass_kg) +
                             " kg: expected > 0 on a body that has mass");
  }
  const double k = mass_kg / m->body_mass[b];
  m->body_mass[b] = mass_kg;
  for (int i = 0; i < 3; ++i) m->body_inertia[3 * b + i] *= k;
  // Keep the derived subtree masses consistent (drivers use them for weight compensation). Parents come
  // before their children in MuJoCo's body order.
  for (int i = 0; i < m->nbody; ++i) m->body_subtreemass[i] = m->body_mass[i];
  for (int i = m->nbody - 1; i > 0; --i) m->body_subtreemass[m->body_parentid[i]] += m->body_subtreemass[i];
  world_->Forward();
}

void TactileRig::PlaceFreeBody(const std::string& body, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  const int b = world_->RequireId(mjOBJ_BODY, body);
  const mjModel* m = world_->model();
  const int j = m->body_jntadr[b];
  if (j < 0 || m->jnt_type[j] != mjJNT_FREE) {
    throw std::runtime_error(world_->path() + ": body '" + body + "' has no free joint");
  }
  mjData* d = world_->mutable_data();
  const int a = m->jnt_qposadr[j];
  const Eigen::Quaterniond q(R);
  for (int i = 0; i < 3; ++i) d->qpos[a + i] = p[i];
  d->qpos[a + 3] = q.w();
  d->qpos[a + 4] = q.x();
  d->qpos[a + 5] = q.y();
  d->qpos[a + 6] = q.z();
  const int v = m->jnt_dofadr[j];
  for (int i = 0; i < 6; ++i) d->qvel[v + i] = 0.0;
  world_->Forward();
}

double TactileRig::NormalForce(const std::string& geom, const std::string& body) const {
  const int g = world_->RequireId(mjOBJ_GEOM, geom);
  const int b = world_->RequireId(mjOBJ_BODY, body);
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  double sum = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.efc_address < 0) continue;
    const bool a = c.geom1 == g && m->geom_bodyid[c.geom2] == b;
    const bool r = c.geom2 == g && m->geom_bodyid[c.geom1] == b;
    if (!a && !r) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    sum += f[0];
  }
  return sum;
}

Pose TactileRig::BodyPose(const std::string& body) const {
  const int b = world_->RequireId(mjOBJ_BODY, body);
  const mjData* d = world_->data();
  Pose X = Pose::Identity();
  X.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * static_cast<std::ptrdiff_t>(b));
  X.translation() =
      Eigen::Vector3d(d->xpos[3 * static_cast<std::ptrdiff_t>(b)], d->xpos[3 * static_cast<std::ptrdiff_t>(b) + 1],
                      d->xpos[3 * static_cast<std::ptrdiff_t>(b) + 2]);
  return X;
}

Pose TactileRig::BenchPose(const Eigen::Vector3d& pad_point) const {
  const double half = 0.5 * world_->data()->ten_length[world_->RequireId(mjOBJ_TENDON, "gripper_width")];
  Pose X = Pose::Identity();
  MakeToolPose(pad_point - Eigen::Vector3d(0, 0, half), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1), &X);
  return X;
}

Status TactileRig::GoToBench(const Eigen::Vector3d& pad_point, double speed) {
  const GripResult g = GripperMoveAndWait(robot_, {gripper_->info().max_width, 0.1, 20.0});
  if (!g.status.ok()) return g.status;
  Guard free;
  free.max_force = 0;
  free.max_touch = 0;
  free.settle_timeout = 2.0;
  const MoveResult r = MoveLinear(robot_, BenchPose(pad_point), speed, free);
  if (r.stop != MoveStop::kReached) {
    return r.status.ok() ? Status{StatusCode::kTimeout, std::string("bench move: ") + ToString(r.stop)} : r.status;
  }
  return Status::Ok();
}

HostReading HostTip::Read(const QuadrantReading& r) const {
  HostReading h;
  if (!r.valid) return h;
  h.conductance_s = haptics::CountsToConductance(readout, r.q);
  h.force_n = haptics::QuadrantForces(cal, h.conductance_s);
  double g = 0, f = 0;
  for (int i = 0; i < 4; ++i) {
    g += h.conductance_s[i];
    f += h.force_n[i];
  }
  if (g <= 0.0 || f <= 0.0) return h;
  h.force_estimate_n = cal.ForceFromSum(g);
  for (int i = 0; i < 4; ++i) h.share[i] = h.force_n[i] / f;
  h.p = haptics::DirectionVector(h.force_n);
  h.valid = true;
  return h;
}

Status MoveSetpoint(Robot& robot, const Pose& target, double speed) {
  Result<EndEffectorState> st = robot.arm->Read();
  if (!st.ok()) return st.status;
  const Pose start = st.value.setpoint;
  const Eigen::Vector3d p0 = start.translation(), p1 = target.translation();
  const double dt = robot.clock->period();
  const int n = std::max(1, static_cast<int>(std::ceil((p1 - p0).norm() / (speed * dt))));
  const Eigen::Quaterniond q0(start.linear()), q1(target.linear());
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    Pose sp = Pose::Identity();
    sp.linear() = q0.slerp(s, q1).toRotationMatrix();
    sp.translation() = p0 + s * (p1 - p0);
    if (Status w = robot.arm->WriteSetpoint(sp); !w.ok()) return w;
    if (Status c = robot.clock->SleepFor(dt); !c.ok()) return c;
  }
  return Status::Ok();
}

TouchResult GuardedTouch(Robot& robot, const HostTip& host, int tip, const Eigen::Vector3d& direction, double speed,
                         double max_travel, double stop_force_n, double hold_s, double stop_latency_s) {
  TouchResult out;
  Result<EndEffectorState> st = robot.arm->Read();
  if (!st.ok()) {
    out.status = st.status;
    return out;
  }
  const Pose start = st.value.setpoint;
  const Eigen::Vector3d dir = direction.normalized();
  const double dt = robot.clock->period();
  const double max_wrist = robot.arm->limits().max_wrist_force;
  Pose sp = start;
  double travel = 0.0;
  // Approach: one setpoint per control period; the tip is read every period (it updates at its own rate).
  double stop_at = -1.0;  // clock time at which the robot actually stops (trigger + latency)
  while (true) {
    Result<TactileFrame> f = robot.tactile->Read();
    if (!f.ok()) {
      out.status = f.status;
      return out;
    }
    const HostReading h = host.Read(f.value.tips.at(static_cast<size_t>(tip)));
    if (!out.contact && h.valid && h.force_estimate_n >= stop_force_n) {
      out.contact = true;
      out.stop_estimate_n = h.force_estimate_n;
      stop_at = robot.clock->now() + stop_latency_s;
    }
    if (out.contact && robot.clock->now() >= stop_at - 1e-9) break;
    if (travel >= max_travel && !out.contact) break;
    travel = std::min(max_travel, travel + speed * dt);
    sp.translation() = start.translation() + travel * dir;
    if (Status w = robot.arm->WriteSetpoint(sp); !w.ok()) {
      out.status = w;
      return out;
    }
    if (Status c = robot.clock->SleepFor(dt); !c.ok()) {
      out.status = c;
      return out;
    }
    st = robot.arm->Read();
    if (!st.ok()) {
      out.status = st.status;
      return out;
    }
    if (st.value.wrench.force.norm() > max_wrist) {
      out.status = {StatusCode::kLimitExceeded, "wrist force above the safety limit during a touch"};
      return out;
    }
  }
  out.travel = travel;
  if (!out.contact) return out;
  // Hold the setpoint; the measurement is the last sample of the hold.
  const double t_end = robot.clock->now() + hold_s;
  double sum = 0.0;
  int n = 0;
  while (robot.clock->now() < t_end - 1e-9) {
    if (Status c = robot.clock->SleepFor(dt); !c.ok()) {
      out.status = c;
      return out;
    }
    Result<TactileFrame> f = robot.tactile->Read();
    if (!f.ok()) {
      out.status = f.status;
      return out;
    }
    out.reading = f.value.tips.at(static_cast<size_t>(tip));
    sum += host.Read(out.reading).force_estimate_n;  // a time average of the held samples
    ++n;
  }
  if (hold_s <= 0.0) {
    Result<TactileFrame> f = robot.tactile->Read();
    if (f.ok()) out.reading = f.value.tips.at(static_cast<size_t>(tip));
  }
  out.host = host.Read(out.reading);
  out.hold_mean_force_n = n > 0 ? sum / n : out.host.force_estimate_n;
  return out;
}

}  // namespace tb::experiments
