// `perceive` (evaluation/perceive.h): the file driver reproduces the simulated camera's primitives
// exactly, the JSON has the documented fields, and bad input is a clear error with no output file.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "devices/drivers/stereo_calibration_io.h"
#include "evaluation/perceive.h"

#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// A fresh empty directory, removed with its contents on destruction.
class TempDir {
 public:
  TempDir() {
    static int n = 0;
    path_ = tb::testing::ScratchRoot() / ("tb_eval_" + std::to_string(n++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  size_t Count() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }

 private:
  fs::path path_;
};

void ExpectSamePrimitives(const std::vector<tb::Primitive2D>& a, const std::vector<tb::Primitive2D>& b) {
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    INFO("primitive " << i);
    CHECK(a[i].pos.x == b[i].pos.x);
    CHECK(a[i].pos.y == b[i].pos.y);
    CHECK(a[i].theta == b[i].theta);
    CHECK(a[i].phase == b[i].phase);
    CHECK(a[i].amplitude == b[i].amplitude);
    CHECK(a[i].is_line == b[i].is_line);
    CHECK(cv::norm(a[i].c_left - b[i].c_left) == 0.0);
    CHECK(cv::norm(a[i].c_right - b[i].c_right) == 0.0);
    CHECK(cv::norm(a[i].c_middle - b[i].c_middle) == 0.0);
  }
}

// A small synthetic rectified pair and a matching calibration (no GL needed): a few rectangles
// shifted by their disparity.
void WriteSyntheticInputs(const TempDir& dir, cv::Size size) {
  tb::StereoCalibration c;
  c.image_size = size;
  const double f = 80, cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
  c.K1 = (cv::Mat_<double>(3, 3) << f, 0, cx, 0, f, cy, 0, 0, 1);
  c.K2 = c.K1.clone();
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  c.R = cv::Mat::eye(3, 3, CV_64F);
  c.T = (cv::Mat_<double>(3, 1) << -0.1, 0, 0);
  tb::WriteStereoCalibration(dir / "calib.yaml", c);
  cv::Mat l(size, CV_8UC3, cv::Scalar(90, 110, 130)), r = l.clone();
  std::mt19937 rng(5);
  for (int k = 0; k < 6; ++k) {
    const int x = 10 + static_cast<int>(rng() % (size.width - 40)),
              y = 5 + static_cast<int>(rng() % (size.height - 25));
    const int d = 3 + static_cast<int>(rng() % 6);
    const cv::Scalar col(rng() % 255, rng() % 255, rng() % 255);
    cv::rectangle(l, cv::Rect(x, y, 18, 14), col, cv::FILLED);
    cv::rectangle(r, cv::Rect(x - d, y, 18, 14), col, cv::FILLED);
  }
  cv::imwrite(dir / "left.png", l);
  cv::imwrite(dir / "right.png", r);
}

tb::PerceiveOptions FileOptions(const TempDir& dir) {
  tb::PerceiveOptions o;
  o.left_image = dir / "left.png";
  o.right_image = dir / "right.png";
  o.calibration_file = dir / "calib.yaml";
  o.already_rectified = true;
  o.output = dir / "out/result.json";
  return o;
}

// The calibration file with one top-level key (and its block) removed.
void RemoveKey(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::stringstream out;
  std::string line;
  bool skipping = false;
  while (std::getline(in, line)) {
    const bool top = !line.empty() && line[0] != ' ';
    if (top) skipping = line.rfind(key + ":", 0) == 0;
    if (!skipping) out << line << "\n";
  }
  in.close();
  std::ofstream(path) << out.str();
}

void ExpectFailsWithNothingWritten(const tb::PerceiveOptions& o, const std::string& must_contain) {
  INFO("expected an error containing '" << must_contain << "'");
  CHECK_THROWS_AS(tb::Perceive(o), std::runtime_error);
  CHECK_THROWS_WITH(tb::Perceive(o), Catch::Contains(must_contain));
  CHECK_FALSE(fs::exists(o.output));
  CHECK_FALSE(fs::exists(fs::path(o.output).parent_path()));  // not even its directory
}

}  // namespace

