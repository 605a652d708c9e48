#include "algorithms/relations/primitive_relations.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Reduces an angle modulo π into (−π/2, π/2].
double ReduceHalfTurn(double a) {
  a = std::fmod(a, kPi);
  if (a <= -kPi / 2) a += kPi;
  if (a > kPi / 2) a -= kPi;
  return a;
}

double Clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }

cv::Vec3d Clamp01(const cv::Vec3d& c) { return {Clamp01(c[0]), Clamp01(c[1]), Clamp01(c[2])}; }

}  // namespace

double CoplanarityAngle(const Eigen::Vector3d& Mi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Mj,
                        const Eigen::Vector3d& tj) {
  const Eigen::Vector3d v = Mi - Mj;
  const Eigen::Vector3d ni = ti.cross(v), nj = tj.cross(v);
  // |ni × nj| = |v|·|det[ti, tj, v]| and ni·nj give the dihedral angle without normalising anything;
  // atan2(0, 0) = 0 covers every degenerate case (coplanar by geometry).
  const double s = v.norm() * std::abs(ti.cross(tj).dot(v));
  const double c = std::abs(ni.dot(nj));
  if (!std::isfinite(s) || !std::isfinite(c)) return kPi / 2;
  return std::atan2(s, c);
}

double Coplanarity(const Eigen::Vector3d& Mi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Mj,
                   const Eigen::Vector3d& tj) {
  return Clamp01(1.0 - 2.0 / kPi * CoplanarityAngle(Mi, ti, Mj, tj));
}

bool DefinesUniquePlane(const Eigen::Vector3d& Mi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Mj,
                        const Eigen::Vector3d& tj, double min_angle, double min_distance) {
  const Eigen::Vector3d v = Mi - Mj;
  const double lv = v.norm(), li = ti.norm(), lj = tj.norm();
  if (!(lv > min_distance) || !(li > 0) || !(lj > 0)) return false;
  const double si = ti.cross(v).norm() / (li * lv), sj = tj.cross(v).norm() / (lj * lv);
  const double smin = std::sin(min_angle);
  return si >= smin && sj >= smin;
}

double Parallelism(const Eigen::Vector3d& ti, const Eigen::Vector3d& tj) {
  const double li = ti.norm(), lj = tj.norm();
  if (!(li > 0) || !(lj > 0) || !std::isfinite(li) || !std::isfinite(lj)) return 0.0;
  const double c = std::min(1.0, std::abs(ti.dot(tj)) / (li * lj));
  return Clamp01(1.0 - 2.0 / kPi * std::acos(c));
}

bool IsParallel(const Eigen::Vector3d& ti, const Eigen::Vector3d& tj, double tau) {
  if (!(ti.norm() > 0) || !(tj.norm() > 0)) return false;
  return 1.0 - Parallelism(ti, tj) < tau;
}

ContinuationAngles ComputeContinuationAngles(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j) {
  ContinuationAngles a;
  const cv::Point2d v = mj - mi;
  if (v.x * v.x + v.y * v.y < 1e-24) {
    a.alpha_i = 0;
    a.alpha_j = ReduceHalfTurn(theta_j - theta_i);
    return a;
  }
  const double phi = std::atan2(v.y, v.x);
  a.alpha_i = ReduceHalfTurn(phi - theta_i);
  a.alpha_j = ReduceHalfTurn(phi - theta_j);
  return a;
}

double Collinearity2D(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j) {
  const ContinuationAngles a = ComputeContinuationAngles(mi, theta_i, mj, theta_j);
  return Clamp01(1.0 - std::abs(std::sin(0.5 * (std::abs(a.alpha_i) + std::abs(a.alpha_j)))));
}

double CoCircularity2D(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j) {
  const ContinuationAngles a = ComputeContinuationAngles(mi, theta_i, mj, theta_j);
  return Clamp01(1.0 - std::abs(std::sin(0.5 * (a.alpha_i + a.alpha_j))));
}

double Proximity(double distance, double rho_tau) {
  if (!(rho_tau > 0) || !std::isfinite(distance)) return 0.0;
  return 1.0 - std::exp(-std::max(1.0 - std::abs(distance) / rho_tau, 0.0));
}

bool LinearlyDependent2D(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j, double t_h) {
  const cv::Point2d v = mj - mi;
  const double lv = std::sqrt(v.x * v.x + v.y * v.y);
  if (!(lv > 1e-12)) return true;
  const double ci = std::abs(std::cos(theta_i) * v.x + std::sin(theta_i) * v.y) / lv;
  const double cj = std::abs(std::cos(theta_j) * v.x + std::sin(theta_j) * v.y) / lv;
  return ci > t_h && cj > t_h;
}

