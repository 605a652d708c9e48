// Stereo calibration on OpenCV's real chessboard pairs (opencv-doc), and the calibration file round trip.
#include <catch2/catch.hpp>

#include "tests/test_scratch.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "devices/drivers/file_stereo_camera.h"
#include "devices/drivers/stereo_calibrate.h"
#include "devices/drivers/stereo_calibration_io.h"

namespace fs = std::filesystem;

namespace {

const char* kData = "/usr/share/doc/opencv-doc/examples/data";

std::vector<std::pair<std::string, std::string>> SamplePairs() {
  INFO("the real chessboard pairs come with the Debian package opencv-doc (scripts/setup.sh installs it)");
  REQUIRE(fs::exists(fs::path(kData) / "left01.jpg"));
  // left*.jpg also matches left.jpg, a scene pair without a board: calibration must skip it.
  return tb::PairImageFiles(std::string(kData) + "/left*.jpg", std::string(kData) + "/right*.jpg");
}

fs::path Scratch(const std::string& name) {
  fs::path d = tb::testing::ScratchRoot() / "drivers" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("stereo calibration of OpenCV's real chessboard pairs rectifies them", "[drivers][slow]") {
  const auto pairs = SamplePairs();
  REQUIRE(pairs.size() == 14);
  tb::ChessboardSpec board;
  board.inner_corners = {9, 6};
  board.square = 0.025;  // the sample board's scale is unknown; 25 mm fixes the unit of T
  const tb::StereoCalibrationResult r = tb::CalibrateStereo(pairs, board);
  CHECK(r.pairs_used >= 10);
  REQUIRE_FALSE(r.rejected.empty());
  CHECK_THAT(r.rejected.front(), Catch::Contains("left.jpg"));
  CHECK(r.rms < 1.0);  // px; OpenCV's stereo_calib sample reports about 0.4-0.5 px on this set
  const tb::StereoCalibration& c = r.calibration;
  CHECK(c.image_size == cv::Size(640, 480));
  // Cameras side by side: the baseline lies along x, camera 1 to the left of camera 2 (T.x < 0).
  CHECK(c.T.at<double>(0) < 0);
  CHECK(std::abs(c.T.at<double>(0)) > 5 * std::abs(c.T.at<double>(1)));
  REQUIRE(c.rectified());

  // Independent check: after rectification, each corner lies on the same row in both images.
  double worst = 0, sum = 0;
  int n = 0;
  std::vector<double> errors;
  for (const auto& [lp, rp] : pairs) {
    cv::Mat img[2] = {cv::imread(lp, cv::IMREAD_GRAYSCALE), cv::imread(rp, cv::IMREAD_GRAYSCALE)};
    std::vector<cv::Point2f> pts[2];
    if (!cv::findChessboardCorners(img[0], board.inner_corners, pts[0]) ||
        !cv::findChessboardCorners(img[1], board.inner_corners, pts[1])) {
      continue;
    }
    for (int k = 0; k < 2; ++k) {
      cv::cornerSubPix(img[k], pts[k], cv::Size(11, 11), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-3));
    }
    std::vector<cv::Point2f> rect[2];
    cv::undistortPoints(pts[0], rect[0], c.K1, c.D1, c.R1, c.P1);
    cv::undistortPoints(pts[1], rect[1], c.K2, c.D2, c.R2, c.P2);
    for (size_t i = 0; i < rect[0].size(); ++i) {
      const double dy = std::abs(rect[0][i].y - rect[1][i].y);
      worst = std::max(worst, dy);
      errors.push_back(dy);
      sum += dy;
      ++n;
    }
  }
  REQUIRE(n > 500);
  std::sort(errors.begin(), errors.end());
  const double p99 = errors[errors.size() * 99 / 100];
  INFO("rms " << r.rms << " mean " << sum / n << " p99 " << p99 << " worst " << worst);
  CHECK(sum / n < 0.3);  // px, mean row (epipolar) error after rectification
  // The 99th percentile, not the maximum: a corner or two on a board seen at a grazing angle is
  // located several pixels off by findChessboardCorners itself.
  CHECK(p99 < 1.0);
}

TEST_CASE("a calibration survives a write/read round trip and the file driver rectifies with it", "[drivers]") {
  tb::StereoCalibration c;
  c.image_size = {640, 480};
  c.K1 = (cv::Mat_<double>(3, 3) << 600, 0, 320, 0, 600, 240, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 610, 0, 315, 0, 610, 245, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.1, 0.01, 0, 0, 0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.12, 0.02, 0, 0, 0);
  c.R = cv::Mat::eye(3, 3, CV_64F);
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -0.12, 0.001, 0.002);
  const fs::path dir = Scratch("roundtrip");
  const std::string file = (dir / "calib.yaml").string();
  tb::WriteStereoCalibration(file, c);
  const tb::StereoCalibration back = tb::ReadStereoCalibration(file);
  CHECK(back.image_size == c.image_size);
  CHECK(cv::norm(back.K1, c.K1) < 1e-12);
  CHECK(cv::norm(back.D2, c.D2) < 1e-12);
  CHECK(cv::norm(back.R, c.R) < 1e-12);
  CHECK(cv::norm(back.T, c.T) < 1e-12);
  CHECK_FALSE(back.rectified());

