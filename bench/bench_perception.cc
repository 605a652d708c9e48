// bench_perception: times the primitive stereo front end against cv::StereoBM and cv::StereoSGBM on
// the same rectified 640x480 pair, on one core (cv::setNumThreads(1)). Not a test: it prints numbers.
//
// The pair is synthetic (no sample stereo data ships with this machine's OpenCV): a textured
// background plane and random flat-coloured polygons, each a fronto-parallel layer with its own
// disparity (nearer layers occlude farther ones), anti-aliased by 3x3 supersampling, plus Gaussian
// noise of 1.5 grey levels. Ground-truth disparity is known per pixel, so the accuracy of each method
// is printed too. Times are per-thread CPU time (CLOCK_THREAD_CPUTIME_ID): everything runs on the
// calling thread, and other processes on a shared machine then do not inflate the figures.
// Usage: bench_perception [runs=15] [seed=1]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "algorithms/perception/stereo_front_end.h"
#include "evaluation/real_pair_scales.h"
#include "reporting/benchmark_stats.h"

namespace {

struct Layer {
  std::vector<cv::Point2d> v;  // convex polygon, left-image coordinates
  cv::Vec3d rgb;
  double disparity;
};

bool InsideConvex(const std::vector<cv::Point2d>& v, double x, double y) {
  bool pos = false, neg = false;
  for (size_t i = 0; i < v.size(); ++i) {
    const cv::Point2d a = v[i], b = v[(i + 1) % v.size()];
    const double c = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
    pos |= c > 0;
    neg |= c < 0;
  }
  return !(pos && neg);
}

struct Scene {
  std::vector<Layer> layers;  // sorted far to near
  double background_disparity = 8.0;

  cv::Vec3d Background(double x, double y) const {  // smooth texture
    const double a = 0.5 + 0.15 * std::sin(0.045 * x + 0.3) * std::cos(0.06 * y) + 0.1 * std::sin(0.013 * (x + 2 * y));
    return {a, 0.9 * a, 0.8 * a};
  }
  // Colour and disparity seen at (x, y) of the view whose content is shifted by −view·disparity.
  cv::Vec3d At(double x, double y, double view, double* disparity) const {
    for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
      if (InsideConvex(it->v, x + view * it->disparity, y)) {
        if (disparity) *disparity = it->disparity;
        return it->rgb;
      }
    }
    if (disparity) *disparity = background_disparity;
    return Background(x + view * background_disparity, y);
  }
};

Scene MakeScene(cv::Size size, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, size.width), uy(0, size.height), ur(15, 70), uc(0.05, 0.95),
      ua(0, 2 * M_PI), ud(12, 60);
  Scene s;
  for (int k = 0; k < count; ++k) {
    Layer l;
    const double cx = ux(rng), cy = uy(rng), r = ur(rng), a0 = ua(rng);
    const int nv = 3 + static_cast<int>(rng() % 5);
    for (int i = 0; i < nv; ++i)
      l.v.push_back({cx + r * std::cos(a0 + 2 * M_PI * i / nv), cy + r * std::sin(a0 + 2 * M_PI * i / nv)});
    l.rgb = {uc(rng), uc(rng), uc(rng)};
    l.disparity = ud(rng);
    s.layers.push_back(l);
  }
  std::sort(s.layers.begin(), s.layers.end(), [](const Layer& a, const Layer& b) { return a.disparity < b.disparity; });
  return s;
}

