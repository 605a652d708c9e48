// Safety limits enforced by the device layer itself (in the non-virtual entry points of each device
// interface), so the simulator and a hardware driver refuse exactly the same requests.
#pragma once

#include <Eigen/Geometry>

#include "devices/status.h"

namespace tb {

struct SafetyLimits {
  double max_linear_speed = 0.25;  // m/s, TCP translation
  double max_angular_speed = 2.0;  // rad/s, TCP rotation
  double max_wrist_force = 40.0;   // N; any motion stops (kLimitExceeded) beyond this contact force
  double max_grip_force = 60.0;    // N, per jaw
  double max_finger_speed = 0.15;  // m/s, width rate
  // Axis-aligned workspace of the TCP, world frame, m.
  Eigen::AlignedBox3d workspace{Eigen::Vector3d(-0.6, -0.6, -0.02), Eigen::Vector3d(0.6, 0.6, 0.9)};

  // Throws std::invalid_argument naming the first bad field.
  void ValidateOrThrow() const;
};

}  // namespace tb
