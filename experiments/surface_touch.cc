// Surface-normal experiments ([F] §4.3, Exp. 1–4): the left pad approaches the bench plate along its own
// axis at ~1.5 mm/s, stops when the host's force estimate passes a threshold, holds 1 s and takes the last
// sample. The plate is tilted (and rolled) by the experimenter through its mocap pose.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <sstream>

#include "algorithms/haptics/tip_response.h"
#include "experiments/experiment_common.h"
#include "experiments/experiment_run.h"
#include "experiments/paper_data.h"

namespace tb::experiments {
namespace {

struct Condition {
  double tilt = 0;        // signed, paper convention
  double roll = 0;        // β ∈ [0, π)
  double stop_force = 1;  // N
};

struct Touch {
  Condition c;
  int variant = 0;  // 0 = the scenario's own sensor/friction, k ≥ 1 = variants[k − 1]
  int rep = 0;
  TouchResult r;
  double true_phi = 0;  // rad, angle of the resultant contact force on the pad from the pad normal
  int n_contacts = 0;
  double outer_n = 0;  // force on the finger link (it must stay 0: only the pad touches)
  bool ok() const { return r.contact && r.host.valid; }
};

// Puts the plate so that its plane, with the given lean, lies `standoff` below the pad point that will
// touch first, and so that it ends 5 mm past that point on the uphill side (clear of the finger link).
void PlacePlate(TactileRig& rig, const PadFrame& pad, const Lean& lean, double standoff) {
  const double st = std::sin(lean.tilt), ct = std::cos(lean.tilt);
  const Eigen::Vector3d n_T(st * lean.dir.x(), st * lean.dir.y(), -ct);  // outward normal, towards the pad
  auto sgn = [](double v) { return std::abs(v) < 1e-9 ? 0.0 : (v > 0 ? 1.0 : -1.0); };
  const bool tilted = lean.tilt > 1e-9;
  const Eigen::Vector3d corner_T(tilted ? -pad.half_ns * sgn(lean.dir.x()) : 0.0,
                                 tilted ? -pad.half_ew * sgn(lean.dir.y()) : 0.0, standoff);
  const Eigen::Vector3d c = pad.origin + pad.R * corner_T;
  const Eigen::Vector3d n = pad.R * n_T;
  Eigen::Vector3d d = pad.R * Eigen::Vector3d(lean.dir.x(), lean.dir.y(), 0.0);
  d = (d - d.dot(n) * n).normalized();
  Eigen::Matrix3d R;
  R.col(0) = d;
  R.col(1) = n.cross(d);
  R.col(2) = n;
  const int g = rig.world().RequireId(mjOBJ_GEOM, "tactile_surface_plate");
  const double half = rig.world().model()->geom_size[3 * static_cast<std::ptrdiff_t>(g)];
  rig.PlaceFixture("tactile_surface", c + (half - 0.005) * d, R);
}

std::vector<Touch> RunTouches(const ExperimentSpec& spec, const SensorSpec& sensor, double friction, int variant,
                              const std::vector<Condition>& conditions, double stop_latency_s) {
  TactileRig rig(spec.scene, MakeTactileOptions(sensor));
  rig.SetPairFriction("tactile_surface_plate", friction);
  const HostTip host;
  Check(rig.GoToBench(Eigen::Vector3d(0, 0, kBenchHeight + spec.standoff)), spec.name + ": bench pose");
  const Pose start = Check(rig.robot().arm->Read(), spec.name + ": arm").setpoint;
  const PadFrame pad = LeftPadFrame(rig);
  std::vector<Touch> out;
  for (const Condition& c : conditions) {
    PlacePlate(rig, pad, LeanOf(c.tilt, c.roll), spec.standoff);
    for (int k = 0; k < spec.touches; ++k) {
      Touch t;
      t.c = c;
      t.variant = variant;
      t.rep = k;
      t.r = GuardedTouch(rig.robot(), host, 0, pad.R.col(2), spec.approach_speed, spec.standoff + 0.004, c.stop_force,
                         spec.hold_s, stop_latency_s);
      Check(t.r.status, spec.name + ": touch");
      Eigen::Vector3d f(0, 0, 0);
      for (const auto& pc : rig.tips().last_contacts(0)) f += Eigen::Vector3d(pc.fx, pc.fy, pc.fz);
      t.true_phi = std::atan2(std::hypot(f.x(), f.y()), f.z());
      t.n_contacts = static_cast<int>(rig.tips().last_contacts(0).size());
      t.outer_n = Check(rig.robot().tactile->Read(), spec.name + ": read").outer[0];
      out.push_back(t);
      Check(MoveSetpoint(rig.robot(), start, 0.01), spec.name + ": retract");
      Check(Wait(rig.robot(), 0.3), spec.name + ": retract");  // let the 10 Hz samples see the release
    }
  }
  return out;
}

std::string Deg(double rad, int prec = 2) { return Num(rad / kDeg, prec); }
std::string Pm(double mean, double std) { return Num(mean, 3) + " ± " + Num(std, 3); }
std::string Key(double tilt) { return Num(tilt / kDeg, 2); }

// Per-condition statistics of the successful touches.
struct Group {
  Condition c;
  int variant = 0;
  int n = 0, failed = 0;
  std::array<std::vector<double>, 4> share;  // N, S, E, W
  std::vector<double> ns, ew, force, phi;
  std::vector<Eigen::Vector2d> p;
};

std::vector<Group> GroupTouches(const std::vector<Touch>& touches, bool by_force) {
  std::vector<Group> groups;
  for (const Touch& t : touches) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return g.variant == t.variant && std::abs(g.c.tilt - t.c.tilt) < 1e-9 && std::abs(g.c.roll - t.c.roll) < 1e-9 &&
             (!by_force || std::abs(g.c.stop_force - t.c.stop_force) < 1e-9);
    });
    if (it == groups.end()) {
      groups.push_back(Group{});
      groups.back().c = t.c;
      groups.back().variant = t.variant;
      it = groups.end() - 1;
    }
    if (!t.ok()) {
      ++it->failed;
      continue;
    }
    ++it->n;
    for (int i = 0; i < 4; ++i) it->share[i].push_back(t.r.host.share[i]);
    it->ns.push_back(t.r.host.p.x());
    it->ew.push_back(t.r.host.p.y());
    it->p.push_back(t.r.host.p);
    it->force.push_back(t.r.host.force_estimate_n);
    it->phi.push_back(t.true_phi);
  }
  return groups;
}

