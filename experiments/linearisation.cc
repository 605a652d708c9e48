// Linearisation ([F] §3.3): the left pad pressed normally onto a scale in steps up to max_load_n
// and back, 2 × steps_per_branch measurements; fit ΣG = c0 + c1·F on the loading branch up to 8 N
// (haptics::FitSumCalibration, as the paper did).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "algorithms/haptics/calibration.h"
#include "experiments/experiment_common.h"
#include "experiments/experiment_run.h"
#include "experiments/paper_data.h"

namespace tb::experiments {
namespace {

struct LoadSample {
  double load_n = 0;  // scale
  bool loading = true;
  QuadrantReading counts;
  HostReading host;
};

// Moves the pad until the scale reads about `target` N (proportional steps on the setpoint, the arm's
// stiffness estimated on the way), then settles for settle_s. Returns the last scale reading.
double PressToLoad(TactileRig& rig, Pose* setpoint, double target, double settle_s, double* stiffness) {
  Robot& robot = rig.robot();
  double f = rig.NormalForce("gripper_pad_left", "tactile_scale");
  for (int it = 0; it < 6; ++it) {
    const double err = target - f;
    if (std::abs(err) < std::max(0.02, 0.01 * target)) break;
    const double dz = std::clamp(err / *stiffness, -0.002, 0.002);
    setpoint->translation().z() -= dz;
    Check(MoveSetpoint(robot, *setpoint, 0.005), "linearisation: press");
    Check(Wait(robot, 0.06), "linearisation: press");
    const double f_new = rig.NormalForce("gripper_pad_left", "tactile_scale");
    if (std::abs(dz) > 1e-5 && f > 0.05 && (f_new - f) / dz > 100.0) {
      *stiffness = 0.5 * *stiffness + 0.5 * (f_new - f) / dz;
    }
    f = f_new;
  }
  Check(Wait(robot, settle_s), "linearisation: settle");
  return rig.NormalForce("gripper_pad_left", "tactile_scale");
}

}  // namespace

ExperimentReport RunLinearisation(const ExperimentSpec& spec, const std::string& out_dir) {
  ExperimentReport rep = StartReport(spec, out_dir);
  TactileRig rig(spec.scene, MakeTactileOptions(spec.sensor));
  const HostTip host;
  const Eigen::Vector3d pad_target(0, 0, kBenchHeight + spec.standoff);
  Check(rig.GoToBench(pad_target), "linearisation: bench pose");
  // The scale pan 'standoff' below the pad (the experimenter measures where the pad is).
  const PadFrame pad = LeftPadFrame(rig);
  rig.PlaceFixture("tactile_scale", pad.origin + spec.standoff * pad.R.col(2), Eigen::Matrix3d::Identity());

  Pose sp = Check(rig.robot().arm->Read(), "linearisation: arm").setpoint;
  // Find the contact: step down until the scale reads something.
  for (int i = 0; i < 400 && rig.NormalForce("gripper_pad_left", "tactile_scale") <= 0.0; ++i) {
    sp.translation().z() -= 0.00005;
    Check(MoveSetpoint(rig.robot(), sp, 0.005), "linearisation: find contact");
  }
  double stiffness = 1500.0;  // N/m, first guess of arm + contact
  std::vector<LoadSample> samples;
  const int n = spec.steps_per_branch;
  for (int branch = 0; branch < 2; ++branch) {
    for (int k = 1; k <= n; ++k) {
      const int step = branch == 0 ? k : n - k;
      const double target = spec.max_load_n * step / n;
      LoadSample s;
      s.loading = branch == 0;
      s.load_n = PressToLoad(rig, &sp, target, spec.settle_s, &stiffness);
      s.counts = ReadTip(rig.robot(), 0);
      s.host = host.Read(s.counts);
      samples.push_back(s);
    }
  }

  // Fit as the paper did.
  std::vector<haptics::CalibrationSample> cal;
  cal.reserve(samples.size());
  for (const LoadSample& s : samples) cal.push_back({s.load_n, s.host.conductance_s});
  const haptics::CalibrationFit fit = haptics::FitSumCalibration(cal);

  // Break force: the smallest loading-branch load at which a quadrant conducts; all four.
  double first_any = NAN, first_all = NAN;
  for (const LoadSample& s : samples) {
    if (!s.loading) continue;
    int conducting = 0;
    for (double q : s.counts.q) conducting += q > 0.0 ? 1 : 0;
    if (conducting > 0 && std::isnan(first_any)) first_any = s.load_n;
    if (conducting == 4 && std::isnan(first_all)) first_all = s.load_n;
  }
  // Hysteresis: unloading minus loading ΣG at matched loads (linear interpolation on the loading branch).
  std::vector<std::pair<double, double>> up;
  for (const LoadSample& s : samples) {
    if (s.loading) up.emplace_back(s.load_n, Sum(s.host.conductance_s));
  }
  std::sort(up.begin(), up.end());
  double hyst_sum = 0;
  int hyst_n = 0;
  for (const LoadSample& s : samples) {
    if (s.loading || s.load_n < 1.0 || s.load_n > up.back().first) continue;
    const auto it = std::lower_bound(up.begin(), up.end(), std::make_pair(s.load_n, -1e300));
    if (it == up.begin() || it == up.end()) continue;
    const auto lo = *(it - 1), hi = *it;
    const double g_up = lo.second + (hi.second - lo.second) * (s.load_n - lo.first) / (hi.first - lo.first);
    if (g_up > 0) {
      hyst_sum += (Sum(s.host.conductance_s) - g_up) / g_up;
      ++hyst_n;
    }
  }
  const double hysteresis = hyst_n > 0 ? hyst_sum / hyst_n : NAN;
  // Second order: the measured ΣG at the top load against the fitted line's extrapolation.
  const LoadSample& top = *std::max_element(
      samples.begin(), samples.end(), [](const LoadSample& a, const LoadSample& b) { return a.load_n < b.load_n; });
  const double curvature = Sum(top.host.conductance_s) / fit.cal.SumFromForce(top.load_n) - 1.0;

  // Outputs.
  CsvWriter csv(OutPath(out_dir, spec.name + ".csv"),
                {"index", "branch", "load_n", "counts_n", "counts_s", "counts_e", "counts_w", "g_n_us", "g_s_us",
                 "g_e_us", "g_w_us", "g_sum_us", "force_estimate_n"});
  for (size_t i = 0; i < samples.size(); ++i) {
    const LoadSample& s = samples[i];
    const auto& g = s.host.conductance_s;
    csv.Row(std::vector<std::string>{std::to_string(i), s.loading ? "loading" : "unloading", Num(s.load_n, 4),
                                     Num(s.counts.q[0], 0), Num(s.counts.q[1], 0), Num(s.counts.q[2], 0),
                                     Num(s.counts.q[3], 0), Num(1e6 * g[0], 3), Num(1e6 * g[1], 3), Num(1e6 * g[2], 3),
                                     Num(1e6 * g[3], 3), Num(1e6 * Sum(g), 3), Num(s.host.force_estimate_n, 4)});
  }
  rep.files.push_back(csv.path());

  const double slope_us = 1e6 * fit.cal.c1_s_per_n, icpt_us = 1e6 * fit.cal.c0_s;
  rep.metrics = {{"slope_us_per_n", slope_us},
                 {"intercept_us", icpt_us},
                 {"inverse_offset_n", fit.inverse_offset_n()},
                 {"inverse_gain_n_per_s", fit.inverse_gain_n_per_s()},
                 {"rms_residual_us", 1e6 * fit.rms_residual_s},
                 {"fit_samples", fit.n_used},
                 {"measurements", static_cast<double>(samples.size())},
                 {"first_conduction_n", first_any},
                 {"all_conduct_n", first_all},
                 {"unloading_minus_loading_rel", hysteresis},
                 {"top_load_n", top.load_n},
                 {"top_vs_line_rel", curvature}};

  std::ostringstream gp;
  gp << "set terminal png size 900,600\nset output '" << spec.name << ".png'\n"
     << "set datafile separator ','\nset key left top\nset grid\n"
     << "set xlabel 'scale load F [N]'\nset ylabel 'sum of the four conductances [uS]'\n"
     << "set title 'Linearisation (" << spec.sensor.preset << "): sum of conductances vs load'\n"
     << "fit_line(x) = " << icpt_us << " + " << slope_us << "*x\n"
     << "paper(x) = " << 1e6 * paper::kCalInterceptS << " + " << 1e6 * paper::kCalSlopeSPerN << "*x\n"
     << "plot '" << spec.name
     << ".csv' using ($2 eq 'loading' ? $3 : 1/0):12 skip 1 with points pt 7 ps 0.8 "
        "title 'loading', \\\n"
     << "     '' using (strcol(2) eq 'unloading' ? $3 : 1/0):12 skip 1 with points pt 6 ps 0.8 title 'unloading', \\\n"
     << "     [0:8] fit_line(x) lw 2 title 'fit (loading, F <= 8 N)', \\\n"
     << "     [0:" << spec.max_load_n << "] paper(x) dt 2 lw 1 title 'paper eq. 4'\n";
  // gnuplot's string comparison needs strcol(): rewrite the first column test accordingly.
  std::string script = gp.str();
  const std::string bad = "($2 eq 'loading'";
  script.replace(script.find(bad), bad.size(), "(strcol(2) eq 'loading'");
  AddPlot(out_dir, spec.name, script, &rep);

  std::ostringstream md;
  md << Heading(spec, "Linearisation of the FSR chain ([F] §3.3)");
  md << "The left pad pressed normally onto the bench scale (`tactile_scale`, reference load = MuJoCo's normal "
        "contact force) in "
     << n << " steps to " << Num(spec.max_load_n, 1) << " N and " << n << " steps back, " << Num(spec.settle_s, 2)
     << " s per step; the four counts are converted to conductances "
        "by the host readout and the sum fitted on the loading branch up to 8 N (haptics::FitSumCalibration).\n\n";
  MarkdownTable t;
  t.header = {"quantity", "paper", "simulation"};
  t.rows = {
      {"measurements", "156", Num(static_cast<double>(samples.size()), 0)},
      {"fitted slope c1 [µS/N]", Num(1e6 * paper::kCalSlopeSPerN, 1), Num(slope_us, 2)},
      {"fitted intercept c0 [µS]", Num(1e6 * paper::kCalInterceptS, 4), Num(icpt_us, 3)},
      {"inverse F = a + b·ΣG: a [N]", Num(paper::kInverseOffsetN, 4), Num(fit.inverse_offset_n(), 4)},
      {"inverse: b [N/S]", Num(paper::kInverseGainNPerS, 2), Num(fit.inverse_gain_n_per_s(), 2)},
      {"fit residual (rms) [µS]", "not given", Num(1e6 * fit.rms_residual_s, 3)},
      {"break force per quadrant [N]", "≈0.2 (≈0.8 N total)",
       Num(first_any / 4, 3) + " (first quadrant at " + Num(first_any, 2) + " N total; all four at " +
           Num(first_all, 2) + " N)"},
      {"unloading branch vs loading (mean rel. ΣG, F ≥ 1 N)", "higher (creep)", Num(100 * hysteresis, 1) + " %"},
      {"ΣG at " + Num(top.load_n, 1) + " N vs the line", "second order (below the line)",
       Num(100 * curvature, 1) + " %"},
  };
  md << t.Render() << "\n";
  md << "Sensor: preset `" << spec.sensor.preset << "`, part " << (spec.sensor.nominal_part ? "nominal" : "drawn")
     << ", hysteresis_frac " << Num(spec.sensor.hysteresis_frac, 2) << ", creep_frac " << Num(spec.sensor.creep_frac, 2)
     << ".\n\n";
  md << "Notes:\n"
        "* The simulated unit follows eq. 4 by construction (sim/tactile/README.md); the experiment checks that "
        "the whole chain (MuJoCo contact → pad statics → FSR → divider → 10-bit ADC → host readout → fit) "
        "returns it. With a drawn part (`part: drawn`) the slope is that unit's, 100.5 µS/N × its mean quadrant "
        "gain, which is why the paper calibrates each sensor.\n"
        "* The paper's unloading branch reads higher because of creep; it gives no amplitude. Here the "
        "hysteresis comes from the model's `hysteresis_frac` (a chosen value, " +
            Num(spec.sensor.hysteresis_frac, 2) +
            "), so its size is an input, not a result.\n"
            "* The curvature above 8 N is the model's concave branch that saturates at 3.5 N per quadrant "
            "(14 N total); the paper shows it only in Fig. 10.\n";
  rep.markdown = md.str();
  FinishReport(out_dir, &rep);
  return rep;
}

}  // namespace tb::experiments
