#include "devices/motion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tb {

const char* ToString(MoveStop stop) {
  switch (stop) {
    case MoveStop::kReached:
      return "reached";
    case MoveStop::kForce:
      return "force";
    case MoveStop::kTouch:
      return "touch";
    case MoveStop::kSafetyLimit:
      return "safety_limit";
    case MoveStop::kTimeout:
      return "timeout";
    case MoveStop::kFault:
      return "fault";
  }
  return "unknown";
}

namespace {

// Trapezoidal progress in [0, 1]: accelerate for ta, cruise, decelerate for ta; total time T.
double TrapezoidProgress(double t, double T, double ta) {
  if (t >= T) return 1.0;
  if (t <= 0.0) return 0.0;
  const double vmax = 1.0 / (T - ta);  // progress rate while cruising
  if (t < ta) return 0.5 * vmax * t * t / ta;
  if (t > T - ta) {
    const double r = T - t;
    return 1.0 - 0.5 * vmax * r * r / ta;
  }
  return vmax * (t - 0.5 * ta);
}

// Checks the guards on one sample; returns true and fills `stop` when the motion must stop.
// `dir` is the commanded direction of motion: above the safety force a move that backs away from the
// contact (along the force) may go on, so the arm can always retreat.
bool GuardTripped(Robot& robot, const Guard& guard, const EndEffectorState& ee, const Vec3& dir, MoveResult* out) {
  const double f = ee.wrench.force.norm();
  out->peak_force = std::max(out->peak_force, f);
  if (f > robot.arm->limits().max_wrist_force && dir.dot(ee.wrench.force) <= 0.0) {
    out->stop = MoveStop::kSafetyLimit;
    out->status = {StatusCode::kLimitExceeded, "wrist force " + std::to_string(f) + " N above the safety limit"};
    return true;
  }
  if (guard.max_force > 0.0 && f > guard.max_force) {
    out->stop = MoveStop::kForce;
    return true;
  }
  if (guard.max_touch > 0.0 && robot.tactile != nullptr) {
    Result<TactileFrame> tf = robot.tactile->Read();
    if (!tf.ok()) {
      out->stop = MoveStop::kFault;
      out->status = tf.status;
      return true;
    }
    bool touched = false;
    for (size_t k = 0; k < tf.value.tips.size(); ++k)
      touched |= TipNewtons(tf.value.tips[k], static_cast<int>(k), guard.readout) > guard.max_touch;
    for (double o : tf.value.outer) touched |= o > guard.max_touch;
    if (touched) {
      out->stop = MoveStop::kTouch;
      return true;
    }
  }
  return false;
}

}  // namespace

