#include "algorithms/perception/primitive2d.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "algorithms/perception/local_signal.h"

namespace tb {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& expected, double got) {
  std::ostringstream os;
  os << "PrimitiveParams." << field << ": expected " << expected << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

// The nearest pixel index of a coordinate by truncating v + 0.5: the rounding every measured result of
// this file used. For v >= 0 (our coordinates) it is round-half-up, and differs from std::lround only
// where v + 0.5 rounds in double (v = 0.5 - 2^-54) and for v < 0, so it stays.
inline int RoundHalfUp(double v) {
  return static_cast<int>(v + 0.5);  // NOLINT(bugprone-incorrect-roundings): the measured rounding, see above
}

// Bilinear sample of a CV_32F map; (x, y) must lie in [0, cols−1] × [0, rows−1].
inline double Bilinear(const cv::Mat& m, double x, double y) {
  const int x0 = std::min(static_cast<int>(x), m.cols - 2);
  const int y0 = std::min(static_cast<int>(y), m.rows - 2);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = m.ptr<float>(y0) + x0;
  const float* r1 = m.ptr<float>(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

inline bool Inside(const cv::Mat& m, double x, double y) {
  return x >= 0 && y >= 0 && x <= m.cols - 1 && y <= m.rows - 1;
}

// Unit normal of the structure (direction of the odd response) at the nearest pixel; false if the
// response vanishes there.
inline bool NormalAt(const LocalSignal& s, double x, double y, double* nx, double* ny) {
  const int xi = RoundHalfUp(x), yi = RoundHalfUp(y);  // x, y >= 0
  const double ox = s.odd_x.at<float>(yi, xi), oy = s.odd_y.at<float>(yi, xi);
  const double r = std::sqrt(ox * ox + oy * oy);
  if (r < 1e-9) return false;
  *nx = ox / r;
  *ny = oy / r;
  return true;
}

// Bilinear interpolation of the odd vector after aligning the signs of the four samples ([P]'s
// "shift θ by π so all differences are < π/2", done on the vectors; the even part is sign-free).
void SampleResponses(const LocalSignal& s, double x, double y, double* ox, double* oy, double* e) {
  const int x0 = std::min(static_cast<int>(x), s.even.cols - 2);
  const int y0 = std::min(static_cast<int>(y), s.even.rows - 2);
  const double fx = x - x0, fy = y - y0;
  const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  const int px[4] = {x0, x0 + 1, x0, x0 + 1}, py[4] = {y0, y0, y0 + 1, y0 + 1};
  double vx[4], vy[4];
  int ref = 0;
  double best = -1;
  for (int k = 0; k < 4; ++k) {
    vx[k] = s.odd_x.at<float>(py[k], px[k]);
    vy[k] = s.odd_y.at<float>(py[k], px[k]);
    const double mag = w[k] * std::sqrt(vx[k] * vx[k] + vy[k] * vy[k]);
    if (mag > best) {
      best = mag;
      ref = k;
    }
  }
  double sx = 0, sy = 0, se = 0;
  for (int k = 0; k < 4; ++k) {
    const double sign = (vx[k] * vx[ref] + vy[k] * vy[ref]) < 0 ? -1.0 : 1.0;
    sx += w[k] * sign * vx[k];
    sy += w[k] * sign * vy[k];
    se += w[k] * s.even.at<float>(py[k], px[k]);
  }
  *ox = sx;
  *oy = sy;
  *e = se;
}

struct Candidate {
  double x, y;
  double amplitude;
  double origin_variance, line_variance;
};

// Spatial hash over the image with square cells, for "anyone accepted within r?" queries.
class PointGrid {
 public:
  PointGrid(cv::Size size, double cell, size_t capacity)
      : cell_(cell),
        cols_(static_cast<int>(size.width / cell) + 1),
        rows_(static_cast<int>(size.height / cell) + 1),
        head_(static_cast<size_t>(cols_) * rows_, -1) {
    next_.reserve(capacity);
    xs_.reserve(capacity);
    ys_.reserve(capacity);
  }
  void Add(double x, double y) {
    const int c = Cell(x, y);
    next_.push_back(head_[c]);
    head_[c] = static_cast<int>(xs_.size());
    xs_.push_back(x);
    ys_.push_back(y);
  }
  // True if some added point lies strictly closer than r (r <= cell) to (x, y).
  bool AnyWithin(double x, double y, double r) const {
    const int cx = static_cast<int>(x / cell_), cy = static_cast<int>(y / cell_);
    for (int j = std::max(0, cy - 1); j <= std::min(rows_ - 1, cy + 1); ++j) {
      for (int i = std::max(0, cx - 1); i <= std::min(cols_ - 1, cx + 1); ++i) {
        for (int id = head_[j * cols_ + i]; id >= 0; id = next_[id]) {
          const double dx = xs_[id] - x, dy = ys_[id] - y;
          if (dx * dx + dy * dy < r * r) return true;
        }
      }
    }
    return false;
  }

 private:
  int Cell(double x, double y) const {
    const int i = std::clamp(static_cast<int>(x / cell_), 0, cols_ - 1);
    const int j = std::clamp(static_cast<int>(y / cell_), 0, rows_ - 1);
    return j * cols_ + i;
  }
  double cell_;
  int cols_, rows_;
  std::vector<int> head_, next_;
  std::vector<double> xs_, ys_;
};

double WrapOrientation(double a) {
  a = std::fmod(a, M_PI);
  if (a < 0) a += M_PI;
  if (a >= M_PI) a -= M_PI;
  return a;
}

cv::Vec3d Rgb01(const int bgr_sum[3], int count) {
  if (count <= 0) return {0, 0, 0};
  const double s = 1.0 / (255.0 * count);
  return {bgr_sum[2] * s, bgr_sum[1] * s, bgr_sum[0] * s};
}

// Throws on an image the extractor cannot work on; returns the border margin in px.
int CheckInputsOrThrow(const cv::Mat& bgr, const cv::Mat* prev_bgr, const PrimitiveParams& p) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("ExtractPrimitives: image must be a non-empty CV_8UC3 BGR image");
  }
  if (prev_bgr && (prev_bgr->size() != bgr.size() || prev_bgr->type() != CV_8UC3)) {
    throw std::invalid_argument("ExtractPrimitives: prev_bgr must be CV_8UC3 and the size of the image");
  }
  const int margin = p.border_margin >= 0 ? p.border_margin : KernelRadius(p.sigma);
  if (bgr.cols <= 2 * margin + 4 || bgr.rows <= 2 * margin + 4) {
    throw std::invalid_argument("ExtractPrimitives: image of " + std::to_string(bgr.cols) + "x" +
                                std::to_string(bgr.rows) + " is too small for a border margin of " +
                                std::to_string(margin) + " px");
  }
  return margin;
}

// Grey levels in [0, 1]; gray8 is kept, the optic flow needs it.
void ToIntensity(const cv::Mat& bgr, cv::Mat* gray8, cv::Mat* intensity) {
  cv::cvtColor(bgr, *gray8, cv::COLOR_BGR2GRAY);
  intensity->create(bgr.size(), CV_32F);
  gray8->convertTo(*intensity, CV_32F, 1.0 / 255.0);
}

// The candidate search of [P] over a hexagonal grid of tiles: per tile, the maximum of the amplitude
// along the normal through its centre, refined to sub-pixel and kept if it is i1D enough. Holds what
// every tile needs (the signal, the bounds inside the border margin, the window weights, scratch).
class CandidateSearch {
 public:
  CandidateSearch(const LocalSignal& s, const PrimitiveParams& p, int margin, cv::Mat* strong, cv::Mat* reach,
                  cv::Mat* seen, std::vector<double>* samples)
      : s_(s), p_(p), amp_(s.amplitude), reach_(*reach), seen_(*seen), samples_(*samples) {
    W_ = amp_.cols;
    H_ = amp_.rows;
    k_ = p.contrast_constant;
    // Amplitude below which origin variance a / (a + k) cannot exceed its threshold.
    a_min_ = k_ * p.min_origin_variance / (1.0 - p.min_origin_variance);

    // Tiles whose disc holds no pixel above a_min cannot yield a candidate: skip them cheaply.
    R_ = static_cast<int>(std::floor(p.search_radius));
    strong->create(amp_.size(), CV_8U);
    cv::compare(amp_, a_min_, *strong, cv::CMP_GT);
    cv::dilate(*strong, *reach, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * R_ + 1, 2 * R_ + 1)));
    seen->create(amp_.size(), CV_8U);
    seen->setTo(0);

