#include "evaluation/real_pair_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "campaign/campaign_run.h"
#include "devices/drivers/stereo_calibration_io.h"
#include "evaluation/real_pair_scales.h"
#include "reporting/benchmark_stats.h"
#include "reporting/format.h"
#include "reporting/output_files.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

double Over(const std::vector<double>& v, double t) {
  if (v.empty()) return std::nan("");
  return static_cast<double>(std::count_if(v.begin(), v.end(), [&](double x) { return x > t; })) / v.size();
}

std::string F(double v, int prec = 3) { return reporting::FixedOr(v, prec, "n/a"); }
std::string Pct(double f) { return std::isfinite(f) ? F(100 * f, 1) + "%" : "n/a"; }

cv::Mat ReadImage(const std::string& path, const char* what) {
  if (path.empty()) throw std::runtime_error(std::string("real pair: ") + what + ": no file given");
  if (!fs::is_regular_file(path))
    throw std::runtime_error(std::string("real pair: ") + what + " " + path + ": no such file");
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error(std::string("real pair: ") + what + " " + path + ": not a readable image");
  return m;
}

// Dense disparity (CV_16S, 4 fractional bits) at a pixel; NaN if invalid (min disparity 0, so
// invalid pixels are negative).
double DenseAt(const cv::Mat& d16, int x, int y) {
  if (x < 0 || y < 0 || x >= d16.cols || y >= d16.rows) return std::nan("");
  const short v = d16.at<short>(y, x);
  return v >= 0 ? v / 16.0 : std::nan("");
}

}  // namespace

void SetFrontEndParam(const std::string& kv, StereoFrontEndParams* p) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos) throw std::runtime_error("--param " + kv + ": expected KEY=VALUE");
  const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
  if (key == "scale" || key == "scales") {
    const std::string expected =
        "--param " + kv + ": expected " + (key == "scale" ? "one scale 1, 2 or 3" : "scales such as 1,2,3");
    std::vector<int> scales;
    std::stringstream list(val);
    std::string item;
    while (std::getline(list, item, ',')) {
      if (item.size() != 1 || item[0] < '1' || item[0] > '3')
        throw std::runtime_error(expected + ", got '" + item + "'");
      if (std::find(scales.begin(), scales.end(), item[0] - '0') != scales.end())
        throw std::runtime_error("--param " + kv + ": scale " + item + " listed twice");
      scales.push_back(item[0] - '0');
    }
    if (scales.empty() || (key == "scale" && scales.size() != 1) || val.back() == ',')
      throw std::runtime_error(expected);
    if (key == "scale") {
      p->primitives = PrimitiveParams::ForScale(scales[0]);
      p->scales.clear();
    } else {
      p->scales = scales;
    }
    return;
  }
  double v = 0;
  try {
    size_t used = 0;
    v = std::stod(val, &used);
    if (used != val.size()) throw std::invalid_argument(val);
  } catch (const std::exception&) {
    throw std::runtime_error("--param " + kv + ": " + val + " is not a number");
  }
  StereoMatchParams& m = p->matching;
  if (key == "patch_radius")
    m.patch_radius = static_cast<int>(v);
  else if (key == "patch_weight")
    m.weights.patch = v;
  else if (key == "max_patch_distance")
    m.max_patch_distance = v;
  else if (key == "patch_sides")
    m.patch_sides = v != 0;
  else if (key == "patch_search_above")
    m.patch_search_above = v;
  else if (key == "patch_search")
    m.patch_search = v != 0;
  else if (key == "uniqueness_ratio")
    m.uniqueness_ratio = v;
  else if (key == "uniqueness_gap")
    m.uniqueness_gap = v;
  else if (key == "left_right_check")
    m.left_right_check = v != 0;
  else if (key == "lr_tolerance")
    m.lr_tolerance = v;
  else if (key == "subpixel_refine")
    m.subpixel_refine = v != 0;
  else if (key == "contour_vote")
    m.contour_vote = v != 0;
  else if (key == "vote_tolerance")
    m.vote_tolerance = v;
  else if (key == "vote_min_support")
    m.vote_min_support = static_cast<int>(v);
  else if (key == "vote_drop")
    m.vote_drop = v != 0;
  else if (key == "vote_search")
    m.vote_search = v != 0;
  else if (key == "vote_rescue")
    m.vote_rescue = v != 0;
  else if (key == "subpixel_reach")
    m.subpixel_reach = static_cast<int>(v);
  else if (key == "subpixel_sides")
    m.subpixel_sides = v != 0;
  else if (key == "subpixel_max")
    m.subpixel_max = v;
  else if (key == "max_disparity")
    m.max_disparity = v;
  else if (key == "epipolar_tolerance")
    m.epipolar_tolerance = v;
  else if (key == "w_orientation")
    m.weights.orientation = v;
  else if (key == "w_phase")
    m.weights.phase = v;
  else if (key == "w_colour")
    m.weights.colour = v;
  else if (key == "contour_orientation")
    p->contour_orientation.enabled = v != 0;
  else if (key == "contour_hops")
    p->contour_orientation.hops = static_cast<int>(v);
  else if (key == "contour_radius")
    p->contour_orientation.radius_factor = v;
  else if (key == "contour_quadratic")
    p->contour_orientation.quadratic_min_points = static_cast<int>(v);
  else if (key == "contour_snap")
    p->contour_orientation.snap_position = v != 0;
  else if (key == "contour_borrow_hops")
    p->contour_orientation.borrow_hops = static_cast<int>(v);
  else if (key == "contour_min_points")
    p->contour_orientation.min_points = static_cast<int>(v);
  else if (key == "contour_min_extent")
    p->contour_orientation.min_extent_px = v;
  else if (key == "contour_max_angle")
    p->contour_orientation.max_angle_deg = v;
  else if (key == "contour_max_offset")
    p->contour_orientation.max_offset_px = v;
  else if (key == "contour_outlier_factor")
    p->contour_orientation.outlier_factor = v;
  else if (key == "use_external_confidence")
    p->use_external_confidence = v != 0;
  else if (key == "external_threshold")
    p->external.threshold = v;
  else if (key == "smoothing_iterations")
    p->smoothing_iterations = static_cast<int>(v);
  else if (key == "reliable_conditioning")
    p->reconstruction.reliable_conditioning = v;
  else if (key == "max_hypotheses")
    p->hypotheses.max_hypotheses = static_cast<int>(v);
  else if (key == "hypothesis_margin")
    p->hypotheses.margin = v;
  else if (key == "hypothesis_separation")
    p->hypotheses.min_separation = v;
  else if (key == "hypothesis_unmatched")
    p->hypotheses.include_unmatched = v != 0;
  else
    throw std::runtime_error("--param " + kv + ": unknown key " + key);
  try {
    p->ValidateOrThrow();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("--param " + kv + ": " + e.what());
  }
}

