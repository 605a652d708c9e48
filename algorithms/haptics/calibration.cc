#include "algorithms/haptics/calibration.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tb::haptics {

CalibrationFit FitSumCalibration(const std::vector<CalibrationSample>& samples, const CalibrationFitOptions& options) {
  for (size_t i = 0; i < samples.size(); ++i) {
    const CalibrationSample& s = samples[i];
    const double sum = s.conductance_s[0] + s.conductance_s[1] + s.conductance_s[2] + s.conductance_s[3];
    if (!std::isfinite(s.load_n) || !std::isfinite(sum)) {
      std::ostringstream os;
      os << "FitSumCalibration: sample " << i << " is not finite (load " << s.load_n << " N, sum " << sum
         << " S): expected finite loads and conductances";
      throw std::runtime_error(os.str());
    }
  }
  size_t end = samples.size();
  if (options.loading_branch_only && !samples.empty()) {
    size_t i_max = 0;
    for (size_t i = 1; i < samples.size(); ++i) {
      if (samples[i].load_n > samples[i_max].load_n) {
        i_max = i;
      }
    }
    end = i_max + 1;
  }
  std::vector<double> xs, ys;
  for (size_t i = 0; i < end; ++i) {
    const CalibrationSample& s = samples[i];
    double sum = 0.0;
    bool all_on = true;
    for (double g : s.conductance_s) {
      sum += g;
      all_on = all_on && g > 0.0;
    }
    if (s.load_n > options.max_load_n) {
      continue;
    }
    if (options.require_all_quadrants && !all_on) {
      continue;
    }
    if (!options.require_all_quadrants && !(sum > 0.0)) {
      continue;
    }
    xs.push_back(s.load_n);
    ys.push_back(sum);
  }
  const double n = static_cast<double>(xs.size());
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < xs.size(); ++i) {
    mx += xs[i];
    my += ys[i];
  }
  if (xs.size() >= 2) {
    mx /= n;
    my /= n;
  }
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < xs.size(); ++i) {
    sxx += (xs[i] - mx) * (xs[i] - mx);
    sxy += (xs[i] - mx) * (ys[i] - my);
  }
  if (xs.size() < 2 || !(sxx > 0.0)) {
    std::ostringstream os;
    os << "FitSumCalibration: " << xs.size() << " usable samples of " << samples.size()
       << " (loading branch, load <= " << options.max_load_n
       << " N, all quadrants conducting): expected at least 2 with distinct loads";
    throw std::runtime_error(os.str());
  }
  CalibrationFit fit;
  fit.cal.c1_s_per_n = sxy / sxx;
  fit.cal.c0_s = my - fit.cal.c1_s_per_n * mx;
  double ss = 0.0;
  for (size_t i = 0; i < xs.size(); ++i) {
    const double r = ys[i] - fit.cal.SumFromForce(xs[i]);
    ss += r * r;
  }
  fit.rms_residual_s = std::sqrt(ss / n);
  fit.n_used = static_cast<int>(xs.size());
  return fit;
}

Eigen::Vector2d ZeroDirection(const std::vector<Eigen::Vector2d>& normal_touch_p) {
  if (normal_touch_p.empty()) {
    throw std::runtime_error("ZeroDirection: no touches given: expected at least one normal touch");
  }
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : normal_touch_p) {
    m += p;
  }
  return m / static_cast<double>(normal_touch_p.size());
}

}  // namespace tb::haptics