    lo_x_ = margin, hi_x_ = W_ - 1 - margin, lo_y_ = margin, hi_y_ = H_ - 1 - margin;
    ws_ = static_cast<int>(std::lround(p.subpixel_half_width));
    samples->resize(2 * std::max(R_, ws_) + 1);

    // Gaussian weights of the structure-tensor window.
    rc_ = p.coherence_radius;
    const size_t window = 2 * static_cast<size_t>(rc_) + 1;
    cw_.resize(window * window);
    const double sc = 0.5 * rc_ + 0.5;
    for (int j = -rc_; j <= rc_; ++j)
      for (int i = -rc_; i <= rc_; ++i)
        cw_[(j + rc_) * (2 * rc_ + 1) + i + rc_] = std::exp(-(i * i + j * j) / (2 * sc * sc));
  }

  // Every tile, row by row (odd rows shifted by half a tile): the candidates in that order.
  std::vector<Candidate> Run() {
    std::vector<Candidate> cands;
    cands.reserve(4096);
    Candidate pending[kLanes];  // found, line variance not yet computed
    size_t np = 0;
    const double dx = p_.grid_dx, dy = std::sqrt(3.0) / 2.0 * dx;
    for (int row = 0;; ++row) {
      const double cy = lo_y_ + row * dy;
      if (cy > hi_y_) break;
      const double off = (row % 2) ? 0.5 * dx : 0.0;
      const uchar* reach_row = reach_.ptr<uchar>(RoundHalfUp(cy));
      for (int col = 0;; ++col) {
        const double cx = lo_x_ + off + col * dx;
        if (cx > hi_x_) break;
        if (!reach_row[RoundHalfUp(cx)]) continue;
        if (AtTile(cx, cy, &pending[np]) && ++np == kLanes) KeepLowLineVariance(pending, &np, &cands);
      }
    }
    KeepLowLineVariance(pending, &np, &cands);
    return cands;
  }

 private:
  // The candidate of the tile centred at (cx, cy), if any.
  bool AtTile(double cx, double cy, Candidate* c) {
    double nx, ny;
    if (!NormalAt(s_, cx, cy, &nx, &ny)) return false;
    int best;
    double best_m;
    PeakAlongNormal(cx, cy, nx, ny, &best, &best_m);
    if (best <= -R_ || best >= R_ || best_m < a_min_) return false;  // the maximum is not inside the tile
    double qx = cx + best * nx, qy = cy + best * ny;
    // One candidate per pixel: neighbouring tiles often find the same maximum.
    uchar& mark = seen_.at<uchar>(RoundHalfUp(qy), RoundHalfUp(qx));
    if (mark) return false;
    mark = 1;
    if (!RefineSubpixel(nx, ny, &qx, &qy)) return false;
    if (qx < lo_x_ || qx > hi_x_ || qy < lo_y_ || qy > hi_y_) return false;
    const double a = Bilinear(amp_, qx, qy);
    const double ov = a / (a + k_);
    if (ov <= p_.min_origin_variance) return false;
    *c = {qx, qy, a, ov, 0.0};  // line variance: KeepLowLineVariance
    return true;
  }

  // The line variance of the *np pending candidates; those below max_line_variance go to *cands, in
  // order. The tile scan collects kLanes candidates before this test: one window's three sums are
  // chains of dependent additions, and several windows side by side (each summed in its own order)
  // overlap them. Deferring it changes nothing else: a tile claims its pixel before the test.
  void KeepLowLineVariance(Candidate* pending, size_t* np, std::vector<Candidate>* cands) const {
    if (*np == 0) return;
    LineVariances(pending, *np);
    for (size_t l = 0; l < *np; ++l)
      if (!(pending[l].line_variance >= p_.max_line_variance)) cands->push_back(pending[l]);
    *np = 0;
  }

  // i1D hypothesis: argmax of m along the line through the tile centre, normal to the structure
  // (1 px steps, nearest pixel: RefineSubpixel refines it).
  void PeakAlongNormal(double cx, double cy, double nx, double ny, int* best_t, double* best_m_out) const {
    int best = -R_ - 1;
    double best_m = -1;
    for (int t = -R_; t <= R_; ++t) {
      const int x = RoundHalfUp(cx + t * nx), y = RoundHalfUp(cy + t * ny);
      const double m = (x >= 0 && y >= 0 && x < W_ && y < H_) ? amp_.ptr<float>(y)[x] : -1.0;
      if (m > best_m) {
        best_m = m;
        best = t;
      }
    }
    *best_t = best;
    *best_m_out = best_m;
  }

  // Sub-pixel: amplitude-weighted centroid (weights above the window minimum) along the normal,
  // re-centred each iteration (README D4). False if the window left the image.
  bool RefineSubpixel(double nx, double ny, double* qx_io, double* qy_io) {
    double qx = *qx_io, qy = *qy_io;
    std::vector<double>& samples = samples_;
    const int ws = ws_;
    bool ok = true;
    for (int it = 0; it < p_.subpixel_iterations && ok; ++it) {
      if (!NormalAt(s_, qx, qy, &nx, &ny)) break;
      double mmin = 1e30;
      for (int t = -ws; t <= ws; ++t) {
        const double x = qx + t * nx, y = qy + t * ny;
        if (!Inside(amp_, x, y)) {
          ok = false;
          break;
        }
        samples[t + ws] = Bilinear(amp_, x, y);
        mmin = std::min(mmin, samples[t + ws]);
      }
      if (!ok) break;
      double sw = 0, st = 0;
      for (int t = -ws; t <= ws; ++t) {
        const double w = samples[t + ws] - mmin;
        sw += w;
        st += w * t;
      }
      if (sw <= 0) break;
      qx += st / sw * nx;
      qy += st / sw * ny;
    }
    *qx_io = qx;
    *qy_io = qy;
    return ok;
  }

  // Line variance of c[0..lanes): 1 − coherence of the odd responses in the window around each
  // (structure tensor), into c[l].line_variance.
  void LineVariances(Candidate* c, size_t lanes) const {
    const int rc = rc_;
    int xi[kLanes], yi[kLanes];
    double sa[kLanes] = {}, sb[kLanes] = {}, sc[kLanes] = {};
    for (size_t l = 0; l < kLanes; ++l) {
      const Candidate& q = c[std::min(l, lanes - 1)];  // unused lanes repeat the last one
      xi[l] = RoundHalfUp(q.x), yi[l] = RoundHalfUp(q.y);
    }
    for (int j = -rc; j <= rc; ++j) {
      const float* ox[kLanes];
      const float* oy[kLanes];
      for (size_t l = 0; l < kLanes; ++l) {
        const int y = std::clamp(yi[l] + j, 0, H_ - 1);
        ox[l] = s_.odd_x.ptr<float>(y);
        oy[l] = s_.odd_y.ptr<float>(y);
      }
      for (int i = -rc; i <= rc; ++i) {
        const double w = cw_[(j + rc) * (2 * rc + 1) + i + rc];
        for (size_t l = 0; l < kLanes; ++l) {
          const int x = std::clamp(xi[l] + i, 0, W_ - 1);
          const float gx = ox[l][x], gy = oy[l][x];
          sa[l] += w * (gx * gx - gy * gy);
          sb[l] += w * 2.0 * gx * gy;
          sc[l] += w * (gx * gx + gy * gy);
        }
      }
    }
    for (size_t l = 0; l < lanes; ++l) c[l].line_variance = sc[l] > 0 ? 1.0 - std::hypot(sa[l], sb[l]) / sc[l] : 1.0;
  }

  static constexpr size_t kLanes = 4;

  const LocalSignal& s_;
  const PrimitiveParams& p_;
  const cv::Mat& amp_;
  const cv::Mat& reach_;  // nonzero where a tile's disc may hold a candidate
  cv::Mat& seen_;         // pixels already claimed by a candidate
  std::vector<double>& samples_;
  std::vector<double> cw_;
  int W_ = 0, H_ = 0, R_ = 0, ws_ = 0, rc_ = 0;
  double k_ = 0, a_min_ = 0, lo_x_ = 0, hi_x_ = 0, lo_y_ = 0, hi_y_ = 0;
};