const RealMethodScore* RealPairResult::Find(const std::string& method, const std::string& population) const {
  for (const RealMethodScore& s : scores)
    if (s.method == method && s.population == population) return &s;
  return nullptr;
}

namespace {

// real_primitives.csv's rows and the "why wrong" counts: per left primitive, every method at its pixel
// and the candidate nearest the ground truth (hypotheses [first[i], first[i+1]) are sorted by d_m, so
// the offset is the candidate's rank).
template <typename GtAt, typename GtAround>
void DiagnosePrimitives(const StereoPerception& res, const std::vector<int>& reliable, double sin_h, const GtAt& gt_at,
                        const GtAround& gt_around, double jump_px, const cv::Mat& d_sgbm, const cv::Mat& d_bm,
                        RealPairResult* r) {
  const StereoMatches& m = res.matches;
  int wrong_sgbm_valid = 0;
  for (size_t i = 0; i < res.left.size(); ++i) {
    const Primitive2D& q = res.left[i];
    RealPrimitiveRow row;
    row.index = static_cast<int>(i);
    row.x = q.pos.x;
    row.y = q.pos.y;
    row.theta_deg = q.theta * 180.0 / M_PI;
    row.non_horizontal = std::abs(std::sin(q.theta)) >= sin_h;
    row.gt = gt_at(q.pos);
    const int h = m.best[i];
    if (h >= 0) {
      row.ours = m.hypotheses[h].disparity;
      row.best_distance = m.hypotheses[h].distance;
    }
    const int x = static_cast<int>(std::lround(q.pos.x)), y = static_cast<int>(std::lround(q.pos.y));
    row.sgbm = DenseAt(d_sgbm, x, y);
    row.bm = DenseAt(d_bm, x, y);
    row.depth_reliable = reliable[i];
    row.candidates = m.CandidateCount(static_cast<int>(i));
    gt_around(q.pos, &row.gt_lo_near, &row.gt_hi_near, &row.gt_unknown_near);
    row.gt_spread = row.gt_hi_near - row.gt_lo_near;
    if (row.gt > 0) {
      double nearest = 1.0;  // within 1 px, or none
      for (int k = m.first[i]; k < m.first[i + 1]; ++k) {
        const double e = std::abs(m.hypotheses[k].disparity - row.gt);
        if (e <= nearest) {
          nearest = e;
          row.correct_rank = k - m.first[i];
          row.correct_distance = m.hypotheses[k].distance;
        }
      }
      if (h >= 0 && std::abs(row.ours - row.gt) > 1.0) {
        ++r->wrong;
        ++(row.correct_rank < 0 ? r->wrong_no_correct_candidate : r->wrong_correct_not_chosen);
      }
      if (h >= 0 && std::isfinite(row.sgbm)) {
        ++r->scored_sgbm_valid;
        wrong_sgbm_valid += std::abs(row.ours - row.gt) > 1.0;
      }
    }
    r->rows.push_back(row);
  }
  if (r->scored_sgbm_valid > 0)
    r->ours_over_1px_sgbm_valid = static_cast<double>(wrong_sgbm_valid) / r->scored_sgbm_valid;

  // Error analysis (report.md): overlapping classes, then the cascade of the wrong ones.
  enum { kHoriz, kDisc, kSgbmInvalid, kNoCand, kLost, kClean, kN };
  const char* names[kN] = {"near-horizontal",
                           "at a ground-truth discontinuity",
                           "SGBM invalid",
                           "no candidate within 1 px",
                           "a candidate within 1 px (chosen or not)",
                           "SGBM valid, no discontinuity, not near-horizontal"};
  r->error_classes.assign(kN, RealErrorClass{});
  for (int k = 0; k < kN; ++k) r->error_classes[k].name = names[k];
  const char* cascade[6] = {
      "near-horizontal",          "at a ground-truth discontinuity",         "SGBM invalid",
      "error 1-2 px (sub-pixel)", "a candidate within 1 px, another chosen", "no candidate within 1 px"};
  r->error_cascade.assign(6, RealErrorClass{});
  for (int k = 0; k < 6; ++k) r->error_cascade[k].name = cascade[k];
  for (const RealPrimitiveRow& row : r->rows) {
    if (std::isnan(row.ours) || !(row.gt > 0)) continue;
    const double e = std::abs(row.ours - row.gt);
    const bool in[kN] = {!row.non_horizontal,   row.gt_spread > jump_px || row.gt_unknown_near,
                         std::isnan(row.sgbm),  row.correct_rank < 0,
                         row.correct_rank >= 0, false};
    bool clean = !in[kHoriz] && !in[kDisc] && !in[kSgbmInvalid];
    for (int k = 0; k < kN; ++k) {
      if (!(k == kClean ? clean : in[k])) continue;
      RealErrorClass& c = r->error_classes[k];
      ++c.scored;
      c.over_1px += e > 1.0;
      c.over_1px_within_2px += e > 1.0 && e <= 2.0;
      if (std::isfinite(row.sgbm)) {
        ++c.sgbm_valid;
        c.sgbm_over_1px += std::abs(row.sgbm - row.gt) > 1.0;
        c.ours_over_1px_sgbm_valid += e > 1.0;
      }
    }
    if (in[kDisc]) {
      const auto in_range = [&](double v) { return v >= row.gt_lo_near - 1.0 && v <= row.gt_hi_near + 1.0; };
      if (e > 1.0 && in_range(row.ours)) ++r->disc_over_1px_in_range;
      if (std::isfinite(row.sgbm) && std::abs(row.sgbm - row.gt) > 1.0) {
        ++r->sgbm_disc_over_1px;
        r->sgbm_disc_over_1px_in_range += in_range(row.sgbm);
      }
    }
    if (!(e > 1.0)) continue;
    const int k = in[kHoriz] ? 0 : in[kDisc] ? 1 : in[kSgbmInvalid] ? 2 : e <= 2.0 ? 3 : row.correct_rank >= 0 ? 4 : 5;
    RealErrorClass& c = r->error_cascade[k];
    ++c.over_1px;
    c.over_1px_within_2px += e <= 2.0;
  }
}

std::string CsvNum(double v, int digits) { return reporting::FixedOr(v, digits, ""); }

std::string PrimitivesCsv(const RealPairResult& r) {
  std::ostringstream c;
  c << "index,x,y,theta_deg,non_horizontal,gt_disparity,ours,sgbm,bm,depth_reliable,candidates,correct_rank,"
       "best_distance,correct_distance,gt_spread,gt_unknown_near\n";
  for (const RealPrimitiveRow& p : r.rows) {
    c << p.index << "," << F(p.x, 2) << "," << F(p.y, 2) << "," << F(p.theta_deg, 1) << "," << p.non_horizontal << ","
      << (p.gt > 0 ? F(p.gt, 3) : std::string()) << "," << CsvNum(p.ours, 3) << "," << CsvNum(p.sgbm, 3) << ","
      << CsvNum(p.bm, 3) << "," << p.depth_reliable << "," << p.candidates << "," << p.correct_rank << ","
      << CsvNum(p.best_distance, 4) << "," << CsvNum(p.correct_distance, 4) << "," << F(p.gt_spread, 2) << ","
      << p.gt_unknown_near << "\n";
  }
  return c.str();
}

}  // namespace

