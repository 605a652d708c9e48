// A stereo camera seen through another calibration of its pose: Capture() is forwarded to the inner
// camera, calibration() is the inner one's with X_WC1 replaced (e.g. by the robot's own hand-eye
// estimate, algorithms/objectbirth/hand_eye.h). The inner camera must outlive this one and be active
// while it is used.
#pragma once

#include "devices/stereo_camera.h"

namespace tb {

class RecalibratedStereoCamera : public StereoCamera {
 public:
  RecalibratedStereoCamera(StereoCamera* inner, const Pose& X_WC1, std::string name = "recalibrated_stereo_camera")
      : StereoCamera(std::move(name)), inner_(inner), calibration_(inner->calibration()) {
    calibration_.X_WC1 = X_WC1;
  }
  const StereoCalibration& calibration() const override { return calibration_; }

 protected:
  Result<StereoFrame> DoCapture() override { return inner_->Capture(); }

 private:
  StereoCamera* inner_;
  StereoCalibration calibration_;
};

}  // namespace tb
