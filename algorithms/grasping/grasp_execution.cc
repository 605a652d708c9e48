#include "algorithms/grasping/grasp_execution.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tb {
namespace {

// A failed device call ends the trial: a safety limit is an unreachable pose; anything else (a
// device fault, a timeout, a lost line) is a hardware fault, which the trial runner turns into a
// sim error when the simulation diverged.
bool Failed(const Status& s, ExecutionLog* log) {
  if (s.ok()) return false;
  log->outcome = s.code() == StatusCode::kLimitExceeded ? Outcome::kUnreachable : Outcome::kHardwareFault;
  log->detail = s.ToString();
  return true;
}

bool MoveFailed(const MoveResult& r, ExecutionLog* log) {
  if (r.stop == MoveStop::kReached) return false;
  log->stop_reason = ToString(r.stop);
  switch (r.stop) {
    case MoveStop::kFault:
      log->outcome = Outcome::kHardwareFault;
      break;
    case MoveStop::kSafetyLimit:
      // Exceeding the safety force is a (hard) collision; any other refused limit means the motion
      // cannot be done as asked.
      log->outcome =
          r.status.message().find("wrist force") != std::string::npos ? Outcome::kEarlyContact : Outcome::kUnreachable;
      break;
    case MoveStop::kTimeout:
      log->outcome = Outcome::kUnreachable;
      break;
    default:
      log->outcome = Outcome::kEarlyContact;
      break;
  }
  log->detail = r.status.ok() ? std::string("stopped: ") + ToString(r.stop) : r.status.ToString();
  return true;
}

// The largest outer-side (finger back) touch of the current tactile frame, N; -1 without a sensor.
double OuterTouch(Robot& robot) {
  if (robot.tactile == nullptr) return -1.0;
  Result<TactileFrame> t = robot.tactile->Read();
  if (!t.ok() || t.value.outer.empty()) return -1.0;
  double hi = 0.0;
  for (double o : t.value.outer) hi = std::max(hi, o);
  return hi;
}

bool Holding(Robot& robot, const GraspPlan& plan, const ExecutionParams& p, double width_after_close, double* width) {
  Result<GripperState> g = robot.gripper->Read();
  if (!g.ok()) return false;
  *width = g.value.width;
  // With touch sensing, holding is touch on both pads (or both outer sides) and jaws not closed
  // empty: an object that turns in the jaws (a plate pinched at its rim) narrows the width but is
  // still held. Without it, a width that shrank by more than drop_width_delta means letting go.
  const bool touch = robot.tactile != nullptr;
  if (plan.close) {
    if (g.value.width <= p.empty_width) return false;
    if (!touch && width_after_close - g.value.width > p.drop_width_delta) return false;
  } else {
    // Opening against the object: letting go shows as the jaws opening further.
    if (g.value.width - width_after_close > p.drop_width_delta) return false;
    if (g.value.width >= robot.gripper->info().max_width - p.empty_width) return false;
  }
  if (robot.tactile != nullptr) {
    Result<TactileFrame> t = robot.tactile->Read();
    if (!t.ok()) return false;
    if (plan.close) {
      for (size_t k = 0; k < t.value.tips.size(); ++k) {
        if (TipNewtons(t.value.tips[k], static_cast<int>(k), p.readout) < p.hold_touch) return false;
      }
    } else {
      // The pads face each other; an opening grasp bears on the fingers' outer sides.
      if (t.value.outer.empty()) return false;
      for (double o : t.value.outer) {
        if (o < p.hold_touch) return false;
      }
    }
  }
  return true;
}

}  // namespace