double CoColority(const cv::Vec3d& ci, const cv::Vec3d& cj) {
  return Clamp01(1.0 - cv::norm(Clamp01(ci) - Clamp01(cj)) / std::sqrt(3.0));
}

int FacingSide(const ColouredEdge2D& a, const ColouredEdge2D& b, double min_sine) {
  const cv::Point2d v = b.pos - a.pos;
  const double lv = std::sqrt(v.x * v.x + v.y * v.y);
  if (!(lv > 1e-12)) return 0;
  const double s = (-std::sin(a.theta) * v.x + std::cos(a.theta) * v.y) / lv;  // v̂·n_a
  if (std::abs(s) < min_sine) return 0;
  return s > 0 ? 1 : -1;
}

double CoColority2D(const ColouredEdge2D& a, const ColouredEdge2D& b, double min_sine) {
  const int sa = FacingSide(a, b, min_sine), sb = FacingSide(b, a, min_sine);
  if (sa != 0 && sb != 0) {
    return CoColority(sa > 0 ? a.right : a.left, sb > 0 ? b.right : b.left);
  }
  // Roughly collinear: compare like sides; n flips with θ at the 0/π seam, so do the sides.
  const bool flipped = std::cos(a.theta - b.theta) < 0;
  const cv::Vec3d& bl = flipped ? b.right : b.left;
  const cv::Vec3d& br = flipped ? b.left : b.right;
  return 0.5 * (CoColority(a.left, bl) + CoColority(a.right, br));
}

ContourShape DescribeContour(const std::vector<LinePrimitive3D>& members) {
  ContourShape c;
  if (members.empty()) return c;
  for (const LinePrimitive3D& m : members) c.x += m.M;
  c.x /= static_cast<double>(members.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const LinePrimitive3D& m : members) cov += (m.M - c.x) * (m.M - c.x).transpose();
  cov /= static_cast<double>(members.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);  // ascending eigenvalues
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(0.0);
  c.u = es.eigenvectors().col(2) * std::sqrt(ev(2));
  c.v = es.eigenvectors().col(1) * std::sqrt(ev(1));
  c.p = es.eigenvectors().col(0) * std::sqrt(ev(0));
  return c;
}

namespace {

double MinDistance(const std::vector<LinePrimitive3D>& a, const std::vector<LinePrimitive3D>& b) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& x : a)
    for (const auto& y : b) d = std::min(d, (x.M - y.M).norm());
  return d;
}

bool ParallelOneWay(const std::vector<LinePrimitive3D>& a, const std::vector<LinePrimitive3D>& b, double tau_par,
                    double tau_e, double d_ab) {
  for (const auto& x : a) {
    const LinePrimitive3D* nearest = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& y : b) {
      const double d = (x.M - y.M).norm();
      if (d < best) {
        best = d;
        nearest = &y;
      }
    }
    if (!nearest || !IsParallel(x.t, nearest->t, tau_par) || !(std::abs(best - d_ab) < tau_e)) return false;
  }
  return true;
}

// Fraction of the members of a that are coplanar with at least ratio r of b.
double CoplanarFraction(const std::vector<LinePrimitive3D>& a, const std::vector<LinePrimitive3D>& b, double cop_min,
                        double r) {
  int ok = 0;
  for (const auto& x : a) {
    int n = 0;
    for (const auto& y : b) n += Coplanarity(x.M, x.t, y.M, y.t) >= cop_min ? 1 : 0;
    if (n >= r * static_cast<double>(b.size())) ++ok;
  }
  return static_cast<double>(ok) / static_cast<double>(a.size());
}

}  // namespace

bool ContoursParallel(const std::vector<LinePrimitive3D>& a, const std::vector<LinePrimitive3D>& b, double tau_par,
                      double tau_e) {
  if (a.empty() || b.empty()) return false;
  const double d_ab = MinDistance(a, b);
  return ParallelOneWay(a, b, tau_par, tau_e, d_ab) && ParallelOneWay(b, a, tau_par, tau_e, d_ab);
}

bool ContoursCoplanar(const std::vector<LinePrimitive3D>& a, const std::vector<LinePrimitive3D>& b, double cop_min,
                      double tau_e, double r) {
  if (a.empty() || b.empty()) return false;
  if (!(MinDistance(a, b) < tau_e)) return false;
  return CoplanarFraction(a, b, cop_min, r) >= r && CoplanarFraction(b, a, cop_min, r) >= r;
}

}  // namespace tb
