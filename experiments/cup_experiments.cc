// The gripper experiments ([F] §4.4, §4.5) on the compliant plastic cup, and the sensitivity/range check
// (E.1) with weights laid on the pad.
//
// Cup grasps are side grasps: approach −x_W towards the cup's axis, closing along y_W, so the pad's 20 mm
// side is vertical and one wall band at a time is squeezed (models/objects/plastic_cup/README.md).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "algorithms/haptics/tactile_primitive.h"
#include "experiments/experiment_common.h"
#include "experiments/experiment_run.h"
#include "experiments/paper_data.h"

namespace tb::experiments {
namespace {

constexpr const char* kCup = "plastic_cup";

Guard FreeGuard() {
  Guard g;
  g.max_force = 0;
  g.max_touch = 0;
  g.settle_timeout = 2.0;
  g.tolerance = 0.003;
  return g;
}

// TCP pose of a side grasp of the cup at `height` above its bottom, `back` metres out along +x.
Pose SideGrasp(const Pose& X_WC, double height, double back) {
  Pose X = Pose::Identity();
  const Eigen::Vector3d p = X_WC.translation() + Eigen::Vector3d(back, 0, height);
  MakeToolPose(p, Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0), &X);
  return X;
}

void MoveFree(Robot& robot, const Pose& X, double speed, const std::string& what) {
  const MoveResult r = MoveLinear(robot, X, speed, FreeGuard());
  if (r.stop != MoveStop::kReached) {
    throw std::runtime_error(what + ": motion stopped (" + std::string(ToString(r.stop)) + ") " + r.status.message());
  }
}

// Reaches the side-grasp pose at `height` from above, beyond the table edge: up, across, down, in.
void ApproachCup(TactileRig& rig, const Pose& X_WC, double height, const std::string& what) {
  Robot& robot = rig.robot();
  Check(GripperMoveAndWait(robot, {rig.gripper().info().max_width, 0.1, 20.0}).status, what + ": open");
  const double edge = std::min(0.595, X_WC.translation().x() + 0.04);  // TCP x where the fingertips clear the cup
  const Pose beside = SideGrasp(X_WC, height, edge - X_WC.translation().x());
  const Pose now = Check(robot.arm->Read(), what + ": arm").X_WE;
  // Already out beside the cup (after LeaveCup) with the grasp orientation: move straight to the new height.
  const bool outside = now.translation().x() > edge - 0.005 && (now.linear() - beside.linear()).norm() < 0.05;
  if (!outside) MoveFree(robot, SideGrasp(X_WC, 0.15, edge - X_WC.translation().x()), 0.2, what + ": above the edge");
  MoveFree(robot, beside, 0.1, what + ": beside the cup");
  MoveFree(robot, SideGrasp(X_WC, height, 0.0), 0.05, what + ": in around the cup");
}

void LeaveCup(TactileRig& rig, const Pose& X_WC, double height, const std::string& what) {
  Robot& robot = rig.robot();
  Check(GripperMoveAndWait(robot, {rig.gripper().info().max_width, 0.05, 20.0}).status, what + ": open");
  const double edge = std::min(0.595, X_WC.translation().x() + 0.04);
  MoveFree(robot, SideGrasp(X_WC, height, edge - X_WC.translation().x()), 0.05, what + ": out");
}

// The tip's forces in the host's view, and the tip pose from the TCP pose and the opening (kinematics).
haptics::TipObservation Observe(Robot& robot, const HostTip& host, const TactileFrame& f, int tip) {
  haptics::TipObservation o;
  o.quadrant_force_n = host.Read(f.tips.at(static_cast<size_t>(tip))).force_n;
  const EndEffectorState ee = Check(robot.arm->Read(), "arm read");
  const GripperState gs = Check(robot.gripper->Read(), "gripper read");
  o.X_WT = ee.X_WE * haptics::StandardTipPose(tip == 0 ? haptics::FingerSide::kLeft : haptics::FingerSide::kRight,
                                              0.5 * gs.width, 0.0);
  return o;
}

// Closes at `speed` (width rate) with force limit `force` until the jaws have stalled on the object (the
// width changes less than 0.02 mm in 0.3 s after it started to close) or `timeout` s pass; the target width
// is 0, so the force limit is what stops the jaws, as on a force-limited gripper. on_period is called after
// every control period with the gripper state.
template <class F>
void CloseUntilStall(Robot& robot, double speed, double force, double timeout, const std::string& what, F&& on_period) {
  Check(robot.gripper->Command({0.0, speed, force}), what + ": close");
  const double t0 = robot.clock->now();
  std::vector<std::pair<double, double>> history;  // (time, width)
  while (robot.clock->now() - t0 < timeout) {
    Check(Wait(robot, robot.clock->period()), what);
    const GripperState gs = Check(robot.gripper->Read(), what);
    on_period(gs);
    history.emplace_back(robot.clock->now(), gs.width);
    while (history.size() > 2 && history.front().first < robot.clock->now() - 0.3) history.erase(history.begin());
    if (robot.clock->now() - t0 > 0.5 && std::abs(history.front().second - gs.width) < 2e-5 &&
        history.front().first <= robot.clock->now() - 0.3 + 1e-9) {
      return;
    }
  }
}

// The weight indicator averaged over the 10 Hz samples of `seconds` (sampled every 0.1 s).
haptics::WeightEstimate MeanIndicator(Robot& robot, const HostTip& host, const haptics::TipResponseModel& model,
                                      const Eigen::Vector3d& g, double seconds, const std::string& what) {
  haptics::WeightEstimate mean;
  int n = 0;
  for (double t = 0.0; t < seconds - 1e-9; t += 0.1) {
    Check(Wait(robot, 0.1), what);
    const TactileFrame f = Check(robot.tactile->Read(), what);
    const haptics::WeightEstimate w =
        haptics::WeightIndicator(model, {Observe(robot, host, f, 0), Observe(robot, host, f, 1)}, g);
    mean.indicator_n += w.indicator_n;
    mean.tangential_force_n += w.tangential_force_n;
    ++n;
  }
  if (n > 0) {
    mean.indicator_n /= n;
    mean.tangential_force_n /= n;
    mean.valid = true;
  }
  return mean;
}

haptics::TipResponseModel HostModel(const SensorSpec& s) {
  return s.preset == "micronav" ? haptics::TipResponseModel::MicroNav() : haptics::TipResponseModel::MicroJoystick();
}

}  // namespace