// Independence test: is c a maximum of m along its own normal at ±d_co?
bool IsIndependent(const Candidate& c, const LocalSignal& s, const PrimitiveParams& p) {
  const cv::Mat& amp = s.amplitude;
  double nx, ny;
  bool independent = false;
  if (NormalAt(s, c.x, c.y, &nx, &ny)) {
    const double x1 = c.x + p.d_co * nx, y1 = c.y + p.d_co * ny;
    const double x2 = c.x - p.d_co * nx, y2 = c.y - p.d_co * ny;
    const double m1 = Inside(amp, x1, y1) ? Bilinear(amp, x1, y1) : 0.0;
    const double m2 = Inside(amp, x2, y2) ? Bilinear(amp, x2, y2) : 0.0;
    independent = c.amplitude >= m1 && c.amplitude >= m2;
  }
  return independent;
}

// Two-stage winner-take-all, strongest first: none within d_leb of a stronger one; then, within d_k
// of a kept one, only independent ones. Returns indices into cands.
std::vector<int> SelectWinners(const std::vector<Candidate>& cands, const LocalSignal& s, const PrimitiveParams& p) {
  const cv::Size size = s.amplitude.size();
  std::vector<int> order(cands.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (cands[a].amplitude != cands[b].amplitude) return cands[a].amplitude > cands[b].amplitude;
    return a < b;
  });
  std::vector<int> stage1;
  {
    PointGrid grid(size, p.d_leb, cands.size());
    for (int id : order) {
      if (grid.AnyWithin(cands[id].x, cands[id].y, p.d_leb)) continue;
      grid.Add(cands[id].x, cands[id].y);
      stage1.push_back(id);
    }
  }
  std::vector<int> kept;
  {
    PointGrid grid(size, p.d_k, stage1.size());
    for (int id : stage1) {
      const Candidate& c = cands[id];
      if (grid.AnyWithin(c.x, c.y, p.d_k) && !IsIndependent(c, s, p)) continue;
      grid.Add(c.x, c.y);
      kept.push_back(id);
    }
  }
  return kept;
}

