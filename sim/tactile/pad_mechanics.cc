#include "sim/tactile/pad_mechanics.h"

#include <cmath>
#include <limits>

namespace tb::tactile {
namespace {

constexpr double kHalfPi = 1.5707963267948966;
// Compression below this (N) counts as no load: avoids dividing by a vanishing resultant.
constexpr double kMinNormal = 1e-12;
// Tolerated negative compression (N): solver round-off, read as zero; anything below is adhesion = invalid.
constexpr double kNegativeTolerance = 1e-9;

}  // namespace

PadContact ContactFromForceOnPad(const Eigen::Vector3d& p_T, const Eigen::Vector3d& f_on_pad_T) {
  PadContact c;
  c.x = p_T.x();
  c.y = p_T.y();
  c.fx = f_on_pad_T.x();
  c.fy = f_on_pad_T.y();
  c.fz = -f_on_pad_T.z();
  return c;
}

PadMechanics::PadMechanics(const PadMechanicsConfig& config) : config_(config) {
  tan_dead_ = std::tan(config_.dead_zone_rad);
  tan_knee_ = config_.knee_rad >= kHalfPi ? std::numeric_limits<double>::infinity() : std::tan(config_.knee_rad);
}

double PadMechanics::TransferredRatio(double ratio) const {
  if (!(ratio > tan_dead_)) {
    return 0.0;
  }
  if (ratio <= tan_knee_) {
    if (tan_dead_ == 0.0) {
      return ratio;
    }
    // tan(φ − φd) without trigonometry.
    return (ratio - tan_dead_) / (1.0 + ratio * tan_dead_);
  }
  const double phi = std::atan(ratio);
  double g = (config_.knee_rad - config_.dead_zone_rad) - config_.post_knee_slope * (phi - config_.knee_rad);
  if (g < 0.0) {
    g = 0.0;
  }
  return std::tan(g);
}

void PadMechanics::SupportLoads(double normal_n, Eigen::Vector2d u, PadLoad* out) {
  out->q = {0.0, 0.0, 0.0, 0.0};
  out->normal_n = normal_n;
  out->tipped = false;
  if (!(normal_n > kMinNormal)) {
    out->u.setZero();
    return;
  }
  const double l1 = std::abs(u.x()) + std::abs(u.y());
  if (l1 > 1.0) {
    u /= l1;
    out->tipped = true;
  }
  out->u = u;
  const double F = normal_n;
  const double un = u.x();
  const double ue = u.y();
  // Indices follow tb::Quadrant: 0 N, 1 S, 2 E, 3 W.
  if (std::abs(un) <= 0.5 && std::abs(ue) <= 0.5) {
    out->q[0] = F * (0.25 + 0.5 * un);
    out->q[1] = F * (0.25 - 0.5 * un);
    out->q[2] = F * (0.25 + 0.5 * ue);
    out->q[3] = F * (0.25 - 0.5 * ue);
  } else if (std::abs(un) > 0.5) {
    // The quadrant opposite the centre of pressure lifts off; three supports are statically determinate.
    const double a = std::abs(un);
    out->q[un > 0.0 ? 0 : 1] = F * a;
    out->q[un > 0.0 ? 1 : 0] = 0.0;
    out->q[2] = 0.5 * F * (1.0 - a + ue);
    out->q[3] = 0.5 * F * (1.0 - a - ue);
  } else {
    const double a = std::abs(ue);
    out->q[ue > 0.0 ? 2 : 3] = F * a;
    out->q[ue > 0.0 ? 3 : 2] = 0.0;
    out->q[0] = 0.5 * F * (1.0 - a + un);
    out->q[1] = 0.5 * F * (1.0 - a - un);
  }
  // Round-off on the diamond edge can leave −1e-17; the contract is q ≥ 0.
  for (double& v : out->q) {
    v = v < 0.0 ? 0.0 : v;
  }
}

PadLoad PadMechanics::Distribute(const std::vector<PadContact>& contacts) const {
  PadLoad load;
  Distribute(contacts, &load);
  return load;
}

void PadMechanics::Distribute(const std::vector<PadContact>& contacts, PadLoad* out) const {
  double F = 0.0, tx = 0.0, ty = 0.0, mx = 0.0, my = 0.0;
  bool ok = true;
  const double max_r2 = config_.max_contact_offset_m * config_.max_contact_offset_m;
  for (const PadContact& c : contacts) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.fx) || !std::isfinite(c.fy) ||
        !std::isfinite(c.fz) || c.fz < -kNegativeTolerance || c.x * c.x + c.y * c.y > max_r2) {
      ok = false;
      break;
    }
    const double fz = c.fz > 0.0 ? c.fz : 0.0;
    F += fz;
    tx += c.fx;
    ty += c.fy;
    mx += fz * c.x;
    my += fz * c.y;
  }
  if (ok && tx * tx + ty * ty + F * F > config_.max_force_n * config_.max_force_n) {
    ok = false;
  }
  if (!ok) {
    *out = PadLoad{};
    out->valid = false;
    return;
  }
  out->valid = true;
  if (!(F > kMinNormal)) {
    SupportLoads(0.0, Eigen::Vector2d::Zero(), out);
    return;
  }
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  const double t_norm = std::sqrt(tx * tx + ty * ty);
  if (t_norm > 0.0 && config_.alpha > 0.0) {
    const double transmitted = TransferredRatio(t_norm / F);  // tan(g)
    const double k = config_.sign_sense * 2.0 * config_.alpha * transmitted / t_norm;
    u.x() += k * tx;
    u.y() += k * ty;
  }
  if (config_.position_gain > 0.0) {
    const double k = config_.position_gain / (F * config_.support_radius_m);
    u.x() += k * mx;
    u.y() += k * my;
  }
  SupportLoads(F, u, out);
}

}  // namespace tb::tactile
