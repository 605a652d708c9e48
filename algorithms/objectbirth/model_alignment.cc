#include "algorithms/objectbirth/model_alignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace tb::objectbirth {

namespace {

struct Pair {
  int ref = -1, mov = -1;
  double residual = 0;  // m, across the reference direction
};

// Pairs under X at `gate`: each moving primitive with its nearest compatible reference primitive.
std::vector<Pair> FindPairs(const std::vector<OrientedPoint>& ref, const std::vector<OrientedPoint>& mov,
                            const Eigen::Isometry3d& X, double gate, double cos_max) {
  std::vector<Pair> pairs;
  const double g2 = gate * gate;
  for (size_t j = 0; j < mov.size(); ++j) {
    const Eigen::Vector3d p = X * mov[j].x;
    const Eigen::Vector3d d = X.linear() * mov[j].d;
    int best = -1;
    double best2 = g2;
    for (size_t i = 0; i < ref.size(); ++i) {
      const double dist2 = (ref[i].x - p).squaredNorm();
      if (dist2 > best2 || std::abs(ref[i].d.dot(d)) < cos_max) continue;
      best2 = dist2;
      best = static_cast<int>(i);
    }
    if (best < 0) continue;
    const Eigen::Vector3d& q = ref[static_cast<size_t>(best)].x;
    const Eigen::Vector3d& n = ref[static_cast<size_t>(best)].d;
    const Eigen::Vector3d e = p - q;
    pairs.push_back({best, static_cast<int>(j), (e - n.dot(e) * n).norm()});
  }
  return pairs;
}

// The closest `trim` fraction (at least one) of the pairs, closest first.
std::vector<Pair> Trimmed(std::vector<Pair> pairs, double trim) {
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.residual < b.residual; });
  const auto keep = static_cast<size_t>(std::ceil(trim * static_cast<double>(pairs.size())));
  pairs.resize(std::min(pairs.size(), std::max<size_t>(keep, 1)));
  return pairs;
}

double Rms(const std::vector<Pair>& pairs) {
  if (pairs.empty()) return 0;
  double s = 0;
  for (const Pair& p : pairs) s += p.residual * p.residual;
  return std::sqrt(s / static_cast<double>(pairs.size()));
}

