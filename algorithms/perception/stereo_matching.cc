#include "algorithms/perception/stereo_matching.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace tb {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& expected, double got) {
  std::ostringstream os;
  os << "StereoMatchParams." << field << ": expected " << expected << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

// The two halves of a left window for the patch cue's side distances (PatchCue::Sides): per half its
// pixels in window order, and the left window's count, sum and centred sum of squares over them,
// which do not depend on the right window and so are summed once per left primitive.
struct WindowSides {
  std::vector<int> pixels[2];
  double n[2] = {0, 0}, sum[2] = {0, 0}, var[2] = {0, 0};
  bool usable[2] = {false, false};  // enough pixels and texture on the left
};

// Grey-level windows on one row band of a rectified pair: ZNCC between a left window at (x, y) and a
// right one at (x', y), interpolated linearly along the row only (both windows use the rows around
// round(y), which are the same rows in both images).
class PatchCue {
 public:
  // The images are read in place as 8-bit grey levels (converted value by value, exactly): no
  // per-call copies, whose fresh pages cost more than the matching on the project's VMs.
  PatchCue(const StereoImages& im, int radius) : r_(radius), n_(2 * radius + 1) {
    if (radius <= 0 || im.left.empty() || im.right.empty()) return;
    if (im.left.type() != CV_8UC1 || im.right.type() != CV_8UC1 || im.left.size() != im.right.size()) {
      throw std::invalid_argument("StereoImages: expected two CV_8UC1 grey images of one size");
    }
    l8_ = im.left;
    r8_ = im.right;
    ok_ = true;
  }
  // (1 − ZNCC) / 2 of a left window against the right windows centred at every INTEGER column c0..c1 on
  // row round(y), into (*out)[c − c0] (2 where undefined: the window leaves the image or is flat). The
  // cross term is accumulated column-innermost, so the compiler vectorises it across columns; per
  // column it is the same float sum per window row in the same order, added in double row by row, so
  // each value is what a per-column loop gives. The right windows' sums and sums of squares are
  // integers, summed exactly (as integral images in double gave them).
  void DistancesAlongRow(const std::vector<float>& lw, double lss, int c0, int c1, double y, std::vector<double>* out) {
    out->assign(c1 >= c0 ? static_cast<size_t>(c1) - static_cast<size_t>(c0) + 1 : 0, 2.0);
    const int yc = static_cast<int>(std::lround(y));
    const int y0 = yc - r_;
    if (y0 < 0 || y0 + n_ > r8_.rows) return;
    const int a = std::max(c0, r_), b = std::min(c1, r8_.cols - n_ + r_);  // windows inside the image
    if (b < a) return;
    const size_t m = static_cast<size_t>(b) - static_cast<size_t>(a) + 1;  // b ≥ a ≥ r_ ≥ 0
    const size_t w = m + static_cast<size_t>(n_) - 1;                      // columns a − r .. b + r
    // The band's grey levels as floats, and its column sums and sums of squares.
    band_.resize(w * static_cast<size_t>(n_));
    col_sum_.assign(w, 0);
    col_sq_.assign(w, 0);
    for (int j = 0; j < n_; ++j) {
      const uchar* src = r8_.ptr<uchar>(y0 + j) + (a - r_);
      float* dst = band_.data() + static_cast<size_t>(j) * w;
      for (size_t x = 0; x < w; ++x) {
        const int v = src[x];
        dst[x] = static_cast<float>(v);
        col_sum_[x] += v;
        col_sq_[x] += v * v;
      }
    }
    dot_.assign(m, 0.0);
    acc_.resize(m);
    const float* l = lw.data();
    for (int j = 0; j < n_; ++j) {
      std::fill(acc_.begin(), acc_.end(), 0.0F);
      const float* row = band_.data() + static_cast<size_t>(j) * w;
      for (int i = 0; i < n_; ++i) {
        const float li = l[i];
        const float* src = row + i;
        float* acc = acc_.data();
        for (size_t k = 0; k < m; ++k) acc[k] += li * src[k];
      }
      for (size_t k = 0; k < m; ++k) dot_[k] += acc_[k];
      l += n_;
    }
    const double nn = static_cast<double>(n_) * n_;
    // Window k covers band columns k .. k + n − 1: its centred sum of squares first, for all k in a
    // loop without branches (which the compiler vectorises), then the distance where it is textured.
    rss_.resize(m);
    for (size_t k = 0; k < m; ++k) {
      int si = 0, qi = 0;
      for (int i = 0; i < n_; ++i)
        si += col_sum_[k + static_cast<size_t>(i)], qi += col_sq_[k + static_cast<size_t>(i)];
      const double s = si, q = qi;
      rss_[k] = q - s * s / nn;
    }
    double* dst = out->data() + (a - c0);
    for (size_t k = 0; k < m; ++k) {
      if (!(rss_[k] < flat_ * nn)) dst[k] = 0.5 * (1.0 - dot_[k] / std::sqrt(lss * rss_[k]));
    }
  }
  bool ok() const { return ok_; }
  // Samples the window of `m` centred at (x, y) into w (n² values, zero mean) and returns its sum of
  // squares; −1 if the window leaves the image.
  double Window(bool right, double x, double y, std::vector<float>* w) const {
    const cv::Mat& m = right ? r8_ : l8_;
    const int yc = static_cast<int>(std::lround(y));
    const int x0 = static_cast<int>(std::floor(x)) - r_;
    const double f = x - std::floor(x);
    if (yc - r_ < 0 || yc + r_ >= m.rows || x0 < 0 || x0 + n_ >= m.cols) return -1;
    w->resize(static_cast<size_t>(n_) * n_);
    double sum = 0;
    float* out = w->data();
    const float a = static_cast<float>(1 - f), b = static_cast<float>(f);
    for (int j = 0; j < n_; ++j) {
      const uchar* row = m.ptr<uchar>(yc - r_ + j) + x0;
      for (int i = 0; i < n_; ++i) {
        const float v = a * static_cast<float>(row[i]) + b * static_cast<float>(row[i + 1]);
        *out++ = v;
        sum += v;
      }
    }
    const float mean = static_cast<float>(sum / (n_ * n_));
    double ss = 0;
    for (float& v : *w) {
      v -= mean;
      ss += static_cast<double>(v) * v;
    }
    return ss;
  }
  // (1 − ZNCC) / 2 ∈ [0, 1] between a left window (from Window) and the right window at (x, y); false
  // if undefined (outside the image, or either window flat: no texture to compare).
  // With `sides` (from Sides: the −n side of the left primitive and the +n side, each with the edge
  // strip), the smallest of the distances over the whole window and over each side's half: at an
  // occluding contour only the occluder's side moves with the contour's disparity.
  bool Distance(const std::vector<float>& lw, double lss, double x, double y, double* d,
                const WindowSides* sides = nullptr) {
    if (lss < flat_ * lw.size()) return false;
    const double rss = Window(true, x, y, &tmp_);
    if (rss < flat_ * tmp_.size()) return false;
    double dot = 0;
    for (size_t k = 0; k < lw.size(); ++k) dot += static_cast<double>(lw[k]) * tmp_[k];
    *d = 0.5 * (1.0 - dot / std::sqrt(lss * rss));
    if (sides) {
      for (int h = 0; h < 2; ++h) {
        double part = 2;
        if (HalfDistance(lw, *sides, h, &part)) *d = std::min(*d, part);
      }
    }
    return true;
  }
  // Distance for several right windows on one row at once: d[c], ok[c] for the window at (xs[c], y),
  // c < count, the same values as Distance gives for each. A single window's sums are chains of
  // dependent additions that leave the core mostly idle; kLanes windows summed side by side (each in
  // its own order, so nothing is reassociated) overlap those chains.
  void DistancesAt(const std::vector<float>& lw, double lss, const double* xs, int count, double y,
                   const WindowSides* sides, double* d, char* ok) {
    std::fill(ok, ok + count, 0);
    if (lss < flat_ * lw.size()) return;
    const int yc = static_cast<int>(std::lround(y));
    if (yc - r_ < 0 || yc + r_ >= r8_.rows) return;
    int lane_of[kLanes];
    int lanes = 0;
    for (int c = 0; c < count; ++c) {
      const int x0 = static_cast<int>(std::floor(xs[c])) - r_;
      if (x0 < 0 || x0 + n_ >= r8_.cols) continue;  // as Window: the window leaves the image
      lane_of[lanes++] = c;
      if (lanes == kLanes) {
        LanesDistances(lw, lss, xs, lane_of, lanes, yc, sides, d, ok);
        lanes = 0;
      }
    }
    if (lanes > 0) LanesDistances(lw, lss, xs, lane_of, lanes, yc, sides, d, ok);
  }
  // The three distances of Distance separately: parts[0] the whole window, parts[1] / parts[2] the
  // −n / +n halves with the strip; 2 where a part is undefined. False if the whole is undefined.
  bool DistanceParts(const std::vector<float>& lw, double lss, double x, double y, const WindowSides& sides,
                     double parts[3]) {
    parts[0] = parts[1] = parts[2] = 2;
    if (!Distance(lw, lss, x, y, &parts[0])) return false;
    for (int h = 0; h < 2; ++h) HalfDistance(lw, sides, h, &parts[1 + h]);
    return true;
  }
  // The halves of a left window (lw, from Window) centred at (x, y) for a primitive with normal n:
  // window pixel k is on the −n side if its offset along n is <= 0.75 px, on the +n side if >= −0.75
  // (the strip between is on both).
  void Sides(double x, double y, cv::Point2d n, const std::vector<float>& lw, WindowSides* sides) const {
    const double fx = x - std::floor(x), fy = std::lround(y) - y;
    for (std::vector<int>& v : sides->pixels) v.clear();
    int k = 0;
    for (int j = -r_; j <= r_; ++j)
      for (int i = -r_; i <= r_; ++i, ++k) {
        const double d = (i - fx) * n.x + (j + fy) * n.y;
        if (d <= 0.75) sides->pixels[0].push_back(k);
        if (d >= -0.75) sides->pixels[1].push_back(k);
      }
    for (int h = 0; h < 2; ++h) {
      double cnt = 0, sum = 0, sq = 0;
      for (int q : sides->pixels[h]) {
        const double a = lw[static_cast<size_t>(q)];
        cnt += 1, sum += a, sq += a * a;
      }
      sides->n[h] = cnt;
      sides->sum[h] = sum;
      sides->var[h] = sq - sum * sum / cnt;
      sides->usable[h] = !(cnt < 0.35 * lw.size()) && !(sides->var[h] < flat_ * cnt);
    }
  }

