// Reading and writing a stereo calibration in the layout of a real rig's file
// (OpenCV's stereo_calib sample / cv::stereoCalibrate + cv::stereoRectify):
//
//   image_width, image_height        int, pixels
//   K1, K2                           3x3 camera matrices
//   D1, D2                           1xN distortion, N in {4, 5, 8, 12, 14} (Nx1 is accepted on read)
//   R (3x3), T (3x1, metres)         pose of camera 1 in camera 2: x2 = R x1 + T
//   R1, R2 (3x3), P1, P2 (3x4), Q (4x4)   rectification: all five, or none (then rectified() is false)
//   X_WC1 (4x4, optional)            left optical frame in world; absent = identity. A testbed extension:
//                                    real rig files carry the hand-eye pose elsewhere.
//
// Matrices are CV_64F. The format follows the file name: .yaml/.yml (default), .xml or .json.
// Written with cv::FileStorage. Read: XML and JSON with cv::FileStorage, YAML with yaml-cpp (OpenCV's
// YAML parser loops on some malformed files; docs/hardening.md), by OpenCV's rules.
// OpenCV-only (no MuJoCo), so hardware and replay drivers use it (target tb_drivers).
#pragma once

#include <string>

#include "devices/stereo_camera.h"

namespace tb {

// Throws std::runtime_error naming the file if it cannot be written or the calibration is incomplete
// (missing K/D/R/T or a non-positive image size).
void WriteStereoCalibration(const std::string& path, const StereoCalibration& calibration);

// Throws std::runtime_error naming the file and the key: file missing or unparsable, key missing, wrong
// shape or type, non-finite values, a non-positive image size or focal length, R not a rotation, or only
// some of the rectification keys present.
StereoCalibration ReadStereoCalibration(const std::string& path);

}  // namespace tb
