// The no-slide condition of the verdict rule (algorithms/surfaces/haptic_verification.h, min_friction)
// against its closed form: a push tilted by theta from straight down cannot slide a resting object with
// friction coefficient mu, whatever its weight, exactly when tan(theta) <= mu.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Geometry>

#include "algorithms/surfaces/haptic_verification.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// A unit push tilted by theta from straight down (−z), its horizontal part towards azimuth phi.
Eigen::Vector3d Push(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta)};
}

}  // namespace

TEST_CASE("PushCannotSlide: tilt from straight down against atan of the friction bound", "[surfaces]") {
  for (const double mu : {0.1, 0.3, 0.6, 1.0, 2.5}) {
    const double limit = std::atan(mu);
    for (int k = 0; k < 8; ++k) {
      const double phi = k * kPi / 4;
      CHECK(tb::surfaces::PushCannotSlide(Push(0, phi), mu));
      CHECK(tb::surfaces::PushCannotSlide(Push(limit - 1e-6, phi), mu));
      CHECK_FALSE(tb::surfaces::PushCannotSlide(Push(limit + 1e-6, phi), mu));
      // The length of the direction does not matter.
      CHECK(tb::surfaces::PushCannotSlide(0.02 * Push(limit - 1e-6, phi), mu));
      CHECK_FALSE(tb::surfaces::PushCannotSlide(50.0 * Push(limit + 1e-6, phi), mu));
    }
  }
  // Sideways or upwards pushes can always slide (or lift) it; mu = 0 (the rule off) and a zero push never
  // count as "cannot slide".
  CHECK_FALSE(tb::surfaces::PushCannotSlide(Eigen::Vector3d::UnitX(), 10.0));
  CHECK_FALSE(tb::surfaces::PushCannotSlide(Push(0, 0) * -1.0, 10.0));
  CHECK_FALSE(tb::surfaces::PushCannotSlide(Push(0, 0), 0.0));
  CHECK_FALSE(tb::surfaces::PushCannotSlide(Eigen::Vector3d::Zero(), 0.3));
  // 0.3: 16.7 degrees from straight down.
  CHECK(tb::surfaces::PushCannotSlide(Push(16.6 * kPi / 180, 1.0), 0.3));
  CHECK_FALSE(tb::surfaces::PushCannotSlide(Push(16.8 * kPi / 180, 1.0), 0.3));
}
