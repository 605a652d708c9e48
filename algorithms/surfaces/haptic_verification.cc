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

// The RMS spread of the contacts across their long axis below which their plane is not used as the
// tactile normal (docs/haptics_surfaces.md, "The tactile normal of a surface"): 10 mm keeps the
// tilt from a 0.2 mm contact-height error near 1 deg.
constexpr double kMinContactSpread = 0.010;  // m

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
  if (!(min_friction >= 0)) bad("min_friction", ">= 0");
  if (!(plan_margin >= 0)) bad("plan_margin", ">= 0 m");
  if (plan_min_points < 1) bad("plan_min_points", ">= 1");
  if (!(max_tilt_deg >= 0 && max_tilt_deg < 90)) bad("max_tilt_deg", "[0, 90) degrees");
  for (const ToolBox& b : tool)
    if (!(b.half.minCoeff() > 0) || !b.centre.allFinite()) bad("tool", "boxes with positive half sizes");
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

Eigen::Isometry3d ProbePose(const Eigen::Vector3d& tip_point, const Eigen::Vector3d& n, const Eigen::Isometry3d& X_ET,
                            double roll) {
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
  if (roll != 0) X_WT.linear() = X_WT.linear() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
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

bool PushCannotSlide(const Eigen::Vector3d& direction, double friction) {
  if (!(friction > 0) || !(direction.norm() > 0)) return false;
  const double down = -direction.z();
  return down > 0 && std::hypot(direction.x(), direction.y()) <= friction * down;
}

std::vector<Approach> CandidateApproaches(const Eigen::Vector3d& n, const ProbeParams& params) {
  const Eigen::Vector3d a0 = -n.normalized();
  const double quarter = 1.5707963267948966;
  std::vector<Approach> out;
  Approach straight;
  straight.direction = a0;
  out.push_back(straight);
  straight.roll = quarter;
  out.push_back(straight);
  if (params.max_tilt_deg <= 0) return out;
  Eigen::Vector3d u = a0.cross(Eigen::Vector3d::UnitZ());
  if (u.norm() < 0.1) u = a0.cross(Eigen::Vector3d::UnitX());
  u.normalize();
  const Eigen::Vector3d v = a0.cross(u);
  for (double tilt : {params.max_tilt_deg / 2, params.max_tilt_deg}) {
    const double th = tilt * 3.14159265358979323846 / 180;
    std::vector<Approach> level;
    for (int k = 0; k < 8; ++k) {
      const double phi = k * 3.14159265358979323846 / 4;
      Approach t;
      t.direction = (std::cos(th) * a0 + std::sin(th) * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
      t.tilt_deg = tilt;
      level.push_back(t);
    }
    // More from above first (the tip moving downwards: the tool body rises behind it).
    std::stable_sort(level.begin(), level.end(),
                     [](const Approach& a, const Approach& b) { return a.direction.z() < b.direction.z() - 1e-9; });
    for (Approach t : level) {
      out.push_back(t);
      t.roll = quarter;
      out.push_back(t);
    }
  }
  return out;
}

bool ApproachClear(const haptics::VisualMono& mono, const Approach& approach, const ProbeScene& scene,
                   const ProbeParams& params, std::string* why, int surface) {
  const Eigen::Vector3d a = approach.direction.normalized();
  auto tcp = [&](const Eigen::Vector3d& tip_point) -> Eigen::Vector3d {
    return ProbePose(tip_point, -a, params.X_ET, approach.roll).translation();
  };
  const Eigen::Matrix3d R = ProbePose(mono.M, -a, params.X_ET, approach.roll).linear();
  const Eigen::Vector3d at_m = tcp(mono.M);
  const Eigen::Vector3d at_start = tcp(mono.M - params.start_offset * a);
  const Eigen::Vector3d at_via = tcp(mono.M - (params.start_offset + params.clearance) * a);
  const Eigen::Vector3d at_top = at_via + std::max(0.0, params.safe_height - at_via.z()) * Eigen::Vector3d::UnitZ();
  struct Segment {
    const char* name;
    Eigen::Vector3d from, to;
    bool sensor;  // include the sensor boxes
  };
  const Segment segments[] = {{"the descent to the via point", at_top, at_via, true},
                              {"the move to the start point", at_via, at_start, true},
                              {"the approach", at_start, at_m, false}};
  for (const Segment& sg : segments) {
    const Eigen::Vector3d d = R.transpose() * (sg.to - sg.from);
    for (const ToolBox& b : params.tool) {
      if (b.sensor && !sg.sensor) continue;
      const Eigen::Vector3d h = b.half + Eigen::Vector3d::Constant(params.plan_margin);
      // The support plane: the lowest corner of the box at either end of the (straight) segment.
      double low = std::numeric_limits<double>::infinity();
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(), c & 4 ? h.z() : -h.z());
        const double z = (R * (b.centre + corner)).z();
        low = std::min(low, std::min(sg.from.z(), sg.to.z()) + z);
      }
      if (low < scene.floor_z) {
        if (why) *why = std::string(sg.name) + ": the " + b.name + " would go below the support plane";
        return false;
      }
      // Seen points inside the box swept along the segment: per axis, the t in [0, 1] where the point lies
      // within the slab; inside if the three intervals meet.
      int inside = 0;
      const bool labelled = surface >= 0 && scene.point_surface.size() == scene.points.size();
      for (size_t pi = 0; pi < scene.points.size(); ++pi) {
        if (labelled && scene.point_surface[pi] == surface) continue;
        const Eigen::Vector3d& x = scene.points[pi];
        const Eigen::Vector3d q = R.transpose() * (x - sg.from) - b.centre;
        double lo = 0, hi = 1;
        for (int i = 0; i < 3 && lo <= hi; ++i) {
          if (std::abs(d[i]) < 1e-12) {
            if (std::abs(q[i]) > h[i]) hi = -1;
            continue;
          }
          double t0 = (q[i] - h[i]) / d[i], t1 = (q[i] + h[i]) / d[i];
          if (t0 > t1) std::swap(t0, t1);
          lo = std::max(lo, t0);
          hi = std::min(hi, t1);
        }
        if (lo <= hi && ++inside >= params.plan_min_points) {
          if (why) *why = std::string(sg.name) + ": seen points inside the " + b.name;
          return false;
        }
      }
    }
  }
  return true;
}

