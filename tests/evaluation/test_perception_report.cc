// Scoring against rendered ground truth (evaluation/scoring.h) and a small perception report run.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "evaluation/perception_report.h"
#include "evaluation/scene_capture.h"
#include "evaluation/scoring.h"

#include "tests/test_scratch.h"

namespace fs = std::filesystem;

namespace {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<int>(it - header.begin());
  }
};

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.push_back(cur), cur.clear();
    else
      cur += c;
  }
  out.push_back(cur);
  return out;
}

Csv ReadCsv(const std::string& path) {
  std::ifstream f(path);
  REQUIRE(f.good());
  Csv c;
  std::string line;
  std::getline(f, line);
  c.header = SplitCsvLine(line);
  while (std::getline(f, line)) {
    if (!line.empty()) c.rows.push_back(SplitCsvLine(line));
  }
  return c;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

}  // namespace

TEST_CASE("3D primitives lie on the rendered geometry within a few millimetres", "[evaluation][gl]") {
  tb::SceneCapturer cap(tb::ResolveScenePath("box_cup_bottle"));
  const tb::SceneCapture pair = cap.Capture(std::nullopt, 0.2, true);
  tb::StereoFrontEnd fe(cap.calibration(), {});
  const tb::StereoPerception s = fe.Process(pair.frame.left, pair.frame.right);
  const tb::PairScore score = tb::ScorePair(s, pair.truth, cap.calibration(), cap.world().model(), cap.world().data());
  REQUIRE(score.primitives3d.size() == s.primitives.size());
  std::vector<double> correct_mm, nonh_mm;
  int nonh = 0, nonh_correct = 0;
  for (const tb::Primitive3DScore& p : score.primitives3d) {
    if (p.near_horizontal) continue;
    ++nonh;
    nonh_correct += p.match_correct;
    nonh_mm.push_back(1000 * p.position_error_m);
    if (p.match_correct) correct_mm.push_back(1000 * p.position_error_m);
  }
  INFO("3D primitives " << s.primitives.size() << ", non-horizontal " << nonh << " of which correctly matched "
                        << nonh_correct << "; median error: correct " << Median(correct_mm) << " mm, non-horizontal "
                        << Median(nonh_mm) << " mm");
  REQUIRE(correct_mm.size() > 100);
  // Bound: at the working distance z ≈ 0.85 m, f·B = 579.4 px · 0.12 m, a disparity error δ gives
  // δz = z² δ / (f B) ≈ 10.4 mm/px. Correct matches are within 1 px by definition; sub-pixel
  // localisation of aliased edges is good to a few tenths of a pixel, so the median must be well
  // under 0.5 px ≈ 5 mm. Contours within 20° of the epipolar direction carry no disparity (their
  // matches are mostly wrong, metres off), so the bounds are for the others.
  CHECK(Median(correct_mm) < 5.0);
  // Most of those are matched right, so their median (wrong ones included) obeys the same bound.
  CHECK(static_cast<double>(nonh_correct) / nonh > 0.5);
  CHECK(Median(nonh_mm) < 5.0);
  // 2D: the median primitive lies within a pixel of a true edge (the truth itself is good to ½ px).
  std::vector<double> d2;
  for (const tb::Primitive2DScore& p : score.primitives2d)
    if (p.edge_found) d2.push_back(p.distance_px);
  CHECK(Median(d2) < 1.0);
}

TEST_CASE("scoring refuses a rig whose rectification is not the identity", "[evaluation]") {
  tb::StereoCalibration c;
  c.image_size = {64, 48};
  c.K1 = (cv::Mat_<double>(3, 3) << 50, 0, 31.5, 0, 50, 23.5, 0, 0, 1);
  c.K2 = c.K1.clone();
  c.R1 = (cv::Mat_<double>(3, 3) << 1, 0, 0, 0, std::cos(0.1), -std::sin(0.1), 0, std::sin(0.1), std::cos(0.1));
  c.R2 = c.R1.clone();
  c.P1 = (cv::Mat_<double>(3, 4) << 50, 0, 31.5, 0, 0, 50, 23.5, 0, 0, 0, 1, 0);
  c.P2 = (cv::Mat_<double>(3, 4) << 50, 0, 31.5, -6, 0, 50, 23.5, 0, 0, 0, 1, 0);
  c.R = cv::Mat::eye(3, 3, CV_64F);
  c.T = (cv::Mat_<double>(3, 1) << -0.12, 0, 0);
  CHECK_THROWS_WITH(tb::CheckIdentityRectification(c), Catch::Contains("not the identity"));
  c.R1 = c.R2 = cv::Mat::eye(3, 3, CV_64F);
  const tb::RigIntrinsics r = tb::CheckIdentityRectification(c);
  CHECK(r.baseline == Approx(0.12));
  CHECK(r.X_WC2.translation().x() == Approx(0.12));  // x2 = x1 + T: the right camera sits at +0.12 in C1
}

