// A stereo camera that plays back image pairs from disk: the replay driver of the device layer, and
// the way to run the perception on real photographs.
// Contract:
//  - Configure() reads the OpenCV stereo calibration (devices/drivers/stereo_calibration_io.h) and
//    checks that every listed image file exists; it fails (kInvalidArgument) naming the file and what
//    is wrong, so a bad input never produces output.
//  - Capture() returns the next pair, rectified: if the calibration has no rectification, it is
//    computed with cv::stereoRectify (alpha 0); raw images are remapped with R1/P1 and R2/P2 unless
//    `already_rectified` is set. An unreadable image, or one whose size differs from the other image
//    or from the calibration, is a kFault naming the file. Timestamps are index · frame_period.
//  - calibration() is the file's calibration with R1/R2/P1/P2/Q filled in: the rectified images
//    follow P1/P2.
//  - After the last pair, Capture() returns kUnavailable, or starts over when `loop` is set.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "devices/drivers/stereo_rectifier.h"
#include "devices/stereo_camera.h"

namespace tb {

struct FileStereoCameraConfig {
  std::string calibration_file;
  std::vector<std::pair<std::string, std::string>> pairs;  // (left, right) image paths, in order
  bool already_rectified = false;  // images on disk are rectified already (e.g. written by the simulator)
  bool loop = false;
  double frame_period = 0.1;  // s between consecutive pairs
};

class FileStereoCamera : public StereoCamera {
 public:
  explicit FileStereoCamera(FileStereoCameraConfig config);
  const StereoCalibration& calibration() const override { return calibration_; }
  int frame_count() const { return static_cast<int>(config_.pairs.size()); }

 protected:
  Status OnConfigure() override;
  Status OnActivate() override;
  Result<StereoFrame> DoCapture() override;

 private:
  FileStereoCameraConfig config_;
  StereoCalibration calibration_;
  StereoRectifier rectifier_;  // the identity when config_.already_rectified
  size_t next_ = 0;
};

// Pairs the files of two directories (or glob patterns, e.g. "data/left*.png") by sorted name.
// Throws std::runtime_error if the counts differ or nothing matches.
std::vector<std::pair<std::string, std::string>> PairImageFiles(const std::string& left_pattern,
                                                                const std::string& right_pattern);

}  // namespace tb
