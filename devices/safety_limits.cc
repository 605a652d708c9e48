#include "devices/safety_limits.h"

#include <stdexcept>
#include <string>

namespace tb {
namespace {
void RequirePositive(double v, const char* field, const char* unit) {
  if (!(v > 0.0)) {
    throw std::invalid_argument(std::string("safety limits: ") + field + ": expected a positive value in " + unit +
                                ", got " + std::to_string(v));
  }
}
}  // namespace

void SafetyLimits::ValidateOrThrow() const {
  RequirePositive(max_linear_speed, "max_linear_speed", "m/s");
  RequirePositive(max_angular_speed, "max_angular_speed", "rad/s");
  RequirePositive(max_wrist_force, "max_wrist_force", "N");
  RequirePositive(max_grip_force, "max_grip_force", "N");
  RequirePositive(max_finger_speed, "max_finger_speed", "m/s");
  if (workspace.isEmpty() || !workspace.min().allFinite() || !workspace.max().allFinite()) {
    throw std::invalid_argument("safety limits: workspace: expected a finite box with min < max");
  }
}

}  // namespace tb