  // The driver computes the rectification the file lacks, and serves images of the calibrated size.
  const cv::Mat img(480, 640, CV_8UC3, cv::Scalar(40, 90, 200));
  cv::imwrite((dir / "l.png").string(), img);
  cv::imwrite((dir / "r.png").string(), img);
  tb::FileStereoCamera cam({file, {{(dir / "l.png").string(), (dir / "r.png").string()}}, false, false, 0.1});
  REQUIRE(cam.Configure().ok());
  REQUIRE(cam.Activate().ok());
  CHECK(cam.calibration().rectified());
  const tb::Result<tb::StereoFrame> f = cam.Capture();
  REQUIRE(f.ok());
  CHECK(f.value.left.size() == cv::Size(640, 480));
  CHECK(cam.Capture().status.code() == tb::StatusCode::kUnavailable);  // one pair only, no loop
}

TEST_CASE("the file driver rejects missing, unreadable and mismatched inputs with the file named", "[drivers]") {
  const fs::path dir = Scratch("bad");
  tb::StereoCalibration c;
  c.image_size = {64, 48};
  c.K1 = c.K2 = (cv::Mat_<double>(3, 3) << 60, 0, 32, 0, 60, 24, 0, 0, 1);
  c.D1 = c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  c.R = cv::Mat::eye(3, 3, CV_64F);
  c.T = (cv::Mat_<double>(3, 1) << -0.1, 0, 0);
  const std::string calib = (dir / "calib.yaml").string();
  tb::WriteStereoCalibration(calib, c);
  const std::string good = (dir / "good.png").string(), big = (dir / "big.png").string(),
                    junk = (dir / "junk.png").string();
  cv::imwrite(good, cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(128)));
  cv::imwrite(big, cv::Mat(96, 128, CV_8UC3, cv::Scalar::all(128)));
  std::ofstream(junk) << "not an image";

  SECTION("missing image") {
    tb::FileStereoCamera cam({calib, {{good, (dir / "nope.png").string()}}});
    const tb::Status s = cam.Configure();
    CHECK(s.code() == tb::StatusCode::kInvalidArgument);
    CHECK_THAT(s.message(), Catch::Contains("nope.png"));
  }
  SECTION("missing calibration key") {
    const std::string partial = (dir / "partial.yaml").string();
    std::ofstream(partial) << "%YAML:1.0\n---\nimage_width: 64\nimage_height: 48\n";
    tb::FileStereoCamera cam({partial, {{good, good}}});
    const tb::Status s = cam.Configure();
    CHECK(s.code() == tb::StatusCode::kInvalidArgument);
    CHECK_THAT(s.message(), Catch::Contains("partial.yaml") && Catch::Contains("K1"));
  }
  SECTION("unreadable image") {
    tb::FileStereoCamera cam({calib, {{good, junk}}});
    REQUIRE(cam.Configure().ok());
    REQUIRE(cam.Activate().ok());
    const tb::Result<tb::StereoFrame> f = cam.Capture();
    CHECK(f.status.code() == tb::StatusCode::kFault);
    CHECK_THAT(f.status.message(), Catch::Contains("junk.png"));
    CHECK(f.value.left.empty());
  }
  SECTION("image size differs from the calibration") {
    tb::FileStereoCamera cam({calib, {{good, big}}});
    REQUIRE(cam.Configure().ok());
    REQUIRE(cam.Activate().ok());
    const tb::Result<tb::StereoFrame> f = cam.Capture();
    CHECK(f.status.code() == tb::StatusCode::kFault);
    CHECK_THAT(f.status.message(), Catch::Contains("big.png") && Catch::Contains("128x96"));
  }
  SECTION("pairing directories of different lengths") {
    fs::create_directories(dir / "L");
    fs::create_directories(dir / "R");
    cv::imwrite((dir / "L" / "a.png").string(), cv::Mat(4, 4, CV_8UC3));
    cv::imwrite((dir / "L" / "b.png").string(), cv::Mat(4, 4, CV_8UC3));
    cv::imwrite((dir / "R" / "a.png").string(), cv::Mat(4, 4, CV_8UC3));
    CHECK_THROWS_WITH(tb::PairImageFiles((dir / "L").string(), (dir / "R").string()),
                      Catch::Contains("2 left but 1 right"));
  }
}

