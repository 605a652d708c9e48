#include "evaluation/edge_truth.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tb {
namespace {

void Require(const cv::Mat& m, int type, cv::Size size, const char* what) {
  if (m.empty()) throw std::invalid_argument(std::string("EdgeTruthInput.") + what + ": missing");
  if (m.type() != type) throw std::invalid_argument(std::string("EdgeTruthInput.") + what + ": wrong image type");
  if (m.size() != size) {
    throw std::invalid_argument(std::string("EdgeTruthInput.") + what + ": size differs from the depth image");
  }
}

struct Fit {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), dir = Eigen::Vector2d::UnitX();
  bool ok = false;
};

Fit FitLine(const std::vector<Eigen::Vector2d>& pts) {
  Fit f;
  if (pts.size() < 3) return f;
  for (const auto& p : pts) f.mean += p;
  f.mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) C += (p - f.mean) * (p - f.mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
  f.dir = es.eigenvectors().col(1);  // largest eigenvalue last
  f.ok = es.eigenvalues()(1) > 1e-9;
  return f;
}

}  // namespace

EdgeTruth::EdgeTruth(const EdgeTruthInput& in, const EdgeTruthParams& params) : params_(params) {
  if (in.depth.empty()) throw std::invalid_argument("EdgeTruthInput.depth: missing");
  if (in.depth.type() != CV_32FC1) throw std::invalid_argument("EdgeTruthInput.depth: expected CV_32FC1");
  size_ = in.depth.size();
  Require(in.body, CV_32SC1, size_, "body");
  Require(in.geom, CV_32SC1, size_, "geom");
  const bool normals = !in.normal.empty();
  if (normals) Require(in.normal, CV_32FC3, size_, "normal");
  const bool surfaces = !in.surface.empty();
  if (surfaces) Require(in.surface, CV_32SC1, size_, "surface");
  const double cos_crease = std::cos(params.crease_deg * M_PI / 180.0);
  const cv::Matx33d Kinv = in.K.inv();
  const int W = size_.width, H = size_.height;

  auto colour_of = [&](int g) -> const cv::Vec3f* {
    return g >= 0 && g < static_cast<int>(in.geom_rgb.size()) ? &in.geom_rgb[g] : nullptr;
  };
  auto classify = [&](int x0, int y0, int x1, int y1) -> uint8_t {
    uint8_t k = 0;
    const int b0 = in.body.at<int>(y0, x0), b1 = in.body.at<int>(y1, x1);
    const int g0 = in.geom.at<int>(y0, x0), g1 = in.geom.at<int>(y1, x1);
    const float z0 = in.depth.at<float>(y0, x0), z1 = in.depth.at<float>(y1, x1);
    if (b0 != b1) k |= kEdgeBody;
    const bool f0 = std::isfinite(z0), f1 = std::isfinite(z1);
    if (f0 != f1) {
      k |= kEdgeDepth;
    } else if (f0 && g0 != g1 && std::abs(z0 - z1) > params.depth_jump * std::min(z0, z1)) {
      // (MuJoCo's primitive geoms are convex: an occlusion always involves two geoms.)
      // A step, not a steep slope: a surface seen at a grazing angle (a cylinder near its silhouette)
      // changes depth fast but smoothly, so the step must also dwarf the differences next to it.
      const int dx = x1 - x0, dy = y1 - y0;
      double beside = 0;
      if (x0 - dx >= 0 && y0 - dy >= 0) {
        const float zb = in.depth.at<float>(y0 - dy, x0 - dx);
        if (std::isfinite(zb)) beside = std::max(beside, static_cast<double>(std::abs(z0 - zb)));
      }
      if (x1 + dx < W && y1 + dy < H) {
        const float za = in.depth.at<float>(y1 + dy, x1 + dx);
        if (std::isfinite(za)) beside = std::max(beside, static_cast<double>(std::abs(za - z1)));
      }
      if (std::abs(z0 - z1) > params.step_ratio * beside) k |= kEdgeDepth;
    }
    if (normals && f0 && f1) {
      const cv::Vec3f n0 = in.normal.at<cv::Vec3f>(y0, x0), n1 = in.normal.at<cv::Vec3f>(y1, x1);
      const bool two_patches = !surfaces || in.surface.at<int>(y0, x0) != in.surface.at<int>(y1, x1);
      if (two_patches && n0.dot(n0) > 0.5f && n1.dot(n1) > 0.5f && n0.dot(n1) < cos_crease) k |= kEdgeCrease;
    }
    if (g0 != g1) {
      const cv::Vec3f* c0 = colour_of(g0);
      const cv::Vec3f* c1 = colour_of(g1);
      if (c0 && c1) {
        const cv::Vec3f d = *c0 - *c1;
        if (std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])}) > params.colour_step) k |= kEdgeColour;
      }
    }
    return k;
  };
  auto add = [&](float u, float v, int x0, int y0, int x1, int y1, uint8_t kind) {
    const float z0 = in.depth.at<float>(y0, x0), z1 = in.depth.at<float>(y1, x1);
    const float z = std::isfinite(z0) && std::isfinite(z1) ? std::min(z0, z1) : (std::isfinite(z0) ? z0 : z1);
    Crack c;
    c.p = {u, v};
    c.kind = kind;
    c.refined = false;
    const bool first_near = !std::isfinite(z1) || (std::isfinite(z0) && z0 <= z1);
    c.geom = first_near ? in.geom.at<int>(y0, x0) : in.geom.at<int>(y1, x1);
    if (in.refine) {
      const cv::Point2d a(x0, y0), b(x1, y1);
      cv::Point2d q;
      Eigen::Vector3d X;
      if (in.refine(first_near ? a : b, first_near ? b : a, &q, &X)) {
        c.p = cv::Point2f(static_cast<float>(q.x), static_cast<float>(q.y));
        c.X = X.cast<float>();
        c.refined = true;
        cracks_.push_back(c);
        return;
      }
    }
    if (std::isfinite(z)) {
      const cv::Vec3d r = Kinv * cv::Vec3d(u, v, 1.0);
      c.X = Eigen::Vector3f(static_cast<float>(r[0] * z), static_cast<float>(r[1] * z), z);
    } else {
      c.X.setConstant(std::numeric_limits<float>::quiet_NaN());
    }
    cracks_.push_back(c);
  };
  std::vector<int> cell_of;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (x + 1 < W) {
        if (uint8_t k = classify(x, y, x + 1, y)) {
          add(x + 0.5f, static_cast<float>(y), x, y, x + 1, y, k);
          cell_of.push_back(y * W + x);
        }
      }
      if (y + 1 < H) {
        if (uint8_t k = classify(x, y, x, y + 1)) {
          add(static_cast<float>(x), y + 0.5f, x, y, x, y + 1, k);
          cell_of.push_back(y * W + x);
        }
      }
    }
  }
  // Already in cell order (row-major scan); build the offsets.
  cell_start_.assign(static_cast<size_t>(W) * H + 1, 0);
  for (int c : cell_of) ++cell_start_[c + 1];
  for (size_t i = 1; i < cell_start_.size(); ++i) cell_start_[i] += cell_start_[i - 1];
}

