#include "algorithms/haptics/touch_readout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tb::haptics {

FsrTouchReadout::FsrTouchReadout(ReadoutConfig config, std::vector<SumCalibration> calibrations)
    : config_(config), cal_(std::move(calibrations)) {
  ValidateOrThrow(config_, "FsrTouchReadout.config");
  if (cal_.empty()) throw std::runtime_error("FsrTouchReadout.calibrations: expected at least one calibration");
  for (const SumCalibration& c : cal_) {
    if (!(c.c1_s_per_n > 0) || !std::isfinite(c.c0_s))
      throw std::runtime_error("FsrTouchReadout.calibrations: expected c1 > 0 and a finite c0");
  }
}

double FsrTouchReadout::TipNewtons(const QuadrantReading& raw, int tip) const {
  const SumCalibration& c = cal_[static_cast<size_t>(std::clamp(tip, 0, static_cast<int>(cal_.size()) - 1))];
  const Quad g = CountsToConductance(config_, Quad{raw.q[0], raw.q[1], raw.q[2], raw.q[3]});
  double sum = 0.0;
  for (double x : g) {
    if (!std::isfinite(x)) return std::nan("");
    sum += x;
  }
  if (sum <= 0.0) return 0.0;
  return std::max(0.0, c.ForceFromSum(sum));
}

}  // namespace tb::haptics
