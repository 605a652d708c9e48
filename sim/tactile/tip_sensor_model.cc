#include "sim/tactile/tip_sensor_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tb::tactile {
namespace {

// Grid instants within this much (s) of the update time count as reached: guards against t = 0.1 arriving
// as 0.09999999999 after summing simulation steps.
constexpr double kTimeEps = 1e-9;

}  // namespace

TipSensorModel::TipSensorModel(const TactileModelConfig& config, double t0)
    : config_(config), mechanics_(config.mechanics), rng_(config.noise.noise_seed) {
  ValidateOrThrow(config_, "TipSensorModel config");
  const bool nominal = config_.noise.gain_spread == 0.0 && config_.noise.break_spread == 0.0;
  part_ = nominal ? NominalPart(config_.fsr) : DrawPart(config_.fsr, config_.noise);
  // Ŝ_i ≈ (1 + ε_i)/4 − mean(ε)/4 for equal shares, so std(Ŝ_i) = σ·√(3/4)/4 = σ·√3/8.
  noise_rel_std_ = config_.noise.share_noise_std * 8.0 / std::sqrt(3.0);
  Reset(t0);
}

void TipSensorModel::Reset(double t0) {
  if (!std::isfinite(t0)) {
    throw std::runtime_error("TipSensorModel::Reset: t0 must be finite");
  }
  rng_.Seed(config_.noise.noise_seed);
  t_ = t0;
  const double rate = config_.dynamics.sample_rate_hz;
  const long long k0 = static_cast<long long>(std::floor(t0 * rate + kTimeEps));
  next_k_ = k0 + 1;
  held_time_ = static_cast<double>(k0) / rate;
  held_ = QuadrantReading{};
  head_ = 0;
  count_ = 1;
  history_[0] = Stamped{held_time_, held_};
  input_valid_ = true;
  load_ = PadLoad{};
  lagged_.fill(0.0);
  creep_.fill(0.0);
  peak_.fill(0.0);
  cached_dt_ = -1.0;
}

void TipSensorModel::Update(double t, const std::vector<PadContact>& contacts) {
  if (!(t >= t_)) {
    std::ostringstream os;
    os << "TipSensorModel::Update: t = " << t << " s is before the last update at " << t_
       << " s: expected non-decreasing, finite time";
    throw std::runtime_error(os.str());
  }
  PadLoad load;
  mechanics_.Distribute(contacts, &load);
  input_valid_ = load.valid;
  if (load.valid) {
    load_ = load;  // an invalid input leaves the last valid target in place
  }

  const double rate = config_.dynamics.sample_rate_hz;
  for (;;) {
    const double t_k = static_cast<double>(next_k_) / rate;
    if (t_k > t + kTimeEps) {
      break;
    }
    Advance(t_k - t_);
    t_ = std::max(t_, t_k);
    TakeSample(t_k, input_valid_);
    ++next_k_;
  }
  Advance(t - t_);
  t_ = std::max(t_, t);
}

void TipSensorModel::Advance(double dt) {
  if (!(dt > 0.0)) {
    return;
  }
  const DynamicsConfig& d = config_.dynamics;
  if (dt != cached_dt_) {
    cached_dt_ = dt;
    cached_lag_ = d.lag_tau_s > 0.0 ? std::exp(-dt / d.lag_tau_s) : 0.0;
    cached_creep_ = std::exp(-dt / d.creep_tau_s);
  }
  const bool memory = d.creep_frac > 0.0 || d.hysteresis_frac > 0.0;
  for (int i = 0; i < 4; ++i) {
    // Exact solution of τ·ḟ = q − f for q constant over dt.
    lagged_[i] = load_.q[i] + (lagged_[i] - load_.q[i]) * cached_lag_;
    if (!memory) {
      continue;
    }
    const double u = std::min(1.0, lagged_[i] / d.creep_ref_force_n);
    creep_[i] = u + (creep_[i] - u) * cached_creep_;
    peak_[i] = lagged_[i] < part_.break_force_n[i] ? 0.0 : std::max(peak_[i], u);
  }
}

std::array<double, 4> TipSensorModel::NoiseFreeConductance() const {
  const DynamicsConfig& d = config_.dynamics;
  std::array<double, 4> g{};
  for (int i = 0; i < 4; ++i) {
    g[i] = QuadrantConductance(config_.fsr, lagged_[i], part_.gain[i], part_.break_force_n[i]);
    if (d.creep_frac > 0.0 || d.hysteresis_frac > 0.0) {
      const double u = std::min(1.0, lagged_[i] / d.creep_ref_force_n);
      g[i] *= 1.0 + d.creep_frac * creep_[i] + d.hysteresis_frac * std::max(0.0, peak_[i] - u);
    }
  }
  return g;
}

void TipSensorModel::PushHistory() {
  head_ = (head_ + 1) % kHistory;
  history_[head_] = Stamped{held_time_, held_};
  count_ = std::min(count_ + 1, kHistory);
}

void TipSensorModel::TakeSample(double t_sample, bool valid) {
  held_time_ = t_sample;
  // Draw four normals every sample, loaded or not, so the noise stream does not depend on the input.
  std::array<double, 4> eps{};
  for (double& e : eps) {
    e = rng_();
  }
  if (!valid) {
    held_ = QuadrantReading{};
    held_.valid = false;
    PushHistory();
    return;
  }
  const std::array<double, 4> g = NoiseFreeConductance();
  QuadrantReading r;
  r.valid = true;
  for (int i = 0; i < 4; ++i) {
    const double noisy = std::max(0.0, g[i] * (1.0 + noise_rel_std_ * eps[i]));
    r.q[i] = VoltageToCounts(config_.fsr, DividerVoltage(config_.fsr, noisy));
    if (!std::isfinite(r.q[i])) {
      r.valid = false;
    }
  }
  if (!r.valid) {
    r.q = {0.0, 0.0, 0.0, 0.0};
  }
  held_ = r;
  PushHistory();
}

QuadrantReading TipSensorModel::Sample(double t) const {
  // Samples are produced by Update on the grid; walk back from the newest to the first one taken at or
  // before t.
  for (int n = 0; n < count_; ++n) {
    const Stamped& s = history_[(head_ - n + kHistory) % kHistory];
    if (s.t <= t + kTimeEps) {
      return s.r;
    }
  }
  QuadrantReading none;
  none.valid = false;
  return none;
}

}  // namespace tb::tactile