cv::Mat Render(const Scene& s, cv::Size size, double view, cv::Mat* gt, unsigned noise_seed) {
  const int S = 3;
  cv::Mat img(size, CV_8UC3);
  if (gt) *gt = cv::Mat(size, CV_32F);
  std::mt19937 rng(noise_seed);
  std::normal_distribution<double> noise(0.0, 1.5);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      cv::Vec3d acc(0, 0, 0);
      for (int j = 0; j < S; ++j)
        for (int i = 0; i < S; ++i) acc += s.At(x - 0.5 + (i + 0.5) / S, y - 0.5 + (j + 0.5) / S, view, nullptr);
      acc *= 255.0 / (S * S);
      img.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uchar>(acc[2] + noise(rng)), cv::saturate_cast<uchar>(acc[1] + noise(rng)),
                    cv::saturate_cast<uchar>(acc[0] + noise(rng)));
      if (gt) {
        double d;
        s.At(x, y, view, &d);
        gt->at<float>(y, x) = static_cast<float>(d);
      }
    }
  }
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1u;
  cv::setNumThreads(1);
  const cv::Size size(640, 480);
  const Scene scene = MakeScene(size, 30, seed);
  cv::Mat gt;
  const cv::Mat left = Render(scene, size, 0.0, &gt, 100 + seed), right = Render(scene, size, 1.0, nullptr, 200 + seed);
  // A previous frame, moved by 2 px to the right, for the optional optic-flow stage.
  Scene moved = scene;
  for (Layer& l : moved.layers)
    for (cv::Point2d& p : l.v) p.x -= 2.0;
  const cv::Mat prev_left = Render(moved, size, 0.0, nullptr, 300 + seed),
                prev_right = Render(moved, size, 1.0, nullptr, 400 + seed);

  tb::StereoCalibration calib;
  calib.image_size = size;
  const double f = 500, B = 0.08, cx = 319.5, cy = 239.5;
  calib.P1 = (cv::Mat_<double>(3, 4) << f, 0, cx, 0, 0, f, cy, 0, 0, 0, 1, 0);
  calib.P2 = (cv::Mat_<double>(3, 4) << f, 0, cx, -f * B, 0, f, cy, 0, 0, 0, 1, 0);
  tb::StereoFrontEndParams params;
  params.matching.max_disparity = 64;  // same search range as the block matchers
  params.ValidateOrThrow();
  tb::PrimitiveExtractor ex_left(params.primitives), ex_right(params.primitives);
  const tb::RectifiedGeometry geometry = tb::RectifiedGeometry::FromCalibration(calib);

  cv::Mat grey_l, grey_r;
  cv::cvtColor(left, grey_l, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, grey_r, cv::COLOR_BGR2GRAY);
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(64, 15);
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, 64, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10, 100, 2);

  std::vector<double> t_el, t_er, t_match, t_group, t_ext, t_rec, t_smooth, t_total, t_flow, t_bm, t_sgbm;
  tb::StereoPerception res;
  cv::Mat disp_bm, disp_sgbm;
  for (int r = 0; r < runs + 1; ++r) {  // the first run warms caches and allocators and is not counted
    tb::StereoPerception out;
    const double c0 = tb::reporting::ThreadCpuMs();
    out.left = ex_left.Extract(left);
    const double c1 = tb::reporting::ThreadCpuMs();
    out.right = ex_right.Extract(right);
    const double c2 = tb::reporting::ThreadCpuMs();
    tb::StereoImages images;  // the patch cue's grey images (their conversion counts, as in Process)
    cv::cvtColor(left, images.left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, images.right, cv::COLOR_BGR2GRAY);
    out.matches = tb::MatchStereo(out.left, out.right, params.matching, images);
    const double c3 = tb::reporting::ThreadCpuMs();
    out.left_groups = tb::GroupPrimitives(out.left, params.grouping);
    out.right_groups = tb::GroupPrimitives(out.right, params.grouping);
    const double c4 = tb::reporting::ThreadCpuMs();
    tb::ApplyExternalConfidence(out.left_groups, out.right_groups, params.external, &out.matches);
    tb::FilterMatches(out.left, out.right, params.matching, images, &out.matches);
    tb::ContourDisparityVote(out.left, out.right, out.left_groups.neighbours, params.matching, images, &out.matches);
    const double c5 = tb::reporting::ThreadCpuMs();
    out.primitives = tb::ReconstructPrimitives(out.left, out.right, out.matches, calib, params.reconstruction);
    const double c6 = tb::reporting::ThreadCpuMs();
    tb::SmoothAlongGroups(out.left, out.left_groups, params.smoothing_iterations, &out.primitives);
    tb::FitContourOrientation(out.left, out.left_groups, geometry, params.contour_orientation, &out.primitives);
    const double c7 = tb::reporting::ThreadCpuMs();
    bm->compute(grey_l, grey_r, disp_bm);
    const double c8 = tb::reporting::ThreadCpuMs();
    sgbm->compute(left, right, disp_sgbm);
    const double c9 = tb::reporting::ThreadCpuMs();
    (void)ex_left.Extract(left, &prev_left);
    (void)ex_right.Extract(right, &prev_right);
    const double c10 = tb::reporting::ThreadCpuMs();
    res = out;
    if (r == 0) continue;
    t_el.push_back(c1 - c0);
    t_er.push_back(c2 - c1);
    t_match.push_back(c3 - c2);
    t_group.push_back(c4 - c3);
    t_ext.push_back(c5 - c4);
    t_rec.push_back(c6 - c5);
    t_smooth.push_back(c7 - c6);
    t_total.push_back(c7 - c0);
    t_flow.push_back((c7 - c0) - (c2 - c0) + (c10 - c9));  // total with flow-enabled extraction
    t_bm.push_back(c8 - c7);
    t_sgbm.push_back(c9 - c8);
  }

  // Accuracy against ground truth, for winner-take-all alone and after the BSCE filter. An edge
  // separates two layers, so either side's disparity (±2 px along the normal) counts as correct.
  // Near-horizontal primitives (|sin θ| < 0.34, within 20° of the epipolar lines) are ambiguous
  // along the row by construction and are counted separately.
  const auto correct = [&](const tb::Primitive2D& q, double disparity) {
    const cv::Point2d n = q.normal();
    for (double s : {-2.0, 0.0, 2.0}) {
      const int x = cvRound(q.pos.x + s * n.x), y = cvRound(q.pos.y + s * n.y);
      if (x < 0 || y < 0 || x >= size.width || y >= size.height) continue;
      if (std::abs(disparity - gt.at<float>(y, x)) < 1.0) return true;
    }
    return false;
  };
  tb::StereoImages grey{grey_l, grey_r};
  const tb::StereoMatches wta_only = tb::MatchStereo(res.left, res.right, params.matching, grey);
  int n_all = 0;
  int n_best[2][2] = {{0, 0}, {0, 0}}, ok_best[2][2] = {{0, 0}, {0, 0}};  // [bsce][horizontal]
  for (size_t i = 0; i < res.left.size(); ++i) {
    n_all += res.matches.CandidateCount(static_cast<int>(i));
    const tb::Primitive2D& q = res.left[i];
    const int horizontal = std::abs(std::sin(q.theta)) < 0.34 ? 1 : 0;
    for (int b = 0; b < 2; ++b) {
      const tb::StereoMatches& m = b ? res.matches : wta_only;
      const int h = m.best[i];
      if (h < 0) continue;
      const bool ok = correct(q, m.hypotheses[h].disparity);
      ++n_best[b][horizontal];
      ok_best[b][horizontal] += ok ? 1 : 0;
    }
  }
  // c_ext of all hypotheses, split by correctness (docs/primitives_stereo.md §Evaluation, Fig. 5 of [G]).
  int pos_ok = 0, n_ok = 0, neg_bad = 0, n_bad = 0;
  for (const tb::StereoHypothesis& h : res.matches.hypotheses) {
    const tb::Primitive2D& q = res.left[h.left];
    if (std::abs(std::sin(q.theta)) < 0.34) continue;
    const bool ok = correct(q, h.disparity);
    if (ok) {
      ++n_ok;
      pos_ok += h.external_confidence > 0 ? 1 : 0;
    } else {
      ++n_bad;
      neg_bad += h.external_confidence < 0 ? 1 : 0;
    }
  }
  auto dense_accuracy = [&](const cv::Mat& d16, int* valid, int* good) {
    *valid = *good = 0;
    for (int y = 0; y < size.height; ++y)
      for (int x = 64; x < size.width; ++x) {
        const short v = d16.at<short>(y, x);
        if (v <= 0) continue;
        ++*valid;
        if (std::abs(v / 16.0 - gt.at<float>(y, x)) < 1.0) ++*good;
      }
  };
  int bm_valid, bm_good, sg_valid, sg_good;
  dense_accuracy(disp_bm, &bm_valid, &bm_good);
  dense_accuracy(disp_sgbm, &sg_valid, &sg_good);
  const int dense_px = size.height * (size.width - 64);

  const double total = tb::reporting::Median(t_total), t_bm_med = tb::reporting::Median(t_bm),
               t_sgbm_med = tb::reporting::Median(t_sgbm);
  std::printf(
      "bench_perception: 640x480 synthetic pair, %d runs, one core (cv::setNumThreads(1)), median thread CPU time "
      "[ms]\n",
      runs);
  std::printf("  primitives: left %zu, right %zu; hypotheses per left primitive %.1f; 3D primitives %zu\n",
              res.left.size(), res.right.size(), res.left.empty() ? 0.0 : static_cast<double>(n_all) / res.left.size(),
              res.primitives.size());
  std::printf("  extract left            %7.2f\n", tb::reporting::Median(t_el));
  std::printf("  extract right           %7.2f\n", tb::reporting::Median(t_er));
  std::printf("  match (epipolar, d_m)   %7.2f\n", tb::reporting::Median(t_match));
  std::printf("  group (both images)     %7.2f\n", tb::reporting::Median(t_group));
  std::printf("  c_ext + match filters   %7.2f\n", tb::reporting::Median(t_ext));
  std::printf("  reconstruct 3D          %7.2f\n", tb::reporting::Median(t_rec));
  std::printf("  smooth + contour Theta  %7.2f\n", tb::reporting::Median(t_smooth));
  std::printf("  front end total         %7.2f\n", total);
  std::printf("  front end + DIS flow    %7.2f   (optional; flow preset %d)\n", tb::reporting::Median(t_flow),
              params.primitives.flow_preset);
  std::printf("  cv::StereoBM  (64, 15)  %7.2f   ratio front end / BM   %.2f\n", t_bm_med, total / t_bm_med);
  std::printf("  cv::StereoSGBM(64, 5)   %7.2f   ratio front end / SGBM %.2f\n", t_sgbm_med, total / t_sgbm_med);
  std::printf("accuracy (|d - d_true| < 1 px):\n");
  auto pct = [](int a, int b) { return b ? 100.0 * a / b : 0.0; };
  std::printf(
      "  primitives, WTA only:    %5.1f%% of %d matched (non-horizontal), %5.1f%% of %d (within 20 deg of "
      "horizontal)\n",
      pct(ok_best[0][0], n_best[0][0]), n_best[0][0], pct(ok_best[0][1], n_best[0][1]), n_best[0][1]);
  std::printf(
      "  primitives, after BSCE:  %5.1f%% of %d matched (non-horizontal), %5.1f%% of %d (within 20 deg of "
      "horizontal)\n",
      pct(ok_best[1][0], n_best[1][0]), n_best[1][0], pct(ok_best[1][1], n_best[1][1]), n_best[1][1]);
  std::printf(
      "  c_ext > 0 for %.1f%% of %d correct hypotheses; c_ext < 0 for %.1f%% of %d wrong ones (non-horizontal)\n",
      pct(pos_ok, n_ok), n_ok, pct(neg_bad, n_bad), n_bad);
  std::printf("  StereoBM:   %.1f%% of %d valid pixels (%.1f%% of pixels valid)\n",
              bm_valid ? 100.0 * bm_good / bm_valid : 0.0, bm_valid, 100.0 * bm_valid / dense_px);
  std::printf("  StereoSGBM: %.1f%% of %d valid pixels (%.1f%% of pixels valid)\n",
              sg_valid ? 100.0 * sg_good / sg_valid : 0.0, sg_valid, 100.0 * sg_valid / dense_px);

  // The real pair (Middlebury Aloe from opencv-doc, half size), if installed: the same front end
  // against BM / SGBM with 80 disparities (the pair's range), one thread.
  const std::string aloe = "/usr/share/doc/opencv-doc/examples/data/aloe";
  cv::Mat al = cv::imread(aloe + "L.jpg", cv::IMREAD_COLOR), ar = cv::imread(aloe + "R.jpg", cv::IMREAD_COLOR);
  if (al.empty() || ar.empty()) {
    std::printf("real pair: %sL.jpg / R.jpg not installed (opencv-doc), skipped\n", aloe.c_str());
    return 0;
  }
  cv::resize(cv::Mat(al), al, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::resize(cv::Mat(ar), ar, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  tb::StereoCalibration rc;
  rc.image_size = al.size();
  const double rf = 1870, rB = 0.16, rcx = 320, rcy = 277;
  rc.P1 = (cv::Mat_<double>(3, 4) << rf, 0, rcx, 0, 0, rf, rcy, 0, 0, 0, 1, 0);
  rc.P2 = (cv::Mat_<double>(3, 4) << rf, 0, rcx, -rf * rB, 0, rf, rcy, 0, 0, 0, 1, 0);
  tb::StereoFrontEnd fe(rc, tb::StereoFrontEndParams{});
  cv::Ptr<cv::StereoBM> rbm = cv::StereoBM::create(80, 15);
  cv::Ptr<cv::StereoSGBM> rsg = cv::StereoSGBM::create(0, 80, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10, 100, 2);
  std::vector<double> r_fe, r_bm, r_sg, r_st[9];
  cv::Mat gl, gr, dd;
  size_t nl = 0;
  for (int r = 0; r < runs + 1; ++r) {
    const double c0 = tb::reporting::ThreadCpuMs();
    const tb::StereoPerception p = fe.Process(al, ar);
    const double c1 = tb::reporting::ThreadCpuMs();
    cv::cvtColor(al, gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(ar, gr, cv::COLOR_BGR2GRAY);
    rbm->compute(gl, gr, dd);
    const double c2 = tb::reporting::ThreadCpuMs();
    rsg->compute(al, ar, dd);
    const double c3 = tb::reporting::ThreadCpuMs();
    if (r == 0) continue;
    r_fe.push_back(c1 - c0);
    r_bm.push_back(c2 - c1);
    r_sg.push_back(c3 - c2);
    const tb::StereoFrontEndTiming& t = p.timing;
    const double v[9] = {t.extract_left, t.extract_right, t.match,  t.group,      t.external,
                         t.filter,       t.reconstruct,   t.smooth, t.orientation};
    for (int k = 0; k < 9; ++k) r_st[k].push_back(v[k]);
    nl = p.left.size();
  }
  const double rfe = tb::reporting::Median(r_fe), rbm_t = tb::reporting::Median(r_bm),
               rsg_t = tb::reporting::Median(r_sg);
  std::printf(
      "real pair (Aloe, %dx%d, %zu left primitives), thread CPU [ms]: front end %.1f, StereoBM (80, 15) %.1f, "
      "StereoSGBM (80, 5) %.1f; front end / BM %.2f, / SGBM %.2f\n",
      al.cols, al.rows, nl, rfe, rbm_t, rsg_t, rfe / rbm_t, rfe / rsg_t);
  std::printf(
      "  stages (wall): extract %.1f + %.1f, match %.1f, group %.1f, c_ext %.1f, filters %.1f, reconstruct %.1f, "
      "smooth %.1f, contour Theta %.1f\n",
      tb::reporting::Median(r_st[0]), tb::reporting::Median(r_st[1]), tb::reporting::Median(r_st[2]),
      tb::reporting::Median(r_st[3]), tb::reporting::Median(r_st[4]), tb::reporting::Median(r_st[5]),
      tb::reporting::Median(r_st[6]), tb::reporting::Median(r_st[7]), tb::reporting::Median(r_st[8]));

  // Accuracy beside time for each of [P]'s scale settings (scales alone and all three, processed
  // independently): the synthetic pair, and the real pair scored against its ground truth
  // (evaluation/real_pair_scales.h; same run, one thread).
  std::printf(
      "scales, synthetic 640x480 pair: setting, left primitives, correct of matched non-horizontal, "
      "front end [ms], / BM\n");
  for (const std::vector<int>& setting : std::vector<std::vector<int>>{{1}, {2}, {3}, {1, 2, 3}}) {
    tb::StereoFrontEndParams sp = params;
    sp.scales = setting;
    tb::StereoFrontEnd sfe(calib, sp);
    std::vector<double> t_fe, t_ref;
    tb::StereoPerception sres;
    for (int r = 0; r < runs + 1; ++r) {
      const double c0 = tb::reporting::ThreadCpuMs();
      sres = sfe.Process(left, right);
      const double c1 = tb::reporting::ThreadCpuMs();
      bm->compute(grey_l, grey_r, disp_bm);
      const double c2 = tb::reporting::ThreadCpuMs();
      if (r == 0) continue;
      t_fe.push_back(c1 - c0);
      t_ref.push_back(c2 - c1);
    }
    int n = 0, ok = 0;
    for (size_t i = 0; i < sres.left.size(); ++i) {
      const int h = sres.matches.best[i];
      const tb::Primitive2D& q = sres.left[i];
      if (h < 0 || std::abs(std::sin(q.theta)) < 0.34) continue;
      ++n;
      ok += correct(q, sres.matches.hypotheses[h].disparity) ? 1 : 0;
    }
    std::printf("  %-6s %6zu   %5.1f%% of %5d   %7.2f   %5.2f\n", tb::ScaleSettingName(setting).c_str(),
                sres.left.size(), pct(ok, n), n, tb::reporting::Median(t_fe),
                tb::reporting::Median(t_fe) / tb::reporting::Median(t_ref));
  }
  tb::RealPairOptions ro;
  ro.left_image = aloe + "L.jpg";
  ro.right_image = aloe + "R.jpg";
  ro.gt_disparity = aloe + "GT.png";
  ro.calibration_file = std::string(TB_SOURCE_DIR_BENCH) + "/tests/data/real/aloe_half_calib.yaml";
  ro.gt_scale = 2;
  ro.downscale = 2;
  ro.runs = std::min(runs, 5);
  std::printf(
      "scales, real pair (Aloe, half size, against its ground truth): setting, left primitives, matched, "
      "> 1 px, > 1 px where SGBM is valid, front end [ms], / BM\n");
  for (const tb::RealScaleRow& r : tb::ScoreRealPairScales(ro)) {
    std::printf("  %-6s %6d   %5.1f%%   %5.1f%%   %5.1f%%   %7.2f   %5.2f\n", tb::ScaleSettingName(r.scales).c_str(),
                r.ours.left_primitives, pct(r.ours.matched, r.ours.left_primitives), 100 * r.ours.over_1px,
                100 * r.ours_over_1px_sgbm_valid, r.ours_ms, r.ours_ms / r.bm_ms);
  }
  return 0;
}