RealPairResult ScoreRealPair(const RealPairOptions& o) {
  // --- validate and load everything before any work or output -------------------------------------
  if (!(o.gt_scale > 0 && o.gt_scale <= 16)) {
    throw std::runtime_error("real pair: --gt-scale: expected a value in (0, 16], got " + F(o.gt_scale));
  }
  if (o.downscale < 1 || o.downscale > 8) {
    throw std::runtime_error("real pair: downscale: expected 1..8, got " + std::to_string(o.downscale));
  }
  if (o.runs < 1) throw std::runtime_error("real pair: runs: expected >= 1, got " + std::to_string(o.runs));
  if (o.num_disparities < 0 || o.num_disparities % 16 != 0) {
    throw std::runtime_error("real pair: num_disparities: expected 0 (auto) or a positive multiple of 16, got " +
                             std::to_string(o.num_disparities));
  }
  try {
    o.params.ValidateOrThrow();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("real pair: ") + e.what());
  }
  cv::Mat left = ReadImage(o.left_image, "left image");
  cv::Mat right = ReadImage(o.right_image, "right image");
  if (o.downscale > 1) {
    const double s = 1.0 / o.downscale;
    cv::resize(cv::Mat(left), left, cv::Size(), s, s, cv::INTER_AREA);
    cv::resize(cv::Mat(right), right, cv::Size(), s, s, cv::INTER_AREA);
  }
  if (left.size() != right.size()) {
    throw std::runtime_error("real pair: right image " + o.right_image + ": " + std::to_string(right.cols) + "x" +
                             std::to_string(right.rows) + " differs from the left image's " +
                             std::to_string(left.cols) + "x" + std::to_string(left.rows));
  }
  if (o.calibration_file.empty()) throw std::runtime_error("real pair: calibration: no file given");
  StereoCalibration calib;
  try {
    calib = ReadStereoCalibration(o.calibration_file);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("real pair: ") + e.what());
  }
  if (!calib.rectified()) {
    throw std::runtime_error("real pair: calibration " + o.calibration_file +
                             ": has no rectification (P1, P2); the pair must be rectified");
  }
  if (calib.image_size != left.size()) {
    throw std::runtime_error("real pair: calibration " + o.calibration_file + ": image size " +
                             std::to_string(calib.image_size.width) + "x" + std::to_string(calib.image_size.height) +
                             " differs from the images' " + std::to_string(left.cols) + "x" +
                             std::to_string(left.rows) + (o.downscale > 1 ? " (after downscale)" : ""));
  }
  if (o.gt_disparity.empty()) throw std::runtime_error("real pair: --gt-disparity: no file given");
  if (!fs::is_regular_file(o.gt_disparity)) {
    throw std::runtime_error("real pair: ground truth " + o.gt_disparity + ": no such file");
  }
  cv::Mat gt_raw = cv::imread(o.gt_disparity, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (gt_raw.empty()) throw std::runtime_error("real pair: ground truth " + o.gt_disparity + ": not a readable image");
  double scale = o.gt_scale;
  {
    const int ew = static_cast<int>(std::lround(left.cols * scale)),
              eh = static_cast<int>(std::lround(left.rows * scale));
    if (gt_raw.cols == ew && gt_raw.rows == eh) {
      // as given
    } else if (gt_raw.size() == left.size()) {
      scale = 1.0;  // same size as the images: --gt-scale does not apply
    } else {
      throw std::runtime_error("real pair: ground truth " + o.gt_disparity + ": " + std::to_string(gt_raw.cols) + "x" +
                               std::to_string(gt_raw.rows) + " matches neither the images (" +
                               std::to_string(left.cols) + "x" + std::to_string(left.rows) + ") nor --gt-scale " +
                               F(o.gt_scale, 3) + " (" + std::to_string(ew) + "x" + std::to_string(eh) + ")");
    }
  }
  cv::Mat gt;
  gt_raw.convertTo(gt, CV_64F, 1.0 / scale);  // image pixels; 0 = unknown
  double gt_max = 0;
  cv::minMaxLoc(gt, nullptr, &gt_max);
  const int ndisp =
      o.num_disparities > 0 ? o.num_disparities : std::max(16, static_cast<int>(std::ceil((gt_max + 4) / 16.0)) * 16);
  auto gt_at = [&](cv::Point2d p) {
    const int x = static_cast<int>(std::lround(scale * p.x + 0.5 * (scale - 1)));
    const int y = static_cast<int>(std::lround(scale * p.y + 0.5 * (scale - 1)));
    if (x < 0 || y < 0 || x >= gt.cols || y >= gt.rows) return 0.0;
    return gt.at<double>(y, x);
  };

  // --- run each method on one thread ---------------------------------------------------------------
  RealPairResult r;
  r.width = left.cols;
  r.height = left.rows;
  r.num_disparities = ndisp;
  const int saved_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  StereoPerception res;
  cv::Mat d_bm, d_sgbm;
  std::vector<double> t_ours, t_bm, t_sg;
  std::vector<double> st[8];
  try {
    StereoFrontEndParams fe_params = o.params;
    if (o.same_disparity_range) {
      fe_params.matching.min_disparity = 0;
      fe_params.matching.max_disparity = ndisp - 1;
    }
    StereoFrontEnd fe(calib, fe_params);
    cv::Mat grey_l, grey_r;
    const int b2 = o.sgbm_block * o.sgbm_block;
    cv::Ptr<cv::StereoSGBM> sgbm =
        cv::StereoSGBM::create(0, ndisp, o.sgbm_block, 8 * 3 * b2, 32 * 3 * b2, 1, 0, 10, 100, 2);
    cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(ndisp, o.bm_block);
    for (int k = 0; k <= o.runs; ++k) {  // run 0 warms caches and allocators
      const double c0 = reporting::ThreadCpuMs();
      StereoPerception p = fe.Process(left, right);
      const double c1 = reporting::ThreadCpuMs();
      cv::cvtColor(left, grey_l, cv::COLOR_BGR2GRAY);  // BM works on grey images: its conversion counts
      cv::cvtColor(right, grey_r, cv::COLOR_BGR2GRAY);
      bm->compute(grey_l, grey_r, d_bm);
      const double c2 = reporting::ThreadCpuMs();
      sgbm->compute(left, right, d_sgbm);
      const double c3 = reporting::ThreadCpuMs();
      if (k == 0) continue;
      t_ours.push_back(c1 - c0);
      t_bm.push_back(c2 - c1);
      t_sg.push_back(c3 - c2);
      const StereoFrontEndTiming& s = p.timing;
      const double v[8] = {s.extract_left, s.extract_right, s.match,  s.group,
                           s.external,     s.reconstruct,   s.smooth, s.filter};
      for (int i = 0; i < 8; ++i) st[i].push_back(v[i]);
      res = std::move(p);
    }
  } catch (const std::exception& e) {
    cv::setNumThreads(saved_threads);
    throw std::runtime_error(std::string("real pair: ") + e.what());
  }
  cv::setNumThreads(saved_threads);
  r.ours_ms = reporting::Median(t_ours);
  r.bm_ms = reporting::Median(t_bm);
  r.sgbm_ms = reporting::Median(t_sg);
  r.stages = {reporting::Median(st[0]), reporting::Median(st[1]), reporting::Median(st[2]), reporting::Median(st[3]),
              reporting::Median(st[4]), reporting::Median(st[5]), reporting::Median(st[6]), r.ours_ms};
  r.stages.filter = reporting::Median(st[7]);
  r.left = res.left.size();
  r.right = res.right.size();
  r.hypotheses = res.matches.hypotheses.size();
  r.primitives3d = CountBestHypotheses(res.primitives);

  // --- score at the same pixels --------------------------------------------------------------------
  std::vector<int> reliable(res.left.size(), -1);  // -1: no 3D primitive, else depth_reliable
  for (const Primitive3D& p : res.primitives)
    if (IsBestHypothesis(p) && p.left >= 0 && p.left < static_cast<int>(reliable.size()))
      reliable[p.left] = p.depth_reliable ? 1 : 0;
  const double sin_h = std::sin(o.horizontal_deg * M_PI / 180.0);
  const char* pops[3] = {"all", "non-horizontal", "depth-reliable"};
  const char* methods[3] = {"ours", "sgbm", "bm"};
  const double ms[3] = {r.ours_ms, r.sgbm_ms, r.bm_ms};
  for (int pop = 0; pop < 3; ++pop) {
    int n_left = 0, n_matched = 0;
    std::vector<double> err[3];
    int scored = 0, invalid[3] = {0, 0, 0};
    for (size_t i = 0; i < res.left.size(); ++i) {
      const Primitive2D& q = res.left[i];
      if (pop == 1 && std::abs(std::sin(q.theta)) < sin_h) continue;
      // The depth-reliable population: primitives the front end would hand on with a trusted depth;
      // its denominator is all left primitives, so its matched fraction is the usable yield.
      const int h = res.matches.best[i];
      ++n_left;
      if (h < 0) continue;
      if (pop == 2 && reliable[i] != 1) continue;
      ++n_matched;
      const double g = gt_at(q.pos);
      if (!(g > 0)) continue;
      ++scored;
      err[0].push_back(std::abs(res.matches.hypotheses[h].disparity - g));
      const int x = static_cast<int>(std::lround(q.pos.x)), y = static_cast<int>(std::lround(q.pos.y));
      const double dense[2] = {DenseAt(d_sgbm, x, y), DenseAt(d_bm, x, y)};
      for (int m = 0; m < 2; ++m) {
        if (std::isfinite(dense[m])) {
          err[m + 1].push_back(std::abs(dense[m] - g));
        } else {
          ++invalid[m + 1];
        }
      }
    }
    for (int m = 0; m < 3; ++m) {
      RealMethodScore s;
      s.method = methods[m];
      s.population = pops[pop];
      s.left_primitives = n_left;
      s.matched = n_matched;
      s.scored = scored;
      s.invalid = invalid[m];
      s.median_abs = reporting::Median(err[m]);
      s.over_1px = Over(err[m], 1.0);
      s.over_2px = Over(err[m], 2.0);
      s.ms = ms[m];
      r.scores.push_back(s);
    }
  }
  // Known ground truth within the radius around a point: its spread, and whether a pixel is unknown.
  auto gt_around = [&](cv::Point2d p, double* lo_out, double* hi_out, bool* unknown) {
    const int rad = static_cast<int>(std::lround(scale * o.discontinuity_radius));
    const int x = static_cast<int>(std::lround(scale * p.x + 0.5 * (scale - 1)));
    const int y = static_cast<int>(std::lround(scale * p.y + 0.5 * (scale - 1)));
    double lo = 1e300, hi = -1e300;
    *unknown = false;
    for (int v = y - rad; v <= y + rad; ++v)
      for (int u = x - rad; u <= x + rad; ++u) {
        if (u < 0 || v < 0 || u >= gt.cols || v >= gt.rows) continue;
        const double g = gt.at<double>(v, u);
        if (!(g > 0)) {
          *unknown = true;
          continue;
        }
        lo = std::min(lo, g);
        hi = std::max(hi, g);
      }
    *lo_out = hi >= lo ? lo : 0.0;
    *hi_out = hi >= lo ? hi : 0.0;
  };
  DiagnosePrimitives(res, reliable, sin_h, gt_at, gt_around, o.discontinuity_px, d_sgbm, d_bm, &r);
  {
    // The alternatives' refined disparities (left_pos.x − right_pos.x of their 3D primitives).
    std::vector<std::vector<double>> alts(res.left.size());
    for (const Primitive3D& p : res.primitives)
      if (!IsBestHypothesis(p) && p.left >= 0 && p.left < static_cast<int>(alts.size()))
        alts[static_cast<size_t>(p.left)].push_back(p.left_pos.x - p.right_pos.x);
    long n = 0, r0 = 0, any = 0, kept = 0;
    for (size_t i = 0; i < res.left.size(); ++i) {
      const int h = res.matches.best[i];
      if (h < 0) continue;
      const double g = gt_at(res.left[i].pos);
      if (!(g > 0)) continue;
      ++n;
      const bool ok0 = std::abs(res.matches.hypotheses[h].disparity - g) <= 1.0;
      bool ok = ok0;
      for (double a : alts[i]) ok |= std::abs(a - g) <= 1.0;
      r0 += ok0;
      any += ok;
      kept += 1 + static_cast<long>(alts[i].size());
    }
    r.max_hypotheses = o.params.hypotheses.max_hypotheses;
    r.kept_scored = static_cast<int>(n);
    r.rank0_within_1px = n ? static_cast<double>(r0) / n : std::nan("");
    r.kept_within_1px = n ? static_cast<double>(any) / n : std::nan("");
    r.kept_per_primitive = n ? static_cast<double>(kept) / n : std::nan("");
  }
  return r;
}