EdgeTruth::Match EdgeTruth::Nearest(cv::Point2d p) const {
  Match m;
  const int W = size_.width, H = size_.height;
  auto for_cells = [&](cv::Point2d c, double r, auto&& fn) {
    const int x0 = std::max(0, static_cast<int>(std::floor(c.x - r)) - 1);
    const int x1 = std::min(W - 1, static_cast<int>(std::floor(c.x + r)) + 1);
    const int y0 = std::max(0, static_cast<int>(std::floor(c.y - r)) - 1);
    const int y1 = std::min(H - 1, static_cast<int>(std::floor(c.y + r)) + 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int i = cell_start_[y * W + x]; i < cell_start_[y * W + x + 1]; ++i) fn(i);
  };
  const double R = params_.search_radius;
  int best = -1;
  double best_d2 = R * R;
  for_cells(p, R, [&](int i) {
    const double dx = cracks_[i].p.x - p.x, dy = cracks_[i].p.y - p.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = i;
    }
  });
  if (best < 0) return m;
  m.found = true;
  m.distance = std::sqrt(best_d2);
  const cv::Point2d c0(cracks_[best].p.x, cracks_[best].p.y);
  const double r2 = params_.fit_radius * params_.fit_radius;
  std::vector<int> idx;
  for_cells(c0, params_.fit_radius, [&](int i) {
    const double dx = cracks_[i].p.x - c0.x, dy = cracks_[i].p.y - c0.y;
    if (dx * dx + dy * dy <= r2) idx.push_back(i);
  });
  auto points = [&](const std::vector<int>& ids) {
    std::vector<Eigen::Vector2d> v;
    v.reserve(ids.size());
    for (int i : ids) v.emplace_back(cracks_[i].p.x, cracks_[i].p.y);
    return v;
  };
  Fit f = FitLine(points(idx));
  if (f.ok) {
    // One refit on the points within 0.75 px of the line through c0 with the first fit's direction:
    // drops the other edge of a junction, and a parallel edge close by (a box's narrow side face).
    std::vector<int> inl;
    const Eigen::Vector2d nrm(-f.dir.y(), f.dir.x()), p0(c0.x, c0.y);
    for (int i : idx) {
      if (std::abs((Eigen::Vector2d(cracks_[i].p.x, cracks_[i].p.y) - p0).dot(nrm)) <= 0.75) inl.push_back(i);
    }
    const Fit f2 = FitLine(points(inl));
    if (f2.ok) {
      f = f2;
      idx = inl;
    }
  }
  m.support = static_cast<int>(idx.size());
  for (int i : idx) m.kinds |= cracks_[i].kind;
  if (!f.ok) return m;
  m.has_theta = true;
  const Eigen::Vector2d nrm(-f.dir.y(), f.dir.x());
  m.distance = std::abs((Eigen::Vector2d(p.x, p.y) - f.mean).dot(nrm));
  double th = std::atan2(f.dir.y(), f.dir.x());
  if (th < 0) th += M_PI;
  if (th >= M_PI) th -= M_PI;
  m.theta = th;
  // 3D direction of the inliers with depth on the nearest crack's geom.
  std::vector<Eigen::Vector3d> X;
  for (int i : idx) {
    if (std::isfinite(cracks_[i].X.x()) && cracks_[i].geom == cracks_[best].geom)
      X.push_back(cracks_[i].X.cast<double>());
  }
  if (X.size() >= 3) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& x : X) mean += x;
    mean /= static_cast<double>(X.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& x : X) C += (x - mean) * (x - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    if (es.eigenvalues()(2) > 1e-12) {
      m.has_direction3d = true;
      m.direction3d = es.eigenvectors().col(2).normalized();
    }
  }
  return m;
}

