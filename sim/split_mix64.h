// SplitMix64 and the seed of a layout: the deterministic randomness every randomised layout is drawn from
// (the campaign's trials, the grasp sources' sampling, the perception report and `testbed verify`).
// Contract: header only, no simulator dependency; bit-identical on every platform and compiler.
#pragma once

#include <cstdint>

namespace tb {

// SplitMix64: a tiny, portable generator, so layouts are identical on every platform and compiler.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }   // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }  // [lo, hi)

 private:
  uint64_t state_;
};

// Seed of layout `index` in a campaign seeded with `campaign_seed`.
inline uint64_t LayoutSeed(uint64_t campaign_seed, int index) {
  SplitMix64 g(campaign_seed ^ (0xD1B54A32D192ED03ULL * static_cast<uint64_t>(index + 1)));
  return g.next();
}

}  // namespace tb
