// Stereo calibration from chessboard image pairs (OpenCV): the command that turns a real rig's
// chessboard shots into the calibration file the file driver and the perception read.
// Contract: pairs whose board is not found in both images are skipped (listed in `rejected`); at
// least 3 usable pairs are required, else std::runtime_error. Units: `square` in metres, so T is in
// metres. The result is rectified (R1/R2/P1/P2/Q from cv::stereoRectify, alpha 0).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "devices/stereo_camera.h"

namespace tb {

struct ChessboardSpec {
  cv::Size inner_corners{9, 6};  // corners per row, per column
  double square = 0.025;         // m, side of one square
};

struct StereoCalibrationResult {
  StereoCalibration calibration;
  double rms = 0.0;  // px, stereo reprojection error
  int pairs_used = 0;
  std::vector<std::string> rejected;  // "left|right: why"
};

StereoCalibrationResult CalibrateStereo(const std::vector<std::pair<std::string, std::string>>& pairs,
                                        const ChessboardSpec& board);

}  // namespace tb