TEST_CASE("perceive: the file driver replays a rendered pair to exactly the simulated camera's primitives",
          "[evaluation][gl]") {
  const TempDir dir;
  tb::PerceiveOptions sim;
  sim.scene = "cup_knife";
  sim.settle_time = 0.2;
  sim.layout_seed = 7;
  sim.overlays = false;
  sim.save_inputs = true;
  sim.output = dir / "sim.json";
  const tb::PerceiveResult a = tb::Perceive(sim);
  REQUIRE(a.perception.left.size() > 50);

  tb::PerceiveOptions file;
  file.left_image = dir / "sim_left.png";
  file.right_image = dir / "sim_right.png";
  file.calibration_file = dir / "sim_calib.yaml";
  file.already_rectified = true;
  file.overlays = false;
  file.output = dir / "file.json";
  const tb::PerceiveResult b = tb::Perceive(file);

  // PNG is lossless: the same pixels, hence the same primitives, bit for bit.
  CHECK(cv::norm(a.left, b.left, cv::NORM_INF) == 0.0);
  CHECK(cv::norm(a.right, b.right, cv::NORM_INF) == 0.0);
  ExpectSamePrimitives(a.perception.left, b.perception.left);
  ExpectSamePrimitives(a.perception.right, b.perception.right);
  CHECK(a.perception.matches.hypotheses.size() == b.perception.matches.hypotheses.size());
  CHECK(a.perception.matches.best == b.perception.matches.best);
  // The calibration goes through a YAML file (printed with 16 significant digits): 3D agrees to ≈ 1e-12.
  REQUIRE(a.perception.primitives.size() == b.perception.primitives.size());
  double worst = 0;
  for (size_t k = 0; k < a.perception.primitives.size(); ++k) {
    worst = std::max(worst, (a.perception.primitives[k].X - b.perception.primitives[k].X).norm());
  }
  CHECK(worst < 1e-9);
  CHECK(cv::norm(a.calibration.P2, b.calibration.P2, cv::NORM_INF) < 1e-9);
}

TEST_CASE("perceive: the JSON parses and has the documented fields, and the overlays are written", "[evaluation][gl]") {
  const TempDir dir;
  tb::PerceiveOptions o;
  o.scene = "box_cup_bottle";
  o.settle_time = 0.1;
  o.output = dir / "p.json";
  const tb::PerceiveResult r = tb::Perceive(o);
  std::ifstream f(o.output);
  const json doc = json::parse(f);
  CHECK(doc.at("schema") == "tb.perception/1");
  CHECK_FALSE(doc.at("code_version").get<std::string>().empty());
  CHECK(doc.at("input").at("kind") == "sim");
  CHECK(doc.at("input").at("scene").get<std::string>().find("box_cup_bottle.xml") != std::string::npos);
  CHECK(doc.at("input").at("layout_seed").is_null());
  const json& cal = doc.at("calibration");
  CHECK(cal.at("image_width") == 640);
  CHECK(cal.at("image_height") == 480);
  // models/common/cameras.xml: fovy 45° at 480 rows → f = 240 / tan(22.5°); baseline 0.12 m.
  CHECK(cal.at("fx").get<double>() == Approx(240.0 / std::tan(M_PI / 8)).epsilon(1e-9));
  CHECK(cal.at("baseline_m").get<double>() == Approx(0.12).epsilon(1e-9));
  CHECK(cal.at("P1").size() == 12u);
  CHECK(cal.at("X_WC1").size() == 16u);
  for (const char* k : {"extract_left", "extract_right", "match", "group", "external", "reconstruct", "smooth",
                        "front_end_total", "capture", "camera_setup"}) {
    INFO(k);
    CHECK(doc.at("timing_ms").at(k).get<double>() >= 0.0);
  }
  const json& counts = doc.at("counts");
  CHECK(counts.at("left") == doc.at("left").size());
  CHECK(counts.at("right") == doc.at("right").size());
  CHECK(counts.at("primitives3d") == doc.at("primitives3d").size());
  CHECK(counts.at("matched_left") == doc.at("matches").size());
  REQUIRE(doc.at("left").size() == r.perception.left.size());
  REQUIRE_FALSE(doc.at("left").empty());
  for (const char* k :
       {"index", "pos", "theta", "phase", "amplitude", "i1d_confidence", "origin_variance", "line_variance", "is_line",
        "c_left", "c_middle", "c_right", "flow", "rho", "group", "best_hypothesis"}) {
    INFO(k);
    CHECK(doc.at("left")[0].contains(k));
  }
  CHECK(doc.at("left")[0].at("pos")[0].get<double>() == r.perception.left[0].pos.x);
  REQUIRE_FALSE(doc.at("matches").empty());
  const json& m = doc.at("matches")[0];
  for (const char* k :
       {"index", "left", "right", "disparity", "right_point", "row_offset", "d_orientation", "d_phase", "d_colour",
        "d_flow", "distance", "internal_confidence", "external_confidence", "rejected", "candidates"}) {
    INFO(k);
    CHECK(m.contains(k));
  }
  // The chosen match of a left primitive is the one its best_hypothesis names.
  const int li = m.at("left");
  CHECK(doc.at("left")[li].at("best_hypothesis") == m.at("index"));
  REQUIRE_FALSE(doc.at("primitives3d").empty());
  // X_W = X_WC1 · X_C1, with X_WC1 as printed in the calibration (row-major 4x4).
  const json& X = cal.at("X_WC1");
  for (const json& p : doc.at("primitives3d")) {
    Eigen::Vector3d xc(p.at("X_C1")[0], p.at("X_C1")[1], p.at("X_C1")[2]);
    for (size_t i = 0; i < 3; ++i) {
      const double xw = X[4 * i].get<double>() * xc.x() + X[4 * i + 1].get<double>() * xc.y() +
                        X[4 * i + 2].get<double>() * xc.z() + X[4 * i + 3].get<double>();
      CHECK(p.at("X_W")[i].get<double>() == Approx(xw).margin(1e-12));
    }
    CHECK(Eigen::Vector3d(p.at("t_C1")[0], p.at("t_C1")[1], p.at("t_C1")[2]).norm() == Approx(1.0));
  }
  for (const char* k : {"X_C1",
                        "t_C1",
                        "gamma_C1",
                        "X_W",
                        "t_W",
                        "gamma_W",
                        "phase",
                        "is_line",
                        "c_left",
                        "c_middle",
                        "c_right",
                        "left",
                        "right",
                        "hypothesis",
                        "left_pos",
                        "right_pos",
                        "confidence",
                        "external_confidence",
                        "conditioning",
                        "relative_conditioning",
                        "depth_reliable",
                        "orientation_source",
                        "group"}) {
    INFO(k);
    CHECK(doc.at("primitives3d")[0].contains(k));
  }
  for (const char* suffix : {"_orientation.png", "_colour.png", "_groups.png", "_reprojection.png"}) {
    const cv::Mat img = cv::imread(dir / (std::string("p") + suffix));
    INFO(suffix);
    CHECK(img.size() == cv::Size(1280, 960));  // OverlayStyle.scale 2
  }
  CHECK_FALSE(cv::imread(dir / "p_topdown.png").empty());
  CHECK(r.written.size() == 6u);
}

