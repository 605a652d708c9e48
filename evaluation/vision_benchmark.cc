#include "evaluation/vision_benchmark.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "evaluation/surface_truth.h"
#include "reporting/benchmark_stats.h"

namespace tb {
namespace {

double Fraction(const std::vector<double>& v, double below) {
  if (v.empty()) return std::nan("");
  return static_cast<double>(std::count_if(v.begin(), v.end(), [&](double x) { return x < below; })) / v.size();
}

}  // namespace

VisionBenchmarkResult RunVisionBenchmark(const SceneCapture& pair, const StereoCalibration& calibration,
                                         const VisionBenchmarkOptions& o) {
  if (o.runs < 1) throw std::runtime_error("benchmark: runs: expected >= 1, got " + std::to_string(o.runs));
  if (o.num_disparities <= 0 || o.num_disparities % 16 != 0) {
    throw std::runtime_error("benchmark: num_disparities: expected a positive multiple of 16, got " +
                             std::to_string(o.num_disparities));
  }
  if (pair.truth.depth_left.empty()) throw std::runtime_error("benchmark: the pair has no ground truth");
  const RigIntrinsics rig = CheckIdentityRectification(calibration);
  const cv::Mat& left = pair.frame.left;
  const cv::Mat& right = pair.frame.right;

  const int saved_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  VisionBenchmarkResult r;
  r.width = left.cols;
  r.height = left.rows;
  r.runs = o.runs;
  StereoFrontEnd fe(calibration, o.params);
  cv::Mat grey_l, grey_r;
  cv::cvtColor(left, grey_l, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, grey_r, cv::COLOR_BGR2GRAY);
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(o.num_disparities, o.bm_block);
  const int b2 = o.sgbm_block * o.sgbm_block;
  cv::Ptr<cv::StereoSGBM> sgbm =
      cv::StereoSGBM::create(0, o.num_disparities, o.sgbm_block, 8 * 3 * b2, 32 * 3 * b2, 1, 0, 10, 100, 2);
  std::vector<double> el, er, ma, gr, ex, rc, sm, tw, tc, tbm, tsg, fl, oq;
  StereoPerception res;
  cv::Mat d_bm, d_sgbm;
  try {
    for (int k = 0; k <= o.runs; ++k) {  // run 0 warms caches and allocators
      const double c0 = reporting::ThreadCpuMs();
      StereoPerception p = fe.Process(left, right);
      const double c1 = reporting::ThreadCpuMs();
      bm->compute(grey_l, grey_r, d_bm);
      const double c2 = reporting::ThreadCpuMs();
      sgbm->compute(left, right, d_sgbm);
      const double c3 = reporting::ThreadCpuMs();
      if (k == 0) continue;
      el.push_back(p.timing.extract_left);
      er.push_back(p.timing.extract_right);
      ma.push_back(p.timing.match);
      gr.push_back(p.timing.group);
      ex.push_back(p.timing.external);
      rc.push_back(p.timing.reconstruct);
      sm.push_back(p.timing.smooth);
      fl.push_back(p.timing.filter);
      oq.push_back(p.timing.orientation);
      tw.push_back(p.timing.total);
      tc.push_back(c1 - c0);
      tbm.push_back(c2 - c1);
      tsg.push_back(c3 - c2);
      res = std::move(p);
    }
  } catch (...) {
    cv::setNumThreads(saved_threads);
    throw;
  }
  cv::setNumThreads(saved_threads);
  r.extract_left = reporting::Median(el);
  r.extract_right = reporting::Median(er);
  r.match = reporting::Median(ma);
  r.group = reporting::Median(gr);
  r.external = reporting::Median(ex);
  r.reconstruct = reporting::Median(rc);
  r.smooth = reporting::Median(sm);
  r.filter = reporting::Median(fl);
  r.orientation = reporting::Median(oq);
  r.total_wall = reporting::Median(tw);
  r.total_cpu = reporting::Median(tc);
  r.bm_cpu = reporting::Median(tbm);
  r.sgbm_cpu = reporting::Median(tsg);
  r.left_primitives = res.left.size();
  r.right_primitives = res.right.size();
  r.hypotheses = res.matches.hypotheses.size();
  r.primitives3d = CountBestHypotheses(res.primitives);

  // Accuracy at the primitives' pixels.
  const double fB = rig.K1(0, 0) * rig.baseline;
  const cv::Mat& depth = pair.truth.depth_left;
  // Occluding boundaries are enough for the true disparity (scoring.h, TrueDepth).
  EdgeTruthInput ein;
  ein.depth = depth;
  ein.body = pair.truth.body_left;
  ein.geom = pair.truth.geom_left;
  ein.K = rig.K1;
  const EdgeTruth edges(ein, o.scoring.edges);
  auto dense_at = [](const cv::Mat& d16, int x, int y) {
    const short v = d16.at<short>(y, x);
    return v > 0 ? v / 16.0 : std::nan("");  // min disparity 0: invalid pixels are negative
  };
  std::vector<double> e_prim, e_sg, e_prim_common, e_bm, n_prim, n_sg;
  const double sin_h = std::sin(o.scoring.horizontal_deg * M_PI / 180.0);
  for (size_t i = 0; i < res.left.size(); ++i) {
    const int h = res.matches.best[i];
    if (h < 0) continue;
    const Primitive2D& q = res.left[i];
    const double z = TrueDepth(edges, depth, q.pos, o.scoring.foreground_reach);
    if (!std::isfinite(z)) continue;
    const double dt = fB / z;
    const double ep = std::abs(res.matches.hypotheses[h].disparity - dt);
    e_prim.push_back(ep);
    const int x = static_cast<int>(std::lround(q.pos.x)), y = static_cast<int>(std::lround(q.pos.y));
    if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
    const double ds = dense_at(d_sgbm, x, y);
    if (std::isfinite(ds)) {
      e_sg.push_back(std::abs(ds - dt));
      e_prim_common.push_back(ep);
      if (std::abs(std::sin(q.theta)) >= sin_h) {
        n_sg.push_back(std::abs(ds - dt));
        n_prim.push_back(ep);
      }
    }
    const double db = dense_at(d_bm, x, y);
    if (std::isfinite(db)) e_bm.push_back(std::abs(db - dt));
  }
  r.primitives_scored = static_cast<int>(e_prim.size());
  r.primitive_median_abs = reporting::Median(e_prim);
  r.primitive_within_1px = Fraction(e_prim, 1.0);
  r.sgbm_valid = static_cast<int>(e_sg.size());
  r.sgbm_median_abs = reporting::Median(e_sg);
  r.sgbm_within_1px = Fraction(e_sg, 1.0);
  r.primitive_median_abs_common = reporting::Median(e_prim_common);
  r.primitive_within_1px_common = Fraction(e_prim_common, 1.0);
  r.nonh_common = static_cast<int>(n_sg.size());
  r.nonh_primitive_median_abs = reporting::Median(n_prim);
  r.nonh_primitive_within_1px = Fraction(n_prim, 1.0);
  r.nonh_sgbm_median_abs = reporting::Median(n_sg);
  r.nonh_sgbm_within_1px = Fraction(n_sg, 1.0);
  r.bm_valid = static_cast<int>(e_bm.size());
  r.bm_median_abs = reporting::Median(e_bm);
  r.bm_within_1px = Fraction(e_bm, 1.0);

  long n = 0, sg_v = 0, sg_ok = 0, bm_v = 0, bm_ok = 0;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = o.num_disparities; x < depth.cols; ++x) {
      const float z = depth.at<float>(y, x);
      if (!std::isfinite(z)) continue;
      ++n;
      const double dt = fB / z;
      const double ds = dense_at(d_sgbm, x, y), db = dense_at(d_bm, x, y);
      if (std::isfinite(ds)) ++sg_v, sg_ok += std::abs(ds - dt) < 1.0 ? 1 : 0;
      if (std::isfinite(db)) ++bm_v, bm_ok += std::abs(db - dt) < 1.0 ? 1 : 0;
    }
  }
  r.sgbm_dense_valid = n ? static_cast<double>(sg_v) / n : 0;
  r.sgbm_dense_within_1px = sg_v ? static_cast<double>(sg_ok) / sg_v : 0;
  r.bm_dense_valid = n ? static_cast<double>(bm_v) / n : 0;
  r.bm_dense_within_1px = bm_v ? static_cast<double>(bm_ok) / bm_v : 0;
  return r;
}

