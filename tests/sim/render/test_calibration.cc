// Stereo calibration from the model (no GL) and its cv::FileStorage round trip and error messages.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "../sim_test_util.h"
#include "devices/drivers/stereo_calibration_io.h"
#include "render_test_util.h"
#include "sim/render/camera_model.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"

#include "tests/test_scratch.h"

using tb::testing::ScenePath;
using tb::testing::TempMjcf;

namespace {

// f = (H/2) / tan(fovy/2), hand-computed for fovy = 45 deg: 240 / 0.41421356237 = 579.41125497 at 480 rows.
constexpr double kF480 = 579.4112549695428;

double MaxAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

std::string TempPath(const std::string& name) { return (tb::testing::ScratchRoot() / ("tb_render_" + name)).string(); }

struct TempFile {
  explicit TempFile(const std::string& name, const std::string& text = "") : path(TempPath(name)) {
    if (!text.empty()) std::ofstream(path) << text;
  }
  ~TempFile() { std::filesystem::remove(path); }
  std::string path;
};

tb::StereoCalibration CupCalibration(cv::Size size = {640, 480}) {
  auto world = tb::SimWorld::Load(ScenePath("cup.xml"));
  return tb::StereoCalibrationFromModel(world->model(), world->data(), world->RequireId(mjOBJ_CAMERA, "stereo_left"),
                                        world->RequireId(mjOBJ_CAMERA, "stereo_right"), size, world->path());
}

// A valid calibration file written by hand (the shapes a real rig's file has), with one key replaced.
std::string CalibYaml(const std::string& replace_key = "", const std::string& replacement = "") {
  const std::pair<const char*, const char*> entries[] = {
      {"image_width", "640"},
      {"image_height", "480"},
      {"K1",
       "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., "
       "0., 1. ]"},
      {"D1", "!!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]"},
      {"K2",
       "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., "
       "0., 1. ]"},
      {"D2", "!!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]"},
      {"R", "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]"},
      {"T", "!!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.12, 0., 0. ]"},
  };
  std::string yaml = "%YAML:1.0\n---\n";
  for (const auto& [key, value] : entries) {
    if (replace_key == key) {
      if (!replacement.empty()) yaml += std::string(key) + ": " + replacement + "\n";
    } else {
      yaml += std::string(key) + ": " + value + "\n";
    }
  }
  if (replace_key.empty() && !replacement.empty()) yaml += replacement + "\n";  // extra keys
  return yaml;
}

}  // namespace

TEST_CASE("Calibration from the model: intrinsics from fovy, pixel centres at integers", "[render]") {
  const tb::StereoCalibration c = CupCalibration();
  CHECK(c.image_size == cv::Size(640, 480));
  for (const cv::Mat* K : {&c.K1, &c.K2}) {
    REQUIRE(K->size() == cv::Size(3, 3));
    CHECK(K->at<double>(0, 0) == Approx(kF480).epsilon(1e-12));
    CHECK(K->at<double>(1, 1) == Approx(kF480).epsilon(1e-12));
    CHECK(K->at<double>(0, 2) == Approx(319.5).epsilon(1e-12));
    CHECK(K->at<double>(1, 2) == Approx(239.5).epsilon(1e-12));
    CHECK(K->at<double>(0, 1) == 0.0);
  }
  CHECK(cv::countNonZero(c.D1) == 0);
  CHECK(cv::countNonZero(c.D2) == 0);
  // Other sizes scale with the height (f = 1158.8 px at 1280x960 per models/common/README.md).
  const tb::StereoCalibration big = CupCalibration({1280, 960});
  CHECK(big.K1.at<double>(0, 0) == Approx(1158.8).margin(0.05));
  CHECK(big.K1.at<double>(0, 2) == Approx(639.5).epsilon(1e-12));
}