MoveResult MoveLinear(Robot& robot, const Pose& target, double speed, const Guard& guard) {
  MoveResult out;
  Clock& clock = *robot.clock;
  EndEffector& arm = *robot.arm;
  const double t0 = clock.now();
  Result<EndEffectorState> st = arm.Read();
  if (!st.ok()) {
    out.stop = MoveStop::kFault;
    out.status = st.status;
    return out;
  }
  const SafetyLimits& lim = arm.limits();
  if (!(speed > 0.0) || speed > lim.max_linear_speed + 1e-12) {
    out.stop = MoveStop::kSafetyLimit;
    out.status = {StatusCode::kLimitExceeded, "requested speed " + std::to_string(speed) + " m/s outside (0, " +
                                                  std::to_string(lim.max_linear_speed) + "]"};
    out.X_WE = st.value.X_WE;
    return out;
  }
  if (!target.translation().allFinite() || !IsRotation(target.linear())) {
    out.stop = MoveStop::kSafetyLimit;
    out.status = {StatusCode::kInvalidArgument, "target pose is not finite or its rotation is not orthonormal"};
    out.X_WE = st.value.X_WE;
    return out;
  }
  if (!lim.workspace.contains(target.translation())) {
    std::ostringstream why;
    why << "target (" << target.translation().transpose() << ") m outside the workspace ["
        << lim.workspace.min().transpose() << "] .. [" << lim.workspace.max().transpose() << "]";
    out.stop = MoveStop::kSafetyLimit;
    out.status = {StatusCode::kLimitExceeded, why.str()};
    out.X_WE = st.value.X_WE;
    return out;
  }

  // Plan from the current setpoint so the stream stays continuous.
  const Pose start = st.value.setpoint;
  const Vec3 p0 = start.translation();
  const Vec3 p1 = target.translation();
  const Quat q0(start.linear());
  const Quat q1(target.linear());
  const double length = (p1 - p0).norm();
  const double angle = AngleBetween(q0, q1);
  const double omega = 0.8 * lim.max_angular_speed;
  const double cruise = std::max(length / speed, angle / omega);
  const double ta = std::min(0.1, cruise);
  const double T = cruise + ta;
  const double dt = clock.period();
  const Vec3 dir = length > 1e-12 ? Vec3((p1 - p0) / length) : Vec3::Zero();

  auto finish = [&](const EndEffectorState& ee) {
    out.X_WE = ee.X_WE;
    out.travelled = (ee.X_WE.translation() - p0).dot(dir);
    out.duration = clock.now() - t0;
    return out;
  };

  EndEffectorState ee = st.value;
  const int n = static_cast<int>(std::ceil(T / dt));
  for (int i = 1; i <= n; ++i) {
    const double s = TrapezoidProgress(i * dt, T, ta);
    Pose sp = Pose::Identity();
    sp.linear() = q0.slerp(s, q1).toRotationMatrix();
    sp.translation() = p0 + s * (p1 - p0);
    if (Status w = arm.WriteSetpoint(sp); !w.ok()) {
      out.stop = w.code() == StatusCode::kLimitExceeded ? MoveStop::kSafetyLimit : MoveStop::kFault;
      out.status = w;
      return finish(ee);
    }
    if (Status c = clock.SleepFor(dt); !c.ok()) {
      out.stop = MoveStop::kFault;
      out.status = c;
      return finish(ee);
    }
    st = arm.Read();
    if (!st.ok()) {
      out.stop = MoveStop::kFault;
      out.status = st.status;
      return finish(ee);
    }
    ee = st.value;
    if (GuardTripped(robot, guard, ee, dir, &out)) return finish(ee);
  }

  // Settle on the target.
  const double settle_end = clock.now() + guard.settle_timeout;
  while ((ee.X_WE.translation() - p1).norm() > guard.tolerance) {
    if (clock.now() >= settle_end) {
      out.stop = MoveStop::kTimeout;
      out.status = {StatusCode::kTimeout, "did not settle within " + std::to_string(guard.tolerance) + " m"};
      return finish(ee);
    }
    if (Status c = clock.SleepFor(dt); !c.ok()) {
      out.stop = MoveStop::kFault;
      out.status = c;
      return finish(ee);
    }
    st = arm.Read();
    if (!st.ok()) {
      out.stop = MoveStop::kFault;
      out.status = st.status;
      return finish(ee);
    }
    ee = st.value;
    if (GuardTripped(robot, guard, ee, dir, &out)) return finish(ee);
  }
  out.stop = MoveStop::kReached;
  return finish(ee);
}

GripResult GripperMoveAndWait(Robot& robot, const GripperCommand& cmd, double timeout) {
  GripResult out;
  Clock& clock = *robot.clock;
  const double t0 = clock.now();
  out.status = robot.gripper->Command(cmd);
  if (!out.status.ok()) return out;
  const double dt = clock.period();
  // Give the jaws a few periods to start before trusting "not moving".
  const double min_time = 5 * dt;
  while (true) {
    if (Status c = clock.SleepFor(dt); !c.ok()) {
      out.status = c;
      break;
    }
    Result<GripperState> r = robot.gripper->Read();
    if (!r.ok()) {
      out.status = r.status;
      break;
    }
    out.state = r.value;
    if (!r.value.moving && clock.now() - t0 >= min_time) break;
    if (clock.now() - t0 > timeout) {
      out.status = {StatusCode::kTimeout, "gripper still moving after " + std::to_string(timeout) + " s"};
      break;
    }
  }
  out.duration = clock.now() - t0;
  return out;
}

Status Wait(Robot& robot, double seconds) {
  // Period by period, so the safety force limit holds while standing still too.
  Clock& clock = *robot.clock;
  const double end = clock.now() + seconds;
  while (clock.now() < end - 0.5 * clock.period()) {
    if (Status s = clock.SleepFor(clock.period()); !s.ok()) return s;
    Result<EndEffectorState> ee = robot.arm->Read();
    if (!ee.ok()) return ee.status;
    const double f = ee.value.wrench.force.norm();
    if (f > robot.arm->limits().max_wrist_force) {
      return {StatusCode::kLimitExceeded,
              "wrist force " + std::to_string(f) + " N above the safety limit while waiting"};
    }
  }
  return Status::Ok();
}

}  // namespace tb