// ------------------------------------------------------------------------------------------------
ExperimentReport RunSoftness(const ExperimentSpec& spec, const std::string& out_dir) {
  ExperimentReport rep = StartReport(spec, out_dir);
  TactileRig rig(spec.scene, MakeTactileOptions(spec.sensor));
  Robot& robot = rig.robot();
  const HostTip host;
  Check(Wait(robot, 0.5), spec.name + ": settle");  // the cup settles on its foot ring first
  const Pose X_WC = rig.BodyPose(kCup);
  struct Point {
    double height, t, closing, force_est, referee;
  };
  std::vector<Point> points;
  struct Run {
    double height;
    haptics::ElasticityEstimate e, e_ref;
    double contact_closing = NAN;  // first sample with a tactile force > threshold
    double max_force = 0;
  };
  std::vector<Run> runs;
  const double thr = 0.1;  // N, tactile contact threshold for "first contact"
  for (double h : spec.heights) {
    const std::string what = spec.name + " at " + Num(1e3 * h, 0) + " mm";
    rig.PlaceFreeBody(kCup, X_WC.translation(), X_WC.linear());  // the experimenter puts the cup back
    ApproachCup(rig, X_WC, h, what);
    // Start opening, then the slow constant-speed close that stops at the force limit.
    Check(GripperMoveAndWait(robot, {spec.start_opening, 0.02, 20.0}).status, what + ": start opening");
    Check(Wait(robot, 0.3), what);
    const double w0 = Check(robot.gripper->Read(), what).width;
    std::vector<haptics::ForceDistanceSample> tactile, referee;
    Run run;
    run.height = h;
    const double t0 = robot.clock->now();
    const double timeout = spec.start_opening / spec.close_speed + 2.0;
    double next_sample = t0;
    CloseUntilStall(robot, spec.close_speed, spec.grip_force_n, timeout, what, [&](const GripperState& gs) {
      if (robot.clock->now() >= next_sample) {
        next_sample += 0.1;  // the tactile samples come at 10 Hz
        const TactileFrame f = Check(robot.tactile->Read(), what);
        const double force = host.Read(f.tips[0]).force_estimate_n;
        double ref = 0;  // the true compression of the left pad (referee)
        for (const auto& c : rig.tips().last_contacts(0)) ref += c.fz;
        const double closing = 0.5 * (w0 - gs.width);
        points.push_back({h, robot.clock->now() - t0, closing, force, ref});
        tactile.push_back({closing, force});
        referee.push_back({closing, ref});
        if (std::isnan(run.contact_closing) && force > thr) run.contact_closing = closing;
        run.max_force = std::max(run.max_force, force);
      }
    });
    run.e = haptics::EstimateElasticity(tactile, 0.3);
    run.e_ref = haptics::EstimateElasticity(referee, 0.3);
    runs.push_back(run);
    LeaveCup(rig, X_WC, h, what);
  }

  CsvWriter csv(OutPath(out_dir, spec.name + ".csv"),
                {"height_mm", "time_s", "closing_mm", "tactile_force_n", "true_pad_force_n"});
  for (const Point& p : points)
    csv.Row(std::vector<double>{1e3 * p.height, p.t, 1e3 * p.closing, p.force_est, p.referee});
  rep.files.push_back(csv.path());
  CsvWriter sum(OutPath(out_dir, spec.name + "_summary.csv"), {"height_mm", "contact_closing_mm", "fit_contact_mm",
                                                               "slope_n_per_mm", "true_slope_n_per_mm", "max_force_n"});
  rep.files.push_back(sum.path());
  MarkdownTable t;
  t.header = {"grasp height",          "first contact (tactile > 0.1 N)", "fitted contact",
              "force slope (tactile)", "force slope (true pad force)",    "max force"};
  for (const Run& r : runs) {
    sum.Row(std::vector<double>{1e3 * r.height, 1e3 * r.contact_closing, 1e3 * r.e.contact_closing_m,
                                1e-3 * r.e.slope_n_per_m, 1e-3 * r.e_ref.slope_n_per_m, r.max_force});
    t.rows.push_back({Num(1e3 * r.height, 0) + " mm", Num(1e3 * r.contact_closing, 2) + " mm",
                      r.e.valid ? Num(1e3 * r.e.contact_closing_m, 2) + " mm" : "–",
                      r.e.valid ? Num(1e-3 * r.e.slope_n_per_m, 2) + " N/mm" : "–",
                      r.e_ref.valid ? Num(1e-3 * r.e_ref.slope_n_per_m, 2) + " N/mm" : "–",
                      Num(r.max_force, 2) + " N"});
    rep.metrics["contact_mm_h" + Num(1e3 * r.height, 0)] = 1e3 * r.contact_closing;
    rep.metrics["slope_n_per_mm_h" + Num(1e3 * r.height, 0)] = 1e-3 * r.e.slope_n_per_m;
  }
  const Run& top =
      *std::max_element(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.height < b.height; });
  const Run& bottom =
      *std::min_element(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.height < b.height; });
  rep.metrics["contact_mm_top"] = 1e3 * top.contact_closing;
  rep.metrics["contact_mm_bottom"] = 1e3 * bottom.contact_closing;
  rep.metrics["slope_ratio_bottom_over_top"] = bottom.e.slope_n_per_m / top.e.slope_n_per_m;

  std::ostringstream md;
  md << Heading(spec, "Softness of a plastic cup ([F] §4.4)");
  md << "Side grasps of the compliant cup (`models/objects/plastic_cup`) at " << runs.size() << " heights; from a "
     << Num(1e3 * spec.start_opening, 1) << " mm opening the jaws close at " << Num(1e3 * spec.close_speed, 1)
     << " mm/s (width rate, half per jaw) and stop at " << Num(spec.grip_force_n, 2)
     << " N per jaw (the gripper's force limit). Closing = travel of one jaw; "
        "force = the left tip's calibrated estimate at 10 Hz. Slope: haptics::EstimateElasticity (least squares "
        "from 0.3 N to the force maximum).\n\n"
     << t.Render() << "\n";
  MarkdownTable h;
  h.header = {"quantity", "paper", "simulation"};
  h.rows = {{"top diameter / first contact", "59 mm, ≈1 mm of closing", Num(1e3 * top.contact_closing, 2) + " mm"},
            {"bottom diameter / first contact", "57.5 mm, ≈2 mm", Num(1e3 * bottom.contact_closing, 2) + " mm"},
            {"force rise top vs bottom", "slow at the top, fast at the bottom",
             Num(1e-3 * top.e.slope_n_per_m, 2) + " vs " + Num(1e-3 * bottom.e.slope_n_per_m, 2) + " N/mm (×" +
                 Num(bottom.e.slope_n_per_m / top.e.slope_n_per_m, 1) + ")"},
            {"intermediate heights", "in between", "see the table above"}};
  md << h.Render() << "\n";
  md << "Notes:\n"
        "* The start opening (61 mm) is not in the paper; with it the geometry alone gives 1.0 mm (top) and "
        "1.75 mm (bottom) per jaw, our reading of \"≈1 / ≈2 mm\" (docs/tactile_model.md). The tactile first contact "
        "comes a little later than the geometric one: the 10 Hz sampling and the force needed to cross the "
        "threshold.\n"
        "* The stiffness profile is a modelling choice (joint springs per band, models/objects/plastic_cup/README.md); "
        "the paper gives no force values, only the slow/fast contrast. At the stiff bottom the rise is limited by "
        "the gripper servo (the force clamps within a fraction of a millimetre), which is also what a real "
        "force-limited gripper does.\n"
        "* The paper plots one sensor's force against closing distance; the plot here has one curve per height.\n";
  std::ostringstream gp;
  gp << "set terminal png size 900,600\nset output '" << spec.name << ".png'\nset datafile separator ','\n"
     << "set grid\nset key left top\nset xlabel 'closing distance of one jaw [mm]'\nset ylabel 'tactile force [N]'\n"
     << "set title 'Cup softness (" << spec.sensor.preset << "): force vs closing at " << runs.size()
     << " heights'\nplot ";
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string hh = Num(1e3 * runs[i].height, 0);
    gp << (i ? ", \\\n     " : "") << "'" << spec.name << ".csv' using (abs($1-" << hh
       << ")<0.5 ? $3 : 1/0):4 skip 1 with linespoints lw 2 title 'height " << hh << " mm'";
  }
  gp << "\n";
  AddPlot(out_dir, spec.name, gp.str(), &rep);
  rep.markdown = md.str();
  FinishReport(out_dir, &rep);
  return rep;
}