 private:
  // (1 − ZNCC) / 2 over half h of the window (the left window lw against the right one in tmp_), into
  // *d; false (and *d untouched) if either side of that half is flat or the half is too small. The
  // left half's sums come from Sides; the right one's are summed here in window order.
  bool HalfDistance(const std::vector<float>& lw, const WindowSides& sides, int h, double* d) const {
    if (!sides.usable[h]) return false;
    double sr = 0, srr = 0, slr = 0;
    for (int q : sides.pixels[h]) {
      const double a = lw[static_cast<size_t>(q)], b = tmp_[static_cast<size_t>(q)];
      sr += b, srr += b * b, slr += a * b;
    }
    const double n = sides.n[h];
    const double vr = srr - sr * sr / n;
    if (vr < flat_ * n) return false;
    *d = 0.5 * (1.0 - (slr - sides.sum[h] * sr / n) / std::sqrt(sides.var[h] * vr));
    return true;
  }

  static constexpr int kLanes = 4;
  // DistancesAt for the windows xs[lane_of[c]], c < lanes (all inside the image, on row band yc):
  // Window's, Distance's and HalfDistance's arithmetic per lane, lane-innermost.
  void LanesDistances(const std::vector<float>& lw, double lss, const double* xs, const int* lane_of, int lanes, int yc,
                      const WindowSides* sides, double* d, char* ok) {
    const size_t nn = static_cast<size_t>(n_) * n_;
    lanes_.resize(nn * kLanes);
    int x0[kLanes];
    float wa[kLanes], wb[kLanes];
    double sum[kLanes], ss[kLanes], dot[kLanes];
    for (int c = 0; c < kLanes; ++c) {
      const double x = xs[lane_of[std::min(c, lanes - 1)]];  // unused lanes repeat the last one
      x0[c] = static_cast<int>(std::floor(x)) - r_;
      const double f = x - std::floor(x);
      wa[c] = static_cast<float>(1 - f), wb[c] = static_cast<float>(f);
      sum[c] = ss[c] = dot[c] = 0;
    }
    float* w = lanes_.data();  // w[k * kLanes + c]: pixel k of lane c's window
    for (int j = 0; j < n_; ++j) {
      const uchar* row = r8_.ptr<uchar>(yc - r_ + j);
      for (int i = 0; i < n_; ++i, w += kLanes) {
        for (int c = 0; c < kLanes; ++c) {
          const float v = wa[c] * static_cast<float>(row[x0[c] + i]) + wb[c] * static_cast<float>(row[x0[c] + i + 1]);
          w[c] = v;
          sum[c] += v;
        }
      }
    }
    float mean[kLanes];
    for (int c = 0; c < kLanes; ++c) mean[c] = static_cast<float>(sum[c] / (n_ * n_));
    w = lanes_.data();
    for (size_t k = 0; k < nn; ++k, w += kLanes) {
      const double a = lw[k];
      for (int c = 0; c < kLanes; ++c) {
        const float v = w[c] - mean[c];
        w[c] = v;
        ss[c] += static_cast<double>(v) * v;
        dot[c] += a * v;
      }
    }
    double part[2][kLanes];
    bool has_part[2][kLanes] = {};
    for (int h = 0; sides != nullptr && h < 2; ++h) LanesHalfDistances(lw, *sides, h, part[h], has_part[h]);
    for (int c = 0; c < lanes; ++c) {
      if (ss[c] < flat_ * nn) continue;
      const int out = lane_of[c];
      d[out] = 0.5 * (1.0 - dot[c] / std::sqrt(lss * ss[c]));
      for (int h = 0; sides != nullptr && h < 2; ++h)
        if (has_part[h][c]) d[out] = std::min(d[out], part[h][c]);
      ok[out] = 1;
    }
  }
  // HalfDistance for the kLanes windows in lanes_.
  void LanesHalfDistances(const std::vector<float>& lw, const WindowSides& sides, int h, double* part,
                          bool* has) const {
    if (!sides.usable[h]) return;
    double sr[kLanes] = {}, srr[kLanes] = {}, slr[kLanes] = {};
    for (int q : sides.pixels[h]) {
      const double a = lw[static_cast<size_t>(q)];
      const float* w = lanes_.data() + static_cast<size_t>(q) * kLanes;
      for (int c = 0; c < kLanes; ++c) {
        const double b = w[c];
        sr[c] += b, srr[c] += b * b, slr[c] += a * b;
      }
    }
    const double n = sides.n[h];
    for (int c = 0; c < kLanes; ++c) {
      const double vr = srr[c] - sr[c] * sr[c] / n;
      if (vr < flat_ * n) continue;
      part[c] = 0.5 * (1.0 - (slr[c] - sides.sum[h] * sr[c] / n) / std::sqrt(sides.var[h] * vr));
      has[c] = true;
    }
  }

