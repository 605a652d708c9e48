// The real-pair scoring (evaluation/real_pair_report.h) on the Middlebury "Aloe" pair that Debian's
// opencv-doc ships, against its ground-truth disparity image, and its bad-input errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "evaluation/real_pair_report.h"
#include "evaluation/real_pair_scales.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;

namespace {

const std::string kData = "/usr/share/doc/opencv-doc/examples/data";
const std::string kCalib = std::string(TB_SOURCE_DIR) + "/tests/data/real/aloe_half_calib.yaml";

tb::RealPairOptions AloeOptions() {
  tb::RealPairOptions o;
  o.left_image = kData + "/aloeL.jpg";
  o.right_image = kData + "/aloeR.jpg";
  o.gt_disparity = kData + "/aloeGT.png";
  o.calibration_file = kCalib;
  o.downscale = 2;
  o.gt_scale = 2;
  o.runs = 1;
  return o;
}

bool HaveAloe() {
  return fs::exists(kData + "/aloeL.jpg") && fs::exists(kData + "/aloeR.jpg") && fs::exists(kData + "/aloeGT.png");
}

fs::path Fresh(const std::string& name) {
  fs::path d = tb::testing::ScratchRoot() / ("real_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void ExpectThrowsNaming(const tb::RealPairOptions& o, const std::string& file) {
  const fs::path out = o.out_dir;
  try {
    tb::RunRealPairReport(o);
    FAIL("expected an error naming " << file);
  } catch (const std::runtime_error& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find(file) != std::string::npos);
  }
  CHECK_FALSE(fs::exists(out / "real.csv"));
  CHECK_FALSE(fs::exists(out / "real_primitives.csv"));
  CHECK_FALSE(fs::exists(out / "report.md"));
}

}  // namespace

