#include "algorithms/perception/stereo_front_end.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace tb {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

StereoPerception BestHypotheses(StereoPerception per) {
  std::vector<Primitive3D>& v = per.primitives;
  v.erase(std::remove_if(v.begin(), v.end(), [](const Primitive3D& p) { return !IsBestHypothesis(p); }), v.end());
  return per;
}

int CountBestHypotheses(const std::vector<Primitive3D>& primitives) {
  return static_cast<int>(std::count_if(primitives.begin(), primitives.end(), IsBestHypothesis));
}

void AppendPerception(StereoPerception part, StereoPerception* out) {
  const int L = static_cast<int>(out->left.size()), R = static_cast<int>(out->right.size());
  const int H = static_cast<int>(out->matches.hypotheses.size());
  const int GL = out->left_groups.num_groups, GR = out->right_groups.num_groups;
  const auto shift = [](int v, int by) { return v >= 0 ? v + by : v; };
  for (Primitive2D& p : part.left) out->left.push_back(p);
  for (Primitive2D& p : part.right) out->right.push_back(p);
  StereoMatches& m = out->matches;
  for (StereoHypothesis h : part.matches.hypotheses) {
    h.left = shift(h.left, L);
    h.right = shift(h.right, R);
    m.hypotheses.push_back(h);
  }
  if (m.first.empty()) m.first.push_back(0);
  for (size_t i = 1; i < part.matches.first.size(); ++i) m.first.push_back(part.matches.first[i] + H);
  for (int b : part.matches.best) m.best.push_back(shift(b, H));
  const auto append_groups = [&](const Grouping& g, int prim_offset, int group_offset, Grouping* to) {
    for (size_t i = 0; i < g.neighbours.size(); ++i) {
      std::vector<int> n = g.neighbours[i];
      for (int& j : n) j += prim_offset;
      to->neighbours.push_back(std::move(n));
      to->affinity.push_back(g.affinity[i]);
    }
    for (int id : g.group) to->group.push_back(shift(id, group_offset));
    for (int sz : g.group_size) to->group_size.push_back(sz);
    to->num_groups += g.num_groups;
  };
  append_groups(part.left_groups, L, GL, &out->left_groups);
  append_groups(part.right_groups, R, GR, &out->right_groups);
  for (Primitive3D q : part.primitives) {
    q.left = shift(q.left, L);
    q.right = shift(q.right, R);
    q.hypothesis = shift(q.hypothesis, H);
    q.group = shift(q.group, GL);
    out->primitives.push_back(q);
  }
  StereoFrontEndTiming& t = out->timing;
  const StereoFrontEndTiming& u = part.timing;
  t.extract_left += u.extract_left, t.extract_right += u.extract_right, t.match += u.match, t.group += u.group;
  t.external += u.external, t.reconstruct += u.reconstruct, t.smooth += u.smooth, t.total += u.total;
  t.filter += u.filter, t.orientation += u.orientation;
}

void StereoFrontEndParams::ValidateOrThrow() const {
  primitives.ValidateOrThrow();
  matching.ValidateOrThrow();
  grouping.ValidateOrThrow();
  external.ValidateOrThrow();
  reconstruction.ValidateOrThrow();
  contour_orientation.ValidateOrThrow();
  hypotheses.ValidateOrThrow();
  for (size_t i = 0; i < scales.size(); ++i) {
    if (scales[i] < 1 || scales[i] > 3)
      throw std::invalid_argument("StereoFrontEndParams.scales: expected scales 1, 2 or 3 (got " +
                                  std::to_string(scales[i]) + ")");
    for (size_t j = 0; j < i; ++j)
      if (scales[j] == scales[i])
        throw std::invalid_argument("StereoFrontEndParams.scales: scale " + std::to_string(scales[i]) +
                                    " is listed twice");
  }
  if (smoothing_iterations < 0 || smoothing_iterations > 100) {
    throw std::invalid_argument("StereoFrontEndParams.smoothing_iterations: expected 0..100 (got " +
                                std::to_string(smoothing_iterations) + ")");
  }
}

StereoFrontEnd::StereoFrontEnd(const StereoCalibration& calibration, const StereoFrontEndParams& params)
    : calibration_(calibration), params_(params) {
  params_.ValidateOrThrow();
  if (params_.scales.empty()) {
    extractors_.push_back({PrimitiveExtractor(params_.primitives), PrimitiveExtractor(params_.primitives)});
  } else {
    for (int s : params_.scales) {
      const PrimitiveParams p = PrimitiveParams::ForScale(s);
      extractors_.push_back({PrimitiveExtractor(p), PrimitiveExtractor(p)});
    }
  }
  geometry_ = RectifiedGeometry::FromCalibration(calibration_);  // fails early on an unrectified calibration
}

