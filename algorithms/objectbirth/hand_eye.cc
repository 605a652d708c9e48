#include "algorithms/objectbirth/hand_eye.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "devices/motion.h"

namespace tb::objectbirth {

void HandEyeParams::ValidateOrThrow() const {
  if (!(side > 0.0)) throw std::invalid_argument("HandEyeParams.side: expected a cube side > 0 m");
  if (!centre.allFinite() || !marker_E.allFinite())
    throw std::invalid_argument("HandEyeParams.centre / marker_E: expected finite points");
  if (!(speed > 0.0)) throw std::invalid_argument("HandEyeParams.speed: expected > 0 m/s");
  if (min_corners < 3 || min_corners > 8)
    throw std::invalid_argument("HandEyeParams.min_corners: expected 3..8, got " + std::to_string(min_corners));
  if (!(min_area > 0 && max_area > min_area))
    throw std::invalid_argument("HandEyeParams.min_area / max_area: expected 0 < min_area < max_area");
}

bool LocateMarker(const cv::Mat& bgr, const HandEyeParams& p, cv::Point2d* centre) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return false;
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat mask;
  cv::inRange(hsv, cv::Scalar(p.hue - p.hue_tol, p.min_saturation, p.min_value),
              cv::Scalar(p.hue + p.hue_tol, 255, 255), mask);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int found = -1;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < p.min_area || area > p.max_area) continue;
    if (found >= 0) return false;  // two candidates: ambiguous
    found = i;
  }
  if (found < 0) return false;
  *centre = cv::Point2d(centroids.at<double>(found, 0), centroids.at<double>(found, 1));
  return true;
}

bool TriangulateMarker(const cv::Mat& left, const cv::Mat& right, const RectifiedGeometry& g, const HandEyeParams& p,
                       Eigen::Vector3d* X_C1) {
  cv::Point2d l, r;
  if (!LocateMarker(left, p, &l) || !LocateMarker(right, p, &r)) return false;
  if (std::abs(l.y - r.y) > p.max_row_mismatch) return false;
  // Linear triangulation (DLT) with the rectified projections, then back to C1.
  Eigen::Matrix4d A;
  A.row(0) = l.x * g.P1.row(2) - g.P1.row(0);
  A.row(1) = l.y * g.P1.row(2) - g.P1.row(1);
  A.row(2) = r.x * g.P2.row(2) - g.P2.row(0);
  A.row(3) = r.y * g.P2.row(2) - g.P2.row(1);
  const Eigen::Vector4d h = Eigen::JacobiSVD<Eigen::Matrix4d>(A, Eigen::ComputeFullV).matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return false;
  const Eigen::Vector3d X_rect = h.head<3>() / h(3);
  if (X_rect.z() <= 0) return false;
  *X_C1 = g.R1.transpose() * X_rect;
  return true;
}

Eigen::Isometry3d SolveHandEye(const std::vector<Eigen::Vector3d>& camera, const std::vector<Eigen::Vector3d>& world,
                               double* rms) {
  if (camera.size() != world.size() || camera.size() < 3)
    throw std::invalid_argument("SolveHandEye: expected at least 3 matching point pairs, got " +
                                std::to_string(camera.size()) + " and " + std::to_string(world.size()));
  Eigen::Matrix3Xd src(3, camera.size()), dst(3, world.size());
  for (size_t i = 0; i < camera.size(); ++i)
    src.col(static_cast<Eigen::Index>(i)) = camera[i], dst.col(static_cast<Eigen::Index>(i)) = world[i];
  Eigen::Isometry3d X(Eigen::umeyama(src, dst, false));
  if (rms != nullptr) {
    double s = 0;
    for (size_t i = 0; i < camera.size(); ++i) s += (X * camera[i] - world[i]).squaredNorm();
    *rms = std::sqrt(s / camera.size());
  }
  return X;
}

HandEyeResult CalibrateHandEye(Robot& robot, const HandEyeParams& params) {
  params.ValidateOrThrow();
  if (robot.camera == nullptr || robot.arm == nullptr || robot.clock == nullptr)
    throw std::invalid_argument("CalibrateHandEye: the robot needs a clock, an arm and a stereo camera");
  HandEyeResult out;
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(robot.camera->calibration());
  Result<EndEffectorState> ee = robot.arm->Read();
  if (!ee.ok()) {
    out.error = "arm: " + ee.status.ToString();
    return out;
  }
  Guard guard;
  guard.max_force = 0.0;
  guard.max_touch = 0.0;
  guard.settle_timeout = 2.0;
  const Eigen::Matrix3d R = ee.value.setpoint.linear();
  int seen = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner =
        params.centre + 0.5 * params.side * Eigen::Vector3d((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
    Pose target = Pose::Identity();
    target.linear() = R;
    target.translation() = corner;
    const MoveResult mv = MoveLinear(robot, target, params.speed, guard);
    if (mv.stop != MoveStop::kReached) {
      out.error = "corner " + std::to_string(c) + ": " + ToString(mv.stop) + " " + mv.status.ToString();
      return out;
    }
    if (Status w = Wait(robot, params.settle); !w.ok()) {
      out.error = "settle: " + w.ToString();
      return out;
    }
    Result<EndEffectorState> st = robot.arm->Read();
    Result<StereoFrame> f = robot.camera->Capture();
    if (!st.ok() || !f.ok()) {
      out.error = "corner " + std::to_string(c) + ": " + (!st.ok() ? st.status.ToString() : f.status.ToString());
      return out;
    }
    Eigen::Vector3d X_C1;
    if (!TriangulateMarker(f.value.left, f.value.right, g, params, &X_C1)) continue;
    ++seen;
    out.camera.push_back(X_C1);
    out.world.push_back(st.value.X_WE * params.marker_E);
  }
  out.corners_seen = seen;
  if (seen < params.min_corners) {
    out.error = "calibration failed: too few corners seen (" + std::to_string(seen) + " of 8, need " +
                std::to_string(params.min_corners) + ")";
    return out;
  }
  out.X_WC1 = SolveHandEye(out.camera, out.world, &out.rms);
  out.ok = true;
  return out;
}

}  // namespace tb::objectbirth