TEST_CASE("Calibration from the model: extrinsics of the parallel rig", "[render]") {
  const tb::StereoCalibration c = CupCalibration();
  // Parallel cameras, right camera 0.12 m along the left camera's +x: x2 = x1 - (0.12, 0, 0).
  CHECK(MaxAbsDiff(c.R, cv::Mat::eye(3, 3, CV_64F)) < 1e-7);
  CHECK(c.T.at<double>(0) == Approx(-0.12).margin(1e-7));
  CHECK(c.T.at<double>(1) == Approx(0.0).margin(1e-7));
  CHECK(c.T.at<double>(2) == Approx(0.0).margin(1e-7));
  // Left optical frame (cameras.xml): at (-0.06, -0.60, 0.60), z (forward) = (0, 0.7071, -0.7071),
  // x (image right) = world +x, y (image down) = z × x = (0, -0.7071, -0.7071).
  const double h = std::sqrt(0.5);
  const Eigen::Matrix3d R = c.X_WC1.linear();
  CHECK((c.X_WC1.translation() - tb::Vec3(-0.06, -0.60, 0.60)).norm() < 1e-9);
  CHECK((R.col(0) - tb::Vec3(1, 0, 0)).norm() < 1e-7);
  CHECK((R.col(1) - tb::Vec3(0, -h, -h)).norm() < 1e-7);
  CHECK((R.col(2) - tb::Vec3(0, h, -h)).norm() < 1e-7);
  // The world origin is 0.849 m ahead of the mid-baseline point; in the left camera it sits at
  // x = +0.06 (half the baseline to the right), z = 0.8485: u = cx + f * 0.06 / 0.8485.
  cv::Point2d uv;
  REQUIRE(tb::ProjectWorldPoint(c.K1, c.X_WC1, tb::Vec3::Zero(), &uv));
  CHECK(uv.x == Approx(319.5 + kF480 * 0.06 / (0.6 * std::sqrt(2.0))).margin(1e-6));
  CHECK(uv.y == Approx(239.5).margin(1e-6));
}

TEST_CASE("Calibration from the model: rectification of an already rectified pair", "[render]") {
  const tb::StereoCalibration c = CupCalibration();
  REQUIRE(c.rectified());
  CHECK(MaxAbsDiff(c.R1, cv::Mat::eye(3, 3, CV_64F)) < 1e-6);
  CHECK(MaxAbsDiff(c.R2, cv::Mat::eye(3, 3, CV_64F)) < 1e-6);
  cv::Mat P1_expected = cv::Mat::zeros(3, 4, CV_64F);
  c.K1.copyTo(P1_expected(cv::Rect(0, 0, 3, 3)));
  CHECK(MaxAbsDiff(c.P1, P1_expected) < 1e-6);
  CHECK(c.P2.at<double>(0, 3) == Approx(-0.12 * kF480).epsilon(1e-6));  // Tx * f
  // Q maps (u, v, disparity, 1) to 3D: Q(3,2) = -1/Tx = 1/0.12, Q(2,3) = f.
  CHECK(c.Q.at<double>(3, 2) == Approx(1.0 / 0.12).epsilon(1e-6));
  CHECK(c.Q.at<double>(2, 3) == Approx(kF480).epsilon(1e-6));
}

TEST_CASE("Calibration from the model: a toed-in pair gives R from the camera poses", "[render]") {
  const double yaw = 0.05;  // right camera turned 0.05 rad about its vertical axis
  TempMjcf mjcf(tb::testing::BallSceneXml(yaw));
  auto world = tb::SimWorld::Load(mjcf.path());
  const tb::StereoCalibration c =
      tb::StereoCalibrationFromModel(world->model(), world->data(), world->RequireId(mjOBJ_CAMERA, "stereo_left"),
                                     world->RequireId(mjOBJ_CAMERA, "stereo_right"), {640, 480}, world->path());
  // The rotation angle of R is the toe-in angle; its axis is the common vertical (the cameras' y).
  cv::Mat rvec;
  cv::Rodrigues(c.R, rvec);
  CHECK(cv::norm(rvec) == Approx(yaw).margin(1e-6));
  CHECK(std::abs(rvec.at<double>(1)) == Approx(yaw).margin(1e-6));
  // The baseline is unchanged in length.
  CHECK(cv::norm(c.T) == Approx(0.12).margin(1e-7));
}