// Optic flow current → previous (into back, split into flow[0..1]); negated by the caller, it is the
// flow of each current pixel from the previous frame.
void BackwardFlow(const cv::Mat& cur8, const cv::Mat& prev_bgr, int preset, cv::Mat* prev8, cv::Mat* back,
                  cv::Mat flow[2]) {
  cv::cvtColor(prev_bgr, *prev8, cv::COLOR_BGR2GRAY);
  // A fresh DIS instance and output each call: DIS seeds itself from earlier results, which would
  // make a frame's flow depend on the history of calls.
  cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(preset);
  back->release();
  dis->calc(cur8, *prev8, *back);
  cv::split(*back, flow);
}

// The primitive of candidate c without its colours and flow: position, iD confidences, orientation,
// phase.
Primitive2D FromCandidate(const Candidate& c, const LocalSignal& s, const PrimitiveParams& p) {
  Primitive2D q;
  q.pos = {c.x, c.y};
  q.amplitude = c.amplitude;
  q.origin_variance = c.origin_variance;
  q.line_variance = c.line_variance;
  // Barycentric iD confidences in the triangle i0D (0,0), i1D (1,0), i2D (1,1) at (ov, ov·lv).
  q.i1d_confidence = c.origin_variance * (1.0 - c.line_variance);
  double ox, oy, e;
  SampleResponses(s, c.x, c.y, &ox, &oy, &e);
  q.theta = WrapOrientation(std::atan2(oy, ox) + M_PI / 2);
  const cv::Point2d n = q.normal();
  const double on = ox * n.x + oy * n.y;
  double phase = (on < 0 ? -1.0 : 1.0) * std::atan2(std::hypot(ox, oy), e);
  if (phase >= M_PI) phase -= 2 * M_PI;
  q.phase = phase;
  q.is_line = std::abs(std::cos(phase)) > std::abs(std::sin(phase));
  q.rho = p.rho;
  q.scale = p.scale;
  return q;
}

