#include "algorithms/surfaces/haptic_verification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "algorithms/haptics/calibration.h"
#include "algorithms/haptics/tactile_primitive.h"
#include "devices/motion.h"

namespace tb::surfaces {

void ProbeParams::ValidateOrThrow() const {
  auto bad = [](const std::string& f, const std::string& e) {
    throw std::invalid_argument("ProbeParams." + f + ": expected " + e);
  };
  if (!(start_offset > 0)) bad("start_offset", "> 0 m");
  if (!(overshoot >= 0)) bad("overshoot", ">= 0 m");
  if (!(approach_speed > 0 && approach_speed <= 0.25)) bad("approach_speed", "(0, 0.25] m/s");
  if (!(transfer_speed > 0 && transfer_speed <= 0.25)) bad("transfer_speed", "(0, 0.25] m/s");
  if (!(clearance >= 0)) bad("clearance", ">= 0 m");
  if (!(touch_threshold_n > 0)) bad("touch_threshold_n", "> 0 N");
  if (!(max_wrist_force_n > 0)) bad("max_wrist_force_n", "> 0 N");
  if (!(max_transfer_force_n > 0)) bad("max_transfer_force_n", "> 0 N");
  if (!(hold_s >= 0)) bad("hold_s", ">= 0 s");
  if (tip < 0) bad("tip", ">= 0");
  if (probes_per_surface < 1) bad("probes_per_surface", ">= 1");
  if (max_candidates < 1) bad("max_candidates", ">= 1");
  if (!(min_probe_spacing >= 0)) bad("min_probe_spacing", ">= 0 m");
  if (!(agree_tolerance >= 0)) bad("agree_tolerance", ">= 0 m");
}

const char* ToString(ProbeOutcome o) {
  switch (o) {
    case ProbeOutcome::kContact:
      return "contact";
    case ProbeOutcome::kNoContact:
      return "no_contact";
    case ProbeOutcome::kUnreachable:
      return "unreachable";
    case ProbeOutcome::kFault:
      return "fault";
  }
  return "?";
}

const char* ToString(SurfaceVerdict v) {
  switch (v) {
    case SurfaceVerdict::kValidated:
      return "validated";
    case SurfaceVerdict::kRejected:
      return "rejected";
    case SurfaceVerdict::kUnverified:
      return "unverified";
  }
  return "?";
}

const char* ToString(TactileNormalSource s) {
  switch (s) {
    case TactileNormalSource::kNone:
      return "";
    case TactileNormalSource::kContactPlane:
      return "contact_plane";
    case TactileNormalSource::kPVector:
      return "p_vector";
  }
  return "?";
}

Eigen::Isometry3d ProbePose(const Eigen::Vector3d& tip_point, const Eigen::Vector3d& n, const Eigen::Isometry3d& X_ET) {
  // Tip frame in world: z_T along −n; y_T horizontal where it can be (so that a tool whose jaws open
  // along y_T keeps them level, clear of the table), else along world x; x_T = y_T × z_T. Deterministic:
  // the same mono always gives the same pose.
  const Eigen::Vector3d z = -n.normalized();
  Eigen::Vector3d y = z.cross(Eigen::Vector3d::UnitZ());
  if (y.norm() < 0.1) {
    const Eigen::Vector3d ref = Eigen::Vector3d::UnitX();
    y = ref - ref.dot(z) * z;
  }
  y.normalize();
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear().col(0) = y.cross(z);
  X_WT.linear().col(1) = y;
  X_WT.linear().col(2) = z;
  X_WT.translation() = tip_point;
  return X_WT * X_ET.inverse();
}

namespace {

bool InWorkspace(const Robot& robot, const Eigen::Vector3d& p) { return robot.arm->limits().workspace.contains(p); }

Guard TransferGuard(const ProbeParams& params, const TouchReadout& readout) {
  Guard g;
  g.max_force = params.max_transfer_force_n;
  g.max_touch = params.touch_threshold_n;
  g.readout = &readout;
  g.settle_timeout = 2.0;
  return g;
}

}  // namespace

ProbeRecord ProbeMono(Robot& robot, const TouchReadout& readout, const ProbeTip& tip, const haptics::VisualMono& mono,
                      const ProbeParams& params) {
  params.ValidateOrThrow();
  ProbeRecord rec;
  rec.visual = mono;
  const Eigen::Vector3d n = mono.n.normalized();
  rec.start = mono.M + params.start_offset * n;
  rec.end = mono.M - params.overshoot * n;
  const double t0 = robot.clock->now();
  auto finish = [&](ProbeOutcome o, std::string why) {
    rec.outcome = o;
    rec.reason = std::move(why);
    rec.duration_s = robot.clock->now() - t0;
    return rec;
  };
  if (robot.tactile == nullptr) return finish(ProbeOutcome::kFault, "the robot has no fingertip sensor");
  const Eigen::Isometry3d via = ProbePose(rec.start + params.clearance * n, n, params.X_ET);
  const Eigen::Isometry3d start = ProbePose(rec.start, n, params.X_ET);
  const Eigen::Isometry3d end = ProbePose(rec.end, n, params.X_ET);
  for (const Eigen::Isometry3d* p : {&via, &start, &end})
    if (!InWorkspace(robot, p->translation()))
      return finish(ProbeOutcome::kUnreachable, "a probe pose lies outside the arm's workspace");
  // Transfer: up to the safe height (keeping the orientation), across at that height while turning to
  // the probe orientation, down to the via point, then to the start point. Guarded: a stop on the way means
  // something is in the way (the probe is unreachable from here), never a verdict on the surface.
  const Guard tg = TransferGuard(params, readout);
  Result<EndEffectorState> now = robot.arm->read();
  if (!now.ok()) return finish(ProbeOutcome::kFault, now.status.message());
  Eigen::Isometry3d lift = now.value.setpoint;
  lift.translation().z() = std::max(lift.translation().z(), params.safe_height);
  Eigen::Isometry3d across = via;
  across.translation().z() = std::max(via.translation().z(), params.safe_height);
  const Eigen::Isometry3d* path[] = {&lift, &across, &via, &start};
  for (const Eigen::Isometry3d* p : path)
    if (!InWorkspace(robot, p->translation()))
      return finish(ProbeOutcome::kUnreachable, "a transfer pose lies outside the arm's workspace");
  const Eigen::Isometry3d* previous = nullptr;
  for (const Eigen::Isometry3d* p : path) {
    // The lift goes straight up, away from anything the tool may still rest against after an earlier
    // stop: unguarded (the safety limit still applies), then a short settle so the guard starts clean.
    Guard g = tg;
    if (p == &lift) {
      g.max_force = 0;
      g.max_touch = 0;
    }
    const MoveResult m = MoveLinear(robot, *p, params.transfer_speed, g);
    if (p == &lift && m.stop == MoveStop::kReached) {
      if (Status w = Wait(robot, 0.2); !w.ok()) return finish(ProbeOutcome::kFault, w.message());
    }
    if (m.stop == MoveStop::kFault) return finish(ProbeOutcome::kFault, m.status.message());
    if (m.stop != MoveStop::kReached) {
      // Back off to the previous waypoint (unguarded: it moves away from whatever stopped us), so the
      // next probe does not start pressed against it.
      Guard back;
      back.max_force = 0;
      back.max_touch = 0;
      if (previous != nullptr) MoveLinear(robot, *previous, params.transfer_speed, back);
      return finish(ProbeOutcome::kUnreachable, std::string("transfer to the start pose stopped: ") + ToString(m.stop) +
                                                    " (peak wrist force " + std::to_string(m.peak_force) + " N)");
    }
    previous = p;
  }
  // The approach: straight along −n through M, stopped by the probe tip's force in newtons.
  Guard ag = tg;
  ag.max_force = params.max_wrist_force_n;
  const MoveResult m = MoveLinear(robot, end, params.approach_speed, ag);
  rec.travelled = m.travelled;
  rec.approach_peak_wrist_n = m.peak_force;
  if (m.stop == MoveStop::kFault || m.stop == MoveStop::kSafetyLimit)
    return finish(ProbeOutcome::kFault, m.status.message());
  if (m.stop == MoveStop::kReached || m.stop == MoveStop::kTimeout) {
    // Nothing touched along the whole line: back to the start point.
    MoveLinear(robot, start, params.transfer_speed, tg);
    return finish(ProbeOutcome::kNoContact, "");
  }
  // Stopped by a touch or the wrist: which one? Only the probe tip's own force counts as contact.
  Result<TactileFrame> f = robot.tactile->read();
  if (!f.ok() || static_cast<size_t>(params.tip) >= f.value.tips.size())
    return finish(ProbeOutcome::kFault, "fingertip read failed after the stop");
  rec.stop_force_n = readout.TipNewtons(f.value.tips[static_cast<size_t>(params.tip)], params.tip);
  if (m.stop == MoveStop::kForce || rec.stop_force_n < params.touch_threshold_n) {
    Guard back;
    back.max_force = 0;
    back.max_touch = 0;
    MoveLinear(robot, start, params.transfer_speed, back);
    return finish(ProbeOutcome::kUnreachable,
                  std::string("the tool body touched before the probe tip (") + ToString(m.stop) + ")");
  }
  // Contact: hold, then take the tactile sample and the pose.
  if (Status s = Wait(robot, params.hold_s); !s.ok()) return finish(ProbeOutcome::kFault, s.message());
  f = robot.tactile->read();
  Result<EndEffectorState> st = robot.arm->read();
  if (!f.ok() || !st.ok()) return finish(ProbeOutcome::kFault, "read failed during the hold");
  const QuadrantReading& raw = f.value.tips[static_cast<size_t>(params.tip)];
  const haptics::Quad forces =
      haptics::QuadrantForces(tip.calibration, haptics::CountsToConductance(tip.readout, raw.q));
  const haptics::TipForceEstimate est = haptics::EstimateTipForce(tip.model, forces, tip.p0);
  rec.p_raw = haptics::DirectionVector(forces);
  haptics::TactilePrimitive tp;
  if (est.valid) {
    tp = haptics::MakeTactilePrimitive(st.value.X_WE, params.X_ET, est);
  } else {
    // Contact was detected but the hold sample conducts nowhere (released): the pad normal stands in.
    tp.X = haptics::ContactPosition(st.value.X_WE, params.X_ET);
    tp.n = -(st.value.X_WE * params.X_ET).linear().col(2);
    tp.normal_from_dead_zone = true;
  }
  rec.offset = m.travelled - params.start_offset;
  rec.agrees = params.agree_tolerance <= 0 || std::abs(rec.offset) <= params.agree_tolerance;
  rec.ms.mono = mono;
  rec.ms.tactile = tp;
  rec.ms.verification = rec.agrees ? haptics::Verification::kConfirmed : haptics::Verification::kRejected;
  Guard back;
  back.max_force = 0;
  back.max_touch = 0;
  MoveLinear(robot, start, params.transfer_speed, back);
  return finish(ProbeOutcome::kContact, "");
}

std::vector<int> ProbeOrder(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& clearance) {
  std::vector<int> out;
  if (points.empty()) return out;
  const bool have = clearance.size() == points.size();
  int best_clear = 0;
  if (have)
    for (int c : clearance) best_clear = std::max(best_clear, c);
  // Pass 0: the points at the largest clearance class first (at least 2 cells when there are any), then the
  // others; within a pass, seed = largest clearance (ties: lowest index), then farthest-point sampling.
  const int deep = std::min(best_clear, 2);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> pool;
    for (size_t i = 0; i < points.size(); ++i) {
      const bool is_deep = have && clearance[i] >= deep;
      if (is_deep == (pass == 0)) pool.push_back(static_cast<int>(i));
    }
    if (pool.empty()) continue;
    std::vector<char> used(pool.size(), 0);
    size_t best = 0;
    for (size_t k = 1; k < pool.size(); ++k)
      if (have && clearance[pool[k]] > clearance[pool[best]]) best = k;
    std::vector<double> dmin(pool.size(), std::numeric_limits<double>::infinity());
    for (size_t it = 0; it < pool.size(); ++it) {
      used[best] = 1;
      out.push_back(pool[best]);
      for (size_t k = 0; k < pool.size(); ++k)
        dmin[k] = std::min(dmin[k], (points[pool[k]] - points[pool[best]]).norm());
      double far = -1;
      for (size_t k = 0; k < pool.size(); ++k)
        if (!used[k] && dmin[k] > far) {
          far = dmin[k];
          best = k;
        }
      if (far < 0) break;
    }
  }
  return out;
}

