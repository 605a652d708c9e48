// Layout randomisation of a scene's free objects (a SimWorld), deterministic in a 64-bit seed (SplitMix64,
// sim/split_mix64.h; the seed of layout i of a campaign is LayoutSeed(seed, i)).
// Contract: Apply() perturbs each named object's nominal pose (its pose after SimWorld::Reset)
// by uniform x/y/yaw offsets and optionally recolours its geoms; it retries (deterministically) until
// no two objects interpenetrate by more than 1 mm, and throws std::runtime_error if it cannot.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/object_randomisation.h"
#include "sim/split_mix64.h"
#include "sim/world.h"

namespace tb {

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

// The randomisation used when none is given: every free root body whose name does not start with
// "gripper" gets x/y offsets within ±xy, a yaw within ±yaw and a random colour per body (each RGB
// channel in [0.1, 0.9]). The kitchen scenes' objects are 4.5+ cm apart, so ±2 cm keeps them apart.
std::vector<ObjectRandomisation> DefaultRandomisation(const SimWorld& world, double xy = 0.02,
                                                      double yaw = 3.14159265358979, bool colour = true);

}  // namespace tb