// Fuzz regression (fuzz/regressions/calibration/): a damaged matrix header made OpenCV allocate and
// zero a matrix of the declared size before noticing the data was short; the run took > 10 s and
// gigabytes. The header is now checked first, and the error names the file and the key. (That file,
// `cols: %`, is not valid YAML either, and the YAML pre-check refuses it first, naming its line.)
TEST_CASE("a calibration matrix whose header declares a huge or inconsistent size is refused up front", "[drivers]") {
  const std::string found = std::string(TB_SOURCE_DIR) + "/fuzz/regressions/calibration/huge_matrix_header.yaml";
  REQUIRE(fs::exists(found));
  CHECK_THROWS_WITH(tb::ReadStereoCalibration(found),
                    Catch::Contains("huge_matrix_header.yaml:22") && Catch::Contains("not valid YAML"));

  const fs::path dir = Scratch("header");
  const auto with_d1 = [&](const std::string& name, const std::string& d1) {
    std::string f = (dir / name).string();
    std::ofstream(f)
        << "%YAML:1.0\n---\nimage_width: 8\nimage_height: 8\n"
        << "K1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 8, 0, 4, 0, 8, 4, 0, 0, 1 ]\n"
        << "D1: !!opencv-matrix\n"
        << d1;
    return f;
  };
  const std::string huge = with_d1("huge.yaml", "   rows: 100000\n   cols: 100000\n   dt: d\n   data: [ 0 ]\n");
  CHECK_THROWS_WITH(tb::ReadStereoCalibration(huge), Catch::Contains("huge.yaml") && Catch::Contains("key 'D1'") &&
                                                         Catch::Contains("declares a 100000x100000 matrix"));
  const std::string shortdata = with_d1("short.yaml", "   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0, 0, 0, 0 ]\n");
  CHECK_THROWS_WITH(tb::ReadStereoCalibration(shortdata),
                    Catch::Contains("short.yaml") && Catch::Contains("'data' holds 4 values"));
  const std::string textcols =
      with_d1("text.yaml", "   rows: 1\n   cols: five\n   dt: d\n   data: [ 0, 0, 0, 0, 0 ]\n");
  CHECK_THROWS_WITH(tb::ReadStereoCalibration(textcols),
                    Catch::Contains("text.yaml") && Catch::Contains("must be integers"));
}

// Fuzz regression: bytes on which OpenCV's parser throws std::length_error (not a cv::Exception).
TEST_CASE("a calibration file OpenCV's parser chokes on gives a named error, not a bare exception", "[drivers]") {
  const std::string found = std::string(TB_SOURCE_DIR) + "/fuzz/regressions/calibration/opencv_length_error.yaml";
  REQUIRE(fs::exists(found));
  try {
    tb::ReadStereoCalibration(found);
    FAIL("the file was accepted");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::StartsWith(found) && Catch::Contains("cannot parse the stereo calibration"));
  }
}

// Fuzz regressions: OpenCV 4.6's YAML parser never returns on these. A YAML calibration is therefore
// read with yaml-cpp only; these must give a named error, promptly.
TEST_CASE("a YAML calibration that OpenCV's parser loops on gives a named error", "[drivers]") {
  for (const char* name :
       {"opencv_yaml_parser_loop.yaml", "opencv_yaml_parser_loop_min.yaml", "opencv_yaml_parser_loop_not_yaml.yaml"}) {
    const std::string found = std::string(TB_SOURCE_DIR) + "/fuzz/regressions/calibration/" + name;
    REQUIRE(fs::exists(found));
    CHECK_THROWS_WITH(tb::ReadStereoCalibration(found),
                      Catch::StartsWith(found) && Catch::Contains("stereo calibration"));
  }
}