bool CalibrateZeroDirection(Robot& robot, const TouchReadout& readout, const ProbeTip& tip,
                            const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const ProbeParams& params,
                            int touches, Eigen::Vector2d* p0) {
  std::vector<Eigen::Vector2d> ps;
  haptics::VisualMono ref;
  ref.M = point;
  ref.n = normal.normalized();
  for (int k = 0; k < touches; ++k) {
    const ProbeRecord r = ProbeMono(robot, readout, tip, ref, params);
    if (r.outcome == ProbeOutcome::kContact) ps.push_back(r.p_raw);
  }
  if (ps.empty()) return false;
  *p0 = haptics::ZeroDirection(ps);
  return true;
}

VerificationResult VerifySurfaces(Robot& robot, const TouchReadout& readout, const ProbeTip& tip,
                                  const std::vector<SurfaceToProbe>& surfaces, const ProbeParams& params) {
  params.ValidateOrThrow();
  VerificationResult out;
  for (const SurfaceToProbe& s : surfaces) {
    if (s.mono_ids.size() != s.monos.size())
      throw std::invalid_argument("VerifySurfaces: surface " + std::to_string(s.id) + ": one id per mono expected");
    SurfaceVerification v;
    v.surface = s.id;
    int contacts = 0, tried = 0, agree = 0, disagree = 0;
    std::vector<Eigen::Vector3d> points;
    for (size_t k = 0; k < s.monos.size() && tried < params.max_candidates; ++k) {
      bool close = false;
      for (const Eigen::Vector3d& p : points) close = close || (p - s.monos[k].M).norm() < params.min_probe_spacing;
      if (close) continue;
      ++tried;
      ProbeRecord r = ProbeMono(robot, readout, tip, s.monos[k], params);
      r.surface = s.id;
      r.mono = s.mono_ids[k];
      v.probes.push_back(static_cast<int>(out.probes.size()));
      out.probes.push_back(r);
      if (r.outcome == ProbeOutcome::kFault) break;
      if (r.outcome == ProbeOutcome::kUnreachable) continue;
      points.push_back(s.monos[k].M);
      if (r.outcome == ProbeOutcome::kNoContact) {
        disagree = -1;  // the whole group goes, whatever came before
        break;
      }
      (r.agrees ? agree : disagree)++;
      if (++contacts >= params.probes_per_surface) break;
    }
    if (disagree < 0) {
      v.verdict = SurfaceVerdict::kRejected;
    } else if (agree > disagree) {
      v.verdict = SurfaceVerdict::kValidated;
    } else if (disagree > 0) {
      v.verdict = SurfaceVerdict::kRejected;
    }
    // Plane through the contact points (least squares), when they span one; mean P-vector normal.
    std::vector<Eigen::Vector3d> xs;
    Eigen::Vector3d pn = Eigen::Vector3d::Zero();
    const Eigen::Vector3d& vis = s.monos.empty() ? Eigen::Vector3d::UnitZ() : s.monos.front().n;
    for (int i : v.probes)
      if (out.probes[static_cast<size_t>(i)].outcome == ProbeOutcome::kContact) {
        const haptics::TactilePrimitive& t = *out.probes[static_cast<size_t>(i)].ms.tactile;
        xs.push_back(t.X);
        pn += t.n.dot(vis) < 0 ? Eigen::Vector3d(-t.n) : t.n;
      }
    if (pn.norm() > 0) v.p_vector_normal = pn.normalized();
    if (xs.size() >= 3) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& x : xs) c += x;
      c /= static_cast<double>(xs.size());
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (const auto& x : xs) C += (x - c) * (x - c).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
      // Non-collinear: the second eigenvalue is not negligible against the largest.
      if (es.eigenvalues()(1) > 1e-4 * es.eigenvalues()(2)) {
        Eigen::Vector3d nn = es.eigenvectors().col(0);
        if (nn.dot(vis) < 0) nn = -nn;
        v.contact_plane_normal = nn;
      }
    }
    if (v.contact_plane_normal.norm() > 0) {
      v.tactile_normal = v.contact_plane_normal;
      v.tactile_normal_source = TactileNormalSource::kContactPlane;
    } else if (v.p_vector_normal.norm() > 0) {
      v.tactile_normal = v.p_vector_normal;
      v.tactile_normal_source = TactileNormalSource::kPVector;
    }
    out.surfaces.push_back(v);
  }
  return out;
}

}  // namespace tb::surfaces