ProbeRecord ProbeMono(Robot& robot, const TouchReadout& readout, const ProbeTip& tip, const haptics::VisualMono& mono,
                      const ProbeParams& params, const Approach* approach) {
  params.ValidateOrThrow();
  ProbeRecord rec;
  rec.visual = mono;
  const Eigen::Vector3d n = mono.n.normalized();
  if (approach != nullptr) {
    rec.approach = *approach;
    rec.approach.direction.normalize();
  } else {
    rec.approach.direction = -n;
  }
  const Eigen::Vector3d a = rec.approach.direction;  // the tip moves along a; −a plays n's part below
  const double roll = rec.approach.roll;
  rec.start = mono.M - params.start_offset * a;
  rec.end = mono.M + params.overshoot * a;
  const double t0 = robot.clock->now();
  auto finish = [&](ProbeOutcome o, std::string why) {
    rec.outcome = o;
    rec.reason = std::move(why);
    rec.duration_s = robot.clock->now() - t0;
    return rec;
  };
  if (robot.tactile == nullptr) return finish(ProbeOutcome::kFault, "the robot has no fingertip sensor");
  const Eigen::Isometry3d via = ProbePose(rec.start - params.clearance * a, -a, params.X_ET, roll);
  const Eigen::Isometry3d start = ProbePose(rec.start, -a, params.X_ET, roll);
  const Eigen::Isometry3d end = ProbePose(rec.end, -a, params.X_ET, roll);
  for (const Eigen::Isometry3d* p : {&via, &start, &end})
    if (!InWorkspace(robot, p->translation()))
      return finish(ProbeOutcome::kUnreachable, "a probe pose lies outside the arm's workspace");
  // Transfer: up to the safe height (keeping the orientation), across at that height while turning to
  // the probe orientation, down to the via point, then to the start point. Guarded: a stop on the way means
  // something is in the way (the probe is unreachable from here), never a verdict on the surface.
  const Guard tg = TransferGuard(params, readout);
  Result<EndEffectorState> now = robot.arm->Read();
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
  Result<TactileFrame> f = robot.tactile->Read();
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
  f = robot.tactile->Read();
  Result<EndEffectorState> st = robot.arm->Read();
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
                                  const std::vector<SurfaceToProbe>& surfaces, const ProbeParams& params,
                                  const ProbeScene* scene) {
  params.ValidateOrThrow();
  VerificationResult out;
  for (const SurfaceToProbe& s : surfaces) {
    if (s.mono_ids.size() != s.monos.size())
      throw std::invalid_argument("VerifySurfaces: surface " + std::to_string(s.id) + ": one id per mono expected");
    SurfaceVerification v;
    v.surface = s.id;
    int contacts = 0, tried = 0, agree = 0, disagree = 0, none = 0;  // contacts: decisive probes
    // Whether an earlier probe of this surface can have slid what it touched (min_friction): a contact
    // pushing sideways enough, or an unreachable probe (its tool body may have shoved something).
    bool may_have_moved = !(params.min_friction > 0);
    std::vector<Eigen::Vector3d> points;
    // Pass 0: the candidates in order, each straight along −n (the tool turned a quarter if the first roll
    // is blocked); pass 1, only with a plan and only while the surface is undecided: the candidates that had
    // no clear straight approach, now with the tilted ones. Straight probes come first because within the
    // MicroJoystick's dead zone a tilted probe reports the pad axis, i.e. the tilt, as its normal.
    const bool plan = scene != nullptr && !params.tool.empty();
    std::vector<char> blocked(s.monos.size(), 0);
    bool done = false;
    for (int pass = 0; pass < (plan ? 2 : 1) && !done; ++pass) {
      for (size_t k = 0; k < s.monos.size() && tried < params.max_candidates && !done; ++k) {
        if (pass == 1 && !blocked[k]) continue;
        bool close = false;
        for (const Eigen::Vector3d& p : points) close = close || (p - s.monos[k].M).norm() < params.min_probe_spacing;
        if (close) continue;
        Approach ap;
        ap.direction = -s.monos[k].n.normalized();
        if (plan) {
          bool clear = false;
          for (const Approach& c : CandidateApproaches(s.monos[k].n, params)) {
            if ((c.tilt_deg > 0) != (pass == 1)) continue;
            if (ApproachClear(s.monos[k], c, *scene, params, nullptr, s.id)) {
              ap = c;
              clear = true;
              break;
            }
          }
          if (!clear) {
            blocked[k] = 1;  // nothing moved: not a probe, and never a verdict on the surface
            continue;
          }
          blocked[k] = 0;
        }
        ++tried;
        ProbeRecord r = ProbeMono(robot, readout, tip, s.monos[k], params, &ap);
        r.surface = s.id;
        r.mono = s.mono_ids[k];
        v.probes.push_back(static_cast<int>(out.probes.size()));
        out.probes.push_back(r);
        if (r.outcome == ProbeOutcome::kFault) {
          done = true;
          break;
        }
        if (r.outcome == ProbeOutcome::kUnreachable) {
          may_have_moved = true;
          continue;
        }
        points.push_back(s.monos[k].M);
        if (r.outcome == ProbeOutcome::kNoContact) {
          ++none;
          if (params.first_no_contact_rejects || agree == 0 || !may_have_moved) {
            disagree = -1;  // the whole group goes, whatever came before
            done = true;
            break;
          }
        } else {
          (r.agrees ? agree : disagree)++;
          may_have_moved = may_have_moved || !PushCannotSlide(r.approach.direction, params.min_friction);
        }
        if (++contacts >= params.probes_per_surface) done = true;
      }
    }
    for (char b : blocked) v.planned_out += b;
    // The rules in order (a rejecting no-contact, the majority, any doubt): two of them reject.
    if (disagree < 0) {  // NOLINT(bugprone-branch-clone): the rules read in order, see above
      v.verdict = SurfaceVerdict::kRejected;
    } else if (agree > disagree + none) {
      v.verdict = SurfaceVerdict::kValidated;
    } else if (disagree + none > 0) {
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
      // Only a plane the contacts span well: its tilt about the contacts' long axis is the contact
      // height error over their spread across it, so three contacts within a few millimetres of one
      // line (a row of probes along an edge) would tilt it by degrees for 0.1 mm of height. The RMS
      // spread across the long axis must reach kMinContactSpread.
      const double across = std::sqrt(std::max(0.0, es.eigenvalues()(1)) / static_cast<double>(xs.size()));
      if (across >= kMinContactSpread) {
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
