#include "algorithms/haptics/tip_response.h"

#include <algorithm>
#include <cmath>

namespace tb::haptics {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

}  // namespace

TipResponseModel TipResponseModel::MicroJoystick() {
  TipResponseModel m;
  m.alpha = 0.835;
  m.sign_sense = -1;
  m.dead_zone_rad = 22.0 * kDeg;
  m.knee_rad = kPi / 2.0;
  // Table 4: below ≈22° |N−S| stays ≲ 0.1 and "behaves randomly".
  m.dead_zone_p = 0.1;
  return m;
}

TipResponseModel TipResponseModel::MicroNav() {
  TipResponseModel m;
  m.alpha = 0.497;
  m.sign_sense = +1;
  m.dead_zone_rad = 0.0;
  m.knee_rad = 22.5 * kDeg;
  m.dead_zone_p = 0.0;
  return m;
}

Eigen::Vector2d DirectionVector(const Quad& q) {
  const double sum = q[0] + q[1] + q[2] + q[3];
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    return Eigen::Vector2d::Zero();
  }
  return Eigen::Vector2d((q[0] - q[1]) / sum, (q[2] - q[3]) / sum);
}

TipForceEstimate EstimateTipForce(const TipResponseModel& model, const Quad& quadrant_force_n,
                                  const Eigen::Vector2d& p0) {
  TipForceEstimate est;
  const double F = quadrant_force_n[0] + quadrant_force_n[1] + quadrant_force_n[2] + quadrant_force_n[3];
  if (!(F > 0.0) || !std::isfinite(F)) {
    return est;
  }
  est.valid = true;
  est.p = DirectionVector(quadrant_force_n) - p0;
  est.f.z() = F;
  const double pm = est.p.norm();
  if (pm < model.dead_zone_p || pm == 0.0 || model.alpha <= 0.0) {
    est.in_dead_zone = model.dead_zone_p > 0.0 && pm < model.dead_zone_p;
    return est;
  }
  // Lean direction of the force on the pad (σ undoes the lever) and the transmitted angle g.
  const Eigen::Vector2d lean = model.sign_sense * est.p / pm;
  double g = std::atan(pm / (2.0 * model.alpha));
  const double g_max = model.knee_rad - model.dead_zone_rad;
  if (g >= g_max) {
    g = g_max;
    est.saturated = true;
  }
  est.tilt_rad = g + model.dead_zone_rad;
  est.roll_rad = std::atan2(-lean.y(), lean.x());
  const double t = F * std::tan(est.tilt_rad);
  est.f.x() = t * lean.x();
  est.f.y() = t * lean.y();
  return est;
}

Eigen::Vector3d SurfaceNormalInTip(double tilt_rad, double roll_rad) {
  return Eigen::Vector3d(std::sin(tilt_rad) * std::cos(roll_rad), -std::sin(tilt_rad) * std::sin(roll_rad),
                         -std::cos(tilt_rad));
}

void ToPaperConvention(double tilt_rad, double roll_rad, double* signed_tilt_rad, double* roll_0_pi_rad) {
  double r = std::fmod(roll_rad, 2.0 * kPi);
  if (r < 0.0) {
    r += 2.0 * kPi;
  }
  if (r >= kPi) {
    *signed_tilt_rad = -tilt_rad;
    *roll_0_pi_rad = r - kPi;
  } else {
    *signed_tilt_rad = tilt_rad;
    *roll_0_pi_rad = r;
  }
}

}  // namespace tb::haptics