  int r_, n_;
  bool ok_ = false;
  cv::Mat l8_, r8_;                    // the grey images (CV_8UC1), shared with the caller
  std::vector<float> tmp_, acc_;       // scratch: a right window; the row scan's per-row sums
  std::vector<float> lanes_;           // scratch: DistancesAt's right windows, interleaved
  std::vector<float> band_;            // scratch: the row scan's band of the right image
  std::vector<int> col_sum_, col_sq_;  // scratch: its column sums and sums of squares
  std::vector<double> dot_, rss_;      // the row scan's cross terms and right windows' sums of squares
  static constexpr double flat_ = 1.0;

 public:
  bool LeftFlat(double lss, size_t n) const {
    return lss < flat_ * n;
  }  // variance per pixel below 1 grey level²: a flat window
};

// Right primitives of each row bucket sorted by x, so that a left primitive visits only those whose
// centre can give a disparity in range instead of the whole row (most of a row is out of range).
class RowsByX {
 public:
  RowsByX(const std::vector<Primitive2D>& right, const std::vector<std::vector<int>>& rows) : rows_(rows.size()) {
    for (size_t r = 0; r < rows.size(); ++r) {
      for (int j : rows[r]) rows_[r].push_back({right[static_cast<size_t>(j)].pos.x, j});
      std::sort(rows_[r].begin(), rows_[r].end());
    }
  }
  // The right primitives of `row` with centre x in [x0, x1], in ascending index: the order of the row
  // bucket, which the hypotheses keep.
  void Collect(int row, double x0, double x1, std::vector<int>* js) const {
    js->clear();
    const std::vector<std::pair<double, int>>& v = rows_[static_cast<size_t>(row)];
    auto it = std::lower_bound(v.begin(), v.end(), std::make_pair(x0, -1));
    for (; it != v.end() && it->first <= x1; ++it) js->push_back(it->second);
    std::sort(js->begin(), js->end());
  }

 private:
  std::vector<std::vector<std::pair<double, int>>> rows_;
};

}  // namespace

