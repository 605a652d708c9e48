// Helpers for the rendering tests: a synthetic stereo scene with small spheres at known positions, and
// image statistics.
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "devices/types.h"

namespace tb::testing {

struct Ball {
  std::string name;
  Vec3 pos;
  double radius;
};

// Balls spread over the view of the standard rig (cameras.xml numbers), some near the image borders.
inline std::vector<Ball> TestBalls() {
  return {{"ball_centre", {0.0, 0.0, 0.05}, 0.02},
          {"ball_far_left", {-0.22, 0.25, 0.10}, 0.02},
          {"ball_near_right", {0.20, -0.18, 0.02}, 0.02},
          {"ball_high", {0.10, 0.15, 0.25}, 0.015},
          {"ball_low_left", {-0.15, -0.22, 0.03}, 0.02}};
}

// A self-contained MJCF: plane z = 0, the standard rig (0.12 m baseline, fovy 45, pitched 45 deg down),
// with the right camera optionally yawed by `right_yaw_rad` about its own vertical axis (a toed-in pair),
// and the balls above. The left camera has fovy `left_fovy`.
inline std::string BallSceneXml(double right_yaw_rad = 0.0, double left_fovy = 45.0) {
  // Right camera axes in rig coordinates: rotate x and y about the rig's y (image up) axis.
  const double c = std::cos(right_yaw_rad), s = std::sin(right_yaw_rad);
  std::string xml = R"(<mujoco model="balls">
  <compiler angle="radian"/>
  <statistic center="0 0 0.1" extent="1"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality offsamples="4"/>
    <map znear="0.02" zfar="10"/>
  </visual>
  <worldbody>
    <light pos="0.3 -0.5 2" dir="-0.1 0.2 -1" directional="true"/>
    <geom name="ground" type="plane" size="2 2 0.01" rgba="0.6 0.5 0.4 1"/>
    <body name="stereo_rig" pos="0 -0.60 0.60" xyaxes="1 0 0 0 0.70710678 0.70710678">
      <camera name="stereo_left" pos="-0.06 0 0" fovy=")" +
                    std::to_string(left_fovy) + R"("/>
      <camera name="stereo_right" pos="0.06 0 0" xyaxes=")" +
                    std::to_string(c) + " 0 " + std::to_string(s) + " 0 1 0" + R"(" fovy="45"/>
    </body>
    <body name="mover" pos="0 0 0.5">
      <freejoint/>
      <geom name="mover_geom" type="box" size="0.01 0.01 0.01" pos="2 2 0" rgba="1 1 1 1" contype="0" conaffinity="0"/>
      <camera name="moving_cam" pos="0 0 0"/>
    </body>
)";
  for (const Ball& b : TestBalls()) {
    xml += "    <geom name=\"" + b.name + "\" type=\"sphere\" size=\"" + std::to_string(b.radius) + "\" pos=\"" +
           std::to_string(b.pos.x()) + " " + std::to_string(b.pos.y()) + " " + std::to_string(b.pos.z()) +
           "\" rgba=\"0.9 0.2 0.2 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  }
  xml += "  </worldbody>\n  <option gravity=\"0 0 0\"/>\n</mujoco>\n";
  return xml;
}

// Centroid (u = column, v = row) and count of the pixels where `labels` == id.
inline cv::Point2d LabelCentroid(const cv::Mat& labels, int id, int* count) {
  double su = 0.0, sv = 0.0;
  int n = 0;
  for (int r = 0; r < labels.rows; ++r) {
    const int* row = labels.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (row[c] == id) {
        su += c;
        sv += r;
        ++n;
      }
    }
  }
  *count = n;
  return n > 0 ? cv::Point2d(su / n, sv / n) : cv::Point2d(-1.0, -1.0);
}

// Where the centroid of a sphere's image lies, for a pinhole camera with square pixels (focal f, principal
// point pp): the image of a sphere is an ellipse whose major axis is radial; its ends are at
// tan(theta -+ alpha) from the principal point (theta = angle of the centre off the axis, alpha = the
// silhouette cone's half-angle asin(r/D)), and the centroid is their midpoint. p_C is the centre in
// the OpenCV camera frame.
inline cv::Point2d SphereImageCentroid(const Vec3& p_C, double radius, double f, cv::Point2d pp) {
  const double D = p_C.norm();
  const double theta = std::acos(p_C.z() / D);
  const double alpha = std::asin(radius / D);
  const double rho = 0.5 * f * (std::tan(theta + alpha) + std::tan(theta - alpha));
  const double phi = std::atan2(p_C.y(), p_C.x());
  return {pp.x + rho * std::cos(phi), pp.y + rho * std::sin(phi)};
}

}  // namespace tb::testing