TEST_CASE("Calibration from the model refuses moving cameras and bad ids", "[render]") {
  TempMjcf mjcf(tb::testing::BallSceneXml());
  auto world = tb::SimWorld::Load(mjcf.path());
  const int left = world->RequireId(mjOBJ_CAMERA, "stereo_left");
  const int moving = world->RequireId(mjOBJ_CAMERA, "moving_cam");
  REQUIRE_THROWS_WITH(
      tb::StereoCalibrationFromModel(world->model(), world->data(), left, moving, {640, 480}, world->path()),
      Catch::Contains(mjcf.path()) && Catch::Contains("moving_cam") && Catch::Contains("moving body"));
  REQUIRE_THROWS_WITH(
      tb::StereoCalibrationFromModel(world->model(), world->data(), left, 99, {640, 480}, world->path()),
      Catch::Contains("out of range"));
  // Unknown camera names fail in the camera's constructor, naming the file and the camera.
  tb::SimStereoCameraOptions o;
  o.right_camera = "no_such_camera";
  REQUIRE_THROWS_WITH(tb::SimStereoCamera(*world, o),
                      Catch::Contains(mjcf.path()) && Catch::Contains("no_such_camera"));
}

TEST_CASE("A render size above the off-screen buffer is refused with a clear error", "[render]") {
  auto world = tb::SimWorld::Load(ScenePath("cup.xml"));
  tb::SimStereoCameraOptions o;
  o.render.width = 1920;
  o.render.height = 1080;
  REQUIRE_THROWS_WITH(tb::SimStereoCamera(*world, o), Catch::Contains(world->path()) && Catch::Contains("1920x1080") &&
                                                          Catch::Contains("1280x960") && Catch::Contains("offwidth"));
  o.render.width = 1280;
  o.render.height = 961;  // one row too many
  REQUIRE_THROWS_WITH(tb::SimStereoCamera(*world, o), Catch::Contains("1280x961"));
  o.render.height = 0;
  REQUIRE_THROWS_WITH(tb::SimStereoCamera(*world, o), Catch::Contains("not positive"));
  o.render.height = 960;  // exactly the buffer: fine (no GL needed to construct)
  REQUIRE_NOTHROW(tb::SimStereoCamera(*world, o));
}

TEST_CASE("Stereo calibration round-trips through cv::FileStorage", "[render]") {
  tb::StereoCalibration c = CupCalibration();
  for (const char* ext : {".yaml", ".xml"}) {
    TempFile file(std::string("calib") + ext);
    tb::WriteStereoCalibration(file.path, c);
    const tb::StereoCalibration r = tb::ReadStereoCalibration(file.path);
    CHECK(r.image_size == c.image_size);
    // FileStorage writes doubles with 17 significant digits: the round trip is exact.
    for (auto [a, b] : {std::pair{&c.K1, &r.K1},
                        {&c.D1, &r.D1},
                        {&c.K2, &r.K2},
                        {&c.D2, &r.D2},
                        {&c.R, &r.R},
                        {&c.T, &r.T},
                        {&c.R1, &r.R1},
                        {&c.R2, &r.R2},
                        {&c.P1, &r.P1},
                        {&c.P2, &r.P2},
                        {&c.Q, &r.Q}}) {
      REQUIRE(a->size() == b->size());
      CHECK(MaxAbsDiff(*a, *b) == 0.0);
    }
    CHECK((r.X_WC1.matrix() - c.X_WC1.matrix()).cwiseAbs().maxCoeff() == 0.0);
  }
  // The YAML file has exactly the keys of a real rig's file (plus the X_WC1 extension).
  TempFile file("keys.yaml");
  tb::WriteStereoCalibration(file.path, c);
  cv::FileStorage fs(file.path, cv::FileStorage::READ);
  std::vector<std::string> keys = fs.root().keys();
  CHECK(keys == std::vector<std::string>{"image_width", "image_height", "K1", "D1", "K2", "D2", "R", "T", "R1", "R2",
                                         "P1", "P2", "Q", "X_WC1"});
}