void WriteTouchCsv(const std::string& path, const std::vector<Touch>& touches) {
  CsvWriter csv(path, {"variant",      "roll_deg",
                       "tilt_deg",     "stop_force_n",
                       "rep",          "contact",
                       "travel_mm",    "stop_estimate_n",
                       "hold_force_n", "counts_n",
                       "counts_s",     "counts_e",
                       "counts_w",     "share_n",
                       "share_s",      "share_e",
                       "share_w",      "p_ns",
                       "p_ew",         "true_force_angle_deg",
                       "pad_contacts", "finger_link_force_n"});
  for (const Touch& t : touches) {
    const auto& h = t.r.host;
    csv.Row(std::vector<double>{static_cast<double>(t.variant),
                                t.c.roll / kDeg,
                                t.c.tilt / kDeg,
                                t.c.stop_force,
                                static_cast<double>(t.rep),
                                t.ok() ? 1.0 : 0.0,
                                1e3 * t.r.travel,
                                t.r.stop_estimate_n,
                                h.force_estimate_n,
                                t.r.reading.q[0],
                                t.r.reading.q[1],
                                t.r.reading.q[2],
                                t.r.reading.q[3],
                                h.share[0],
                                h.share[1],
                                h.share[2],
                                h.share[3],
                                h.p.x(),
                                h.p.y(),
                                t.true_phi / kDeg,
                                static_cast<double>(t.n_contacts),
                                t.outer_n});
  }
}

bool AllMultiplesOf(const std::vector<double>& tilts, double step) {
  for (double t : tilts) {
    const double k = t / step;
    if (std::abs(k - std::round(k)) > 1e-6) return false;
  }
  return true;
}

