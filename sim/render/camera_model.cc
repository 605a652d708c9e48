#include "sim/render/camera_model.h"

#include <cmath>
#include <cstddef>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace tb {
namespace {

void RequireFixedCamera(const mjModel* m, int cam, const std::string& model_path) {
  if (cam < 0 || cam >= m->ncam) {
    throw std::runtime_error(model_path + ": camera id " + std::to_string(cam) + " out of range (model has " +
                             std::to_string(m->ncam) + " cameras)");
  }
  const char* name = mj_id2name(m, mjOBJ_CAMERA, cam);
  const std::string label = "camera '" + std::string(name != nullptr ? name : std::to_string(cam)) + "'";
  if (m->cam_mode[cam] != mjCAMLIGHT_FIXED) {
    throw std::runtime_error(model_path + ": " + label +
                             " must have mode=\"fixed\" for a stereo calibration (it would move)");
  }
  if (m->body_weldid[m->cam_bodyid[cam]] != 0) {
    throw std::runtime_error(model_path + ": " + label +
                             " is on a moving body; a stereo calibration needs cameras fixed in the world");
  }
}

cv::Mat ToCv(const Eigen::Matrix3d& R) {
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = R(r, c);
  return out;
}

}  // namespace

cv::Mat CameraMatrixFromFovy(double fovy_deg, cv::Size size) {
  const double f = 0.5 * size.height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = f;
  K.at<double>(1, 1) = f;
  K.at<double>(0, 2) = 0.5 * (size.width - 1);
  K.at<double>(1, 2) = 0.5 * (size.height - 1);
  return K;
}

Pose CameraOpticalPose(const mjModel* m, const mjData* d, int cam_id) {
  (void)m;
  Eigen::Matrix3d R_mj;  // columns: the MuJoCo camera's x, y, z axes in world
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_mj(r, c) = d->cam_xmat[9 * cam_id + 3 * r + c];
  Pose X = Pose::Identity();
  X.linear() = R_mj * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  X.translation() = Vec3(d->cam_xpos[3 * static_cast<std::ptrdiff_t>(cam_id)],
                         d->cam_xpos[3 * static_cast<std::ptrdiff_t>(cam_id) + 1],
                         d->cam_xpos[3 * static_cast<std::ptrdiff_t>(cam_id) + 2]);
  return X;
}

StereoCalibration StereoCalibrationFromModel(const mjModel* m, const mjData* d, int left_cam, int right_cam,
                                             cv::Size size, const std::string& model_path) {
  RequireFixedCamera(m, left_cam, model_path);
  RequireFixedCamera(m, right_cam, model_path);
  if (left_cam == right_cam) throw std::runtime_error(model_path + ": left and right camera are the same");
  StereoCalibration c;
  c.image_size = size;
  c.K1 = CameraMatrixFromFovy(m->cam_fovy[left_cam], size);
  c.K2 = CameraMatrixFromFovy(m->cam_fovy[right_cam], size);
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  const Pose X_WC1 = CameraOpticalPose(m, d, left_cam);
  const Pose X_WC2 = CameraOpticalPose(m, d, right_cam);
  const Pose X_C2C1 = X_WC2.inverse() * X_WC1;  // x2 = R x1 + T
  c.R = ToCv(X_C2C1.linear());
  c.T = (cv::Mat_<double>(3, 1) << X_C2C1.translation().x(), X_C2C1.translation().y(), X_C2C1.translation().z());
  if (cv::norm(c.T) < 1e-6) {
    throw std::runtime_error(model_path + ": the two stereo cameras are at the same position (no baseline)");
  }
  // alpha = -1: no zoom, so for an already rectified pair P1 = [K1 | 0] and R1 = R2 = I.
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, size, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q, cv::CALIB_ZERO_DISPARITY, -1,
                    size);
  c.X_WC1 = X_WC1;
  return c;
}

bool ProjectWorldPoint(const cv::Mat& K, const Pose& X_WC, const Vec3& p_W, cv::Point2d* uv) {
  const Vec3 p = X_WC.inverse() * p_W;
  if (p.z() <= 0.0) return false;
  uv->x = K.at<double>(0, 0) * p.x() / p.z() + K.at<double>(0, 1) * p.y() / p.z() + K.at<double>(0, 2);
  uv->y = K.at<double>(1, 1) * p.y() / p.z() + K.at<double>(1, 2);
  return true;
}

}  // namespace tb
