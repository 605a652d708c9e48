// How one free object of a scene is randomised (sim/layout_randomiser.h applies it; campaign scenarios,
// the perception report and `testbed verify` fill it in). Header only: a plain struct, no simulator dependency.
// Units: metres, radians.
#pragma once

#include <string>

#include <Eigen/Core>

namespace tb {

// Uniform perturbation of one object's nominal pose (the scene's keyframe "home", else its MJCF pose).
struct ObjectRandomisation {
  std::string body;          // MJCF body name of a free-floating object
  Eigen::Vector2d xy{0, 0};  // m, half-ranges: x += U(-xy.x, xy.x), y += U(-xy.y, xy.y)
  double yaw = 0.0;          // rad, half-range of a rotation about world z
  // Optional colour randomisation: each RGB channel of the body's geoms is drawn in [lo, hi].
  bool colour = false;
  double colour_lo = 0.1, colour_hi = 0.9;
};

}  // namespace tb