TEST_CASE("perceive: bad input is a clear error and writes nothing", "[evaluation]") {
  const TempDir dir;
  WriteSyntheticInputs(dir, {96, 64});
  {  // The good case works (so the failures below are the inputs' fault).
    const tb::PerceiveOptions o = FileOptions(dir);
    const tb::PerceiveResult r = tb::Perceive(o);
    CHECK(fs::exists(o.output));
    CHECK(r.perception.left.size() > 10);
    fs::remove_all(fs::path(o.output).parent_path());
  }
  SECTION("no input, or two inputs") {
    tb::PerceiveOptions o = FileOptions(dir);
    o.left_image = o.right_image = o.calibration_file = "";
    ExpectFailsWithNothingWritten(o, "no input");
    o = FileOptions(dir);
    o.scene = "cup";
    ExpectFailsWithNothingWritten(o, "not both");
    o = FileOptions(dir);
    o.right_image = "";
    ExpectFailsWithNothingWritten(o, "right image");
  }
  SECTION("missing image file") {
    tb::PerceiveOptions o = FileOptions(dir);
    o.left_image = dir / "nope.png";
    ExpectFailsWithNothingWritten(o, dir / "nope.png");
  }
  SECTION("unreadable image") {
    std::ofstream(dir / "junk.png") << "this is not a PNG";
    tb::PerceiveOptions o = FileOptions(dir);
    o.right_image = dir / "junk.png";
    ExpectFailsWithNothingWritten(o, dir / "junk.png");
  }
  SECTION("images of a different size than each other and the calibration") {
    cv::imwrite(dir / "small.png", cv::Mat(32, 48, CV_8UC3, cv::Scalar(1, 2, 3)));
    tb::PerceiveOptions o = FileOptions(dir);
    o.right_image = dir / "small.png";
    ExpectFailsWithNothingWritten(o, dir / "small.png");
  }
  SECTION("calibration with a missing field") {
    fs::copy_file(dir / "calib.yaml", dir / "calib_no_k2.yaml");
    RemoveKey(dir / "calib_no_k2.yaml", "K2");
    tb::PerceiveOptions o = FileOptions(dir);
    o.calibration_file = dir / "calib_no_k2.yaml";
    ExpectFailsWithNothingWritten(o, "K2");
    CHECK_THROWS_WITH(tb::Perceive(o), Catch::Contains("calib_no_k2.yaml"));
  }
  SECTION("missing calibration file") {
    tb::PerceiveOptions o = FileOptions(dir);
    o.calibration_file = dir / "none.yaml";
    ExpectFailsWithNothingWritten(o, dir / "none.yaml");
  }
  SECTION("unknown scene") {
    tb::PerceiveOptions o;
    o.scene = dir / "no_such_scene.xml";
    o.output = dir / "out/x.json";
    ExpectFailsWithNothingWritten(o, "no_such_scene");
  }
  SECTION("bad front-end parameters name the field") {
    tb::PerceiveOptions o = FileOptions(dir);
    o.params.matching.max_disparity = -5;
    ExpectFailsWithNothingWritten(o, "max_disparity");
  }
}
