// Hand-eye calibration pieces against closed forms: umeyama recovers a known rigid transform from the
// 8 cube corners; the marker is found at a drawn disc's centre; triangulation inverts the projection.
#include <catch2/catch.hpp>

#include <random>

#include <opencv2/imgproc.hpp>

#include "algorithms/objectbirth/hand_eye.h"

using namespace tb;
using namespace tb::objectbirth;

TEST_CASE("SolveHandEye recovers a known camera pose from 8 corners", "[objectbirth]") {
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 0.2, -0.3).normalized()).toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0.1, -0.6, 0.6);
  std::vector<Eigen::Vector3d> cam, world, noisy;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.0003);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d w(0.05 * ((c & 1) ? 1 : -1), -0.15 + 0.05 * ((c & 2) ? 1 : -1),
                            0.3 + 0.05 * ((c & 4) ? 1 : -1));
    world.push_back(w);
    cam.push_back(truth.inverse() * w);
    noisy.push_back(cam.back() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  double rms = 1;
  const Eigen::Isometry3d X = SolveHandEye(cam, world, &rms);
  CHECK((X.translation() - truth.translation()).norm() < 1e-9);
  CHECK(rms < 1e-9);
  // 0.3 mm of marker noise on a 10 cm cube: rotation error ≈ 0.3 mm / (5 cm · √8) ≈ 0.1°, which the
  // ≈ 0.8 m lever to the camera turns into ≈ 1 mm of position error.
  const Eigen::Isometry3d Xn = SolveHandEye(noisy, world, &rms);
  CHECK((Xn.translation() - truth.translation()).norm() < 0.003);
  CHECK(Eigen::AngleAxisd(Xn.linear() * truth.linear().transpose()).angle() < 0.3 * M_PI / 180);
  CHECK(rms < 0.001);
  CHECK_THROWS_AS(SolveHandEye({cam[0], cam[1]}, {world[0], world[1]}), std::invalid_argument);
}

TEST_CASE("the marker is located and triangulated where it was drawn", "[objectbirth]") {
  StereoCalibration c;
  c.image_size = cv::Size(640, 480);
  const double f = 580, B = 0.12;
  c.P1 = (cv::Mat_<double>(3, 4) << f, 0, 320, 0, 0, f, 240, 0, 0, 0, 1, 0);
  c.P2 = (cv::Mat_<double>(3, 4) << f, 0, 320, -f * B, 0, f, 240, 0, 0, 0, 1, 0);
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(c);
  const Eigen::Vector3d X(0.03, -0.02, 0.5);
  const cv::Point2d l(320 + f * X.x() / X.z(), 240 + f * X.y() / X.z()), r(l.x - f * B / X.z(), l.y);
  auto draw = [&](cv::Point2d p) {
    cv::Mat img(480, 640, CV_8UC3, cv::Scalar(40, 90, 40));
    cv::rectangle(img, {100, 100}, {160, 160}, cv::Scalar(0, 0, 255), -1);  // a red distractor
    // Supersampled disc so its centroid is the sub-pixel centre.
    cv::circle(img, cv::Point(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))), 9 * 16,
               cv::Scalar(200, 20, 200), -1, cv::LINE_8, 4);
    return img;
  };
  const HandEyeParams p;
  cv::Point2d found;
  REQUIRE(LocateMarker(draw(l), p, &found));
  CHECK(cv::norm(found - l) < 0.1);
  Eigen::Vector3d Xt;
  REQUIRE(TriangulateMarker(draw(l), draw(r), g, p, &Xt));
  CHECK((Xt - X).norm() < 0.0005);
  cv::Mat none(480, 640, CV_8UC3, cv::Scalar(40, 90, 40));
  CHECK_FALSE(LocateMarker(none, p, &found));
}