TEST_CASE("A hand-written rig file without rectification reads", "[render]") {
  TempFile file("rig.yaml", CalibYaml());
  const tb::StereoCalibration c = tb::ReadStereoCalibration(file.path);
  CHECK(c.image_size == cv::Size(640, 480));
  CHECK(c.K1.at<double>(0, 0) == 500.0);
  CHECK(c.T.at<double>(0) == -0.12);
  CHECK_FALSE(c.rectified());
  CHECK(c.X_WC1.matrix().isIdentity());
}

TEST_CASE("Reading a calibration names the file and the bad key", "[render]") {
  SECTION("missing file") {
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration("/nonexistent/calib.yaml"),
                        Catch::Contains("/nonexistent/calib.yaml") && Catch::Contains("does not exist"));
  }
  SECTION("missing key") {
    TempFile file("missing.yaml", CalibYaml("K2"));
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path),
                        Catch::Contains(file.path) && Catch::Contains("'K2'") && Catch::Contains("missing"));
  }
  SECTION("ill-shaped matrix") {
    TempFile file(
        "shape.yaml",
        CalibYaml("K1", "!!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0. ]"));
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path), Catch::Contains(file.path) && Catch::Contains("'K1'") &&
                                                                  Catch::Contains("3x3") && Catch::Contains("2x3"));
  }
  SECTION("scalar where a matrix belongs") {
    TempFile file("scalar.yaml", CalibYaml("R", "1.0"));
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path), Catch::Contains(file.path) && Catch::Contains("'R'"));
  }
  SECTION("translation of the wrong length") {
    TempFile file("t.yaml",
                  CalibYaml("T", "!!opencv-matrix\n   rows: 2\n   cols: 1\n   dt: d\n   data: [ -0.12, 0. ]"));
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path), Catch::Contains("'T'") && Catch::Contains("3x1"));
  }
  SECTION("not a rotation") {
    TempFile file("rot.yaml", CalibYaml("R",
                                        "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 2., "
                                        "0., 0., 0., 1., 0., 0., 0., 1. ]"));
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path), Catch::Contains("'R'") && Catch::Contains("rotation"));
  }
  SECTION("negative image size") {
    TempFile file("size.yaml", CalibYaml("image_width", "-640"));
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path),
                        Catch::Contains("'image_width'") && Catch::Contains("positive"));
  }
  SECTION("only part of the rectification") {
    TempFile file("rect.yaml", CalibYaml("",
                                         "R1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ "
                                         "1., 0., 0., 0., 1., 0., 0., 0., 1. ]"));
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path), Catch::Contains(file.path) && Catch::Contains("R2") &&
                                                                  Catch::Contains("all present or all absent"));
  }
  SECTION("unparsable file") {
    TempFile file("garbage.yaml", "%YAML:1.0\n---\nK1: [ unclosed\n");
    REQUIRE_THROWS_WITH(tb::ReadStereoCalibration(file.path), Catch::Contains(file.path));
  }
}

TEST_CASE("Writing an incomplete calibration is refused", "[render]") {
  tb::StereoCalibration c = CupCalibration();
  c.P2.release();
  TempFile file("incomplete.yaml");
  REQUIRE_THROWS_WITH(tb::WriteStereoCalibration(file.path, c),
                      Catch::Contains(file.path) && Catch::Contains("all set or all empty"));
  REQUIRE_THROWS_WITH(tb::WriteStereoCalibration("/nonexistent/dir/c.yaml", CupCalibration()),
                      Catch::Contains("/nonexistent/dir/c.yaml"));
}