void StereoMatchParams::ValidateOrThrow() const {
  if (!std::isfinite(min_disparity)) Bad("min_disparity", "a finite value", min_disparity);
  if (!(max_disparity >= min_disparity) || !std::isfinite(max_disparity))
    Bad("max_disparity", ">= min_disparity", max_disparity);
  if (!(epipolar_tolerance >= 0) || epipolar_tolerance > 100)
    Bad("epipolar_tolerance", "[0, 100] px", epipolar_tolerance);
  if (!(min_crossing_angle >= 0 && min_crossing_angle < M_PI / 2))
    Bad("min_crossing_angle", "[0, pi/2) rad", min_crossing_angle);
  if (!(segment_fraction > 0 && segment_fraction <= 1)) Bad("segment_fraction", "(0, 1]", segment_fraction);
  if (!(max_distance > 0 && max_distance <= 1)) Bad("max_distance", "(0, 1]", max_distance);
  if (!(flow_epsilon > 0)) Bad("flow_epsilon", "> 0 px/frame", flow_epsilon);
  weights.ValidateOrThrow("StereoMatchParams");
  if (patch_radius < 0 || patch_radius > 15) Bad("patch_radius", "0..15 px", patch_radius);
  if (!(uniqueness_ratio > 0 && uniqueness_ratio <= 1)) Bad("uniqueness_ratio", "(0, 1]", uniqueness_ratio);
  if (!(uniqueness_gap >= 0)) Bad("uniqueness_gap", ">= 0 px", uniqueness_gap);
  if (!(lr_tolerance >= 0)) Bad("lr_tolerance", ">= 0 px", lr_tolerance);
  if (!(patch_search_above >= 0)) Bad("patch_search_above", ">= 0", patch_search_above);
  if (!(max_patch_distance > 0 && max_patch_distance <= 1)) Bad("max_patch_distance", "(0, 1]", max_patch_distance);
  if (!(subpixel_max > 0 && subpixel_max <= 1)) Bad("subpixel_max", "(0, 1] px", subpixel_max);
  if (subpixel_reach < 1 || subpixel_reach > 8) Bad("subpixel_reach", "1..8 px", subpixel_reach);
  if (!(vote_tolerance > 0 && std::isfinite(vote_tolerance))) Bad("vote_tolerance", "> 0 px", vote_tolerance);
  if (vote_min_support < 1 || vote_min_support > 100) Bad("vote_min_support", "1..100", vote_min_support);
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
  return MatchStereo(left, right, p, StereoImages{});
}