// Colours: half-discs of radius rho/2 at ±n beyond the gap; the ridge strip |d| <= 0.5 px.
// Row by row over the disc's span, integer sums.
void SampleColours(const cv::Mat& bgr, const PrimitiveParams& p, Primitive2D* q) {
  const int W = bgr.cols, H = bgr.rows;
  const double rcol = 0.5 * p.rho;
  const double cx = q->pos.x, cy = q->pos.y;
  const cv::Point2d n = q->normal();
  const double gap = q->is_line ? std::max(p.colour_gap, 0.5 * p.d_leb) : p.colour_gap;
  int sl[3] = {0, 0, 0}, sm[3] = {0, 0, 0}, sr[3] = {0, 0, 0};
  int nl = 0, nm = 0, nr = 0;
  const int y0 = std::max(0, static_cast<int>(std::ceil(cy - rcol)));
  const int y1 = std::min(H - 1, static_cast<int>(std::floor(cy + rcol)));
  for (int y = y0; y <= y1; ++y) {
    const double py = y - cy;
    const double half = std::sqrt(std::max(0.0, rcol * rcol - py * py));
    const int x0 = std::max(0, static_cast<int>(std::ceil(cx - half)));
    const int x1 = std::min(W - 1, static_cast<int>(std::floor(cx + half)));
    const uchar* row = bgr.ptr<uchar>(y);
    double d = (x0 - cx) * n.x + py * n.y;
    for (int x = x0; x <= x1; ++x, d += n.x) {
      const uchar* v = row + 3 * static_cast<std::ptrdiff_t>(x);
      if (std::abs(d) <= 0.5) {
        sm[0] += v[0], sm[1] += v[1], sm[2] += v[2];
        ++nm;
      }
      if (d > gap) {
        sr[0] += v[0], sr[1] += v[1], sr[2] += v[2];
        ++nr;
      } else if (d < -gap) {
        sl[0] += v[0], sl[1] += v[1], sl[2] += v[2];
        ++nl;
      }
    }
  }
  q->c_left = Rgb01(sl, nl);
  q->c_middle = Rgb01(sm, nm);
  q->c_right = Rgb01(sr, nr);
}

}  // namespace