ExecutionLog ExecuteGrasp(Robot& robot, const GraspPlan& plan, const ExecutionParams& p, ExecutionObserver* observer) {
  ExecutionLog log;
  auto phase = [&](Phase ph) {
    if (observer != nullptr) observer->OnPhase(ph);
  };
  phase(Phase::kStart);
  const SafetyLimits& lim = robot.arm->limits();
  const Vec3 approach = plan.X_WE.linear().col(2);
  Pose pre = plan.X_WE;
  pre.translation() -= p.pregrasp_distance * approach;
  Pose lift = plan.X_WE;
  lift.translation().z() += p.lift_height;
  for (const Pose* X : std::initializer_list<const Pose*>{&pre, &plan.X_WE, &lift}) {
    if (!lim.workspace.contains(X->translation())) {
      log.outcome = Outcome::kUnreachable;
      log.detail = "a waypoint lies outside the workspace";
      return log;
    }
  }
  const GripperInfo jaw = robot.gripper->info();
  if (plan.opening < jaw.min_width || plan.opening > jaw.max_width) {
    log.outcome = Outcome::kUnreachable;
    log.detail = "initial opening outside the jaw range";
    return log;
  }

  // Pre-shape the jaws, then transfer to the pre-grasp; contact on the way is an early failure.
  GripResult pre_shape = GripperMoveAndWait(robot, {plan.opening, std::min(0.1, lim.max_finger_speed), p.grip_force});
  if (Failed(pre_shape.status, &log)) return log;
  Guard transfer;
  transfer.max_force = p.approach_max_force;
  transfer.max_touch = p.approach_max_touch;
  transfer.settle_timeout = 2.0;
  transfer.readout = p.readout;
  transfer.tolerance = 0.005;
  // Via the safe plane (ExecutionParams::transfer_height): every leg starts and ends above the
  // objects except the last, which comes straight down onto the pre-grasp.
  if (p.transfer_height > 0 && pre.translation().z() < p.transfer_height) {
    Result<EndEffectorState> now = robot.arm->Read();
    if (Failed(now.status, &log)) return log;
    std::vector<Pose> legs;
    if (now.value.X_WE.translation().z() < p.transfer_height) {
      Pose up = now.value.X_WE;
      up.translation().z() = p.transfer_height;
      legs.push_back(up);
    }
    Pose above = pre;
    above.translation().z() = p.transfer_height;
    legs.push_back(above);
    for (const Pose& X : legs) {
      if (!lim.workspace.contains(X.translation())) break;  // the direct leg below still applies
      if (MoveFailed(MoveLinear(robot, X, p.transfer_speed, transfer), &log)) return log;
    }
  }
  if (MoveFailed(MoveLinear(robot, pre, p.transfer_speed, transfer), &log)) return log;
  phase(Phase::kTransferred);

  // Guarded approach along the approach direction.
  Guard approach_guard = transfer;
  approach_guard.tolerance = 0.002;
  const MoveResult appr = MoveLinear(robot, plan.X_WE, p.approach_speed, approach_guard);
  log.approach_travel = appr.travelled;
  log.peak_force = appr.peak_force;
  log.stop_reason = ToString(appr.stop);
  if (MoveFailed(appr, &log)) return log;
  phase(Phase::kApproached);

  // Close on (or open against) the object with the force limit.
  const double goal = plan.close ? jaw.min_width : jaw.max_width;
  GripResult grip = GripperMoveAndWait(robot, {goal, p.close_speed, p.grip_force}, 4.0);
  if (grip.status.code() != StatusCode::kTimeout && Failed(grip.status, &log)) return log;
  log.width_after_close = grip.state.width;
  phase(Phase::kGripped);
  if (plan.close) {
    if (grip.state.width <= p.empty_width) {
      log.outcome = Outcome::kClosedEmpty;
      log.detail = "jaws closed to " + std::to_string(grip.state.width * 1000) + " mm";
      log.width_final = grip.state.width;
      return log;
    }
    if (plan.pinch && p.max_pinch_width > 0 && grip.state.width > p.max_pinch_width) {
      log.outcome = Outcome::kTooWide;
      log.detail = "pinch stopped at " + std::to_string(grip.state.width * 1000) + " mm";
      log.width_final = grip.state.width;
      return log;
    }
  } else if (plan.side_contact) {
    const double outer = OuterTouch(robot);
    if (outer < p.side_touch) {
      log.outcome = Outcome::kNoSideContact;
      log.detail = outer < 0 ? "no side contact: no tactile sensor with outer-side touch"
                             : "no side contact after opening (outer touch " + std::to_string(outer) + " N)";
      log.width_final = grip.state.width;
      return log;
    }
  } else if (grip.state.width >= jaw.max_width - p.empty_width) {
    log.outcome = Outcome::kOpenedNoContact;
    log.detail = "jaws opened fully without contact";
    log.width_final = grip.state.width;
    return log;
  }

  // Lift and hold; any move failure now is reported, contact guards are off (we carry a load).
  Guard carry;
  carry.max_force = 0.0;
  carry.max_touch = 0.0;
  carry.settle_timeout = 1.0;
  carry.tolerance = 0.005;
  if (MoveFailed(MoveLinear(robot, lift, p.lift_speed, carry), &log)) return log;
  phase(Phase::kLifted);
  if (Failed(Wait(robot, p.hold_time), &log)) return log;
  phase(Phase::kHeld);
  if (p.shake) {
    for (int i = 0; i < p.shake_cycles; ++i) {
      for (double side : {1.0, -1.0}) {
        Pose X = lift;
        X.translation() += side * p.shake_amplitude * lift.linear().col(0);
        if (MoveFailed(MoveLinear(robot, X, p.shake_speed, carry), &log)) return log;
      }
    }
    if (MoveFailed(MoveLinear(robot, lift, p.shake_speed, carry), &log)) return log;
  }
  const bool held = Holding(robot, plan, p, log.width_after_close, &log.width_final);
  log.outcome = held ? Outcome::kSuccess : Outcome::kLost;
  if (!held) log.detail = "width/touch lost after lifting";
  phase(Phase::kDone);
  return log;
}

}  // namespace tb