StereoMatches MatchStereo(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                          const StereoMatchParams& p, const StereoImages& images) {
  p.ValidateOrThrow();
  if (!images.left.empty() &&
      (images.left.type() != CV_8UC1 || images.right.type() != CV_8UC1 || images.left.size() != images.right.size())) {
    throw std::invalid_argument("MatchStereo: images must be two CV_8UC1 grey images of one size");
  }
  PatchCue patch(images, p.patch_radius);
  std::vector<float> lwin;
  std::vector<double> scan;
  WindowSides lside;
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
  // A candidate's x* lies within tolerance / sin_min + max_half of its centre (|dy| <= tolerance +
  // h sin θ, x* − x = dy cos θ / sin θ), so centres outside the disparity range widened by that (and
  // 1 px against rounding) cannot pass; an unbounded width (sin_min = 0) visits whole rows.
  const RowsByX rows_by_x(right, rows);
  const double slack = p.epipolar_tolerance / sin_min + max_half + 1.0;
  const bool windowed = std::isfinite(slack);
  std::vector<int> row_js;

  // The right primitives whose patch crosses a left primitive's row with a disparity in range
  // (j, x*, dy), in row-bucket order, for all left primitives first: their number bounds the
  // hypotheses, which are then written into storage reserved once (growing it by doubling copied
  // every hypothesis again and touched fresh pages at each step: a fifth of the match time on Aloe).
  struct Crossing {
    int j;
    double xs, dy;
  };
  std::vector<Crossing> crossings;
  std::vector<int> crossings_first(left.size() + 1, 0);
  for (size_t i = 0; i < left.size(); ++i) {
    const Primitive2D& l = left[i];
    const int r0 = std::max(0, static_cast<int>(std::floor(l.pos.y - reach)));
    const int r1 = std::min(max_row, static_cast<int>(std::floor(l.pos.y + reach)));
    for (int row = r0; row <= r1; ++row) {
      if (windowed) {
        rows_by_x.Collect(row, l.pos.x - p.max_disparity - slack, l.pos.x - p.min_disparity + slack, &row_js);
      } else {
        row_js = rows[row];
      }
      for (int j : row_js) {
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
        crossings.push_back({j, xs, dy});
      }
    }
    crossings_first[i + 1] = static_cast<int>(crossings.size());
  }
  out.hypotheses.reserve(crossings.size() + left.size());  // + at most one patch-search hypothesis each

  std::vector<StereoHypothesis> cands;
  std::vector<double> cand_x, cand_patch;
  std::vector<char> cand_has;
  for (int i = 0; i < static_cast<int>(left.size()); ++i) {
    const Primitive2D& l = left[i];
    cands.clear();
    const double lss = patch.ok() ? patch.Window(false, l.pos.x, l.pos.y, &lwin) : -1;
    if (lss > 0 && p.patch_sides) patch.Sides(l.pos.x, l.pos.y, l.normal(), lwin, &lside);
    const WindowSides* sides = p.patch_sides ? &lside : nullptr;
    for (int k = crossings_first[i]; k < crossings_first[i + 1]; ++k) {
      const Crossing& x = crossings[static_cast<size_t>(k)];
      StereoHypothesis hyp;
      hyp.left = i;
      hyp.right = x.j;
      hyp.disparity = l.pos.x - x.xs;
      hyp.right_point = {x.xs, l.pos.y};
      hyp.row_offset = x.dy;
      hyp.d = ComputeModalityDistances(l, right[x.j], p.flow_epsilon);
      cands.push_back(hyp);
    }
    // The patch cue of all candidates at once (PatchCue::DistancesAt), then their combined distance.
    if (lss > 0) {
      cand_x.clear();
      for (const StereoHypothesis& h : cands) cand_x.push_back(h.right_point.x);
      cand_patch.resize(cands.size());
      cand_has.resize(cands.size());
      patch.DistancesAt(lwin, lss, cand_x.data(), static_cast<int>(cands.size()), l.pos.y, sides, cand_patch.data(),
                        cand_has.data());
      for (size_t c = 0; c < cands.size(); ++c) {
        cands[c].d.has_patch = cand_has[c] != 0;
        if (cand_has[c]) cands[c].d.patch = cand_patch[c];
      }
    }
    for (StereoHypothesis& h : cands) {
      h.distance = CombinedDistance(h.d, p.weights);
      h.internal_confidence = 1.0 - h.distance;
    }
    cands.erase(std::remove_if(cands.begin(), cands.end(),
                               [&p](const StereoHypothesis& h) { return !(h.distance <= p.max_distance); }),
                cands.end());
    // Patch search along the row: the best patch position over the whole disparity range, added as a
    // hypothesis when no primitive hypothesis lies within 1 px of it (the right image's primitives do
    // not always sample the corresponding contour point). Its right primitive is the nearest one to
    // the found point, for the other cues and for 3D.
    double best_patch = 2;
    for (const StereoHypothesis& h : cands)
      if (h.d.has_patch) best_patch = std::min(best_patch, h.d.patch);
    if (p.patch_search && lss > 0 && !patch.LeftFlat(lss, lwin.size()) && best_patch > p.patch_search_above) {
      const int xl = static_cast<int>(std::floor(l.pos.x));
      const double frac = l.pos.x - xl;  // right column x ⇔ disparity x_l − x
      const int c0 = std::max(0, static_cast<int>(std::ceil(xl + frac - p.max_disparity)));
      const int c1 = std::min(static_cast<int>(std::floor(l.pos.x - p.min_disparity)), 1 << 20);
      patch.DistancesAlongRow(lwin, lss, c0, c1, l.pos.y, &scan);
      int best_c = -1;
      double best_v = 2;
      for (int c = c0; c <= c1; ++c) {
        const double v = scan[static_cast<size_t>(c - c0)];
        if (v < best_v) best_v = v, best_c = c;
      }
      if (best_c > c0 && best_c < c1 && best_v <= 1) {
        const double a = scan[best_c - 1 - c0], b = scan[best_c - c0], c = scan[best_c + 1 - c0];
        const double curv = a - 2 * b + c;
        const double delta = (a <= 1 && c <= 1 && curv > 1e-12) ? std::clamp(0.5 * (a - c) / curv, -0.5, 0.5) : 0.0;
        const double xs = best_c + delta;
        const double disparity = l.pos.x - xs;
        bool covered = false;
        for (const StereoHypothesis& h : cands) covered |= std::abs(h.disparity - disparity) <= 1.0;
        if (!covered) {
          // Nearest right primitive to (xs, y) within half a patch.
          int jn = -1;
          double dn = 0.25 * reach * reach;
          const int q0 = std::max(0, static_cast<int>(std::floor(l.pos.y - 0.5 * reach)));
          const int q1 = std::min(max_row, static_cast<int>(std::floor(l.pos.y + 0.5 * reach)));
          for (int row = q0; row <= q1; ++row)
            for (int j : rows[row]) {
              const double dx = right[j].pos.x - xs, dy = right[j].pos.y - l.pos.y;
              if (dx * dx + dy * dy < dn) dn = dx * dx + dy * dy, jn = j;
            }
          if (jn >= 0) {
            StereoHypothesis hyp;
            hyp.left = i;
            hyp.right = jn;
            hyp.disparity = disparity;
            hyp.right_point = {xs, l.pos.y};
            hyp.row_offset = l.pos.y - right[jn].pos.y;
            hyp.d = ComputeModalityDistances(l, right[jn], p.flow_epsilon);
            hyp.d.has_patch = patch.Distance(lwin, lss, xs, l.pos.y, &hyp.d.patch, sides);
            hyp.distance = CombinedDistance(hyp.d, p.weights);
            hyp.internal_confidence = 1.0 - hyp.distance;
            hyp.from_patch_search = true;
            if (hyp.distance <= p.max_distance) cands.push_back(hyp);
          }
        }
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

void RefineSubpixel(const std::vector<Primitive2D>& left, const StereoMatchParams& p, const StereoImages& images,
                    const std::vector<int>& which, StereoMatches* m) {
  PatchCue patch(images, p.patch_radius);
  if (!patch.ok()) return;
  std::vector<float> lwin;
  WindowSides lside;
  std::vector<double> cost, xs;
  std::vector<char> cost_ok;
  for (int b : which) {
    if (b < 0 || b >= static_cast<int>(m->hypotheses.size())) continue;
    StereoHypothesis& s = m->hypotheses[b];
    if (s.left < 0 || s.left >= static_cast<int>(left.size())) continue;
    const Primitive2D& l = left[s.left];
    const double lss = patch.Window(false, l.pos.x, l.pos.y, &lwin);
    if (lss <= 0) continue;
    if (p.subpixel_reach <= 1 && !p.subpixel_sides) {
      double c[3];
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) ok = patch.Distance(lwin, lss, s.right_point.x + (k - 1), l.pos.y, &c[k]);
      if (!ok) continue;
      const double curv = c[0] - 2 * c[1] + c[2];
      if (!(curv > 1e-9)) continue;
      const double delta = 0.5 * (c[0] - c[2]) / curv;
      if (std::abs(delta) > p.subpixel_max) continue;
      s.right_point.x += delta;
      s.disparity -= delta;
      continue;
    }
    // The search variant: the patch cost at x* + k, k = −R..R (one part of the window throughout:
    // with subpixel_sides the part, whole or a half, that is best at x*), the parabola through the
    // smallest interior sample and its two neighbours.
    const int R = std::max(1, p.subpixel_reach);
    if (p.subpixel_sides) patch.Sides(l.pos.x, l.pos.y, l.normal(), lwin, &lside);
    cost.assign(2 * R + 1, 2.0);
    int part = 0;
    double parts[3];
    if (p.subpixel_sides) {
      if (!patch.DistanceParts(lwin, lss, s.right_point.x, l.pos.y, lside, parts)) continue;
      part = static_cast<int>(std::min_element(parts, parts + 3) - parts);
    }
    bool ok = true;
    if (p.subpixel_sides) {
      for (int k = -R; k <= R && ok; ++k) {
        ok = patch.DistanceParts(lwin, lss, s.right_point.x + k, l.pos.y, lside, parts);
        if (ok) cost[k + R] = parts[part];
      }
    } else {
      xs.resize(cost.size());
      for (int k = -R; k <= R; ++k) xs[k + R] = s.right_point.x + k;
      cost_ok.resize(cost.size());
      patch.DistancesAt(lwin, lss, xs.data(), 2 * R + 1, l.pos.y, nullptr, cost.data(), cost_ok.data());
      ok = std::all_of(cost_ok.begin(), cost_ok.end(), [](char c) { return c != 0; });
    }
    if (!ok) continue;
    const int k0 = static_cast<int>(std::min_element(cost.begin() + 1, cost.end() - 1) - cost.begin());
    if (cost[k0] > 1 || cost[k0 - 1] > 1 || cost[k0 + 1] > 1) continue;
    const double curv = cost[k0 - 1] - 2 * cost[k0] + cost[k0 + 1];
    if (!(curv > 1e-9)) continue;
    const double delta = 0.5 * (cost[k0 - 1] - cost[k0 + 1]) / curv;
    if (std::abs(delta) > p.subpixel_max) continue;
    const double shift = (k0 - R) + delta;
    s.right_point.x += shift;
    s.disparity -= shift;
  }
}

void MultiHypothesisParams::ValidateOrThrow() const {
  const auto bad = [](const std::string& field, const std::string& expected, double got) {
    std::ostringstream os;
    os << "MultiHypothesisParams." << field << ": expected " << expected << " (got " << got << ")";
    throw std::invalid_argument(os.str());
  };
  if (max_hypotheses < 1 || max_hypotheses > 16) bad("max_hypotheses", "1..16", max_hypotheses);
  if (!(margin >= 0 && margin <= 1)) bad("margin", "a distance in [0, 1]", margin);
  if (!(min_separation >= 0 && std::isfinite(min_separation)))
    bad("min_separation", "a finite disparity >= 0 px", min_separation);
}

std::vector<std::vector<int>> SelectAlternatives(const StereoMatches& m, const StereoMatchParams& match,
                                                 const MultiHypothesisParams& p,
                                                 const std::vector<int>* before_filter) {
  p.ValidateOrThrow();
  const int nl = static_cast<int>(m.best.size());
  if (before_filter != nullptr && static_cast<int>(before_filter->size()) != nl) {
    throw std::invalid_argument("SelectAlternatives: before_filter and best differ in size");
  }
  std::vector<std::vector<int>> out(nl);
  if (p.max_hypotheses <= 1) return out;
  std::vector<double> kept_disp;
  for (int i = 0; i < nl; ++i) {
    const int b = m.best[i];
    int anchor = b;  // the hypothesis the margin is measured from
    kept_disp.clear();
    if (b >= 0) {
      kept_disp.push_back(m.hypotheses[b].disparity);
    } else if (p.include_unmatched && before_filter != nullptr && (*before_filter)[i] >= 0) {
      anchor = (*before_filter)[i];
    } else {
      continue;
    }
    const StereoHypothesis& sb = m.hypotheses[anchor];
    if (b < 0 && sb.d.has_patch && sb.d.patch > match.max_patch_distance) continue;
    // Hypotheses are in ascending d_m order: the first that qualify are the closest to the best.
    for (int h = m.first[i]; h < m.first[i + 1] && static_cast<int>(kept_disp.size()) < p.max_hypotheses; ++h) {
      const StereoHypothesis& s = m.hypotheses[h];
      if (h == b || s.rejected || s.distance > sb.distance + p.margin) continue;
      if (s.d.has_patch && s.d.patch > match.max_patch_distance) continue;  // the best's own patch gate
      bool distinct = true;
      for (double d : kept_disp) distinct &= std::abs(s.disparity - d) > p.min_separation;
      if (!distinct) continue;
      kept_disp.push_back(s.disparity);
      out[i].push_back(h);
    }
  }
  return out;
}

int FilterMatches(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                  const StereoMatchParams& p, const StereoImages& images, StereoMatches* m) {
  p.ValidateOrThrow();
  const int nl = static_cast<int>(m->best.size());
  if (nl != static_cast<int>(left.size())) {
    throw std::invalid_argument("FilterMatches: matches and left primitives differ in size");
  }
  int dropped = 0;
  std::vector<int> keep = m->best;
  // Uniqueness: the best must beat every clearly different disparity by the ratio.
  if (p.uniqueness_ratio < 1) {
    for (int i = 0; i < nl; ++i) {
      const int b = m->best[i];
      if (b < 0) continue;
      const StereoHypothesis& sb = m->hypotheses[b];
      double second = 2.0;
      for (int h = m->first[i]; h < m->first[i + 1]; ++h) {
        const StereoHypothesis& s = m->hypotheses[h];
        if (h == b || s.rejected || std::abs(s.disparity - sb.disparity) <= p.uniqueness_gap) continue;
        second = std::min(second, s.distance);
      }
      if (second <= 1.0 && sb.distance > p.uniqueness_ratio * second) keep[i] = -1;
    }
  }
  if (p.max_patch_distance < 1) {
    for (int i = 0; i < nl; ++i) {
      const int b = m->best[i];
      if (b >= 0 && m->hypotheses[b].d.has_patch && m->hypotheses[b].d.patch > p.max_patch_distance) keep[i] = -1;
    }
  }
  // Left-right: the right primitive's own best choice over all left primitives.
  if (p.left_right_check) {
    std::vector<int> rbest(right.size(), -1);
    for (int h = 0; h < static_cast<int>(m->hypotheses.size()); ++h) {
      const StereoHypothesis& s = m->hypotheses[h];
      if (s.rejected || s.right < 0 || s.right >= static_cast<int>(right.size())) continue;
      int& rb = rbest[s.right];
      if (rb < 0 || s.distance < m->hypotheses[rb].distance) rb = h;
    }
    for (int i = 0; i < nl; ++i) {
      const int b = m->best[i];
      if (b < 0 || keep[i] < 0) continue;
      const StereoHypothesis& sb = m->hypotheses[b];
      const int rb = rbest[sb.right];
      if (rb >= 0 && std::abs(m->hypotheses[rb].disparity - sb.disparity) > p.lr_tolerance) keep[i] = -1;
    }
  }
  for (int i = 0; i < nl; ++i) {
    if (m->best[i] >= 0 && keep[i] < 0) ++dropped;
    m->best[i] = keep[i];
  }
  // Sub-pixel: parabola through the patch cost at x* − 1, x*, x* + 1.
  if (p.subpixel_refine) {
    std::vector<int> which;
    for (int i = 0; i < nl; ++i)
      if (m->best[i] >= 0) which.push_back(m->best[i]);
    RefineSubpixel(left, p, images, which, m);
  }
  return dropped;
}

namespace {

// The disparity most of `d` agree on: the value with the most others within tol (ties: the first),
// returned as the median of its supporters; *support = their number (0 if d is empty).
double Consensus(std::vector<double> d, double tol, int* support) {
  *support = 0;
  if (d.empty()) return 0;
  std::sort(d.begin(), d.end());
  int best_lo = 0, best_hi = 0;  // supporters [lo, hi)
  int lo = 0, hi = 0;
  for (size_t k = 0; k < d.size(); ++k) {
    while (d[lo] < d[k] - tol) ++lo;
    while (hi < static_cast<int>(d.size()) && d[hi] <= d[k] + tol) ++hi;
    if (hi - lo > best_hi - best_lo) best_lo = lo, best_hi = hi;
  }
  *support = best_hi - best_lo;
  const int n = best_hi - best_lo;
  return n % 2 ? d[best_lo + n / 2] : 0.5 * (d[best_lo + n / 2 - 1] + d[best_lo + n / 2]);
}

// vote_search: the patch-cost minimum over the columns within vote_tolerance of the consensus c,
// parabola sub-pixel, as a hypothesis with the nearest right primitive (within 0.5 · reach as the
// patch search) if it passes the patch gate; false if none.
bool VoteSearch(const Primitive2D& l, const std::vector<Primitive2D>& right, const StereoMatchParams& p, double c,
                PatchCue* patch, std::vector<float>* lwin, WindowSides* lside, StereoHypothesis* out) {
  const double lss = patch->Window(false, l.pos.x, l.pos.y, lwin);
  if (lss <= 0 || patch->LeftFlat(lss, lwin->size())) return false;
  if (p.patch_sides) patch->Sides(l.pos.x, l.pos.y, l.normal(), *lwin, lside);
  const WindowSides* sides = p.patch_sides ? lside : nullptr;
  const double x0 = l.pos.x - c;  // right column of the consensus
  const int k_max = static_cast<int>(std::floor(p.vote_tolerance));
  double cost[64];
  const int n = std::min(2 * k_max + 1, 63);
  int kb = -1;
  for (int k = 0; k < n; ++k) {
    const double x = x0 + (k - k_max);
    const double d = l.pos.x - x;
    if (d < p.min_disparity || d > p.max_disparity || !patch->Distance(*lwin, lss, x, l.pos.y, &cost[k], sides)) {
      cost[k] = 2;
    }
    if (cost[k] <= 1 && (kb < 0 || cost[k] < cost[kb])) kb = k;
  }
  if (kb < 0 || cost[kb] > p.max_patch_distance) return false;
  double delta = 0;
  if (kb > 0 && kb < n - 1 && cost[kb - 1] <= 1 && cost[kb + 1] <= 1) {
    const double curv = cost[kb - 1] - 2 * cost[kb] + cost[kb + 1];
    if (curv > 1e-12) delta = std::clamp(0.5 * (cost[kb - 1] - cost[kb + 1]) / curv, -0.5, 0.5);
  }
  const double xs = x0 + (kb - k_max) + delta;
  int jn = -1;
  double best_d2 = 1e300;
  for (int j = 0; j < static_cast<int>(right.size()); ++j) {
    const double dx = right[j].pos.x - xs, dy = right[j].pos.y - l.pos.y;
    if (std::abs(dy) > 8 || std::abs(dx) > 8) continue;
    if (dx * dx + dy * dy < best_d2) best_d2 = dx * dx + dy * dy, jn = j;
  }
  const double reach = p.epipolar_tolerance + p.segment_fraction * l.rho;
  if (jn < 0 || best_d2 > 0.25 * reach * reach) return false;
  out->right = jn;
  out->disparity = l.pos.x - xs;
  out->right_point = {xs, l.pos.y};
  out->row_offset = l.pos.y - right[jn].pos.y;
  out->d = ComputeModalityDistances(l, right[jn], p.flow_epsilon);
  out->d.has_patch = patch->Distance(*lwin, lss, xs, l.pos.y, &out->d.patch, sides);
  out->distance = CombinedDistance(out->d, p.weights);
  out->internal_confidence = 1.0 - out->distance;
  out->from_patch_search = true;
  return out->d.has_patch && out->d.patch <= p.max_patch_distance;
}

}  // namespace

int ContourDisparityVote(const std::vector<Primitive2D>& left, const std::vector<Primitive2D>& right,
                         const std::vector<std::vector<int>>& neighbours, const StereoMatchParams& p,
                         const StereoImages& images, StereoMatches* m, std::vector<int>* indices) {
  p.ValidateOrThrow();
  if (!p.contour_vote) return 0;
  const int nl = static_cast<int>(m->best.size());
  if (nl != static_cast<int>(left.size()) || nl != static_cast<int>(neighbours.size())) {
    throw std::invalid_argument("ContourDisparityVote: matches, left primitives and neighbours differ in size");
  }
  const std::vector<int> best = m->best;  // the votes, frozen
  std::vector<int> next = best;
  std::vector<double> votes;
  std::vector<int> refine;
  int changed = 0;
  PatchCue patch(p.vote_search ? images : StereoImages{}, p.patch_radius);
  std::vector<float> lwin;
  WindowSides lside;
  std::vector<std::pair<int, StereoHypothesis>> added;  // (left, hypothesis) found by vote_search
  for (int i = 0; i < nl; ++i) {
    if (best[i] < 0 && !p.vote_rescue) continue;
    votes.clear();
    for (int j : neighbours[i]) {
      if (j < 0 || j >= nl) throw std::invalid_argument("ContourDisparityVote: a neighbour index is out of range");
      if (best[j] >= 0) votes.push_back(m->hypotheses[best[j]].disparity);
    }
    int support = 0;
    const double c = Consensus(votes, p.vote_tolerance, &support);
    if (support < p.vote_min_support || 2 * support <= static_cast<int>(votes.size())) continue;
    if (best[i] >= 0 && std::abs(m->hypotheses[best[i]].disparity - c) <= p.vote_tolerance) continue;
    // The best hypothesis near the consensus (ascending d_m: the first that qualifies).
    int pick = -1;
    for (int h = m->first[i]; h < m->first[i + 1]; ++h) {
      const StereoHypothesis& s = m->hypotheses[h];
      if (s.rejected || std::abs(s.disparity - c) > p.vote_tolerance) continue;
      if (s.d.has_patch && s.d.patch > p.max_patch_distance) continue;
      pick = h;
      break;
    }
    if (pick >= 0) {
      next[i] = pick;
      refine.push_back(pick);
      ++changed;
      continue;
    }
    StereoHypothesis found;
    if (patch.ok() && VoteSearch(left[i], right, p, c, &patch, &lwin, &lside, &found)) {
      found.left = i;
      added.emplace_back(i, found);
      next[i] = -1;  // set below, once the hypothesis has its index
      ++changed;
    } else if (best[i] >= 0 && p.vote_drop) {
      next[i] = -1;
      ++changed;
    }
  }
  m->best = next;
  if (!added.empty()) {
    // Insert each found hypothesis (at most one per left primitive) into its primitive's range, kept
    // in ascending d_m, and make it the best: in place, merging from the back (a new vector of all
    // hypotheses per frame made the next frame's matching markedly slower: allocator churn).
    std::vector<int> extra_of(nl, -1);
    for (size_t k = 0; k < added.size(); ++k) extra_of[added[k].first] = static_cast<int>(k);
    std::vector<char> picked(nl, 0);
    for (int h : refine) picked[m->hypotheses[h].left] = 1;
    const int H = static_cast<int>(m->hypotheses.size()), E = static_cast<int>(added.size());
    // The caller's indices as (left primitive, rank in its range), to be placed again below.
    std::vector<std::pair<int, int>> keep;
    if (indices) {
      for (int h : *indices) {
        if (h < 0 || h >= H) {
          keep.emplace_back(-1, -1);
        } else {
          const int i = m->hypotheses[h].left;
          keep.emplace_back(i, h - m->first[i]);
        }
      }
    }
    m->hypotheses.resize(H + E);
    int shift = E;  // extras at primitives <= i, while walking i downwards
    for (int i = nl - 1; i >= 0; --i) {
      const int f0 = m->first[i], f1 = m->first[i + 1];
      if (extra_of[i] < 0) {
        if (shift > 0) {
          for (int h = f1 - 1; h >= f0; --h) m->hypotheses[h + shift] = m->hypotheses[h];
          if (m->best[i] >= 0) m->best[i] += shift;
        }
      } else {
        const StereoHypothesis& x = added[extra_of[i]].second;
        int w = f1 + shift - 1, h = f1 - 1;
        bool placed = false;
        while (w >= f0 + shift - 1 && w >= 0) {
          if (!placed && (h < f0 || !(x.distance < m->hypotheses[h].distance))) {
            m->hypotheses[w] = x;
            m->best[i] = w;
            placed = true;
          } else {
            m->hypotheses[w] = m->hypotheses[h--];
          }
          if (h < f0 && placed) break;
          --w;
        }
        --shift;
      }
      m->first[i + 1] = f1 + shift + (extra_of[i] >= 0 ? 1 : 0);
    }
    refine.clear();
    for (int i = 0; i < nl; ++i)
      if ((picked[i] || extra_of[i] >= 0) && m->best[i] >= 0) refine.push_back(m->best[i]);
    if (indices) {
      for (size_t k = 0; k < keep.size(); ++k) {
        const auto [i, r] = keep[k];
        if (i < 0) continue;
        // The added hypothesis (the best of i, if i has one) sits at rank m->best[i] − first[i].
        const int at = extra_of[i] >= 0 ? m->best[i] - m->first[i] : (1 << 30);
        (*indices)[k] = m->first[i] + r + (r >= at ? 1 : 0);
      }
    }
  }
  if (p.subpixel_refine && !refine.empty()) RefineSubpixel(left, p, images, refine, m);
  return changed;
}

}  // namespace tb