// ------------------------------------------------------------------------------------------------
ExperimentReport ReportTiltSweep(const ExperimentSpec& spec, const std::string& out_dir,
                                 const std::vector<Touch>& touches) {
  ExperimentReport rep = StartReport(spec, out_dir);
  WriteTouchCsv(OutPath(out_dir, spec.name + ".csv"), touches);
  rep.files.push_back(OutPath(out_dir, spec.name + ".csv"));
  const std::vector<Group> groups = GroupTouches(touches, false);
  // Exp. 2 (Tables 1–3) when every tilt is a multiple of π/16 at β = 0, else Exp. 3 (Tables 4–6).
  const bool exp2 = spec.rolls_rad.size() == 1 && spec.rolls_rad[0] == 0.0 && AllMultiplesOf(spec.tilts_rad, kPi / 16);

  CsvWriter sum(OutPath(out_dir, spec.name + "_summary.csv"),
                {"variant", "roll_deg", "tilt_deg", "n", "ns_mean", "ns_std", "ew_mean", "ew_std", "share_n", "share_e",
                 "share_s", "share_w", "paper_ns", "paper_ew", "paper_ns_std", "paper_ew_std", "true_angle_deg"});
  rep.files.push_back(sum.path());
  std::ostringstream md;
  md << Heading(spec, exp2 ? "Tilt sweep, MicroJoystick (Exp. 2, Tables 1–3)" : "Roll × tilt (Exp. 3, Tables 4–6)");
  md << "Touches: " << spec.touches << " per condition at " << Num(1e3 * spec.approach_speed, 1)
     << " mm/s along the pad axis, stop when the calibrated force estimate exceeds " << Num(spec.stop_force_n, 2)
     << " N, hold " << Num(spec.hold_s, 1) << " s, measurement = last sample of the hold (10 Hz). Plate-pad "
     << "friction " << Num(spec.surface_friction, 2) << (spec.surface_friction == 0 ? " (frictionless pair)" : "")
     << ". Tilts are the paper's signed tilts (negative: the surface normal leans towards β + π, i.e. towards S "
        "for β = 0).\n\n";

  std::vector<double> share_stds, p_stds;
  int failed = 0;
  for (int v = 0; v <= static_cast<int>(spec.variant_frictions.size()); ++v) {
    if (v > 0) {
      md << "\n### Variant " << v << ": sensor dead zone " << Deg(spec.variant_dead_zones_rad[v - 1], 1)
         << "°, plate friction " << Num(spec.variant_frictions[v - 1], 2) << "\n\n";
    }
    for (double roll : spec.rolls_rad) {
      MarkdownTable t;
      t.header = {"tilt",
                  "sim N−S",
                  "paper N−S",
                  "sim E−W",
                  "paper E−W",
                  "sim Ŝ (N, E, S, W)",
                  "paper Ŝ (N, E, S, W)",
                  "force angle (sim, true)"};
      for (const Group& g : groups) {
        if (g.variant != v || std::abs(g.c.roll - roll) > 1e-9) continue;
        failed += g.failed;
        std::optional<paper::PRow> pr =
            exp2 ? paper::Find(paper::Exp2P(), g.c.tilt) : paper::Find(paper::Exp3P(roll), g.c.tilt);
        std::string paper_share = "";
        if (exp2) {
          for (const auto& s : paper::Exp2Shares()) {
            if (std::abs(s.tilt_rad - g.c.tilt) < 1e-6) {
              paper_share = Num(s.n, 3) + ", " + Num(s.e, 3) + ", " + Num(s.s, 3) + ", " + Num(s.w, 3);
            }
          }
        }
        const double ns = Mean(g.ns), ew = Mean(g.ew);
        const std::array<double, 4> sh{Mean(g.share[0]), Mean(g.share[1]), Mean(g.share[2]), Mean(g.share[3])};
        t.rows.push_back({Deg(g.c.tilt) + "°", Pm(ns, Std(g.ns)), pr ? Pm(pr->ns, pr->ns_std) : "–", Pm(ew, Std(g.ew)),
                          pr ? Pm(pr->ew, pr->ew_std) : "–",
                          Num(sh[0], 3) + ", " + Num(sh[2], 3) + ", " + Num(sh[1], 3) + ", " + Num(sh[3], 3),
                          paper_share.empty() ? "–" : paper_share, Deg(Mean(g.phi), 1) + "°"});
        sum.Row(std::vector<double>{static_cast<double>(v), roll / kDeg, g.c.tilt / kDeg, static_cast<double>(g.n), ns,
                                    Std(g.ns), ew, Std(g.ew), sh[0], sh[2], sh[1], sh[3], pr ? pr->ns : NAN,
                                    pr ? pr->ew : NAN, pr ? pr->ns_std : NAN, pr ? pr->ew_std : NAN,
                                    Mean(g.phi) / kDeg});
        if (v == 0) {
          for (int i = 0; i < 4; ++i) share_stds.push_back(Std(g.share[i]));
          p_stds.push_back(Std(g.ns));
          p_stds.push_back(Std(g.ew));
          rep.metrics["ns_roll" + Num(roll / kDeg, 0) + "_tilt" + Key(g.c.tilt)] = ns;
          rep.metrics["ew_roll" + Num(roll / kDeg, 0) + "_tilt" + Key(g.c.tilt)] = ew;
        } else {
          rep.metrics["v" + std::to_string(v) + "_ns_roll" + Num(roll / kDeg, 0) + "_tilt" + Key(g.c.tilt)] = ns;
        }
      }
      md << "Roll β = " << Deg(roll, 0) << "°:\n\n" << t.Render() << "\n";
    }
  }
  rep.metrics["mean_share_std"] = Mean(share_stds);
  rep.metrics["mean_p_std"] = Mean(p_stds);
  rep.metrics["failed_touches"] = failed;
  md << "Mean std of Ŝ over tilts × quadrants: sim " << Num(Mean(share_stds), 4) << ", paper "
     << Num(paper::kExp2MeanShareStd, 5) << " (Exp. 2). Mean std of P: sim " << Num(Mean(p_stds), 4)
     << ". Touches that did not reach the stop force: " << failed << ".\n\n";

  md << "Where the simulation differs from the paper, and why:\n"
        "* The MicroJoystick preset's 22° dead zone and lever gain α = 0.835 were fitted to Tables 3 and 4 "
        "(sim/tactile/README.md), so the N−S growth beyond ≈22° is reproduced by construction; the experiment "
        "shows the whole chain (plate → MuJoCo contact → driver → host inverse) keeps it.\n"
        "* Below the dead zone the paper's P behaves randomly (±0.05) and E−W leaks down to −0.15 at mid tilts "
        "(cross-axis coupling, probably friction inside the stick): the model has no cross-talk, so the simulated "
        "E−W stays ≈0 and N−S is exactly 0 plus noise there.\n"
        "* Rolls β = π/6 and π/3 (Exp. 3): the paper saw no clear trend and stopped at −5/32π because the finger "
        "corner hit the surface. The simulated stick is isotropic, so it shows the expected trend (N−S and E−W "
        "in the ratio cos β : sin β beyond the dead zone); the bench plate is placed to clear the finger link.\n"
        "* The paper's per-tilt stds come from friction and the touch process; here they come from the sensor "
        "noise model (0.009 per share) and the stop-force scatter.\n";
  if (!spec.variant_frictions.empty()) {
    md << "* Variants: with the sensor's dead zone removed and friction on the plate instead, MuJoCo's soft "
          "Coulomb friction holds the force axial only while it sticks; its regularised friction lets the pad creep, "
          "so the force angle is not exactly tilt − atan(μ) and the dead zone comes out softer (see the variant "
          "tables).\n";
  }

  // Plot: N−S vs signed tilt, per roll, sim with error bars and paper points.
  std::ostringstream gp;
  gp << "set terminal png size 900,600\nset output '" << spec.name << ".png'\nset datafile separator ','\n"
     << "set grid\nset key left top\nset xlabel 'tilt [deg] (paper sign)'\nset ylabel 'P_{NS} = (n - s)/sum'\n"
     << "set title '" << (exp2 ? "Exp. 2 tilt sweep" : "Exp. 3 roll x tilt") << " (" << spec.sensor.preset
     << "): N-S vs tilt'\nplot ";
  bool first = true;
  for (double roll : spec.rolls_rad) {
    const std::string r = Num(roll / kDeg, 0);
    gp << (first ? "" : ", \\\n     ") << "'" << spec.name << "_summary.csv' using ($1==0 && abs($2-" << r
       << ")<1e-6 ? $3 : 1/0):5:6 skip 1 with yerrorlines lw 2 title 'sim beta=" << r << "', \\\n     '" << spec.name
       << "_summary.csv' using ($1==0 && abs($2-" << r << ")<1e-6 ? $3 : 1/0):13 skip 1 with points pt 7 ps 1.5 "
       << "title 'paper beta=" << r << "'";
    first = false;
  }
  for (size_t v = 1; v <= spec.variant_frictions.size(); ++v) {
    gp << ", \\\n     '" << spec.name << "_summary.csv' using ($1==" << v
       << " ? $3 : 1/0):5 skip 1 with linespoints dt 2 "
       << "title 'variant " << v << "'";
  }
  gp << "\n";
  AddPlot(out_dir, spec.name, gp.str(), &rep);
  rep.markdown = md.str();
  FinishReport(out_dir, &rep);
  return rep;
}