TEST_CASE("real pair: the opencv-doc Aloe pair scored against its ground-truth disparity", "[real]") {
  INFO("the Aloe pair comes with the Debian package opencv-doc (scripts/setup.sh installs it)");
  REQUIRE(HaveAloe());
  const tb::RealPairResult r = tb::ScoreRealPair(AloeOptions());
  CHECK(r.width == 641);
  CHECK(r.height == 555);
  const tb::RealMethodScore* ours = r.Find("ours", "all");
  const tb::RealMethodScore* sgbm = r.Find("sgbm", "all");
  const tb::RealMethodScore* bm = r.Find("bm", "all");
  REQUIRE(ours);
  REQUIRE(sgbm);
  REQUIRE(bm);
  // The same pixels for every method.
  CHECK(sgbm->scored == ours->scored);
  CHECK(bm->scored == ours->scored);
  CHECK(ours->invalid == 0);
  // The ground truth is read at the right scale: SGBM, an independent method, agrees with it to a
  // fraction of a pixel at most of these pixels (a wrong scale or offset would give errors of many px).
  CHECK(sgbm->median_abs < 0.5);
  CHECK(sgbm->over_1px < 0.2);
  INFO("ours: matched " << ours->matched << "/" << ours->left_primitives << ", median " << ours->median_abs
                        << " px, >1 px " << ours->over_1px << ", >2 px " << ours->over_2px << "; SGBM >1 px "
                        << sgbm->over_1px);
  // Bounds the current front end reaches on this pair (README figures: 80.5 % matched, median
  // 0.252 px, 22.8 % > 1 px, 20.8 % > 2 px, 18.7 % > 1 px at SGBM's valid pixels), with some margin.
  CHECK(ours->scored > 0.7 * ours->left_primitives);
  CHECK(static_cast<double>(ours->matched) / ours->left_primitives >= 0.79);
  CHECK(ours->median_abs < 0.3);
  CHECK(ours->over_1px < 0.25);
  CHECK(ours->over_2px < 0.23);
  CHECK(r.ours_over_1px_sgbm_valid < 0.21);
  const tb::RealMethodScore* nonh = r.Find("ours", "non-horizontal");
  REQUIRE(nonh);
  CHECK(nonh->over_1px <= ours->over_1px + 0.02);

  // The per-primitive rows (real_primitives.csv) recount the aggregate figures another way.
  REQUIRE(r.rows.size() == r.left);
  int matched = 0, scored = 0, over1 = 0, sgbm_invalid = 0;
  for (const tb::RealPrimitiveRow& p : r.rows) {
    if (std::isnan(p.ours)) continue;
    ++matched;
    if (!(p.gt > 0)) continue;
    ++scored;
    const bool off = std::abs(p.ours - p.gt) > 1.0;
    over1 += off;
    sgbm_invalid += std::isnan(p.sgbm);
    // A primitive within 1 px has a right candidate (the chosen one, at least); a wrong one's right
    // candidate, if any, was not ranked first or was not chosen.
    if (!off) CHECK(p.correct_rank >= 0);
    CHECK(p.candidates >= 1);
  }
  CHECK(matched == ours->matched);
  CHECK(scored == ours->scored);
  CHECK(sgbm_invalid == sgbm->invalid);
  CHECK(over1 == r.wrong);
  CHECK_THAT(static_cast<double>(over1) / scored, Catch::Matchers::WithinAbs(ours->over_1px, 1e-9));
  CHECK(r.wrong == r.wrong_no_correct_candidate + r.wrong_correct_not_chosen);
  CHECK(r.scored_sgbm_valid == sgbm->scored - sgbm->invalid);  // the pixels of SGBM's own figure
  INFO("wrong " << r.wrong << ": no correct candidate " << r.wrong_no_correct_candidate << ", correct not chosen "
                << r.wrong_correct_not_chosen);
  CHECK(r.wrong_no_correct_candidate > 0);  // the known state of this pair (docs/primitives_stereo.md)

  // The error analysis recounts the same primitives: the cascade assigns every one more than 1 px
  // off to exactly one class; the two candidate classes split the scored ones; the rows' ground-truth
  // neighbourhoods give the discontinuity class.
  REQUIRE(r.error_classes.size() == 6);
  REQUIRE(r.error_cascade.size() == 6);
  int cascade = 0;
  for (const tb::RealErrorClass& c : r.error_cascade) cascade += c.over_1px;
  CHECK(cascade == r.wrong);
  CHECK(r.error_classes[3].scored + r.error_classes[4].scored == scored);
  CHECK(r.error_classes[3].over_1px == r.wrong_no_correct_candidate);
  CHECK(r.error_classes[2].scored == sgbm->invalid);
  CHECK(r.error_classes[2].sgbm_valid == 0);
  int disc = 0, disc_wrong = 0;
  for (const tb::RealPrimitiveRow& p : r.rows) {
    if (std::isnan(p.ours) || !(p.gt > 0)) continue;
    if (p.gt_spread > 2.0 || p.gt_unknown_near) {
      ++disc;
      disc_wrong += std::abs(p.ours - p.gt) > 1.0;
    }
  }
  CHECK(disc == r.error_classes[1].scored);
  CHECK(disc_wrong == r.error_classes[1].over_1px);
  // Where this pair's errors are (docs/primitives_stereo.md §Real pair: error analysis): most of them
  // at ground-truth discontinuities, and away from them, from near-horizontal contours and from
  // SGBM's invalid pixels, ours is within 1 px at >= 93 % of the primitives.
  CHECK(r.error_classes[1].over_1px > r.wrong / 2);
  const tb::RealErrorClass& clean = r.error_classes[5];
  REQUIRE(clean.scored > 1000);
  CHECK(clean.over_1px < 0.07 * clean.scored);
}

