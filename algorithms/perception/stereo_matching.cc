#include "algorithms/perception/stereo_matching.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tb {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& expected, double got) {
  std::ostringstream os;
  os << "StereoMatchParams." << field << ": expected " << expected << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

}  // namespace

void StereoMatchParams::ValidateOrThrow() const {
  if (!std::isfinite(min_disparity)) Bad("min_disparity", "a finite value", min_disparity);
  if (!(max_disparity >= min_disparity) || !std::isfinite(max_disparity))
    Bad("max_disparity", ">= min_disparity", max_disparity);
  if (!(epipolar_tolerance >= 0) || epipolar_tolerance > 100) Bad("epipolar_tolerance", "[0, 100] px", epipolar_tolerance);
  if (!(min_crossing_angle >= 0 && min_crossing_angle < M_PI / 2))
    Bad("min_crossing_angle", "[0, pi/2) rad", min_crossing_angle);
  if (!(segment_fraction > 0 && segment_fraction <= 1)) Bad("segment_fraction", "(0, 1]", segment_fraction);
  if (!(max_distance > 0 && max_distance <= 1)) Bad("max_distance", "(0, 1]", max_distance);
  if (!(flow_epsilon > 0)) Bad("flow_epsilon", "> 0 px/frame", flow_epsilon);
  weights.ValidateOrThrow("StereoMatchParams");
}

void SelectBest(StereoMatches* m) {
  const int n = static_cast<int>(m->first.size()) - 1;
  m->best.assign(std::max(n, 0), -1);
  for (int i = 0; i < n; ++i) {
    double best = 2.0;
    for (int h = m->first[i]; h < m->first[i + 1]; ++h) {
      const StereoHypothesis& s = m->hypotheses[h];
      if (!s.rejected && s.distance < best) {
        best = s.distance;
        m->best[i] = h;
      }
    }
  }
}

StereoMatches MatchStereo(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                          const StereoMatchParams& p) {
  p.ValidateOrThrow();
  StereoMatches out;
  out.first.assign(left.size() + 1, 0);
  if (left.empty()) return out;

  // Right primitives bucketed by row (integer part of y).
  int max_row = 0;
  double max_half = 0;
  for (const Primitive2D& r : right) {
    max_row = std::max(max_row, static_cast<int>(std::floor(r.pos.y)) + 1);
    max_half = std::max(max_half, p.segment_fraction * r.rho);
  }
  std::vector<std::vector<int>> rows(max_row + 1);
  for (int j = 0; j < static_cast<int>(right.size()); ++j) {
    const int r = static_cast<int>(std::floor(right[j].pos.y));
    if (r >= 0 && r <= max_row) rows[r].push_back(j);
  }
  std::vector<double> sin_r(right.size()), cos_r(right.size());
  for (size_t j = 0; j < right.size(); ++j) {
    sin_r[j] = std::sin(right[j].theta);
    cos_r[j] = std::cos(right[j].theta);
  }
  const double sin_min = std::sin(p.min_crossing_angle);
  const double reach = p.epipolar_tolerance + max_half;

  std::vector<StereoHypothesis> cands;
  for (int i = 0; i < static_cast<int>(left.size()); ++i) {
    const Primitive2D& l = left[i];
    cands.clear();
    const int r0 = std::max(0, static_cast<int>(std::floor(l.pos.y - reach)));
    const int r1 = std::min(max_row, static_cast<int>(std::floor(l.pos.y + reach)));
    for (int row = r0; row <= r1; ++row) {
      for (int j : rows[row]) {
        const Primitive2D& r = right[j];
        const double h = p.segment_fraction * r.rho;
        const double st = sin_r[j], ct = cos_r[j];  // st >= 0 for θ in [0, π)
        const double dy = l.pos.y - r.pos.y;
        if (std::abs(dy) > p.epipolar_tolerance + h * st) continue;
        // Where j's line crosses the row (extrapolated within the tolerance: clamping to the patch
        // end would bias x* by up to tolerance / tan θ).
        double xs = r.pos.x;
        if (st >= sin_min) xs = r.pos.x + dy / st * ct;
        const double disparity = l.pos.x - xs;
        if (disparity < p.min_disparity || disparity > p.max_disparity) continue;
        StereoHypothesis hyp;
        hyp.left = i;
        hyp.right = j;
        hyp.disparity = disparity;
        hyp.right_point = {xs, l.pos.y};
        hyp.row_offset = dy;
        hyp.d = ComputeModalityDistances(l, r, p.flow_epsilon);
        hyp.distance = CombinedDistance(hyp.d, p.weights);
        hyp.internal_confidence = 1.0 - hyp.distance;
        if (hyp.distance <= p.max_distance) cands.push_back(hyp);
      }
    }
    std::sort(cands.begin(), cands.end(), [](const StereoHypothesis& a, const StereoHypothesis& b) {
      if (a.distance != b.distance) return a.distance < b.distance;
      // Ties (several samples of one contour): the one whose centre is closest to the row.
      if (std::abs(a.row_offset) != std::abs(b.row_offset)) return std::abs(a.row_offset) < std::abs(b.row_offset);
      return a.right < b.right;
    });
    out.hypotheses.insert(out.hypotheses.end(), cands.begin(), cands.end());
    out.first[i + 1] = static_cast<int>(out.hypotheses.size());
  }
  SelectBest(&out);
  return out;
}

}  // namespace tb