// ------------------------------------------------------------------------------------------------
ExperimentReport RunWeight(const ExperimentSpec& spec, const std::string& out_dir) {
  ExperimentReport rep = StartReport(spec, out_dir);
  TactileRig rig(spec.scene, MakeTactileOptions(spec.sensor));
  Robot& robot = rig.robot();
  const HostTip host;
  const haptics::TipResponseModel model = HostModel(spec.sensor);
  Check(Wait(robot, 0.5), spec.name + ": settle");  // the cup settles on its foot ring first
  const Pose X_WC = rig.BodyPose(kCup);
  const double cup_mass = rig.world().model()->body_subtreemass[rig.world().RequireId(mjOBJ_BODY, kCup)];
  const double payload0 = rig.world().model()->body_mass[rig.world().RequireId(mjOBJ_BODY, "plastic_cup_payload")];
  const double empty_mass = cup_mass - payload0;
  struct Row {
    double payload, total;
    haptics::WeightEstimate w;                    // tared
    double raw;                                   // N, indicator before the tare
    double true_shear = 0, true_normal = 0;       // N, on the left pad (referee)
    Eigen::Vector2d u = Eigen::Vector2d::Zero();  // the model's normalised centre of pressure, left pad
    double lifted;                                // m, cup rise (ground truth)
    double slip;                                  // m, cup motion relative to the TCP during the hold (ground truth)
    double slip_lift = 0;                         // m, the same from the grasp (before the lift) to the end of the hold
    double force_left;                            // N, tactile force estimate
  };
  std::vector<Row> rows;
  const Eigen::Vector3d g(0, 0, -9.81);
  for (double m : spec.masses_kg) {
    const std::string what = spec.name + " with " + Num(1e3 * m, 0) + " g";
    rig.SetBodyMass("plastic_cup_payload", std::max(m, 1e-4));
    rig.PlaceFreeBody(kCup, X_WC.translation(), X_WC.linear());
    Check(Wait(robot, 0.2), what);
    ApproachCup(rig, X_WC, spec.grasp_height, what);
    CloseUntilStall(robot, spec.close_speed, spec.grip_force_n, spec.start_opening / spec.close_speed + 2.0, what,
                    [](const GripperState&) {});
    Check(Wait(robot, 0.3), what);
    // Tare while the table still carries the cup: the indicator's offset (part gains, centre of pressure).
    const haptics::WeightEstimate tare = MeanIndicator(robot, host, model, g, 0.5, what);
    const Pose X_EC_grasp = rig.BodyPose("gripper_mount").inverse() * rig.BodyPose(kCup);
    // Lift (the compliant arm sags a few mm under a heavy cup: no settle check).
    Check(MoveSetpoint(robot, SideGrasp(X_WC, spec.grasp_height + spec.lift, 0.0), 0.05), what + ": lift");
    Check(Wait(robot, 0.3), what + ": lift");
    const Pose X_EC0 = rig.BodyPose("gripper_mount").inverse() * rig.BodyPose(kCup);
    Row r;
    r.payload = m;
    r.total = empty_mass + std::max(m, 1e-4);
    r.w = MeanIndicator(robot, host, model, g, 1.0, what + ": hold");  // the 1 s hold, 10 samples averaged
    r.raw = r.w.indicator_n;
    r.w.indicator_n -= tare.indicator_n;
    r.w.tangential_force_n -= tare.tangential_force_n;
    const TactileFrame f = Check(robot.tactile->Read(), what);
    r.force_left = host.Read(f.tips[0]).force_estimate_n;
    Eigen::Vector3d sum_f(0, 0, 0);  // referee: the resultant on the left pad in its tip frame
    for (const auto& c : rig.tips().last_contacts(0)) sum_f += Eigen::Vector3d(c.fx, c.fy, c.fz);
    r.true_shear = std::hypot(sum_f.x(), sum_f.y());
    r.true_normal = sum_f.z();
    r.u = rig.tips().model(0).last_load().u;
    const Pose X_EC1 = rig.BodyPose("gripper_mount").inverse() * rig.BodyPose(kCup);
    r.slip = (X_EC1.translation() - X_EC0.translation()).norm();
    r.slip_lift = (X_EC1.translation() - X_EC_grasp.translation()).norm();
    r.lifted = rig.BodyPose(kCup).translation().z() - X_WC.translation().z();
    rows.push_back(r);
    Check(MoveSetpoint(robot, SideGrasp(X_WC, spec.grasp_height + 0.002, 0.0), 0.05), what + ": put down");
    Check(Wait(robot, 0.3), what + ": put down");
    LeaveCup(rig, X_WC, spec.grasp_height, what);
  }
  // Linear fit of the indicator against mass on the masses up to 300 g (the paper's linear range).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const Row& r : rows) {
    if (r.total > paper::kWeightLinearLimitKg + 1e-9) continue;
    sx += r.total, sy += r.w.indicator_n, sxx += r.total * r.total, sxy += r.total * r.w.indicator_n;
    ++n;
  }
  const double slope = n >= 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : NAN;
  const double icpt = n >= 2 ? (sy - slope * sx) / n : NAN;
  double max_dev_lin = 0, max_ind = -1e9, mass_at_max = NAN;
  for (const Row& r : rows) {
    if (r.total <= paper::kWeightLinearLimitKg + 1e-9) {
      max_dev_lin = std::max(max_dev_lin, std::abs(r.w.indicator_n - (icpt + slope * r.total)));
    }
    if (r.w.indicator_n > max_ind) max_ind = r.w.indicator_n, mass_at_max = r.total;
  }
  const Row& heaviest = rows.back();
  const double extrapolated = icpt + slope * heaviest.total;
  rep.metrics["slope_n_per_kg_to_300g"] = slope;
  rep.metrics["max_dev_from_line_n"] = max_dev_lin;
  rep.metrics["mass_at_max_indicator_kg"] = mass_at_max;
  rep.metrics["heaviest_over_line"] = heaviest.w.indicator_n / extrapolated;
  rep.metrics["max_slip_mm"] = 0;
  for (const Row& r : rows) rep.metrics["max_slip_mm"] = std::max(rep.metrics["max_slip_mm"], 1e3 * r.slip);

  CsvWriter csv(OutPath(out_dir, spec.name + ".csv"),
                {"payload_g", "total_g", "indicator_n", "tangential_estimate_n", "true_weight_n",
                 "tactile_force_left_n", "lifted_mm", "slip_mm", "indicator_untared_n", "true_shear_left_n",
                 "true_normal_left_n", "u_ns_left", "u_ew_left", "slip_since_grasp_mm"});
  for (const Row& r : rows) {
    csv.Row(std::vector<double>{1e3 * r.payload, 1e3 * r.total, r.w.indicator_n, r.w.tangential_force_n, 9.81 * r.total,
                                r.force_left, 1e3 * r.lifted, 1e3 * r.slip, r.raw, r.true_shear, r.true_normal, r.u.x(),
                                r.u.y(), 1e3 * r.slip_lift});
  }
  rep.files.push_back(csv.path());
  MarkdownTable t;
  t.header = {"cup + payload",       "indicator (mean vertical N−S/E−W difference)",
              "linear fit to 300 g", "shear estimate",
              "true weight",         "slip in the hold"};
  for (const Row& r : rows) {
    t.rows.push_back({Num(1e3 * r.total, 0) + " g", Num(r.w.indicator_n, 3) + " N",
                      Num(icpt + slope * r.total, 3) + " N", Num(r.w.tangential_force_n, 2) + " N",
                      Num(9.81 * r.total, 2) + " N", Num(1e3 * r.slip, 2) + " mm"});
  }
  std::ostringstream md;
  md << Heading(spec, "Weight of a filled cup ([F] §4.5)");
  md << "Side grasp at " << Num(1e3 * spec.grasp_height, 0) << " mm with " << Num(spec.grip_force_n, 2)
     << " N per jaw, lift " << Num(1e3 * spec.lift, 0)
     << " mm, hold 1 s; the payload (the paper's \"metal objects\") is a mass welded inside the cup. Indicator: "
        "haptics::WeightIndicator, the mean over the two tips of the quadrant difference along gravity (σ-signed), "
        "averaged over the 10 samples of the hold, minus its value in the grasp before the lift (tare: the table "
        "then carries the cup; the paper does not say how it zeroed).\n\n"
     << t.Render() << "\n";
  MarkdownTable h;
  h.header = {"quantity", "paper", "simulation"};
  h.rows = {
      {"shape", "linear in mass up to ≈300 g, then levels off",
       "max deviation from the ≤300 g line " + Num(max_dev_lin, 3) + " N; heaviest (" + Num(1e3 * heaviest.total, 0) +
           " g) at " + Num(100 * heaviest.w.indicator_n / extrapolated, 0) + " % of the line"},
      {"largest indicator at", "≈300 g and above", Num(1e3 * mass_at_max, 0) + " g"}};
  md << h.Render() << "\n";
  md << "Why it levels off here: with a fixed grip force F per jaw, each tip carries m·g/2 of shear, so the force "
        "leans by φ = atan(m·g/(2F)) from the pad normal. The MicroNav cap transmits the lean linearly only up to "
        "its 22.5° knee (fitted to the tilt tables, Exp. 4) and less beyond it, so the indicator grows linearly "
        "until m ≈ 2F·tan 22.5°/g (≈300 g at 3.5 N) and then falls back. The paper says only that it \"levels "
        "off\"; the mechanism here is the sensor's angular response, not slip (slip is reported per row and stays "
        "small while the cup is held).\n";
  std::ostringstream gp;
  gp << "set terminal png size 900,600\nset output '" << spec.name << ".png'\nset datafile separator ','\n"
     << "set grid\nset key left top\nset xlabel 'cup + payload [g]'\nset ylabel 'weight indicator [N]'\n"
     << "set title 'Weight (" << spec.sensor.preset << "): mean vertical quadrant difference vs mass'\n"
     << "line(x) = " << icpt << " + " << slope << "*x/1000.0\n"
     << "set arrow from 300, graph 0 to 300, graph 1 nohead dt 3\n"
     << "plot '" << spec.name << ".csv' using 2:3 skip 1 with linespoints lw 2 pt 7 title 'simulation', \\\n"
     << "     line(x) dt 2 title 'linear fit up to 300 g'\n";
  AddPlot(out_dir, spec.name, gp.str(), &rep);
  rep.markdown = md.str();
  FinishReport(out_dir, &rep);
  return rep;
}