// The yaml-cpp reader against OpenCV's own: on well-formed files (which OpenCV parses safely) both
// give the same values bit for bit, for every element type OpenCV writes, with its saturating
// conversion into the declared type.
TEST_CASE("the YAML calibration reader agrees with cv::FileStorage on well-formed files", "[drivers]") {
  const fs::path dir = Scratch("yaml_vs_opencv");
  cv::RNG rng(12345);
  tb::StereoCalibration c;
  c.image_size = {641, 555};
  c.K1 = (cv::Mat_<double>(3, 3) << 1870.123456789012, 0.0, 320.5, 0.0, 1869.9876543210987, 277.25, 0.0, 0.0, 1.0);
  c.K2 = c.K1.clone();
  c.K2.at<double>(0, 2) = 1e-300;  // tiny, huge and negative exponents survive
  c.D1 = cv::Mat(1, 14, CV_64F);
  rng.fill(c.D1, cv::RNG::UNIFORM, -1e3, 1e3);
  c.D1.at<double>(0, 3) = -0.0;
  c.D1.at<double>(0, 4) = 4.9406564584124654e-324;
  c.D2 = cv::Mat(1, 5, CV_64F);
  rng.fill(c.D2, cv::RNG::NORMAL, 0.0, 1e-7);
  cv::Rodrigues(cv::Vec3d(0.01, -0.2, 0.03), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -0.16, 1e-17, 123456.789);
  const std::string yaml = (dir / "c.yaml").string();
  tb::WriteStereoCalibration(yaml, c);
  const tb::StereoCalibration ours = tb::ReadStereoCalibration(yaml);
  cv::FileStorage reference(yaml, cv::FileStorage::READ);
  REQUIRE(reference.isOpened());
  CHECK(ours.image_size.width == static_cast<int>(reference["image_width"]));
  CHECK(ours.image_size.height == static_cast<int>(reference["image_height"]));
  for (auto [key, m] : {std::pair{"K1", &ours.K1},
                        {"D1", &ours.D1},
                        {"K2", &ours.K2},
                        {"D2", &ours.D2},
                        {"R", &ours.R},
                        {"T", &ours.T}}) {
    INFO(key);
    cv::Mat ref;
    reference[key] >> ref;
    ref = ref.reshape(1, m->rows);
    REQUIRE(ref.size() == m->size());
    CHECK(std::memcmp(ref.ptr<double>(), m->ptr<double>(), m->total() * sizeof(double)) == 0);  // bit for bit
  }

  // Other element types, as OpenCV stores them: read into the declared type (rounding, saturating).
  for (const char* dt : {"f", "i", "s", "w", "u", "c"}) {
    INFO(dt);
    const std::string f = (dir / (std::string("d1_") + dt + ".yaml")).string();
    std::ofstream(f)
        << "%YAML:1.0\n---\nimage_width: 8\nimage_height: 8\n"
        << "K1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 8, 0, 4, 0, 8, 4, 0, 0, 1 ]\n"
        << "D1: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: " << dt
        << "\n   data: [ 1.6, -2.5, 300.7, 0.1234567890123, -70000 ]\n"
        << "K2: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 8, 0, 4, 0, 8, 4, 0, 0, 1 ]\n"
        << "D2: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n   data: [ 0, 0, 0, 0 ]\n"
        << "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1, 0, 0, 0, 1, 0, 0, 0, 1 ]\n"
        << "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.1, 0, 0 ]\n";
    const tb::StereoCalibration typed = tb::ReadStereoCalibration(f);
    cv::FileStorage ref_fs(f, cv::FileStorage::READ);
    cv::Mat ref;
    ref_fs["D1"] >> ref;
    ref.convertTo(ref, CV_64F);
    REQUIRE(ref.total() == typed.D1.total());
    for (int i = 0; i < 5; ++i) CHECK(typed.D1.at<double>(0, i) == ref.at<double>(0, i));
  }
}