TEST_CASE("real pair: report files, and bad input names the file and writes nothing", "[real]") {
  REQUIRE(HaveAloe());
  const fs::path dir = Fresh("files");
  {
    tb::RealPairOptions o = AloeOptions();
    o.out_dir = (dir / "good").string();
    REQUIRE(tb::RunRealPairReport(o) == 0);
    std::ifstream csv(dir / "good" / "real.csv");
    std::string header;
    std::getline(csv, header);
    CHECK(header.rfind("method,population,left_primitives,matched,matched_frac,scored,invalid,median_abs_px,", 0) == 0);
    int rows = 0;
    for (std::string line; std::getline(csv, line);) rows += !line.empty();
    CHECK(rows == 9);  // 3 methods x 3 populations
    CHECK(fs::exists(dir / "good" / "report.md"));
    std::ifstream prim(dir / "good" / "real_primitives.csv");
    std::getline(prim, header);
    CHECK(header.rfind("index,x,y,theta_deg,non_horizontal,gt_disparity,ours,sgbm,bm,", 0) == 0);
    int prows = 0;
    for (std::string line; std::getline(prim, line);) prows += !line.empty();
    CHECK(prows > 500);  // one per left primitive
  }
  tb::RealPairOptions o = AloeOptions();
  o.out_dir = (dir / "bad").string();
  {
    tb::RealPairOptions b = o;
    b.left_image = (dir / "missing.png").string();
    ExpectThrowsNaming(b, b.left_image);
  }
  {
    const std::string junk = (dir / "junk.jpg").string();
    std::ofstream(junk) << "not an image";
    tb::RealPairOptions b = o;
    b.right_image = junk;
    ExpectThrowsNaming(b, junk);
  }
  {
    // A ground truth of the wrong size for both the images and --gt-scale.
    const std::string gt = (dir / "gt_small.png").string();
    cv::imwrite(gt, cv::Mat(100, 100, CV_8U, cv::Scalar(40)));
    tb::RealPairOptions b = o;
    b.gt_disparity = gt;
    ExpectThrowsNaming(b, gt);
    b.gt_disparity = kData + "/aloeGT.png";
    b.gt_scale = 3;  // the full-size ground truth is 2x, not 3x, the half-size images
    ExpectThrowsNaming(b, b.gt_disparity);
  }
  {
    tb::RealPairOptions b = o;
    b.calibration_file = (dir / "no_calib.yaml").string();
    ExpectThrowsNaming(b, b.calibration_file);
    b.calibration_file = kCalib;
    b.downscale = 1;  // full-size images vs a half-size calibration
    ExpectThrowsNaming(b, kCalib);
  }
}

// Scales are processed independently and concatenated, so the all-scales setting must hold exactly the
// primitives and the matches of the three single-scale runs; coarser scales sample fewer primitives
// (patch diameters 11 / 19 / 37 px).
TEST_CASE("real pair: the scale table's all-scales row is the sum of the single scales", "[real]") {
  REQUIRE(HaveAloe());
  const std::vector<tb::RealScaleRow> rows = tb::ScoreRealPairScales(AloeOptions());
  REQUIRE(rows.size() == 4);
  CHECK(tb::ScaleSettingName(rows[0].scales) == "1");
  CHECK(tb::ScaleSettingName(rows[3].scales) == "1+2+3");
  CHECK(rows[3].ours.left_primitives ==
        rows[0].ours.left_primitives + rows[1].ours.left_primitives + rows[2].ours.left_primitives);
  CHECK(rows[3].ours.matched == rows[0].ours.matched + rows[1].ours.matched + rows[2].ours.matched);
  CHECK(rows[3].ours.scored == rows[0].ours.scored + rows[1].ours.scored + rows[2].ours.scored);
  CHECK(rows[0].ours.left_primitives > rows[1].ours.left_primitives);
  CHECK(rows[1].ours.left_primitives > rows[2].ours.left_primitives);
  // Scale 1 alone is the default front end: the same figures as the plain scoring.
  const tb::RealPairResult plain = tb::ScoreRealPair(AloeOptions());
  CHECK(rows[0].ours.matched == plain.Find("ours", "all")->matched);
  CHECK(rows[0].ours.over_1px == plain.Find("ours", "all")->over_1px);
  for (const tb::RealScaleRow& r : rows) CHECK(r.bm_ms > 0);

  // --param scale / scales.
  tb::StereoFrontEndParams p;
  tb::SetFrontEndParam("scales=3,1", &p);
  CHECK(p.scales == std::vector<int>{3, 1});
  tb::SetFrontEndParam("scale=2", &p);
  CHECK(p.scales.empty());
  CHECK(p.primitives.scale == 2);
  for (const char* bad : {"scales=1,1", "scales=4", "scales=", "scale=1,2", "scales=1,", "scale=x"})
    CHECK_THROWS_WITH(tb::SetFrontEndParam(bad, &p), Catch::Contains(bad));
}
