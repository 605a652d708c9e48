// Micro-benchmark of the fingertip model: wall time per TipSensorModel::Update (ns), for both presets and
// 1 or 4 contacts, at a 2 ms simulation step (500 Hz, like mj_step) and the preset's 10 Hz sampling, plus
// an every-step sampling case (500 Hz) that pays the noise and ADC chain each call.
// Usage: bench_tactile [updates_per_case]   (default 2,000,000). Prints the median of 5 repeats.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sim/tactile/tip_sensor_model.h"

namespace {

using tb::tactile::PadContact;
using tb::tactile::TactileModelConfig;
using tb::tactile::TactilePreset;
using tb::tactile::TipSensorModel;

double RunOnce(const TactileModelConfig& config, int n_contacts, long long updates, double* checksum) {
  TipSensorModel model(config);
  std::vector<PadContact> contacts(static_cast<size_t>(n_contacts));
  const double dt = 0.002;
  const auto start = std::chrono::steady_clock::now();
  for (long long i = 0; i < updates; ++i) {
    // A slowly varying press so that branches are not constant-folded.
    const double phase = static_cast<double>(i % 1000) * 1e-3;
    for (int c = 0; c < n_contacts; ++c) {
      contacts[static_cast<size_t>(c)] = PadContact{0.0005 * c, -0.0003 * c, 0.3 * phase, -0.1, 1.0 + phase};
    }
    model.Update(static_cast<double>(i + 1) * dt, contacts);
  }
  const auto stop = std::chrono::steady_clock::now();
  *checksum += model.Sample(model.time()).sum();
  return std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(updates);
}

}  // namespace

int main(int argc, char** argv) {
  const long long updates = argc > 1 ? std::atoll(argv[1]) : 2000000LL;
  if (updates <= 0) {
    std::fprintf(stderr, "bench_tactile: updates_per_case must be a positive integer\n");
    return 2;
  }
  double checksum = 0.0;
  std::printf("%-14s %-8s %-10s %12s\n", "preset", "contacts", "sample_hz", "ns/update");
  for (TactilePreset preset : {TactilePreset::kMicroJoystick, TactilePreset::kMicroNav}) {
    for (double rate : {10.0, 500.0}) {
      for (int n : {1, 4}) {
        TactileModelConfig config = tb::tactile::MakePresetConfig(preset);
        config.dynamics.sample_rate_hz = rate;
        config.dynamics.creep_frac = 0.05;  // exercise the memory branch too
        std::vector<double> times;
        times.reserve(5);
        for (int r = 0; r < 5; ++r) {
          times.push_back(RunOnce(config, n, updates, &checksum));
        }
        std::nth_element(times.begin(), times.begin() + 2, times.end());
        std::printf("%-14s %-8d %-10.0f %12.1f\n", tb::tactile::ToString(preset), n, rate, times[2]);
      }
    }
  }
  std::printf("(checksum %.1f)\n", checksum);
  return 0;
}
