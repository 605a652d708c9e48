// Layout randomisation of a scene's free objects, deterministic in a 64-bit seed.
// Contract: ApplyLayout() perturbs each named object's nominal pose (its pose after SimWorld::Reset)
// by uniform x/y/yaw offsets and optionally recolours its geoms; it retries (deterministically) until
// no two objects interpenetrate by more than 1 mm, and throws std::runtime_error if it cannot.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "campaign/scenario.h"
#include "sim/world.h"

namespace tb {

// SplitMix64: a tiny, portable generator, so layouts are identical on every platform and compiler.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next();
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)

 private:
  uint64_t state_;
};

// Seed of layout `index` in a campaign seeded with `campaign_seed`.
uint64_t LayoutSeed(uint64_t campaign_seed, int index);

class LayoutRandomiser {
 public:
  // Records the model's original colours; throws if a body is unknown or not free-floating.
  LayoutRandomiser(SimWorld* world, std::vector<ObjectRandomisation> specs);
  // Call right after SimWorld::Reset().
  void Apply(uint64_t seed);

 private:
  struct Target {
    ObjectRandomisation spec;
    int body = -1, qpos_adr = -1;
  };
  bool Interpenetrating() const;
  SimWorld* world_;
  std::vector<Target> targets_;
  std::vector<float> original_rgba_;
};

}  // namespace tb
