// The cv::VideoCapture stereo camera (devices/drivers/video_stereo_camera.h), on video files that
// cv::VideoWriter wrote (FFV1, lossless) from frames the simulated stereo camera rendered:
//   - two files at different frame rates (left 10 fps; right 20 fps, whose odd frames are
//     decoys): the driver pairs by timestamp, and every pair is the rendered pair, pixel for pixel;
//   - one side-by-side file: the halves are the rendered views;
//   - the calibration is the file's; a frame size that does not match it fails Configure() naming
//     the source; a missing source is named; the end of a stream is kUnavailable.
// About 2 s (one GL context, three 3-frame videos).
#include <catch2/catch.hpp>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "devices/drivers/stereo_calibration_io.h"
#include "devices/drivers/video_stereo_camera.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path Dir() {
  fs::path d = tb::testing::ScratchRoot() / "video_camera";
  fs::create_directories(d);
  return d;
}

bool Same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

cv::VideoWriter Writer(const fs::path& path, double fps, cv::Size size) {
  cv::VideoWriter w(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), fps, size, true);
  INFO("OpenCV must write FFV1 through FFmpeg (Debian libopencv-dev does)");
  REQUIRE(w.isOpened());
  return w;
}

}  // namespace

TEST_CASE("the VideoCapture stereo camera replays rendered frames from video files", "[drivers][video][gl]") {
  const fs::path dir = Dir();
  std::unique_ptr<tb::SimWorld> world = tb::SimWorld::Load(std::string(TB_SOURCE_DIR) + "/models/scenes/cup.xml");
  tb::SimStereoCamera cam(*world);
  REQUIRE(cam.Configure().ok());
  REQUIRE(cam.Activate().ok());
  tb::Result<tb::StereoFrame> shot = cam.Capture();
  REQUIRE(shot.ok());
  const std::string calib = (dir / "calib.yaml").string();
  tb::WriteStereoCalibration(calib, cam.calibration());
  const cv::Size size = shot.value.left.size();

  // Three rendered pairs, told apart by a frame number drawn on them.
  std::vector<std::pair<cv::Mat, cv::Mat>> rendered;
  for (int k = 0; k < 3; ++k) {
    cv::Mat l = shot.value.left.clone(), r = shot.value.right.clone();
    for (cv::Mat* m : {&l, &r})
      cv::putText(*m, std::to_string(k), {40, 80}, cv::FONT_HERSHEY_SIMPLEX, 2.0, {0, 0, 255}, 3);
    rendered.emplace_back(l, r);
  }
  {
    cv::VideoWriter wl = Writer(dir / "left.avi", 10.0, size);
    cv::VideoWriter wr = Writer(dir / "right.avi", 20.0, size);
    cv::VideoWriter ws = Writer(dir / "sbs.avi", 10.0, cv::Size(2 * size.width, size.height));
    const cv::Mat decoy(size, CV_8UC3, cv::Scalar(255, 0, 255));
    for (const auto& [l, r] : rendered) {
      wl.write(l);
      wr.write(r);
      wr.write(decoy);  // 0.05 s later: not the partner of any left frame
      cv::Mat both;
      cv::hconcat(l, r, both);
      ws.write(both);
    }
  }

  SECTION("two files at different rates pair by timestamp") {
    tb::VideoStereoCameraConfig c;
    c.calibration_file = calib;
    c.left = (dir / "left.avi").string();
    c.right = (dir / "right.avi").string();
    c.already_rectified = true;
    tb::VideoStereoCamera v(c);
    const tb::Status s = v.Configure();
    INFO(s.ToString());
    REQUIRE(s.ok());
    REQUIRE(v.Activate().ok());
    CHECK(v.calibration().P1.at<double>(0, 0) == cam.calibration().P1.at<double>(0, 0));
    for (int k = 0; k < 3; ++k) {
      tb::Result<tb::StereoFrame> f = v.Capture();
      INFO("pair " << k << ": " << f.status.ToString());
      REQUIRE(f.ok());
      CHECK(f.value.stamp_left == Approx(0.1 * k).margin(1e-6));
      CHECK(std::abs(f.value.stamp_left - f.value.stamp_right) <= c.pair_tolerance);
      CHECK(Same(f.value.left, rendered[static_cast<size_t>(k)].first));
      CHECK(Same(f.value.right, rendered[static_cast<size_t>(k)].second));
    }
    CHECK(v.Capture().status.code() == tb::StatusCode::kUnavailable);
  }
  SECTION("one side-by-side file splits into the two views") {
    tb::VideoStereoCameraConfig c;
    c.calibration_file = calib;
    c.side_by_side = (dir / "sbs.avi").string();
    c.already_rectified = true;
    tb::VideoStereoCamera v(c);
    REQUIRE(v.Configure().ok());
    REQUIRE(v.Activate().ok());
    for (int k = 0; k < 3; ++k) {
      tb::Result<tb::StereoFrame> f = v.Capture();
      REQUIRE(f.ok());
      CHECK(Same(f.value.left, rendered[static_cast<size_t>(k)].first));
      CHECK(Same(f.value.right, rendered[static_cast<size_t>(k)].second));
    }
  }
  SECTION("a frame size the calibration does not have, or a missing file, fails configure naming it") {
    tb::VideoStereoCameraConfig c;
    c.calibration_file = calib;
    c.left = (dir / "sbs.avi").string();  // twice as wide
    c.right = (dir / "right.avi").string();
    tb::VideoStereoCamera v(c);
    tb::Status s = v.Configure();
    CHECK(s.code() == tb::StatusCode::kInvalidArgument);
    CHECK_THAT(s.message(), Contains("sbs.avi"));
    c.left = (dir / "nothing.avi").string();
    tb::VideoStereoCamera w(c);
    s = w.Configure();
    CHECK(s.code() == tb::StatusCode::kInvalidArgument);
    CHECK_THAT(s.message(), Contains("nothing.avi"));
  }
}