std::string BenchmarkMarkdown(const VisionBenchmarkResult& r) {
  char b[4096];
  std::snprintf(b, sizeof b,
                "| stage | ms |\n|---|---|\n"
                "| extract left | %.2f |\n| extract right | %.2f |\n| match | %.2f |\n| group (both) | %.2f |\n"
                "| external confidence | %.2f |\n| match filters | %.2f |\n| reconstruct | %.2f |\n| smooth | %.2f |\n"
                "| contour orientation | %.2f |\n"
                "| **front end total (wall)** | **%.2f** |\n| front end total (thread CPU) | %.2f |\n"
                "| cv::StereoBM (thread CPU) | %.2f |\n| cv::StereoSGBM (thread CPU) | %.2f |\n\n"
                "%dx%d pair, one core, median of %d runs; %zu / %zu primitives, %zu hypotheses, %zu 3D primitives.\n\n"
                "| disparity vs truth at the matched left primitives' pixels | n | median abs error [px] | < 1 px |\n"
                "|---|---|---|---|\n"
                "| primitives (all matched with truth) | %d | %.3f | %.1f%% |\n"
                "| primitives, where SGBM has a value | %d | %.3f | %.1f%% |\n"
                "| SGBM at the same pixels | %d | %.3f | %.1f%% |\n"
                "| BM at the same pixels (where valid) | %d | %.3f | %.1f%% |\n"
                "| non-horizontal primitives, where SGBM has a value | %d | %.3f | %.1f%% |\n"
                "| SGBM at those pixels | %d | %.3f | %.1f%% |\n\n"
                "Dense, every pixel with truth right of the search range: SGBM valid %.1f%%, of those < 1 px %.1f%%; "
                "BM valid %.1f%%, < 1 px %.1f%%.\n",
                r.extract_left, r.extract_right, r.match, r.group, r.external, r.filter, r.reconstruct, r.smooth,
                r.orientation, r.total_wall, r.total_cpu, r.bm_cpu, r.sgbm_cpu, r.width, r.height, r.runs,
                r.left_primitives, r.right_primitives, r.hypotheses, r.primitives3d, r.primitives_scored,
                r.primitive_median_abs, 100 * r.primitive_within_1px, r.sgbm_valid, r.primitive_median_abs_common,
                100 * r.primitive_within_1px_common, r.sgbm_valid, r.sgbm_median_abs, 100 * r.sgbm_within_1px,
                r.bm_valid, r.bm_median_abs, 100 * r.bm_within_1px, r.nonh_common, r.nonh_primitive_median_abs,
                100 * r.nonh_primitive_within_1px, r.nonh_common, r.nonh_sgbm_median_abs, 100 * r.nonh_sgbm_within_1px,
                100 * r.sgbm_dense_valid, 100 * r.sgbm_dense_within_1px, 100 * r.bm_dense_valid,
                100 * r.bm_dense_within_1px);
  return b;
}

}  // namespace tb