PrimitiveParams PrimitiveParams::ForScale(int scale) {
  if (scale < 1 || scale > 3) Bad("scale", "1, 2 or 3", scale);
  // Table 1 of [P]: d_leb 3 / 6 / 7.5, d_x = 0.85 d_leb, d_k = 2.2 d_leb; s1 = 1, 2, 4.
  static const double kDleb[3] = {3.0, 6.0, 7.5};
  static const double kS1[3] = {1.0, 2.0, 4.0};
  PrimitiveParams p;
  const int i = scale - 1;
  p.sigma = SigmaForDopScale(kS1[i]);
  p.d_leb = kDleb[i];
  p.grid_dx = 0.85 * p.d_leb;
  p.search_radius = std::round(2.0 / std::sqrt(3.0) * p.grid_dx) + 1.0;  // eq. 5
  p.d_k = 2.2 * p.d_leb;
  p.d_co = 0.5 * p.d_leb;
  p.subpixel_half_width = p.d_leb;
  p.coherence_radius = static_cast<int>(std::lround(2.0 * p.sigma));
  p.rho = 2.0 * KernelRadius(p.sigma) + 1.0;  // [G]: the patch is the filter kernel
  p.colour_gap = kS1[i];
  p.scale = scale;
  return p;
}

void PrimitiveParams::ValidateOrThrow() const {
  if (!(sigma >= 0.5 && sigma <= 50)) Bad("sigma", "a value in [0.5, 50] px", sigma);
  if (!(even_weight > 0.5773 && even_weight <= 1.0)) Bad("even_weight", "a value in (1/sqrt(3), 1]", even_weight);
  if (!(d_leb > 0)) Bad("d_leb", "> 0 px", d_leb);
  if (!(grid_dx >= 0.5)) Bad("grid_dx", ">= 0.5 px", grid_dx);
  if (!(search_radius >= 1)) Bad("search_radius", ">= 1 px", search_radius);
  if (!(d_k >= d_leb)) Bad("d_k", ">= d_leb", d_k);
  if (!(d_co > 0)) Bad("d_co", "> 0 px", d_co);
  if (!(subpixel_half_width >= 1)) Bad("subpixel_half_width", ">= 1 px", subpixel_half_width);
  if (subpixel_iterations < 0 || subpixel_iterations > 10) Bad("subpixel_iterations", "0..10", subpixel_iterations);
  if (!(contrast_constant > 0)) Bad("contrast_constant", "> 0", contrast_constant);
  if (!(min_origin_variance >= 0 && min_origin_variance < 1)) Bad("min_origin_variance", "[0, 1)", min_origin_variance);
  if (!(max_line_variance > 0 && max_line_variance <= 1)) Bad("max_line_variance", "(0, 1]", max_line_variance);
  if (coherence_radius < 1 || coherence_radius > 50) Bad("coherence_radius", "1..50 px", coherence_radius);
  if (!(rho >= 2)) Bad("rho", ">= 2 px", rho);
  if (!(colour_gap >= 0 && colour_gap < rho / 2)) Bad("colour_gap", "[0, rho/2)", colour_gap);
  if (border_margin < -1) Bad("border_margin", ">= 0, or -1 for the kernel radius", border_margin);
  if (flow_preset < 0 || flow_preset > 2) Bad("flow_preset", "0, 1 or 2", flow_preset);
}