StereoPerception StereoFrontEnd::Process(const cv::Mat& left, const cv::Mat& right, const cv::Mat* prev_left,
                                         const cv::Mat* prev_right) {
  if (left.size() != right.size()) throw std::invalid_argument("StereoFrontEnd::Process: left and right sizes differ");
  const cv::Size expect = calibration_.image_size;
  if (expect.area() > 0 && left.size() != expect) {
    throw std::invalid_argument("StereoFrontEnd::Process: image is " + std::to_string(left.cols) + "x" +
                                std::to_string(left.rows) + " but StereoCalibration.image_size is " +
                                std::to_string(expect.width) + "x" + std::to_string(expect.height));
  }
  if ((prev_left == nullptr) != (prev_right == nullptr)) {
    throw std::invalid_argument("StereoFrontEnd::Process: give both previous images or neither");
  }
  // Grey images for the patch cue (the extractor's own grey image uses the same conversion), shared
  // by every scale; their time counts as matching.
  const auto t0 = Clock::now();
  StereoImages images;
  if (params_.matching.patch_radius > 0) {
    cv::cvtColor(left, images.left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, images.right, cv::COLOR_BGR2GRAY);
  }
  const double grey_ms = Ms(t0, Clock::now());
  StereoPerception out;
  if (extractors_.size() == 1) {
    out = ProcessScale(extractors_[0], left, right, images, prev_left, prev_right);
  } else {
    for (ScaleExtractors& ex : extractors_) {
      AppendPerception(ProcessScale(ex, left, right, images, prev_left, prev_right), &out);
    }
  }
  out.timing.match += grey_ms;
  out.timing.total += grey_ms;
  return out;
}

StereoPerception StereoFrontEnd::ProcessScale(ScaleExtractors& ex, const cv::Mat& left, const cv::Mat& right,
                                              const StereoImages& images, const cv::Mat* prev_left,
                                              const cv::Mat* prev_right) {
  StereoPerception out;
  const auto t0 = Clock::now();
  out.left = ex.left.Extract(left, prev_left);
  const auto t1 = Clock::now();
  out.right = ex.right.Extract(right, prev_right);
  const auto t2 = Clock::now();
  out.matches = MatchStereo(out.left, out.right, params_.matching, images);
  const auto t3 = Clock::now();
  out.left_groups = GroupPrimitives(out.left, params_.grouping);
  out.right_groups = GroupPrimitives(out.right, params_.grouping);
  const auto t4 = Clock::now();
  if (params_.use_external_confidence) {
    ApplyExternalConfidence(out.left_groups, out.right_groups, params_.external, &out.matches);
  }
  const auto t5 = Clock::now();
  std::vector<int> before_filter;
  if (params_.hypotheses.max_hypotheses > 1) before_filter = out.matches.best;
  FilterMatches(out.left, out.right, params_.matching, images, &out.matches);
  ContourDisparityVote(out.left, out.right, out.left_groups.neighbours, params_.matching, images, &out.matches,
                       params_.hypotheses.max_hypotheses > 1 ? &before_filter : nullptr);
  const auto t5b = Clock::now();
  out.primitives = ReconstructPrimitives(out.left, out.right, out.matches, calibration_, params_.reconstruction);
  const auto t6 = Clock::now();
  SmoothAlongGroups(out.left, out.left_groups, params_.smoothing_iterations, &out.primitives);
  const auto t7 = Clock::now();
  FitContourOrientation(out.left, out.left_groups, geometry_, params_.contour_orientation, &out.primitives);
  const auto t7b = Clock::now();
  if (params_.hypotheses.max_hypotheses > 1) {
    // Alternatives after the rank-0 chain, so smoothing and contour fits never see them.
    const std::vector<std::vector<int>> alts =
        SelectAlternatives(out.matches, params_.matching, params_.hypotheses, &before_filter);
    std::vector<int> which;
    for (const std::vector<int>& a : alts) which.insert(which.end(), a.begin(), a.end());
    // Refined on a copy: `matches` keeps the alternatives as matched (the hypotheses' ROC is that of
    // K = 1); an alternative's refined disparity is its left_pos.x − right_pos.x.
    StereoMatches refined = out.matches;
    if (params_.matching.subpixel_refine) RefineSubpixel(out.left, params_.matching, images, which, &refined);
    for (Primitive3D& q :
         ReconstructHypotheses(out.left, out.right, refined, calibration_, params_.reconstruction, which)) {
      const std::vector<int>& a = alts[static_cast<size_t>(q.left)];
      q.hypothesis_rank = static_cast<int>(std::find(a.begin(), a.end(), q.hypothesis) - a.begin()) + 1;
      q.group = out.left_groups.group[static_cast<size_t>(q.left)];
      out.primitives.push_back(q);
    }
  }
  const auto t8 = Clock::now();
  out.timing = {Ms(t0, t1), Ms(t1, t2), Ms(t2, t3), Ms(t3, t4), Ms(t4, t5), Ms(t5b, t6) + Ms(t7b, t8),
                Ms(t6, t7), Ms(t0, t8)};
  out.timing.filter = Ms(t5, t5b);
  out.timing.orientation = Ms(t7, t7b);
  return out;
}

}  // namespace tb
