#include "evaluation/surface_truth.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace tb {
namespace {

// Face index of point p (geom frame) on geom g: box → 2·axis + (positive side), cylinder → 0 side,
// 1 top, 2 bottom; others 0.
int FaceOf(const mjModel* m, int g, const Eigen::Vector3d& p) {
  const double* s = m->geom_size + 3 * static_cast<std::ptrdiff_t>(g);
  switch (m->geom_type[g]) {
    case mjGEOM_BOX: {
      int k = 0;
      double best = -1;
      for (int i = 0; i < 3; ++i) {
        const double q = std::abs(p[i]) / s[i];
        if (q > best) best = q, k = i;
      }
      return 2 * k + (p[k] >= 0 ? 1 : 0);
    }
    case mjGEOM_CYLINDER:
      if (std::abs(p[2]) / s[1] > std::hypot(p[0], p[1]) / s[0]) return p[2] >= 0 ? 1 : 2;
      return 0;
    default:
      return 0;
  }
}

}  // namespace

cv::Mat SurfaceNormals(const mjModel* m, const mjData* d, const cv::Mat& depth, const cv::Mat& geom,
                       const cv::Matx33d& K, const Eigen::Isometry3d& X_WC, cv::Mat* surface_class) {
  cv::Mat out(depth.size(), CV_32FC3, cv::Scalar(0, 0, 0));
  if (surface_class) *surface_class = cv::Mat(depth.size(), CV_32SC1, cv::Scalar(-1));
  const cv::Matx33d Kinv = K.inv();
  const Eigen::Matrix3d R_CW = X_WC.linear().transpose();
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      const int g = geom.at<int>(v, u);
      if (!std::isfinite(z) || g < 0 || g >= m->ngeom) continue;
      const cv::Vec3d r = Kinv * cv::Vec3d(u, v, 1.0);
      const Eigen::Vector3d P_W = X_WC * Eigen::Vector3d(r[0] * z, r[1] * z, z);
      const Eigen::Map<const Eigen::Vector3d> c(d->geom_xpos + 3 * static_cast<std::ptrdiff_t>(g));
      // geom_xmat is row-major: columns are the geom's axes in the world.
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->geom_xmat +
                                                                             9 * static_cast<std::ptrdiff_t>(g));
      const Eigen::Vector3d p = R.transpose() * (P_W - c);
      const double* s = m->geom_size + 3 * static_cast<std::ptrdiff_t>(g);
      if (surface_class) surface_class->at<int>(v, u) = 8 * g + FaceOf(m, g, p);
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      switch (m->geom_type[g]) {
        case mjGEOM_PLANE:
          n = Eigen::Vector3d::UnitZ();
          break;
        case mjGEOM_BOX: {
          int k = 0;
          double best = -1;
          for (int i = 0; i < 3; ++i) {
            const double q = std::abs(p[i]) / s[i];
            if (q > best) best = q, k = i;
          }
          n[k] = p[k] >= 0 ? 1.0 : -1.0;
          break;
        }
        case mjGEOM_SPHERE:
          n = p;
          break;
        case mjGEOM_ELLIPSOID:
          n = Eigen::Vector3d(p[0] / (s[0] * s[0]), p[1] / (s[1] * s[1]), p[2] / (s[2] * s[2]));
          break;
        case mjGEOM_CAPSULE:
          n = p - Eigen::Vector3d(0, 0, std::clamp(p[2], -s[1], s[1]));
          break;
        case mjGEOM_CYLINDER: {
          const double radial = std::hypot(p[0], p[1]);
          if (std::abs(p[2]) / s[1] > radial / s[0]) {
            n = Eigen::Vector3d(0, 0, p[2] >= 0 ? 1.0 : -1.0);
          } else {
            n = Eigen::Vector3d(p[0], p[1], 0);
          }
          break;
        }
        default:
          continue;  // mesh, height field: unknown
      }
      if (n.norm() < 1e-12) continue;
      const Eigen::Vector3d n_C = R_CW * (R * n.normalized());
      out.at<cv::Vec3f>(v, u) =
          cv::Vec3f(static_cast<float>(n_C.x()), static_cast<float>(n_C.y()), static_cast<float>(n_C.z()));
    }
  }
  return out;
}

std::vector<cv::Vec3f> EffectiveGeomColours(const mjModel* m) {
  std::vector<cv::Vec3f> out(static_cast<size_t>(m->ngeom));
  for (int g = 0; g < m->ngeom; ++g) {
    const float* rgba = m->geom_rgba + 4 * static_cast<std::ptrdiff_t>(g);
    const bool default_rgba = rgba[0] == 0.5f && rgba[1] == 0.5f && rgba[2] == 0.5f && rgba[3] == 1.0f;
    const int mat = m->geom_matid[g];
    const float* c = (mat >= 0 && default_rgba) ? m->mat_rgba + 4 * static_cast<std::ptrdiff_t>(mat) : rgba;
    out[g] = cv::Vec3f(c[0], c[1], c[2]);
  }
  return out;
}