// ------------------------------------------------------------------------------------------------
ExperimentReport RunSensitivity(const ExperimentSpec& spec, const std::string& out_dir) {
  ExperimentReport rep = StartReport(spec, out_dir);
  TactileRig rig(spec.scene, MakeTactileOptions(spec.sensor));
  Robot& robot = rig.robot();
  const HostTip host;
  Check(rig.GoToBench(Eigen::Vector3d(0, 0, kBenchHeight)), spec.name + ": bench pose");
  const PadFrame right = PadFrameOf(rig, 1);  // faces up (z_T = +z_W)
  const tactile::TactileModelConfig& cfg = rig.tips().model(1).config();
  struct Row {
    double mass;
    QuadrantReading r;
    HostReading h;
    double referee;
    bool detected, saturated;
  };
  std::vector<Row> rows;
  const int wgeom = rig.world().RequireId(mjOBJ_GEOM, "tactile_weight_box");
  const double half_h = rig.world().model()->geom_size[3 * wgeom + 2];
  for (double m : spec.loads_kg) {
    rig.SetBodyMass("tactile_weight", m);
    // Laid on the pad centre, 0.2 mm above it, box edges along the pad's N and E axes.
    rig.PlaceFreeBody("tactile_weight", right.origin + right.R.col(2) * (half_h + 0.0002), right.R);
    Check(Wait(robot, 1.0), spec.name + ": settle");
    Row row;
    row.mass = m;
    row.r = ReadTip(robot, 1);
    row.h = host.Read(row.r);
    row.referee = rig.NormalForce("gripper_pad_right", "tactile_weight");
    row.detected = row.r.sum() > 0;
    // Saturated: a quadrant's load (the model's ground truth) is on the FSR's plateau, where the reading no
    // longer changes with the load.
    row.saturated = false;
    for (double q : rig.tips().model(1).last_load().q) row.saturated = row.saturated || q >= cfg.fsr.saturation_force_n;
    rows.push_back(row);
    // Take it off again (back to the table corner).
    rig.PlaceFreeBody("tactile_weight", Eigen::Vector3d(0.2, -0.25, half_h + 0.0005), Eigen::Matrix3d::Identity());
    Check(Wait(robot, 0.3), spec.name);
  }
  double min_detected = NAN, max_unsat = NAN, first_sat = NAN;
  for (const Row& r : rows) {
    if (r.detected && std::isnan(min_detected)) min_detected = r.mass;
    if (!r.saturated) max_unsat = r.mass;
    if (r.saturated && std::isnan(first_sat)) first_sat = r.mass;
  }
  rep.metrics["min_detected_g"] = 1e3 * min_detected;
  rep.metrics["max_unsaturated_g"] = 1e3 * max_unsat;
  rep.metrics["first_saturated_g"] = std::isnan(first_sat) ? -1 : 1e3 * first_sat;
  CsvWriter csv(OutPath(out_dir, spec.name + ".csv"),
                {"mass_g", "true_load_n", "counts_n", "counts_s", "counts_e", "counts_w", "counts_sum",
                 "force_estimate_n", "detected", "saturated"});
  for (const Row& r : rows) {
    csv.Row(std::vector<double>{1e3 * r.mass, r.referee, r.r.q[0], r.r.q[1], r.r.q[2], r.r.q[3], r.r.sum(),
                                r.h.force_estimate_n, r.detected ? 1.0 : 0.0, r.saturated ? 1.0 : 0.0});
  }
  rep.files.push_back(csv.path());
  MarkdownTable t;
  t.header = {"weight on the pad", "true load", "counts (N, S, E, W)", "force estimate", "detected", "saturated"};
  for (const Row& r : rows) {
    t.rows.push_back({Num(1e3 * r.mass, 0) + " g", Num(r.referee, 3) + " N",
                      Num(r.r.q[0], 0) + ", " + Num(r.r.q[1], 0) + ", " + Num(r.r.q[2], 0) + ", " + Num(r.r.q[3], 0),
                      Num(r.h.force_estimate_n, 3) + " N", r.detected ? "yes" : "no", r.saturated ? "yes" : "no"});
  }
  const bool nav = spec.sensor.preset == "micronav";
  std::ostringstream md;
  md << Heading(spec, "Sensitivity and range ([F] §2.2, §3)");
  md << "Weights laid on the right pad (facing up in the bench pose), 1 s to settle; load = MuJoCo's normal force. "
        "Detected = any quadrant conducts; saturated = a quadrant's load (model ground truth) on the FSR's plateau "
        "(3.5 N per quadrant, 14 N total under a centred load), where the counts stop changing with the load.\n\n"
     << t.Render() << "\n";
  MarkdownTable h;
  h.header = {"quantity", "paper", "simulation"};
  h.rows = {{"smallest load detected",
             nav ? "≈5 g (MicroNav + silicone cap); ≈10 g in the hand" : "≈70–80 g (MicroJoystick break)",
             Num(1e3 * min_detected, 0) + " g"},
            {"range", nav ? "≈1.5 kg (MicroNav); > 1 kg in the hand" : "tested to ≈14 N (≈1.4 kg)",
             "largest unsaturated " + Num(1e3 * max_unsat, 0) + " g" +
                 (std::isnan(first_sat) ? std::string(", none saturated")
                                        : ", first saturated " + Num(1e3 * first_sat, 0) + " g")}};
  md << h.Render() << "\n";
  md << "Notes: the range is the model's 3.5 N per quadrant plateau (sim/tactile/README.md), set where the "
        "paper's calibration ends (14 N); the paper's ≈1.5 kg for the MicroNav is 14.7 N, so the two agree to a "
        "few per cent. The smallest load is the break force (MicroNav 0.0125 N per quadrant, MicroJoystick 0.2 N) "
        "times four, varied by the drawn part. Lifting 1–2 kg loads the tips mostly in shear; whether a quadrant "
        "saturates then depends on the grip force (each quadrant carries about F/4 plus the tilt share).\n";
  std::ostringstream gp;
  gp << "set terminal png size 900,600\nset output '" << spec.name << ".png'\nset datafile separator ','\n"
     << "set grid\nset key left top\nset logscale x\nset xlabel 'weight on the pad [g]'\nset ylabel 'sum of counts'\n"
     << "set title 'Sensitivity and range (" << spec.sensor.preset << ")'\n"
     << "plot '" << spec.name << ".csv' using 1:7 skip 1 with linespoints lw 2 pt 7 title 'sum of the four counts'\n";
  AddPlot(out_dir, spec.name, gp.str(), &rep);
  rep.markdown = md.str();
  FinishReport(out_dir, &rep);
  return rep;
}

}  // namespace tb::experiments
