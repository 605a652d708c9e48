#include "algorithms/haptics/tactile_primitive.h"

#include <algorithm>
#include <cmath>

namespace tb::haptics {

Pose StandardTipPose(FingerSide side, double half_opening_m, double tip_depth_m) {
  const double s = side == FingerSide::kLeft ? 1.0 : -1.0;
  const Eigen::Vector3d x_T(0.0, 0.0, 1.0);    // north = approach
  const Eigen::Vector3d z_T(0.0, -s, 0.0);     // towards the other jaw
  const Eigen::Vector3d y_T = z_T.cross(x_T);  // east
  Pose X_ET = Pose::Identity();
  X_ET.linear().col(0) = x_T;
  X_ET.linear().col(1) = y_T;
  X_ET.linear().col(2) = z_T;
  X_ET.translation() = Eigen::Vector3d(0.0, s * half_opening_m, tip_depth_m);
  return X_ET;
}

Eigen::Vector3d ContactPosition(const Pose& X_WE, const Pose& X_ET, const Eigen::Vector3d& p_T) {
  return X_WE * (X_ET * p_T);
}

TactilePrimitive MakeTactilePrimitive(const Pose& X_WE, const Pose& X_ET, const TipForceEstimate& estimate,
                                      const Eigen::Vector3d& p_T) {
  TactilePrimitive prim;
  prim.X = ContactPosition(X_WE, X_ET, p_T);
  const Eigen::Matrix3d R_WT = X_WE.linear() * X_ET.linear();
  prim.n = (R_WT * SurfaceNormalInTip(estimate.tilt_rad, estimate.roll_rad)).normalized();
  prim.tilt_rad = estimate.tilt_rad;
  prim.normal_from_dead_zone = estimate.in_dead_zone;
  return prim;
}

ElasticityEstimate EstimateElasticity(const std::vector<ForceDistanceSample>& samples, double contact_threshold_n) {
  ElasticityEstimate est;
  if (samples.empty()) {
    return est;
  }
  size_t i_max = 0;
  for (size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].force_n > samples[i_max].force_n) {
      i_max = i;
    }
  }
  double sx = 0.0, sy = 0.0;
  int n = 0;
  for (size_t i = 0; i <= i_max; ++i) {
    const ForceDistanceSample& s = samples[i];
    if (!std::isfinite(s.closing_m) || !std::isfinite(s.force_n)) {
      return est;
    }
    if (s.force_n < contact_threshold_n) {
      continue;
    }
    sx += s.closing_m;
    sy += s.force_n;
    ++n;
  }
  if (n < 2) {
    return est;
  }
  const double mx = sx / n, my = sy / n;
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i <= i_max; ++i) {
    const ForceDistanceSample& s = samples[i];
    if (s.force_n < contact_threshold_n) {
      continue;
    }
    sxx += (s.closing_m - mx) * (s.closing_m - mx);
    sxy += (s.closing_m - mx) * (s.force_n - my);
  }
  if (!(sxx > 0.0)) {
    return est;
  }
  est.slope_n_per_m = sxy / sxx;
  est.n_used = n;
  if (est.slope_n_per_m != 0.0) {
    est.contact_closing_m = mx - my / est.slope_n_per_m;
  }
  est.valid = std::isfinite(est.slope_n_per_m);
  return est;
}

WeightEstimate WeightIndicator(const TipResponseModel& model, const std::vector<TipObservation>& tips,
                               const Eigen::Vector3d& gravity_W) {
  WeightEstimate est;
  const double gn = gravity_W.norm();
  if (tips.empty() || !(gn > 0.0) || !std::isfinite(gn)) {
    return est;
  }
  const Eigen::Vector3d g_hat = gravity_W / gn;
  double sum = 0.0;
  for (const TipObservation& tip : tips) {
    const Quad& q = tip.quadrant_force_n;
    const Eigen::Vector3d d_T(q[0] - q[1], q[2] - q[3], 0.0);
    sum += model.sign_sense * (tip.X_WT.linear() * d_T).dot(g_hat);
  }
  if (!std::isfinite(sum)) {
    return est;
  }
  est.indicator_n = sum / static_cast<double>(tips.size());
  est.tangential_force_n = model.alpha > 0.0 ? sum / (2.0 * model.alpha) : 0.0;
  est.valid = true;
  return est;
}

}  // namespace tb::haptics
