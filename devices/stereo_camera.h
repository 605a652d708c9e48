// A calibrated stereo camera: a synchronised left/right image pair with timestamps, and the
// calibration in OpenCV's stereo conventions (as cv::stereoCalibrate + cv::stereoRectify give it).
#pragma once

#include <opencv2/core.hpp>

#include "devices/lifecycle.h"
#include "devices/types.h"

namespace tb {

struct StereoCalibration {
  cv::Size image_size;
  cv::Mat K1, D1, K2, D2;         // intrinsics and distortion of each camera
  cv::Mat R, T;                   // pose of camera 1 in camera 2: x2 = R x1 + T (T in metres)
  cv::Mat R1, R2, P1, P2, Q;      // rectification; empty if not computed
  Pose X_WC1 = Pose::Identity();  // left camera optical frame in world (hand-eye calibration)
  bool rectified() const { return !P1.empty(); }
};

struct StereoFrame {
  Timestamp stamp_left = 0.0, stamp_right = 0.0;
  cv::Mat left, right;  // CV_8UC3, BGR, top row first
};

class StereoCamera : public Component {
 public:
  using Component::Component;
  Result<StereoFrame> Capture();
  virtual const StereoCalibration& calibration() const = 0;

 protected:
  virtual Result<StereoFrame> DoCapture() = 0;
};

}  // namespace tb