// ------------------------------------------------------------------------------------------------
ExperimentReport ReportForceInvariance(const ExperimentSpec& spec, const std::string& out_dir,
                                       const std::vector<Touch>& touches) {
  ExperimentReport rep = StartReport(spec, out_dir);
  WriteTouchCsv(OutPath(out_dir, spec.name + ".csv"), touches);
  rep.files.push_back(OutPath(out_dir, spec.name + ".csv"));
  const std::vector<Group> all_tilt = GroupTouches(touches, false);  // all stop forces of one tilt together
  const std::vector<Group> all_force = GroupTouches(touches, true);
  auto only = [](const std::vector<Group>& g, int v) {
    std::vector<Group> out;
    for (const Group& x : g) {
      if (x.variant == v) out.push_back(x);
    }
    return out;
  };
  const std::vector<Group> by_tilt = only(all_tilt, 0), by_force = only(all_force, 0);
  std::vector<double> instant_stds;
  std::vector<double> instant_forces;
  for (const Group& g : only(all_tilt, 1)) {
    for (int i = 0; i < 4; ++i) instant_stds.push_back(Std(g.share[i]));
    instant_forces.insert(instant_forces.end(), g.force.begin(), g.force.end());
  }
  CsvWriter sum(OutPath(out_dir, spec.name + "_summary.csv"),
                {"tilt_deg", "stop_force_n", "n", "hold_force_n", "share_n", "share_s", "share_e", "share_w", "p_ns"});
  rep.files.push_back(sum.path());
  for (const Group& g : by_force) {
    sum.Row(std::vector<double>{g.c.tilt / kDeg, g.c.stop_force, static_cast<double>(g.n), Mean(g.force),
                                Mean(g.share[0]), Mean(g.share[1]), Mean(g.share[2]), Mean(g.share[3]), Mean(g.ns)});
  }
  std::vector<double> stds;
  MarkdownTable t;
  t.header = {"tilt", "forces reached [N]", "std Ŝ_N", "std Ŝ_S", "std Ŝ_E", "std Ŝ_W", "mean Ŝ (N, S, E, W)"};
  int failed = 0;
  for (const Group& g : by_tilt) {
    failed += g.failed;
    std::string forces;
    for (const Group& f : by_force) {
      if (std::abs(f.c.tilt - g.c.tilt) < 1e-9) forces += (forces.empty() ? "" : ", ") + Num(Mean(f.force), 2);
    }
    std::vector<std::string> row{Deg(g.c.tilt) + "°", forces};
    for (int i = 0; i < 4; ++i) {
      stds.push_back(Std(g.share[i]));
      row.push_back(Num(Std(g.share[i]), 4));
    }
    row.push_back(Num(Mean(g.share[0]), 3) + ", " + Num(Mean(g.share[1]), 3) + ", " + Num(Mean(g.share[2]), 3) + ", " +
                  Num(Mean(g.share[3]), 3));
    t.rows.push_back(row);
  }
  rep.metrics["mean_within_group_std"] = Mean(stds);
  if (!instant_stds.empty()) rep.metrics["mean_within_group_std_instant_stop"] = Mean(instant_stds);
  rep.metrics["groups"] = static_cast<double>(stds.size());
  rep.metrics["failed_touches"] = failed;
  std::ostringstream md;
  md << Heading(spec, "Force invariance (Exp. 1, E.2)");
  md << "One touch per (tilt, stop force); stop forces ";
  for (size_t i = 0; i < spec.stop_forces_n.size(); ++i) md << (i ? ", " : "") << Num(spec.stop_forces_n[i], 2);
  md << " N on the calibrated force estimate; groups = tilt × quadrant; the std of Ŝ is taken over the stop "
        "forces of a group.\n\n"
     << t.Render() << "\n";
  MarkdownTable h;
  h.header = {"quantity", "paper", "simulation"};
  h.rows = {
      {"groups", "28 (7 tilts × 4 quadrants)", Num(static_cast<double>(stds.size()), 0)},
      {"mean within-group std of Ŝ", Num(paper::kExp1WithinGroupStd, 3) + " (1.8 %, a worst case)", Num(Mean(stds), 4)},
      {"touches that did not reach the stop force", "–", std::to_string(failed)}};
  if (!instant_stds.empty()) {
    std::vector<double> reached;
    for (const Group& g : by_tilt) reached.insert(reached.end(), g.force.begin(), g.force.end());
    h.rows.insert(h.rows.begin() + 2,
                  {"… the same with an instant stop (no reaction time)", "–",
                   Num(Mean(instant_stds), 4) + " (forces reached " +
                       Num(*std::min_element(instant_forces.begin(), instant_forces.end()), 2) + "–" +
                       Num(*std::max_element(instant_forces.begin(), instant_forces.end()), 2) + " N)"});
    h.rows.insert(h.rows.begin() + 2,
                  {"stop reaction time / forces reached", "not given / not given",
                   Num(spec.stop_latency_s, 2) + " s / " + Num(*std::min_element(reached.begin(), reached.end()), 2) +
                       "–" + Num(*std::max_element(reached.begin(), reached.end()), 2) + " N"});
  }
  md << h.Render() << "\n";
  md << "Where the simulation differs, and why:\n"
        "* The paper assumes the quadrant ratios do not depend on the press force, and the simulated sensor obeys "
        "that above its break force: once all conducting quadrants are well above 0.2 N the spread is the noise "
        "model's (0.009 per share), below the paper's 0.018 worst case, which also contains the real unit's "
        "force-dependent effects (creep, friction in the stick) that the model does not have.\n"
        "* Near the break force it does not hold: the MicroJoystick quadrants switch on one by one above 0.2 N "
        "each (0.8 N for a normal press), so a stop at 0.2–0.4 N on the calibrated estimate (which only sees "
        "the conducting quadrants) measures fewer quadrants than a stop at 0.8 N. With an instant stop the "
        "within-group std is therefore far larger than the paper's (row above). The paper's stops presumably "
        "landed above the break: the press force \"depends on stop latency, threshold and speed\" ([F] §4.2); "
        "the scenario's reaction time (" +
            Num(spec.stop_latency_s, 2) +
            " s, a choice: 10 Hz sampling, the "
            "serial link and the robot's stop) reproduces that.\n"
            "* The 10 Hz sampling at 1.5 mm/s overshoots each threshold by up to one sample of force rise, as on the "
            "real set-up.\n";
  std::ostringstream gp;
  gp << "set terminal png size 900,600\nset output '" << spec.name << ".png'\nset datafile separator ','\n"
     << "set grid\nset key outside right\nset xlabel 'stop force [N]'\nset ylabel 'share S_N (North)'\n"
     << "set title 'Exp. 1 force invariance (" << spec.sensor.preset << "): north share vs stop force'\nplot ";
  for (size_t i = 0; i < spec.tilts_rad.size(); ++i) {
    const std::string tt = Num(spec.tilts_rad[i] / kDeg, 3);
    gp << (i ? ", \\\n     " : "") << "'" << spec.name << "_summary.csv' using (abs($1-(" << tt
       << "))<1e-3 ? $2 : 1/0):5 skip 1 with linespoints lw 2 title 'tilt " << Num(spec.tilts_rad[i] / kDeg, 1) << "'";
  }
  gp << "\n";
  AddPlot(out_dir, spec.name, gp.str(), &rep);
  rep.markdown = md.str();
  FinishReport(out_dir, &rep);
  return rep;
}

