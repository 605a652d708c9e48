#include "devices/drivers/stereo_rectifier.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace tb {

void CompleteRectification(StereoCalibration& c) {
  if (c.rectified()) return;
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, c.image_size, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q,
                    cv::CALIB_ZERO_DISPARITY, 0.0);
}

bool RectificationIsIdentity(const StereoCalibration& c) {
  auto zero = [](const cv::Mat& D) { return D.empty() || cv::norm(D, cv::NORM_INF) < 1e-12; };
  auto identity = [](const cv::Mat& R) {
    return R.empty() || cv::norm(R, cv::Mat::eye(3, 3, R.type()), cv::NORM_INF) < 1e-9;
  };
  auto same_k = [](const cv::Mat& P, const cv::Mat& K) {
    if (P.empty()) return false;
    cv::Mat p3 = P(cv::Rect(0, 0, 3, 3));
    cv::Mat k;
    K.convertTo(k, p3.type());
    return cv::norm(p3, k, cv::NORM_INF) < 1e-6;
  };
  return zero(c.D1) && zero(c.D2) && identity(c.R1) && identity(c.R2) && same_k(c.P1, c.K1) && same_k(c.P2, c.K2);
}

StereoRectifier::StereoRectifier(const StereoCalibration& c) {
  if (RectificationIsIdentity(c)) return;
  cv::initUndistortRectifyMap(c.K1, c.D1, c.R1, c.P1, c.image_size, CV_32FC1, map_lx_, map_ly_);
  cv::initUndistortRectifyMap(c.K2, c.D2, c.R2, c.P2, c.image_size, CV_32FC1, map_rx_, map_ry_);
}

void StereoRectifier::Apply(const cv::Mat& left, const cv::Mat& right, cv::Mat& out_left, cv::Mat& out_right) const {
  if (identity()) {
    out_left = left;
    out_right = right;
    return;
  }
  cv::remap(left, out_left, map_lx_, map_ly_, cv::INTER_LINEAR);
  cv::remap(right, out_right, map_rx_, map_ry_, cv::INTER_LINEAR);
}

}  // namespace tb