struct PrimitiveExtractor::Workspace {
  cv::Mat intensity, scratch, strong, reach, seen, cur8, prev8, back, flow[2];
  LocalSignal signal;
  std::vector<double> samples;
};

PrimitiveExtractor::PrimitiveExtractor(const PrimitiveParams& params)
    : params_(params), ws_(std::make_shared<Workspace>()) {
  params_.ValidateOrThrow();
}

std::vector<Primitive2D> ExtractPrimitives(const cv::Mat& bgr, const PrimitiveParams& params, const cv::Mat* prev_bgr) {
  PrimitiveExtractor extractor(params);
  return extractor.Extract(bgr, prev_bgr);
}

std::vector<Primitive2D> PrimitiveExtractor::Extract(const cv::Mat& bgr, const cv::Mat* prev_bgr) {
  const PrimitiveParams& p = params_;
  Workspace& wk = *ws_;
  const int margin = CheckInputsOrThrow(bgr, prev_bgr, p);
  ToIntensity(bgr, &wk.cur8, &wk.intensity);
  ComputeLocalSignal(wk.intensity, p.sigma, p.even_weight, &wk.signal, &wk.scratch);
  const LocalSignal& s = wk.signal;

  // Candidates on the tile grid, then the winners among them.
  std::vector<Candidate> cands = CandidateSearch(s, p, margin, &wk.strong, &wk.reach, &wk.seen, &wk.samples).Run();
  const std::vector<int> kept = SelectWinners(cands, s, p);

  if (prev_bgr) BackwardFlow(wk.cur8, *prev_bgr, p.flow_preset, &wk.prev8, &wk.back, wk.flow);
  const cv::Mat& flow_x = wk.flow[0];
  const cv::Mat& flow_y = wk.flow[1];

  // Attributes at the sub-pixel positions.
  std::vector<Primitive2D> out;
  out.reserve(kept.size());
  for (int id : kept) {
    const Candidate& c = cands[id];
    Primitive2D q = FromCandidate(c, s, p);
    SampleColours(bgr, p, &q);
    if (prev_bgr) {
      q.flow = {-Bilinear(flow_x, c.x, c.y), -Bilinear(flow_y, c.x, c.y)};
      q.has_flow = true;
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace tb