const EdgeTruth::Crack* EdgeTruth::NearestCrack(cv::Point2d p, double radius, uint8_t kind_mask) const {
  const int W = size_.width, H = size_.height;
  const int x0 = std::max(0, static_cast<int>(std::floor(p.x - radius)) - 1);
  const int x1 = std::min(W - 1, static_cast<int>(std::floor(p.x + radius)) + 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(p.y - radius)) - 1);
  const int y1 = std::min(H - 1, static_cast<int>(std::floor(p.y + radius)) + 1);
  const Crack* best = nullptr;
  double best_d2 = radius * radius;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      for (int i = cell_start_[y * W + x]; i < cell_start_[y * W + x + 1]; ++i) {
        const Crack& c = cracks_[i];
        if (!(c.kind & kind_mask)) continue;
        const double d2 = (c.p.x - p.x) * (c.p.x - p.x) + (c.p.y - p.y) * (c.p.y - p.y);
        if (d2 <= best_d2) best_d2 = d2, best = &c;
      }
    }
  }
  return best;
}

double EdgeTruth::refined_fraction() const {
  if (cracks_.empty()) return 0.0;
  size_t n = 0;
  for (const Crack& c : cracks_) n += c.refined ? 1 : 0;
  return static_cast<double>(n) / cracks_.size();
}

cv::Mat EdgeTruth::KindImage() const {
  cv::Mat out(size_, CV_8UC1, cv::Scalar(0));
  for (const Crack& c : cracks_) {
    const int x = static_cast<int>(std::floor(c.p.x)), y = static_cast<int>(std::floor(c.p.y));
    out.at<uint8_t>(y, x) |= c.kind;
  }
  return out;
}

EdgeTruthSelfError MeasureEdgeTruthError(const EdgeTruthParams& params, int angles, int offsets,
                                         bool exact_boundaries) {
  const int S = 64;
  std::vector<double> dist, deg;
  for (int k = 0; k < angles; ++k) {
    const double a = M_PI * k / angles;
    const Eigen::Vector2d t(std::cos(a), std::sin(a)), n(-std::sin(a), std::cos(a));
    for (int o = 0; o < offsets; ++o) {
      const Eigen::Vector2d c(S / 2.0 + 0.5 * o / offsets + 0.1, S / 2.0 + 0.3 * o / offsets);
      EdgeTruthInput in;
      in.depth = cv::Mat(S, S, CV_32FC1, cv::Scalar(1.0f));
      in.body = cv::Mat(S, S, CV_32SC1);
      for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x) in.body.at<int>(y, x) = (Eigen::Vector2d(x, y) - c).dot(n) > 0 ? 1 : 0;
      in.geom = in.body.clone();
      if (exact_boundaries) {
        // Where the segment a → b crosses the line (x − c)·n = 0.
        in.refine = [c, n](cv::Point2d u, cv::Point2d w, cv::Point2d* q, Eigen::Vector3d* X) {
          const double fu = (Eigen::Vector2d(u.x, u.y) - c).dot(n), fw = (Eigen::Vector2d(w.x, w.y) - c).dot(n);
          if (fu == fw) return false;
          const double s = fu / (fu - fw);
          *q = u + s * (w - u);
          *X = Eigen::Vector3d(q->x, q->y, 1.0);  // any 3D point: only the 2D fit is measured
          return true;
        };
      }
      const EdgeTruth truth(in, params);
      for (double s : {-6.0, 0.0, 6.0}) {
        const Eigen::Vector2d p = c + s * t;
        const EdgeTruth::Match m = truth.Nearest({p.x(), p.y()});
        if (!m.found || !m.has_theta) {
          dist.push_back(std::numeric_limits<double>::infinity());
          deg.push_back(90.0);
          continue;
        }
        dist.push_back(m.distance);
        double d = std::fmod(std::abs(m.theta - a), M_PI);
        if (d > M_PI / 2) d = M_PI - d;
        deg.push_back(d * 180.0 / M_PI);
      }
    }
  }
  auto q = [](std::vector<double> v, double f) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<size_t>(f * (v.size() - 1))];
  };
  EdgeTruthSelfError e;
  e.samples = static_cast<int>(dist.size());
  e.median_px = q(dist, 0.5);
  e.p90_px = q(dist, 0.9);
  e.max_px = q(dist, 1.0);
  e.median_deg = q(deg, 0.5);
  e.p90_deg = q(deg, 0.9);
  e.max_deg = q(deg, 1.0);
  return e;
}

}  // namespace tb
