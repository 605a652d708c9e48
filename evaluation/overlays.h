// Pictures of the front end's output for people to look at (PNG overlays). Every function returns a
// CV_8UC3 BGR image `scale` times the input size (nearest-neighbour upscaled, so pixels stay visible);
// primitives are drawn as short oriented segments of length `segment` input pixels centred on the
// primitive's sub-pixel position, along its tangent.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "algorithms/perception/grouping.h"
#include "algorithms/perception/primitive2d.h"
#include "algorithms/perception/primitive3d.h"
#include "devices/stereo_camera.h"

namespace tb {

struct OverlayStyle {
  int scale = 2;         // output pixels per input pixel
  double segment = 7.0;  // segment length [input px]
};

// On the dimmed grey image; hue = orientation θ (0 → red, π/3 → green, 2π/3 → blue, continuous at π).
cv::Mat DrawOrientationOverlay(const cv::Mat& bgr, const std::vector<Primitive2D>& primitives,
                               const OverlayStyle& style = {});
// On a neutral grey background: two parallel segments per primitive, 1.5 px either side of it, in its
// sampled c_left (−n side) and c_right (+n side) colours; lines get a third in c_middle on the ridge.
cv::Mat DrawColourOverlay(const cv::Mat& bgr, const std::vector<Primitive2D>& primitives,
                          const OverlayStyle& style = {});
// On the dimmed image: one colour per large group (golden-ratio hue steps); groups of one are grey.
cv::Mat DrawGroupOverlay(const cv::Mat& bgr, const std::vector<Primitive2D>& primitives, const Grouping& groups,
                         const OverlayStyle& style = {});
// The 3D primitives reprojected into the rectified RIGHT image (ProjectPrimitive, camera 1), coloured
// by depth z (turbo colour map: red near, blue far; the range is the 2nd–98th percentile of the
// well-conditioned primitives, conditioning > 0.3), on the
// dimmed right image. A white tick joins each to its matched right correspondence point when they are
// more than 1 px apart, so reprojection residuals show.
cv::Mat DrawReprojectionOverlay(const cv::Mat& right_bgr, const std::vector<Primitive3D>& primitives,
                                const StereoCalibration& calibration, const OverlayStyle& style = {});
// Top-down plot of the 3D primitives in the WORLD frame (x right, y up the picture, 5 cm grid), a
// square of `span` metres centred on the median x/y of the well-conditioned primitives (conditioning
// > 0.3; primitives outside the square are counted, not drawn): each drawn as its Θ projected onto the x–y plane (1.2
// cm long; a dot if Θ is nearly vertical), coloured by height z (turbo: blue low, red high; range [min(0, 5th pct),
// 95th pct] of the well-conditioned ones).
cv::Mat DrawTopDown(const std::vector<Primitive3D>& primitives_world, cv::Size size = {800, 800}, double span = 0.6);

}  // namespace tb
