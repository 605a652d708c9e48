// Hand-eye calibration by the robot itself (docs/objectbirth.md, "Hand-eye calibration"): the robot
// moves its TCP to the 8 corners of a virtual cube, keeping its orientation; at each it locates, in both
// rectified images, the fiducial on its flange (a magenta ball, models/gripper/README.md) and
// triangulates it in the left camera frame C1. Its world position at each corner is the measured TCP
// pose times the ball's offset in the TCP frame (the tool drawing). Eigen::umeyama (rigid, no scale)
// on the corner pairs gives X_WC1. Device layer only; the camera's own X_WC1 is never read.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "algorithms/perception/primitive3d.h"
#include "devices/robot.h"

namespace tb::objectbirth {

struct HandEyeParams {
  Eigen::Vector3d centre{0.0, -0.22, 0.22};    // cube centre, world [m] (the fiducial stays in view)
  double side = 0.10;                          // cube side [m]
  Eigen::Vector3d marker_E{0.0, 0.0, -0.113};  // ball centre in the TCP frame [m] (tool drawing)
  double speed = 0.10;                         // m/s
  double settle = 0.4;                         // s still before each capture
  int min_corners = 6;                         // fewer seen: the calibration fails
  // The ball in HSV (OpenCV 8-bit: H in [0, 180)): hue within ±hue_tol of `hue`, saturation and value
  // at least these; blob area within [min_area, max_area] px.
  double hue = 150, hue_tol = 12, min_saturation = 120, min_value = 40;
  double min_area = 20, max_area = 5000;
  double max_row_mismatch = 2.0;  // px: rectified rows of the two blobs must agree
  void ValidateOrThrow() const;   // names "HandEyeParams.<field>"
};

struct HandEyeResult {
  bool ok = false;
  std::string error;  // why it failed ("too few corners seen", a refused move)
  int corners_seen = 0;
  Eigen::Isometry3d X_WC1 = Eigen::Isometry3d::Identity();
  double rms = 0;                              // m, residual of the fit
  std::vector<Eigen::Vector3d> world, camera;  // the pairs used
};

// The ball's centre in one BGR image (centroid of the blob); false if no single blob qualifies.
bool LocateMarker(const cv::Mat& bgr, const HandEyeParams& params, cv::Point2d* centre);
// Triangulates the marker from a rectified pair; false if either view misses it or the rows disagree.
bool TriangulateMarker(const cv::Mat& left, const cv::Mat& right, const RectifiedGeometry& geometry,
                       const HandEyeParams& params, Eigen::Vector3d* X_C1);
// X_WC1 from pairs world_i = X_WC1 · camera_i (Eigen::umeyama, rigid). Throws std::invalid_argument
// with fewer than 3 pairs or mismatched sizes.
Eigen::Isometry3d SolveHandEye(const std::vector<Eigen::Vector3d>& camera, const std::vector<Eigen::Vector3d>& world,
                               double* rms = nullptr);
// Runs the whole routine with the robot (its camera's calibration gives the intrinsics only).
HandEyeResult CalibrateHandEye(Robot& robot, const HandEyeParams& params);

}  // namespace tb::objectbirth