// Mean truncated squared residual over all moving primitives, an unpaired one counting as the gate:
// the criterion that decides whether the refinement is better than the estimate.
double TruncatedCost(const std::vector<Pair>& pairs, size_t moving, double gate) {
  if (moving == 0) return 0;
  double s = static_cast<double>(moving - pairs.size()) * gate * gate;
  for (const Pair& p : pairs) s += std::min(p.residual * p.residual, gate * gate);
  return s / static_cast<double>(moving);
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

void AlignmentParams::ValidateOrThrow() const {
  auto bad = [](const char* field, const char* expected) {
    throw std::invalid_argument(std::string("AlignmentParams.") + field + ": expected " + expected);
  };
  if (!(final_gate > 0)) bad("final_gate", "> 0 m");
  if (!(gate >= final_gate)) bad("gate", ">= final_gate");
  if (!(shrink > 0 && shrink <= 1)) bad("shrink", "in (0, 1]");
  if (!(max_angle_deg > 0 && max_angle_deg <= 90)) bad("max_angle_deg", "in (0, 90] degrees");
  if (!(trim > 0 && trim <= 1)) bad("trim", "in (0, 1]");
  if (iterations < 1) bad("iterations", ">= 1");
  if (min_pairs < 6) bad("min_pairs", ">= 6 (a rigid transform has 6 unknowns)");
  if (!(prior_turn_deg >= 0)) bad("prior_turn_deg", ">= 0 degrees");
  if (!(prior_shift >= 0)) bad("prior_shift", ">= 0 m");
  if (!(residual_sigma > 0)) bad("residual_sigma", "> 0 m");
  if (!(max_shift > 0)) bad("max_shift", "> 0 m");
  if (!(max_turn_deg > 0)) bad("max_turn_deg", "> 0 degrees");
}

AlignmentResult AlignModels(const std::vector<OrientedPoint>& reference, const std::vector<OrientedPoint>& moving,
                            const Eigen::Isometry3d& estimate, const AlignmentParams& params) {
  params.ValidateOrThrow();
  const double cos_max = std::cos(params.max_angle_deg * M_PI / 180.0);
  AlignmentResult out;
  out.X = estimate;
  const std::vector<Pair> all_before = FindPairs(reference, moving, estimate, params.final_gate, cos_max);
  const std::vector<Pair> before = Trimmed(all_before, params.trim);
  out.rms_before = Rms(before);

  Eigen::Isometry3d X = estimate;
  double gate = params.gate;
  for (int it = 0; it < params.iterations; ++it) {
    const std::vector<Pair> pairs = Trimmed(FindPairs(reference, moving, X, gate, cos_max), params.trim);
    if (static_cast<int>(pairs.size()) < params.min_pairs) break;
    // Gauss-Newton on r = P (p' + ω × p' + t − q), P = I − n nᵀ: J = P [−[p']×, I].
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (const Pair& pr : pairs) {
      const OrientedPoint& r = reference[static_cast<size_t>(pr.ref)];
      const Eigen::Vector3d p = X * moving[static_cast<size_t>(pr.mov)].x;
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - r.d * r.d.transpose();
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>() = -P * Skew(p);
      J.rightCols<3>() = P;
      const Eigen::Vector3d res = P * (p - r.x);
      H += J.transpose() * J;
      b += J.transpose() * res;
    }
    // The prior pulls the whole correction C = X · estimate⁻¹ (rotation vector, translation) to zero.
    const Eigen::Isometry3d C = X * estimate.inverse();
    const Eigen::AngleAxisd ca(C.linear());
    const Eigen::Vector3d c_rot = ca.angle() * ca.axis();
    const double s2 = params.residual_sigma * params.residual_sigma;
    if (params.prior_turn_deg > 0) {
      const double lam = s2 / std::pow(params.prior_turn_deg * M_PI / 180.0, 2);
      H.topLeftCorner<3, 3>().diagonal().array() += lam;
      b.head<3>() += lam * c_rot;
    }
    if (params.prior_shift > 0) {
      const double lam = s2 / (params.prior_shift * params.prior_shift);
      H.bottomRightCorner<3, 3>().diagonal().array() += lam;
      b.tail<3>() += lam * C.translation();
    }
    // A little damping keeps a direction no pair constrains (all edges parallel) from running away.
    H.diagonal().array() += 1e-9 + 1e-6 * H.diagonal().maxCoeff();
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(b);
    const Eigen::Vector3d w = delta.head<3>();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (w.norm() > 0) step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    step.translation() = delta.tail<3>();
    X = step * X;
    gate = std::max(params.final_gate, gate * params.shrink);
    if (gate <= params.final_gate && delta.tail<3>().norm() < 1e-6 && w.norm() < 1e-6) break;
  }

  const std::vector<Pair> all_after = FindPairs(reference, moving, X, params.final_gate, cos_max);
  const std::vector<Pair> after = Trimmed(all_after, params.trim);
  const Eigen::Isometry3d correction = X * estimate.inverse();
  out.pairs = static_cast<int>(after.size());
  out.rms_after = Rms(after);
  out.shift = correction.translation().norm();
  out.turn_deg = Eigen::AngleAxisd(correction.linear()).angle() * 180.0 / M_PI;
  if (out.pairs < params.min_pairs) {
    out.reason = "too few pairs (" + std::to_string(out.pairs) + " < " + std::to_string(params.min_pairs) + ")";
  } else if (out.shift > params.max_shift || out.turn_deg > params.max_turn_deg) {
    out.reason = "correction too large";
  } else if (!(TruncatedCost(all_after, moving.size(), params.final_gate) <
               TruncatedCost(all_before, moving.size(), params.final_gate))) {
    out.reason = "no better than the estimate";
  } else {
    out.X = X;
    out.refined = true;
  }
  if (!out.refined) {
    out.pairs = static_cast<int>(before.size());
    out.rms_after = out.rms_before;
  }
  return out;
}

}  // namespace tb::objectbirth