BoundaryRefiner::BoundaryRefiner(const mjModel* m, const mjData* d, const cv::Matx33d& K, const Eigen::Isometry3d& X_WC)
    : m_(m), d_(d), Kinv_(K.inv()), X_WC_(X_WC) {
  mjvOption o;
  mjv_defaultOption(&o);  // the renderer's options: geom groups 0–2 shown
  for (int i = 0; i < mjNGROUP; ++i) groups_[i] = o.geomgroup[i];
}

int BoundaryRefiner::Class(cv::Point2d px, Eigen::Vector3d* X_C) const {
  const cv::Vec3d r = Kinv_ * cv::Vec3d(px.x, px.y, 1.0);
  const Eigen::Vector3d dir = X_WC_.linear() * Eigen::Vector3d(r[0], r[1], r[2]);  // camera z = 1: t = depth
  const Eigen::Vector3d origin = X_WC_.translation();
  int g = -1;
  const double t = mj_ray(m_, d_, origin.data(), dir.data(), groups_.data(), 1, -1, &g);
  if (t < 0 || g < 0) return -1;
  const Eigen::Vector3d P_W = origin + t * dir;
  if (X_C) *X_C = X_WC_.inverse() * P_W;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d_->geom_xmat +
                                                                         9 * static_cast<std::ptrdiff_t>(g));
  const mjtNum* xpos = d_->geom_xpos + 3 * static_cast<std::ptrdiff_t>(g);
  const Eigen::Vector3d p = R.transpose() * (P_W - Eigen::Vector3d(xpos[0], xpos[1], xpos[2]));
  return 8 * g + FaceOf(m_, g, p);
}

bool BoundaryRefiner::Refine(cv::Point2d near, cv::Point2d far, cv::Point2d* boundary, Eigen::Vector3d* X_C) const {
  Eigen::Vector3d X_lo;
  const int c_near = Class(near, &X_lo);
  if (c_near < 0 || Class(far) == c_near) return false;
  double lo = 0, hi = 1;  // fraction from near to far: class(lo) = c_near, class(hi) != c_near
  for (int it = 0; it < 12; ++it) {
    const double mid = 0.5 * (lo + hi);
    Eigen::Vector3d X;
    if (Class(near + mid * (far - near), &X) == c_near) {
      lo = mid;
      X_lo = X;
    } else {
      hi = mid;
    }
  }
  *boundary = near + lo * (far - near);
  *X_C = X_lo;
  return true;
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  // Closest point by Voronoi regions of the triangle (vertices, edges, face).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double DistanceToRenderedSurface(const cv::Mat& depth, const cv::Matx33d& K, cv::Point2d pixel,
                                 const Eigen::Vector3d& X, int radius, double max_jump) {
  const cv::Matx33d Kinv = K.inv();
  const int cx = static_cast<int>(std::lround(pixel.x)), cy = static_cast<int>(std::lround(pixel.y));
  const int x0 = std::max(0, cx - radius), x1 = std::min(depth.cols - 1, cx + radius);
  const int y0 = std::max(0, cy - radius), y1 = std::min(depth.rows - 1, cy + radius);
  if (x0 > x1 || y0 > y1) return std::numeric_limits<double>::quiet_NaN();
  const int w = x1 - x0 + 1;
  std::vector<Eigen::Vector3d> P(static_cast<size_t>(w) * (y1 - y0 + 1));
  std::vector<char> ok(P.size(), 0);
  double best = std::numeric_limits<double>::infinity();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const float z = depth.at<float>(y, x);
      if (!std::isfinite(z)) continue;
      const cv::Vec3d r = Kinv * cv::Vec3d(x, y, 1.0);
      const size_t i = static_cast<size_t>(y - y0) * w + (x - x0);
      P[i] = Eigen::Vector3d(r[0] * z, r[1] * z, z);
      ok[i] = 1;
      best = std::min(best, (X - P[i]).norm());
    }
  }
  if (!std::isfinite(best)) return std::numeric_limits<double>::quiet_NaN();
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const size_t i00 = static_cast<size_t>(y - y0) * w + (x - x0), i10 = i00 + 1, i01 = i00 + w, i11 = i01 + 1;
      if (!(ok[i00] && ok[i10] && ok[i01] && ok[i11])) continue;
      const double zs[4] = {P[i00].z(), P[i10].z(), P[i01].z(), P[i11].z()};
      const double zmin = *std::min_element(zs, zs + 4), zmax = *std::max_element(zs, zs + 4);
      if (zmax - zmin > max_jump * zmin) continue;  // the cell straddles a depth edge
      best = std::min(best, PointTriangleDistance(X, P[i00], P[i10], P[i11]));
      best = std::min(best, PointTriangleDistance(X, P[i00], P[i11], P[i01]));
    }
  }
  return best;
}

}  // namespace tb
