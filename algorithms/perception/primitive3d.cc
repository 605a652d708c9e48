#include "algorithms/perception/primitive3d.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

namespace tb {
namespace {

Eigen::Matrix<double, 3, 4> ToProjection(const cv::Mat& m, const char* field) {
  if (m.rows != 3 || m.cols != 4 || m.channels() != 1) {
    std::ostringstream os;
    os << "StereoCalibration." << field << ": expected a 3x4 rectified projection matrix (got " << m.rows << "x"
       << m.cols << "); the stereo front end needs a rectified calibration";
    throw std::invalid_argument(os.str());
  }
  cv::Mat d;
  m.convertTo(d, CV_64F);
  Eigen::Matrix<double, 3, 4> P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) P(r, c) = d.at<double>(r, c);
  if (!P.allFinite()) {
    throw std::invalid_argument(std::string("StereoCalibration.") + field + ": contains non-finite values");
  }
  return P;
}

Eigen::Vector3d CameraCentre(const Eigen::Matrix<double, 3, 4>& P, const char* field) {
  const Eigen::Matrix3d M = P.leftCols<3>();
  if (std::abs(M.determinant()) < 1e-12) {
    throw std::invalid_argument(std::string("StereoCalibration.") + field + ": singular left 3x3 block");
  }
  return -M.inverse() * P.col(3);
}

Eigen::Vector3d Homogeneous(cv::Point2d p) { return {p.x, p.y, 1.0}; }

// Back-projected plane normal of the image line through p with tangent angle theta.
Eigen::Vector3d PlaneNormal(const Eigen::Matrix<double, 3, 4>& P, cv::Point2d p, double theta) {
  const Eigen::Vector3d l = Homogeneous(p).cross(Eigen::Vector3d(p.x + std::cos(theta), p.y + std::sin(theta), 1.0));
  const Eigen::Vector4d plane = P.transpose() * l;
  return plane.head<3>();
}

bool Project(const Eigen::Matrix<double, 3, 4>& P, const Eigen::Vector3d& X, Eigen::Vector2d* x) {
  const Eigen::Vector3d h = P * X.homogeneous();
  if (!(h.z() > 0)) return false;
  *x = h.head<2>() / h.z();
  return true;
}

double WrapPi(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

}  // namespace

RectifiedGeometry RectifiedGeometry::FromCalibration(const StereoCalibration& c) {
  RectifiedGeometry g;
  g.P1 = ToProjection(c.P1, "P1");
  g.P2 = ToProjection(c.P2, "P2");
  if (!c.R1.empty()) {
    if (c.R1.rows != 3 || c.R1.cols != 3) {
      throw std::invalid_argument("StereoCalibration.R1: expected empty or a 3x3 rotation (got " +
                                  std::to_string(c.R1.rows) + "x" + std::to_string(c.R1.cols) + ")");
    }
    cv::Mat d;
    c.R1.convertTo(d, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) g.R1(r, k) = d.at<double>(r, k);
  }
  g.C1 = CameraCentre(g.P1, "P1");
  g.C2 = CameraCentre(g.P2, "P2");
  return g;
}

void ReconstructionParams::ValidateOrThrow() const {
  if (!(min_conditioning >= 0 && min_conditioning < 1)) {
    throw std::invalid_argument("ReconstructionParams.min_conditioning: expected [0, 1) (got " +
                                std::to_string(min_conditioning) + ")");
  }
  if (!(reliable_conditioning >= 0 && reliable_conditioning <= 1)) {
    throw std::invalid_argument("ReconstructionParams.reliable_conditioning: expected [0, 1] (got " +
                                std::to_string(reliable_conditioning) + ")");
  }
  if (!(min_depth >= 0) || !(max_depth > min_depth)) {
    std::ostringstream os;
    os << "ReconstructionParams.min_depth/max_depth: expected 0 <= min_depth < max_depth (got " << min_depth << ", "
       << max_depth << ")";
    throw std::invalid_argument(os.str());
  }
}

bool ReconstructPair(const Primitive2D& l, const Primitive2D& r, cv::Point2d xr, const RectifiedGeometry& g,
                     Primitive3D* out) {
  // Linear triangulation in the rectified left frame: the four DLT equations A·(X, 1) = 0 solved
  // for X by least squares (inhomogeneous form; points at infinity, d ≈ 0, come out far away and
  // fail the depth range).
  Eigen::Matrix4d A;
  A.row(0) = l.pos.x * g.P1.row(2) - g.P1.row(0);
  A.row(1) = l.pos.y * g.P1.row(2) - g.P1.row(1);
  A.row(2) = xr.x * g.P2.row(2) - g.P2.row(0);
  A.row(3) = xr.y * g.P2.row(2) - g.P2.row(1);
  const Eigen::Matrix<double, 4, 3> A3 = A.leftCols<3>();
  const Eigen::Matrix3d N = A3.transpose() * A3;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(N);
  if (!lu.isInvertible()) return false;
  const Eigen::Vector3d X = lu.solve(-A3.transpose() * A.col(3));
  if (!X.allFinite()) return false;
  if (!((g.P1 * X.homogeneous()).z() > 0) || !((g.P2 * X.homogeneous()).z() > 0)) return false;

  // Orientation: intersection of the two back-projected planes.
  const Eigen::Vector3d nl = PlaneNormal(g.P1, l.pos, l.theta), nr = PlaneNormal(g.P2, r.pos, r.theta);
  Eigen::Vector3d t = nl.cross(nr);
  const double denom = nl.norm() * nr.norm();
  const double cond = denom > 0 ? t.norm() / denom : 0.0;
  if (t.norm() > 1e-300) {
    t.normalize();
  } else {
    t = Eigen::Vector3d::UnitX();
  }
  // Sign: the left projection of t runs along the left primitive's tangent.
  Eigen::Vector2d x0, x1;
  const double step = std::max(1e-6, 1e-3 * X.norm());
  if (Project(g.P1, X, &x0) && Project(g.P1, X + step * t, &x1)) {
    const Eigen::Vector2d d = x1 - x0;
    if (d.x() * std::cos(l.theta) + d.y() * std::sin(l.theta) < 0) t = -t;
  }
  const Eigen::Vector3d vpov = 0.5 * ((X - g.C1) + (X - g.C2));
  Eigen::Vector3d gamma = t.cross(vpov);
  gamma = gamma.norm() > 0 ? Eigen::Vector3d(gamma.normalized()) : Eigen::Vector3d::UnitY();

  const AlignedAppearance ra = AlignTo(l, r);
  const double sx = std::sin(l.phase) + std::sin(ra.phase), cx = std::cos(l.phase) + std::cos(ra.phase);
  Primitive3D& p = *out;
  p.phase = (sx * sx + cx * cx > 1e-12) ? WrapPi(std::atan2(sx, cx)) : l.phase;
  p.is_line = std::abs(std::cos(p.phase)) > std::abs(std::sin(p.phase));
  p.c_left = 0.5 * (l.c_left + ra.c_left);
  p.c_middle = 0.5 * (l.c_middle + ra.c_middle);
  p.c_right = 0.5 * (l.c_right + ra.c_right);
  // Back from the rectified left frame to C1.
  const Eigen::Matrix3d Rt = g.R1.transpose();
  p.X = Rt * X;
  p.t = Rt * t;
  p.gamma = Rt * gamma;
  p.left_pos = l.pos;
  p.right_pos = xr;
  p.conditioning = cond;
  {
    // With the LEFT orientation in both views: a wrong right orientation would make the planes meet
    // at a large angle and fake a good conditioning.
    const Eigen::Vector3d ml = PlaneNormal(g.P2, xr, l.theta);
    const double den2 = nl.norm() * ml.norm();
    const double cond_l = den2 > 0 ? nl.cross(ml).norm() / den2 : 0.0;
    const Eigen::Vector3d a = X - g.C1, b = X - g.C2;
    const double sin_verg = a.cross(b).norm() / std::max(1e-300, a.norm() * b.norm());
    p.relative_conditioning = sin_verg > 0 ? std::min(1.0, cond_l / sin_verg) : 0.0;
  }
  return true;
}

std::vector<Primitive3D> ReconstructHypotheses(const std::vector<Primitive2D>& left,
                                               const std::vector<Primitive2D>& right, const StereoMatches& m,
                                               const StereoCalibration& calibration, const ReconstructionParams& params,
                                               const std::vector<int>& which) {
  params.ValidateOrThrow();
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(calibration);
  std::vector<Primitive3D> out;
  for (int h : which) {
    if (h < 0 || h >= static_cast<int>(m.hypotheses.size())) {
      throw std::invalid_argument("ReconstructPrimitives: hypothesis " + std::to_string(h) + " does not exist");
    }
    const StereoHypothesis& s = m.hypotheses[h];
    if (s.left < 0 || s.right < 0 || s.left >= static_cast<int>(left.size()) ||
        s.right >= static_cast<int>(right.size())) {
      throw std::invalid_argument("ReconstructPrimitives: hypothesis " + std::to_string(h) +
                                  " indexes outside the primitive lists");
    }
    Primitive3D p;
    if (!ReconstructPair(left[s.left], right[s.right], s.right_point, g, &p)) continue;
    const double z = (g.R1 * p.X).z();
    if (!(z > params.min_depth && z < params.max_depth)) continue;
    if (p.conditioning < params.min_conditioning) continue;
    p.depth_reliable = p.relative_conditioning >= params.reliable_conditioning;
    p.left = s.left;
    p.right = s.right;
    p.hypothesis = h;
    p.confidence = s.internal_confidence;
    p.external_confidence = s.external_confidence;
    out.push_back(p);
  }
  return out;
}

std::vector<Primitive3D> ReconstructPrimitives(const std::vector<Primitive2D>& left,
                                               const std::vector<Primitive2D>& right, const StereoMatches& m,
                                               const StereoCalibration& calibration,
                                               const ReconstructionParams& params) {
  std::vector<int> which;
  if (params.best_only) {
    for (int h : m.best)
      if (h >= 0) which.push_back(h);
  } else {
    for (int h = 0; h < static_cast<int>(m.hypotheses.size()); ++h)
      if (!m.hypotheses[h].rejected) which.push_back(h);
  }
  return ReconstructHypotheses(left, right, m, calibration, params, which);
}

Primitive3D TransformPrimitive(const Primitive3D& p, const Eigen::Isometry3d& T) {
  Primitive3D q = p;
  q.X = T * p.X;
  q.t = T.linear() * p.t;
  q.gamma = T.linear() * p.gamma;
  return q;
}

bool ProjectPrimitive(const Primitive3D& p, const RectifiedGeometry& g, int camera, cv::Point2d* pos, double* theta) {
  const Eigen::Matrix<double, 3, 4>& P = camera == 0 ? g.P1 : g.P2;
  const Eigen::Vector3d X = g.R1 * p.X, t = g.R1 * p.t;
  Eigen::Vector2d x0, x1;
  const double step = std::max(1e-6, 1e-3 * X.norm());
  if (!Project(P, X, &x0) || !Project(P, X + step * t, &x1)) return false;
  *pos = {x0.x(), x0.y()};
  double a = std::atan2(x1.y() - x0.y(), x1.x() - x0.x());
  a = std::fmod(a, M_PI);
  if (a < 0) a += M_PI;
  if (a >= M_PI) a -= M_PI;
  *theta = a;
  return true;
}

}  // namespace tb