// ------------------------------------------------------------------------------------------------
ExperimentReport ReportTiltRoll(const ExperimentSpec& spec, const std::string& out_dir,
                                const std::vector<Touch>& touches) {
  ExperimentReport rep = StartReport(spec, out_dir);
  WriteTouchCsv(OutPath(out_dir, spec.name + ".csv"), touches);
  rep.files.push_back(OutPath(out_dir, spec.name + ".csv"));
  const std::vector<Group> groups = GroupTouches(touches, false);
  // Zero calibration (Exp. 4): P0 = mean P of the touches normal to the pad.
  std::vector<Eigen::Vector2d> zero;
  for (const Group& g : groups) {
    if (std::abs(g.c.tilt) < 1e-9) zero.insert(zero.end(), g.p.begin(), g.p.end());
  }
  const Eigen::Vector2d p0 = zero.empty() ? Eigen::Vector2d::Zero()
                                          : Eigen::Vector2d(Mean([&] {
                                                              std::vector<double> v;
                                                              v.reserve(zero.size());
                                                              for (auto& p : zero) v.push_back(p.x());
                                                              return v;
                                                            }()),
                                                            Mean([&] {
                                                              std::vector<double> v;
                                                              v.reserve(zero.size());
                                                              for (auto& p : zero) v.push_back(p.y());
                                                              return v;
                                                            }()));
  const haptics::TipResponseModel host_model = spec.sensor.preset == "micronav"
                                                   ? haptics::TipResponseModel::MicroNav()
                                                   : haptics::TipResponseModel::MicroJoystick();

  CsvWriter sum(OutPath(out_dir, spec.name + "_summary.csv"),
                {"roll_deg", "tilt_deg", "n", "dns", "dew", "dns_std", "dew_std", "paper_dns", "paper_dew", "paper_ns",
                 "paper_ew", "roll_est_deg", "roll_err_deg", "tilt_est_deg", "tilt_err_deg", "along_lean"});
  rep.files.push_back(sum.path());
  std::ostringstream md;
  md << Heading(spec, "Roll × tilt with the MicroNav (Exp. 4, Tables 7–10)");
  md << "Touches: " << spec.touches << " per (roll, tilt), stop at " << Num(spec.stop_force_n, 2)
     << " N. Zero calibration as in the paper: P0 = mean P of the tilt-0 touches; the tables compare P − P0 (sim) "
        "with the paper's P − P0 (its raw α = 0 row (0.106, −0.206) subtracted) and give the paper's raw P too. "
        "Roll estimate β̂ = atan2(−ΔE−W, ΔN−S); tilt estimate from the host's inverse (haptics::EstimateTipForce).\n\n"
     << "Sim P0 = (" << Num(p0.x(), 3) << ", " << Num(p0.y(), 3) << "); paper P0 = (0.106, −0.206).\n\n";

  std::vector<double> roll_err_lin, tilt_err_lin, slope_num, slope_den;
  double peak_tilt_b0 = NAN, peak_val_b0 = -1;
  for (double roll : spec.rolls_rad) {
    MarkdownTable t;
    t.header = {"tilt",           "sim ΔN−S",         "paper ΔN−S", "sim ΔE−W", "paper ΔE−W", "paper raw (N−S, E−W)",
                "roll error sim", "tilt estimate sim"};
    const auto& table = paper::Exp4P(roll);
    for (const Group& g : groups) {
      if (std::abs(g.c.roll - roll) > 1e-9) continue;
      std::vector<double> dns, dew;
      for (const auto& p : g.p) {
        dns.push_back(p.x() - p0.x());
        dew.push_back(p.y() - p0.y());
      }
      const double mns = Mean(dns), mew = Mean(dew);
      const std::optional<paper::PRow> pr = paper::Find(table, g.c.tilt);
      const double pdns = pr ? pr->ns - 0.106 : NAN, pdew = pr ? pr->ew + 0.206 : NAN;
      // Estimates from the mean quadrant forces of the group, with the zero offset.
      const Lean lean = LeanOf(g.c.tilt, g.c.roll);
      double roll_est = NAN, roll_err = NAN, tilt_est = NAN;
      if (std::abs(g.c.tilt) > 1e-9 && g.n > 0) {
        roll_est = std::atan2(-mew, mns);
        const double truth = std::atan2(-lean.dir.y(), lean.dir.x());
        roll_err = std::remainder(roll_est - truth, 2 * kPi);
        haptics::Quad q{};
        const double F = 1.0;
        const Eigen::Vector2d pm(mns + p0.x(), mew + p0.y());
        // A quadrant set with the group's mean P and unit sum: n − s = P_NS, e − w = P_EW.
        q = {0.25 + pm.x() / 2, 0.25 - pm.x() / 2, 0.25 + pm.y() / 2, 0.25 - pm.y() / 2};
        for (double& x : q) x *= F;
        tilt_est = haptics::EstimateTipForce(host_model, q, p0).tilt_rad;
        if (lean.tilt <= paper::kLinearTiltLimitRad + 1e-9) {
          roll_err_lin.push_back(std::abs(roll_err));
          tilt_err_lin.push_back(std::abs(tilt_est - lean.tilt));
          slope_num.push_back(std::hypot(mns, mew) * std::tan(lean.tilt));
          slope_den.push_back(std::tan(lean.tilt) * std::tan(lean.tilt));
        }
      }
      const double along = mns * lean.dir.x() + mew * lean.dir.y();
      if (std::abs(roll) < 1e-9 && along > peak_val_b0) {
        peak_val_b0 = along;
        peak_tilt_b0 = g.c.tilt;
      }
      t.rows.push_back({Deg(g.c.tilt) + "°", Pm(mns, Std(dns)), pr ? Num(pdns, 3) : "–", Pm(mew, Std(dew)),
                        pr ? Num(pdew, 3) : "–", pr ? Num(pr->ns, 3) + ", " + Num(pr->ew, 3) : "–",
                        std::isnan(roll_err) ? "–" : Deg(roll_err, 1) + "°",
                        std::isnan(tilt_est) ? "–" : Deg(tilt_est, 1) + "°"});
      sum.Row(std::vector<double>{roll / kDeg, g.c.tilt / kDeg, static_cast<double>(g.n), mns, mew, Std(dns), Std(dew),
                                  pdns, pdew, pr ? pr->ns : NAN, pr ? pr->ew : NAN, roll_est / kDeg, roll_err / kDeg,
                                  tilt_est / kDeg, (tilt_est - lean.tilt) / kDeg, along});
      rep.metrics["dp_along_roll" + Num(roll / kDeg, 0) + "_tilt" + Key(g.c.tilt)] = along;
    }
    md << "Roll β = " << Deg(roll, 0) << "°:\n\n" << t.Render() << "\n";
  }
  double num = 0, den = 0;
  for (size_t i = 0; i < slope_num.size(); ++i) num += slope_num[i], den += slope_den[i];
  const double k = den > 0 ? num / den : NAN;
  rep.metrics["slope_k_tan"] = k;
  rep.metrics["peak_tilt_deg_roll0"] = peak_tilt_b0 / kDeg;
  rep.metrics["mean_abs_roll_err_deg_lin"] = Mean(roll_err_lin) / kDeg;
  rep.metrics["mean_abs_tilt_err_deg_lin"] = Mean(tilt_err_lin) / kDeg;
  MarkdownTable h;
  h.header = {"quantity", "paper", "simulation"};
  h.rows = {{"|ΔP| ≈ k·tan(tilt) for tilt ≤ 22.5°: k", "≈0.99 [DERIVED, docs/tactile_model.md]", Num(k, 3)},
            {"tilt of the largest ΔN−S at β = 0", "22.5° (4/32π), then falling", Deg(peak_tilt_b0, 2) + "°"},
            {"mean |roll error| for tilt ≤ 22.5°", "G.4 [DERIVED]: from −27.6° to +15.9°, bias ≈ −17° at β = 90°",
             Deg(Mean(roll_err_lin) / 1.0, 1) + "°"},
            {"mean |tilt error| for tilt ≤ 22.5°", "within ≈ ±4° [DERIVED]", Deg(Mean(tilt_err_lin), 1) + "°"}};
  md << h.Render() << "\n";
  md << "Where the simulation differs, and why:\n"
        "* The MicroNav preset (α = 0.497, knee 22.5°, slope 0.37 after it) was fitted to the β = 0 column, so "
        "that column is reproduced by construction; the other rolls test that the cap's response is isotropic. "
        "The paper's response is not: at β = 60° and 90° it keeps rising after 22.5° and it carries a persistent "
        "N−S leak (≈0.11 at β = 90°, a −17° roll bias) — cross-axis effects the model does not have, so the "
        "simulated roll error is near zero where the paper's is tens of degrees.\n"
        "* The rubber tip glued on the MicroNav takes the force at its end (position_gain 0 in the scenario); "
        "the contact on the simulated pad is its edge, which the model then ignores.\n"
        "* The plate is frictionless here: the MicroNav readings in the paper grow from the first tilt step, "
        "which a sticking contact could not give (it would keep the force axial); MuJoCo has no separate "
        "tangential compliance of the rubber tip to stand in for.\n"
        "* The paper's offset P0 = (0.106, −0.206) is a property of its unit; the simulated unit's offset comes "
        "only from its drawn part gains.\n";
  std::ostringstream gp;
  gp << "set terminal png size 900,600\nset output '" << spec.name << ".png'\nset datafile separator ','\n"
     << "set grid\nset key left top\nset xlabel 'tilt [deg]'\nset ylabel 'P - P0 along the lean direction'\n"
     << "set title 'Exp. 4 roll x tilt (" << spec.sensor.preset << ")'\nplot ";
  for (size_t i = 0; i < spec.rolls_rad.size(); ++i) {
    const std::string r = Num(spec.rolls_rad[i] / kDeg, 0);
    // Paper along-lean component: dns·cos β − dew·sin β (lean direction (cos β, −sin β)).
    const double b = spec.rolls_rad[i];
    gp << (i ? ", \\\n     " : "") << "'" << spec.name << "_summary.csv' using (abs($1-" << r
       << ")<1e-6 ? $2 : 1/0):16 skip 1 with linespoints lw 2 title 'sim beta=" << r << "', \\\n     '" << spec.name
       << "_summary.csv' using (abs($1-" << r << ")<1e-6 ? $2 : 1/0):($8*" << std::cos(b) << "-$9*" << std::sin(b)
       << ") skip 1 with points pt 7 ps 1.3 title 'paper beta=" << r << "'";
  }
  gp << "\n";
  AddPlot(out_dir, spec.name, gp.str(), &rep);
  rep.markdown = md.str();
  FinishReport(out_dir, &rep);
  return rep;
}

}  // namespace

