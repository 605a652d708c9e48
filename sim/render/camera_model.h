// The pinhole model of a MuJoCo camera, in OpenCV's conventions. No GL: it reads the model and data only.
//
// Frames. A MuJoCo camera looks along its local -z with image-up = +y and image-right = +x. The OpenCV
// optical frame C has x right, y DOWN, z FORWARD; so R_WC = R_W,mujoco-cam · diag(1, -1, -1) and the
// origins coincide.
// Intrinsics (2.2.2 has only fovy): square pixels, f = (H/2) / tan(fovy/2) for fx and fy. MuJoCo's
// frustum is symmetric about the optical axis and spans the whole viewport, and OpenCV puts pixel
// centres at integer coordinates, so the principal point is ((W-1)/2, (H-1)/2). Zero distortion.
// (Checked against rendered images: tests/sim/render, sphere centroids to < 0.5 px.)
#pragma once

#include <mujoco/mujoco.h>

#include <opencv2/core.hpp>
#include <string>

#include "devices/stereo_camera.h"
#include "devices/types.h"

namespace tb {

// 3x3 CV_64F camera matrix for a vertical field of view (degrees) and an image size in pixels.
cv::Mat CameraMatrixFromFovy(double fovy_deg, cv::Size size);

// X_WC: the OpenCV optical frame of camera `cam_id` in world, from d->cam_xpos/cam_xmat (so the data
// must have had mj_forward or mj_kinematics run).
Pose CameraOpticalPose(const mjModel* m, const mjData* d, int cam_id);

// Full stereo calibration of two model cameras at `size`: K1, D1 = 0 (1x5), K2, D2, R, T with
// x2 = R x1 + T (metres), R1/R2/P1/P2/Q from cv::stereoRectify (CALIB_ZERO_DISPARITY, no scaling),
// and X_WC1. The cameras must be fixed in the world (on a static body, mode "fixed"): the calibration
// is taken once and a moving rig would make it stale. Throws std::runtime_error naming `model_path`
// and the camera otherwise, or if the ids are out of range.
StereoCalibration StereoCalibrationFromModel(const mjModel* m, const mjData* d, int left_cam, int right_cam,
                                             cv::Size size, const std::string& model_path);

// Projects a world point with K and X_WC (no distortion). Returns false if it is behind the camera.
bool ProjectWorldPoint(const cv::Mat& K, const Pose& X_WC, const Vec3& p_W, cv::Point2d* uv);

}  // namespace tb
