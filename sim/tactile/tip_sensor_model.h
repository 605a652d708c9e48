// Stateful model of one fingertip sensor: contact forces in, four ADC readings (counts) out.
//
// Pipeline per quadrant: PadMechanics (N) → first-order lag (lag_tau_s) → creep/hysteresis memory →
// FSR conductance of the drawn part → multiplicative noise → divider → ADC. See pad_mechanics.h and
// fsr_chain.h for the equations, sim/tactile/README.md for every parameter's source.
//
// Time: Update(t, contacts) says these contacts acted over (t_prev, t] (the input is held constant over the
// interval; the lag and creep states are advanced exactly). Samples are taken on the grid k/sample_rate_hz
// (k integer, absolute time) as Update passes grid instants; Sample(t) returns the newest sample taken at a
// grid instant ≤ t (zero-order hold); the last kHistory samples are kept, so t may lag the last Update a
// little; a t older than every kept sample gives q = 0, valid = false; a t after the last Update gives
// the newest sample (call Update first). Time must not decrease. The model starts unloaded at t0.
//
// Validity: if the contacts of an interval are invalid (NaN, negative compression, off the pad, overload)
// the state holds the last valid input and every sample taken in that interval reads q = 0, valid = false.
// Outputs are always ≥ 0 (counts in [0, 2^adc_bits − 1]).
//
// Not thread-safe; one instance per pad. Seeds: noise.noise_seed (per-sample noise), noise.part_seed (unit).
#pragma once

#include <array>
#include <vector>

#include "devices/fingertip_sensor.h"
#include "sim/tactile/fsr_chain.h"
#include "sim/tactile/pad_mechanics.h"
#include "sim/tactile/tactile_config.h"

namespace tb::tactile {

class TipSensorModel {
 public:
  // Validates the config (throws std::runtime_error naming the bad field).
  explicit TipSensorModel(const TactileModelConfig& config, double t0 = 0.0);

  void Update(double t, const std::vector<PadContact>& contacts);
  QuadrantReading Sample(double t) const;

  // Back to the unloaded state at t0, reseeding the noise stream (the part is kept).
  void Reset(double t0 = 0.0);

  // Diagnostics and ground truth (for scoring and tests, not for algorithms).
  double time() const { return t_; }                                     // s, time of the last Update
  double last_sample_time() const { return held_time_; }                 // s, grid instant of the held sample
  const PadLoad& last_load() const { return load_; }                     // mechanical loads of the last valid input
  const std::array<double, 4>& lagged_force() const { return lagged_; }  // N, after the lag
  // Noise-free conductance (S) of each quadrant at the current state (drawn part, creep, hysteresis).
  std::array<double, 4> NoiseFreeConductance() const;
  const TactileModelConfig& config() const { return config_; }
  const FsrPart& part() const { return part_; }

 private:
  void Advance(double dt);  // moves the lag/creep state forward by dt with the current target
  void TakeSample(double t_sample, bool valid);
  void PushHistory();

  TactileModelConfig config_;
  PadMechanics mechanics_;
  FsrPart part_;
  NormalRng rng_;
  double noise_rel_std_ = 0.0;

  double t_ = 0.0;
  long long next_k_ = 1;  // index of the next grid instant to sample
  bool input_valid_ = true;
  PadLoad load_;  // target of the lag (last valid input)
  std::array<double, 4> lagged_{0.0, 0.0, 0.0, 0.0};
  std::array<double, 4> creep_{0.0, 0.0, 0.0, 0.0};  // creep memory in [0, 1]
  std::array<double, 4> peak_{0.0, 0.0, 0.0, 0.0};   // hysteresis peak in [0, 1]

  static constexpr int kHistory = 16;
  struct Stamped {
    double t = 0.0;
    QuadrantReading r;
  };
  std::array<Stamped, kHistory> history_{};  // ring buffer of samples, newest at history_[head_]
  int head_ = 0;
  int count_ = 0;
  QuadrantReading held_;
  double held_time_ = 0.0;

  // exp(−dt/τ) caches: simulation steps usually repeat the same dt.
  double cached_dt_ = -1.0, cached_lag_ = 0.0, cached_creep_ = 0.0;
};

}  // namespace tb::tactile