int RunRealPairReport(const RealPairOptions& o) {
  if (o.out_dir.empty()) throw std::runtime_error("real pair: out: no output directory given");
  RealPairResult r = ScoreRealPair(o);
  const fs::path dir(o.out_dir);
  std::ostringstream csv, md;
  csv << "method,population,left_primitives,matched,matched_frac,scored,invalid,median_abs_px,over_1px_frac,"
         "over_2px_frac,ms_one_thread\n";
  for (const RealMethodScore& s : r.scores) {
    csv << s.method << "," << s.population << "," << s.left_primitives << "," << s.matched << ","
        << F(s.left_primitives ? static_cast<double>(s.matched) / s.left_primitives : std::nan(""), 4) << ","
        << s.scored << "," << s.invalid << "," << F(s.median_abs, 4) << "," << F(s.over_1px, 4) << ","
        << F(s.over_2px, 4) << "," << F(s.ms, 2) << "\n";
  }
  md << "# Real pair: stereo front end vs cv::StereoSGBM / cv::StereoBM\n\n"
     << "Code: `" << CodeVersion() << "`. Left `" << o.left_image << "`, right `" << o.right_image << "`, calibration `"
     << o.calibration_file << "`, ground truth `" << o.gt_disparity << "` (scale " << F(o.gt_scale, 2) << ")"
     << (o.downscale > 1 ? ", images downscaled by " + std::to_string(o.downscale) : "") << ". " << r.width << "x"
     << r.height << ", " << r.left << " / " << r.right << " primitives, " << r.hypotheses << " hypotheses, "
     << r.primitives3d << " 3D primitives. BM / SGBM: " << r.num_disparities << " disparities, blocks " << o.bm_block
     << " / " << o.sgbm_block << "; the front end searches "
     << (o.same_disparity_range ? "the same range, 0.." + std::to_string(r.num_disparities - 1) + " px"
                                : "its own range, " + F(o.params.matching.min_disparity, 0) + ".." +
                                      F(o.params.matching.max_disparity, 0) + " px")
     << ".\n\n"
     << "Pixels compared: the matched left primitives with a ground-truth disparity (nearest ground-truth pixel); "
        "SGBM and BM read at the rounded pixel, invalid values counted apart and left out of their errors.\n\n"
     << "| population | method | matched / left | scored | invalid | median abs [px] | > 1 px | > 2 px | ms (1 thread) "
        "|\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const RealMethodScore& s : r.scores) {
    md << "| " << s.population << " | " << s.method << " | " << s.matched << " / " << s.left_primitives << " ("
       << Pct(s.left_primitives ? static_cast<double>(s.matched) / s.left_primitives : std::nan("")) << ") | "
       << s.scored << " | " << s.invalid << " | " << F(s.median_abs, 3) << " | " << Pct(s.over_1px) << " | "
       << Pct(s.over_2px) << " | " << F(s.ms, 1) << " |\n";
  }
  const StereoFrontEndTiming& t = r.stages;
  md << "\nFront-end stages, one thread, median of " << o.runs << " runs [ms]: extract left " << F(t.extract_left, 1)
     << ", right " << F(t.extract_right, 1) << ", match " << F(t.match, 1) << ", group " << F(t.group, 1)
     << ", external confidence " << F(t.external, 1) << ", match filters and contour vote " << F(t.filter, 1)
     << ", reconstruct " << F(t.reconstruct, 1) << ", smooth " << F(t.smooth, 1) << "; total (thread CPU) "
     << F(r.ours_ms, 1) << " ms = " << F(r.ours_ms / r.bm_ms, 2) << "x StereoBM, " << F(r.ours_ms / r.sgbm_ms, 2)
     << "x StereoSGBM.\n";
  if (r.max_hypotheses > 1) {
    md << "\nMultiple hypotheses (K = " << r.max_hypotheses << ", docs/primitives_stereo.md §Multiple hypotheses): of "
       << r.kept_scored << " matched left primitives with ground truth, " << Pct(r.rank0_within_1px)
       << " have the best hypothesis within 1 px, " << Pct(r.kept_within_1px) << " one of the kept ones ("
       << F(r.kept_per_primitive, 2) << " kept per primitive).\n";
  }
  md << "\nWhy ours is wrong where it is (`real_primitives.csv`: every left primitive, each method at its pixel, and "
        "the rank of the candidate nearest the ground truth): of the "
     << r.wrong << " scored primitives more than 1 px off, " << r.wrong_no_correct_candidate
     << " had no candidate within 1 px (nothing to choose: features or search) and " << r.wrong_correct_not_chosen
     << " had one but chose another (the choice: distances, uniqueness, smoothing). On the " << r.scored_sgbm_valid
     << " scored pixels where SGBM has a value (the pixels of its figure), ours is more than 1 px "
     << "off at " << Pct(r.ours_over_1px_sgbm_valid) << ".\n";
  {
    int scored = 0;
    for (const RealPrimitiveRow& p : r.rows) scored += !std::isnan(p.ours) && p.gt > 0;
    md << "\n## Error analysis\n\nOurs over the " << scored << " scored primitives (" << r.wrong
       << " more than 1 px off). A ground-truth discontinuity: the known ground truth within " << o.discontinuity_radius
       << " px spreads by more than " << F(o.discontinuity_px, 1)
       << " px, or a ground-truth pixel there is unknown (occluded). Classes overlap.\n\n"
       << "| class | scored | > 1 px | of which <= 2 px | > 1 px in the class | share of all > 1 px | SGBM valid | "
          "SGBM "
          "> 1 px | ours > 1 px at SGBM-valid |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    const auto frac = [](int a, int b) { return Pct(b ? static_cast<double>(a) / b : std::nan("")); };
    for (const RealErrorClass& c : r.error_classes) {
      md << "| " << c.name << " | " << c.scored << " | " << c.over_1px << " | " << c.over_1px_within_2px << " | "
         << frac(c.over_1px, c.scored) << " | " << frac(c.over_1px, r.wrong) << " | " << c.sgbm_valid << " | "
         << frac(c.sgbm_over_1px, c.sgbm_valid) << " | " << frac(c.ours_over_1px_sgbm_valid, c.sgbm_valid) << " |\n";
    }
    md << "\nAt the discontinuities, " << r.disc_over_1px_in_range << " of our " << r.error_classes[1].over_1px
       << " primitives more than 1 px off lie within the range of the known ground truth around them (+-1 px): the "
          "disparity of the other side of the boundary, or between (SGBM: "
       << r.sgbm_disc_over_1px_in_range << " of its " << r.sgbm_disc_over_1px << ").\n"
       << "\nEach primitive more than 1 px off in the first class that applies (top to bottom):\n\n"
       << "| class | > 1 px | share |\n|---|---|---|\n";
    for (const RealErrorClass& c : r.error_cascade) {
      md << "| " << c.name << " | " << c.over_1px << " | "
         << Pct(r.wrong ? static_cast<double>(c.over_1px) / r.wrong : std::nan("")) << " |\n";
    }
  }
  std::vector<RealScaleRow> scale_rows;
  if (o.scale_table) {
    scale_rows = ScoreRealPairScales(o);
    md << RealScalesSection(scale_rows, o.runs);
  }
  reporting::OutputFiles files;
  files.Add((dir / "real.csv").string(), csv.str());
  files.Add((dir / "real_primitives.csv").string(), PrimitivesCsv(r));
  files.Add((dir / "report.md").string(), md.str());
  r.files = {(dir / "real.csv").string(), (dir / "real_primitives.csv").string(), (dir / "report.md").string()};
  if (o.scale_table) {
    files.Add((dir / "real_scales.csv").string(), RealScalesCsv(scale_rows));
    r.files.push_back((dir / "real_scales.csv").string());
  }
  files.Commit();
  const RealMethodScore* a = r.Find("ours", "all");
  const RealMethodScore* b = r.Find("sgbm", "all");
  const RealMethodScore* c = r.Find("bm", "all");
  std::printf(
      "real pair: ours %d/%d matched, median %.3f px, >1px %.1f%%, >2px %.1f%%, %.1f ms; SGBM median %.3f, "
      ">1px %.1f%% (%d invalid), %.1f ms; BM median %.3f, >1px %.1f%% (%d invalid), %.1f ms -> %s/report.md\n",
      a->matched, a->left_primitives, a->median_abs, 100 * a->over_1px, 100 * a->over_2px, a->ms, b->median_abs,
      100 * b->over_1px, b->invalid, b->ms, c->median_abs, 100 * c->over_1px, c->invalid, c->ms, o.out_dir.c_str());
  if (r.max_hypotheses > 1) {
    std::printf(
        "real pair, K = %d: within 1 px at rank 0 %.1f%%, among kept %.1f%% (%.2f kept per primitive, %d scored)\n",
        r.max_hypotheses, 100 * r.rank0_within_1px, 100 * r.kept_within_1px, r.kept_per_primitive, r.kept_scored);
  }
  return 0;
}

}  // namespace tb