ExperimentReport RunSurfaceTouches(const ExperimentSpec& spec, const std::string& out_dir) {
  std::vector<Condition> conditions;
  if (spec.kind == ExperimentKind::kForceInvariance) {
    for (double tilt : spec.tilts_rad) {
      for (double f : spec.stop_forces_n) conditions.push_back({tilt, spec.rolls_rad.front(), f});
    }
  } else {
    for (double roll : spec.rolls_rad) {
      for (double tilt : spec.tilts_rad) conditions.push_back({tilt, roll, spec.stop_force_n});
    }
  }
  std::vector<Touch> touches = RunTouches(spec, spec.sensor, spec.surface_friction, 0, conditions, spec.stop_latency_s);
  for (size_t v = 0; v < spec.variant_frictions.size(); ++v) {
    SensorSpec s = spec.sensor;
    s.dead_zone_rad = spec.variant_dead_zones_rad[v];
    const std::vector<Touch> more =
        RunTouches(spec, s, spec.variant_frictions[v], static_cast<int>(v) + 1, conditions, spec.stop_latency_s);
    touches.insert(touches.end(), more.begin(), more.end());
  }
  if (spec.kind == ExperimentKind::kForceInvariance && spec.stop_latency_s > 0.0) {
    // The same touches with an instant stop, to show what the reaction time does to the spread.
    const std::vector<Touch> instant = RunTouches(spec, spec.sensor, spec.surface_friction, 1, conditions, 0.0);
    touches.insert(touches.end(), instant.begin(), instant.end());
  }
  switch (spec.kind) {
    case ExperimentKind::kForceInvariance:
      return ReportForceInvariance(spec, out_dir, touches);
    case ExperimentKind::kTiltRoll:
      return ReportTiltRoll(spec, out_dir, touches);
    default:
      return ReportTiltSweep(spec, out_dir, touches);
  }
}

}  // namespace tb::experiments