TEST_CASE("perception report: one scene, one layout gives the CSVs, plots and report with sane numbers",
          "[evaluation][gl]") {
  const fs::path dir = tb::testing::ScratchRoot() / "tb_eval_report";
  fs::remove_all(dir);
  tb::PerceptionReportOptions o;
  o.scenes = {"cup"};
  o.layouts = 1;
  o.settle_time = 0.1;
  o.out_dir = dir.string();
  o.benchmark_runs = 1;
  o.progress = false;
  const tb::PerceptionReportResult r = tb::MakePerceptionReport(o);
  CHECK(r.pairs == 1);
  for (const char* f : {"report.md", "summary.csv", "layouts.csv", "roc.csv", "auc.csv", "wta.csv", "primitives2d.csv",
                        "primitives3d.csv", "benchmark.csv", "roc_modalities.gp", "roc_external.gp",
                        "roc_modalities.png", "roc_external.png"}) {
    INFO(f);
    CHECK(fs::is_regular_file(dir / f));
    CHECK(fs::file_size(dir / f) > 0);
  }
  CHECK(r.plotted);  // gnuplot-nox is part of scripts/setup.sh

  const Csv summary = ReadCsv((dir / "summary.csv").string());
  REQUIRE(summary.rows.size() == 2u);  // cup, all
  CHECK(summary.rows[0][0] == "cup");
  CHECK(summary.rows[1][0] == "all");
  const auto& all = summary.rows[1];
  auto num = [&](const char* col) { return std::stod(all[summary.Col(col)]); };
  CHECK(num("pairs") == 1);
  CHECK(num("left_per_pair") > 50);
  for (const char* f : {"edge_found_frac", "within_1px_frac", "within_3px_frac", "pos3d_over_10mm_frac",
                        "matched_correct_frac", "oracle_frac"}) {
    INFO(f);
    CHECK(num(f) >= 0.0);
    CHECK(num(f) <= 1.0);
  }
  CHECK(num("within_1px_frac") <= num("within_3px_frac"));
  CHECK(num("pos3d_median_mm") > 0.0);
  // Away from the epipolar direction the combined distance separates correct from wrong candidates
  // better than chance (what [G] reports). Over ALL primitives it does not on these scenes (exactly
  // horizontal contours give many identical wrong candidates), so nothing is asserted there.
  CHECK(num("auc_combined_nonh") > 0.5);
  CHECK(num("auc_combined_nonh") <= 1.0);
  CHECK(num("auc_combined_nonh") == Approx(r.auc_combined_nonh).margin(1e-4));
  CHECK(num("auc_combined") >= 0.0);
  CHECK(num("auc_combined") <= 1.0);

  // ROC points are rates, non-decreasing along each curve.
  const Csv roc = ReadCsv((dir / "roc.csv").string());
  std::map<std::string, std::pair<double, double>> last;
  for (const auto& row : roc.rows) {
    const double fpr = std::stod(row[3]), tpr = std::stod(row[4]);
    CHECK(fpr >= 0.0);
    CHECK(fpr <= 1.0);
    CHECK(tpr >= 0.0);
    CHECK(tpr <= 1.0);
    const std::string key = row[0] + "/" + row[1];
    auto it = last.find(key);
    if (it != last.end()) {
      CHECK(fpr >= it->second.first);
      CHECK(tpr >= it->second.second);
    }
    last[key] = {fpr, tpr};
  }
  for (const char* key : {"all/combined", "non-horizontal/combined", "all/colour"}) {
    INFO(key);
    REQUIRE(last.count(key) == 1u);
    CHECK(last.at(key).first == Approx(1.0));  // unfiltered curves end at (1, 1)
    CHECK(last.at(key).second == Approx(1.0));
  }
  // A c_ext filter keeps fewer candidates: its curve ends at kept/all, not beyond.
  const Csv auc = ReadCsv((dir / "auc.csv").string());
  int filtered = 0;
  for (const auto& row : auc.rows) {
    const double a = std::stod(row[auc.Col("auc")]);
    CHECK(a >= 0.0);
    CHECK(a <= 1.0);
    if (row[1].rfind("combined (c_ext", 0) == 0) {
      ++filtered;
      const double P = std::stod(row[auc.Col("positives")]), kp = std::stod(row[auc.Col("kept_positives")]);
      CHECK(std::stod(row[auc.Col("end_tpr")]) == Approx(kp / P).margin(1e-4));
    }
  }
  CHECK(filtered == 8);  // 4 thresholds × 2 populations

  const Csv bench = ReadCsv((dir / "benchmark.csv").string());
  std::map<std::string, double> b;
  for (const auto& row : bench.rows) b[row[0]] = std::stod(row[1]);
  CHECK(b.at("width") == 640);
  CHECK(b.at("total_wall_ms") > 0);
  CHECK(b.at("stereo_sgbm_cpu_ms") > 0);
  CHECK(b.at("primitives_scored") > 0);

  std::ifstream md(dir / "report.md");
  std::stringstream text;
  text << md.rdbuf();
  CHECK(text.str().find("Comparison with [G]") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("perception report: bad options are refused before anything is written", "[evaluation]") {
  const fs::path dir = tb::testing::ScratchRoot() / "tb_eval_bad";
  fs::remove_all(dir);
  tb::PerceptionReportOptions o;
  o.out_dir = dir.string();
  o.layouts = 0;
  CHECK_THROWS_WITH(tb::MakePerceptionReport(o), Catch::Contains("layouts"));
  o.layouts = 1;
  o.scenes = {"no_such_scene"};
  CHECK_THROWS_WITH(tb::MakePerceptionReport(o), Catch::Contains("no_such_scene"));
  o.scenes = {"cup"};
  o.params.external.iterations = 2;
  CHECK_THROWS_WITH(tb::MakePerceptionReport(o), Catch::Contains("iterations"));
  CHECK_FALSE(fs::exists(dir));
}
