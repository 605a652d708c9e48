#include "algorithms/perception/grouping.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "algorithms/relations/primitive_relations.h"

namespace tb {
namespace {

[[noreturn]] void Bad(const char* owner, const std::string& field, const std::string& expected, double got) {
  std::ostringstream os;
  os << owner << "." << field << ": expected " << expected << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

void GroupingParams::ValidateOrThrow() const {
  if (!(rho_tau_factor > 0 && rho_tau_factor <= 20)) Bad("GroupingParams", "rho_tau_factor", "(0, 20]", rho_tau_factor);
  if (!(alpha >= 0 && alpha <= 1)) Bad("GroupingParams", "alpha", "[0, 1]", alpha);
  if (!(link_threshold >= 0 && link_threshold < 1)) Bad("GroupingParams", "link_threshold", "[0, 1)", link_threshold);
  if (!(flow_epsilon > 0)) Bad("GroupingParams", "flow_epsilon", "> 0", flow_epsilon);
  weights.ValidateOrThrow("GroupingParams");
}

void ExternalConfidenceParams::ValidateOrThrow() const {
  if (!(threshold >= -1 && threshold <= 1)) Bad("ExternalConfidenceParams", "threshold", "[-1, 1]", threshold);
  if (iterations < 0 || iterations > 20) Bad("ExternalConfidenceParams", "iterations", "0..20", iterations);
}

bool Grouping::Linked(int i, int j) const {
  const std::vector<int>& n = neighbours[i];
  return std::binary_search(n.begin(), n.end(), j);
}

Affinity ComputeAffinity(const Primitive2D& a, const Primitive2D& b, const GroupingParams& p) {
  Affinity f;
  const double rho_tau = p.rho_tau_factor * std::max(a.rho, b.rho);
  f.proximity = Proximity(cv::norm(b.pos - a.pos), rho_tau);
  if (f.proximity <= 0) return f;
  f.collinearity = Collinearity2D(a.pos, a.theta, b.pos, b.theta);
  f.cocircularity = CoCircularity2D(a.pos, a.theta, b.pos, b.theta);
  f.geometric = std::cbrt(f.proximity * f.collinearity * f.cocircularity);
  f.multimodal = 1.0 - CombinedDistance(ComputeModalityDistances(a, b, p.flow_epsilon), p.weights);
  f.value = std::sqrt(std::max(0.0, f.geometric * (p.alpha * f.geometric + (1 - p.alpha) * f.multimodal)));
  return f;
}

namespace {

// A_ij when it can exceed `threshold`; otherwise some value <= threshold. Skips the remaining terms
// as soon as even M = 1 could not lift A above the threshold (A increases with G and with M).
double AffinityAbove(const Primitive2D& a, const Primitive2D& b, const GroupingParams& p, double threshold) {
  const double rho_tau = p.rho_tau_factor * std::max(a.rho, b.rho);
  const cv::Point2d v = b.pos - a.pos;
  const double d2 = v.x * v.x + v.y * v.y;
  if (d2 >= rho_tau * rho_tau) return 0.0;
  const double cp = Proximity(std::sqrt(d2), rho_tau);
  auto bound = [&](double g) { return std::sqrt(g * (p.alpha * g + (1 - p.alpha))); };
  if (bound(std::cbrt(cp)) <= threshold) return 0.0;
  // c_co and c_ci from one evaluation of the angles (as Collinearity2D / CoCircularity2D).
  const ContinuationAngles ang = ComputeContinuationAngles(a.pos, a.theta, b.pos, b.theta);
  const double cco = 1.0 - std::abs(std::sin(0.5 * (std::abs(ang.alpha_i) + std::abs(ang.alpha_j))));
  const double cci = 1.0 - std::abs(std::sin(0.5 * (ang.alpha_i + ang.alpha_j)));
  const double g = std::cbrt(std::max(0.0, cp * cco * cci));
  if (bound(g) <= threshold) return 0.0;
  const double m = 1.0 - CombinedDistance(ComputeModalityDistances(a, b, p.flow_epsilon), p.weights);
  return std::sqrt(std::max(0.0, g * (p.alpha * g + (1 - p.alpha) * m)));
}

}  // namespace

Grouping GroupPrimitives(const std::vector<Primitive2D>& prims, const GroupingParams& p) {
  p.ValidateOrThrow();
  const int n = static_cast<int>(prims.size());
  Grouping g;
  g.neighbours.assign(n, {});
  g.affinity.assign(n, {});
  g.group.assign(n, -1);
  if (n == 0) return g;

  // Uniform grid with cells of the largest ρ_τ: all partners of a primitive lie in its 3x3 cells.
  double rho_max = 0, xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (const Primitive2D& q : prims) {
    rho_max = std::max(rho_max, q.rho);
    xmin = std::min(xmin, q.pos.x);
    ymin = std::min(ymin, q.pos.y);
    xmax = std::max(xmax, q.pos.x);
    ymax = std::max(ymax, q.pos.y);
  }
  const double cell = std::max(1.0, p.rho_tau_factor * rho_max);
  const int cols = static_cast<int>((xmax - xmin) / cell) + 1, rows = static_cast<int>((ymax - ymin) / cell) + 1;
  std::vector<int> head(static_cast<size_t>(cols) * rows, -1), next(n, -1);
  auto cell_of = [&](const Primitive2D& q, int* cx, int* cy) {
    *cx = std::min(cols - 1, static_cast<int>((q.pos.x - xmin) / cell));
    *cy = std::min(rows - 1, static_cast<int>((q.pos.y - ymin) / cell));
  };
  for (int i = 0; i < n; ++i) {
    int cx, cy;
    cell_of(prims[i], &cx, &cy);
    next[i] = head[cy * cols + cx];
    head[cy * cols + cx] = i;
  }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i) {
    int cx, cy;
    cell_of(prims[i], &cx, &cy);
    for (int y = std::max(0, cy - 1); y <= std::min(rows - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(cols - 1, cx + 1); ++x) {
        // A cell's list holds descending indices (each primitive was put at its head): stop at the
        // first j <= i, so that each unordered pair is visited once.
        for (int j = head[y * cols + x]; j > i; j = next[j]) {
          const double a = AffinityAbove(prims[i], prims[j], p, p.link_threshold);
          if (a > p.link_threshold) {
            g.neighbours[i].push_back(j);
            g.affinity[i].push_back(a);
            g.neighbours[j].push_back(i);
            g.affinity[j].push_back(a);
            parent[Find(parent, i)] = Find(parent, j);
          }
        }
      }
    }
  }
  // Sort each neighbour list by index (affinities alongside).
  for (int i = 0; i < n; ++i) {
    std::vector<int> idx(g.neighbours[i].size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return g.neighbours[i][a] < g.neighbours[i][b]; });
    std::vector<int> nb(idx.size());
    std::vector<double> af(idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
      nb[k] = g.neighbours[i][idx[k]];
      af[k] = g.affinity[i][idx[k]];
    }
    g.neighbours[i].swap(nb);
    g.affinity[i].swap(af);
  }
  // Component ids in order of first appearance.
  std::vector<int> id_of_root(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = Find(parent, i);
    if (id_of_root[r] < 0) {
      id_of_root[r] = g.num_groups++;
      g.group_size.push_back(0);
    }
    g.group[i] = id_of_root[r];
    ++g.group_size[g.group[i]];
  }
  return g;
}

void ApplyExternalConfidence(const Grouping& lg, const Grouping& rg, const ExternalConfidenceParams& params,
                             StereoMatches* m) {
  params.ValidateOrThrow();
  const int nl = static_cast<int>(m->best.size());
  if (static_cast<int>(lg.neighbours.size()) != nl) {
    throw std::invalid_argument("ApplyExternalConfidence: left grouping has " + std::to_string(lg.neighbours.size()) +
                                " primitives but the matches have " + std::to_string(nl));
  }
  const int nr = static_cast<int>(rg.neighbours.size());
  for (int it = 0; it < params.iterations; ++it) {
    const std::vector<int> best = m->best;  // s_{j→p} of every neighbour, frozen for this round
    for (int i = 0; i < nl; ++i) {
      for (int h = m->first[i]; h < m->first[i + 1]; ++h) {
        StereoHypothesis& s = m->hypotheses[h];
        if (s.right < 0 || s.right >= nr) {
          throw std::invalid_argument("ApplyExternalConfidence: hypothesis " + std::to_string(h) +
                                      " indexes outside the right grouping");
        }
        double sum = 0;
        int count = 0;
        for (size_t k = 0; k < lg.neighbours[i].size(); ++k) {
          const int j = lg.neighbours[i][k];
          if (best[j] < 0) continue;
          const StereoHypothesis& sj = m->hypotheses[best[j]];
          const double e = std::sqrt(std::max(0.0, sj.internal_confidence) * lg.affinity[i][k]);
          const bool linked = sj.right == s.right || rg.Linked(s.right, sj.right);
          sum += linked ? e : -e;
          ++count;
        }
        s.external_confidence = count > 0 ? sum / count : 0.0;
        if (s.external_confidence < params.threshold) s.rejected = true;
      }
    }
    SelectBest(m);
  }
}

void SmoothAlongGroups(const std::vector<Primitive2D>& left, const Grouping& lg, int iterations,
                       std::vector<Primitive3D>* prims) {
  if (iterations < 0) throw std::invalid_argument("SmoothAlongGroups: iterations must be >= 0");
  if (lg.neighbours.size() != left.size()) {
    throw std::invalid_argument("SmoothAlongGroups: grouping and left primitives differ in size");
  }
  std::vector<Primitive3D>& P = *prims;
  std::vector<int> of_left(left.size(), -1);  // first 3D primitive of each left primitive
  for (int k = 0; k < static_cast<int>(P.size()); ++k) {
    const int i = P[k].left;
    if (i < 0 || i >= static_cast<int>(left.size())) {
      throw std::invalid_argument("SmoothAlongGroups: primitive " + std::to_string(k) + " has left index " +
                                  std::to_string(i) + " outside the left list");
    }
    if (of_left[i] < 0) of_left[i] = k;
    P[k].group = lg.group[i];
  }
  // The two interpolation partners of each 3D primitive: nearest linked neighbour ahead of it and
  // behind it along its 2D tangent (fixed: they depend on the 2D layout only).
  struct Partners {
    int ahead = -1, behind = -1;
    double s_ahead = 0, s_behind = 0;
  };
  std::vector<Partners> partners(P.size());
  for (int k = 0; k < static_cast<int>(P.size()); ++k) {
    const int i = P[k].left;
    const cv::Point2d t = left[i].tangent();
    Partners& pt = partners[k];
    for (int j : lg.neighbours[i]) {
      if (of_left[j] < 0) continue;
      const double s = (left[j].pos - left[i].pos).dot(t);
      if (s > 0 && (pt.ahead < 0 || s < pt.s_ahead)) {
        pt.ahead = of_left[j];
        pt.s_ahead = s;
      } else if (s < 0 && (pt.behind < 0 || s > pt.s_behind)) {
        pt.behind = of_left[j];
        pt.s_behind = s;
      }
    }
  }
  for (int it = 0; it < iterations; ++it) {
    const std::vector<Primitive3D> prev = P;
    for (int k = 0; k < static_cast<int>(P.size()); ++k) {
      const Partners& pt = partners[k];
      if (pt.ahead < 0 || pt.behind < 0) continue;
      const double lambda = -pt.s_behind / (pt.s_ahead - pt.s_behind);  // 0 at behind, 1 at ahead
      const Primitive3D &a = prev[pt.ahead], &b = prev[pt.behind];
      const Eigen::Vector3d xi = b.X + lambda * (a.X - b.X);
      const Eigen::Vector3d ta = a.t.dot(prev[k].t) < 0 ? Eigen::Vector3d(-a.t) : a.t;
      const Eigen::Vector3d tb = b.t.dot(prev[k].t) < 0 ? Eigen::Vector3d(-b.t) : b.t;
      Eigen::Vector3d ti = (1 - lambda) * tb + lambda * ta;
      P[k].X = 0.5 * (prev[k].X + xi);
      Eigen::Vector3d t = prev[k].t + (ti.norm() > 0 ? Eigen::Vector3d(ti.normalized()) : prev[k].t);
      if (t.norm() > 1e-12) P[k].t = t.normalized();
      Eigen::Vector3d gm = P[k].gamma - P[k].gamma.dot(P[k].t) * P[k].t;
      if (gm.norm() > 1e-12) P[k].gamma = gm.normalized();
    }
  }
}

namespace {

// The rectified-left-frame point seen at xl in the left image with disparity d (right point
// (xl.x − d, xl.y)): linear least squares on the four projection equations.
bool TriangulateRectified(const RectifiedGeometry& g, cv::Point2d xl, double d, Eigen::Vector3d* X) {
  Eigen::Matrix4d A;
  A.row(0) = xl.x * g.P1.row(2) - g.P1.row(0);
  A.row(1) = xl.y * g.P1.row(2) - g.P1.row(1);
  A.row(2) = (xl.x - d) * g.P2.row(2) - g.P2.row(0);
  A.row(3) = xl.y * g.P2.row(2) - g.P2.row(1);
  const Eigen::Matrix<double, 4, 3> A3 = A.leftCols<3>();
  const Eigen::Matrix3d N = A3.transpose() * A3;
  if (std::abs(N.determinant()) < 1e-300) return false;
  *X = N.ldlt().solve(-A3.transpose() * A.col(3));
  return X->allFinite();
}

}  // namespace

void ContourOrientationParams::ValidateOrThrow() const {
  const char* o = "ContourOrientationParams";
  if (hops < 1 || hops > 20) Bad(o, "hops", "1..20", hops);
  if (!(radius_factor > 0 && radius_factor <= 20)) Bad(o, "radius_factor", "(0, 20]", radius_factor);
  if (!(max_angle_deg >= 0 && max_angle_deg <= 90)) Bad(o, "max_angle_deg", "[0, 90]", max_angle_deg);
  if (!(max_offset_px >= 0)) Bad(o, "max_offset_px", ">= 0 px", max_offset_px);
  if (min_points < 2) Bad(o, "min_points", ">= 2", min_points);
  if (!(min_extent_px >= 0)) Bad(o, "min_extent_px", ">= 0 px", min_extent_px);
  if (!(outlier_factor >= 1)) Bad(o, "outlier_factor", ">= 1", outlier_factor);
  if (quadratic_min_points != 0 && quadratic_min_points < 4)
    Bad(o, "quadratic_min_points", "0 (off) or >= 4", quadratic_min_points);
  if (borrow_hops < 0 || borrow_hops > 20) Bad(o, "borrow_hops", "0..20", borrow_hops);
}

void FitContourOrientation(const std::vector<Primitive2D>& left, const Grouping& lg, const RectifiedGeometry& g,
                           const ContourOrientationParams& p, std::vector<Primitive3D>* prims) {
  p.ValidateOrThrow();
  if (!p.enabled) return;
  if (lg.neighbours.size() != left.size()) {
    throw std::invalid_argument("FitContourOrientation: grouping and left primitives differ in size");
  }
  std::vector<Primitive3D>& P = *prims;
  std::vector<int> of_left(left.size(), -1);
  for (int k = 0; k < static_cast<int>(P.size()); ++k) {
    const int i = P[k].left;
    if (i < 0 || i >= static_cast<int>(left.size())) {
      throw std::invalid_argument("FitContourOrientation: primitive " + std::to_string(k) + " has left index " +
                                  std::to_string(i) + " outside the left list");
    }
    if (of_left[i] < 0) of_left[i] = k;
  }
  const double cos_max = std::cos(p.max_angle_deg * M_PI / 180.0);
  std::vector<Eigen::Vector3d> t_new(P.size());
  std::vector<unsigned char> fitted(P.size(), 0);  // 0, 1 or 2: orientation_source
  std::vector<Eigen::Vector3d> x_new(P.size(), Eigen::Vector3d::Constant(std::nan("")));
  std::vector<Eigen::Vector3d> line_c(P.size());  // a point of the fitted 3D line (C1)
  std::vector<int> seen(left.size(), -1), frontier, next, support;
  std::vector<double> res, ss, ds;
  // Breadth-first over the left links from primitive k, up to `hops` links, visiting the primitives
  // within the radius that are roughly collinear with it in 2D (walking on through those without a
  // usable 3D primitive); visit(q, j) is called with each one's depth-reliable 3D primitive q.
  int stamp = 0;
  auto walk = [&](int k, int hops, auto&& visit) {
    const Primitive2D& a = left[P[k].left];
    const cv::Point2d t2 = a.tangent(), n2 = a.normal();
    const double radius = p.radius_factor * a.rho;
    ++stamp;
    frontier.assign(1, P[k].left);
    seen[P[k].left] = stamp;
    for (int hop = 0; hop < hops && !frontier.empty(); ++hop) {
      next.clear();
      for (int u : frontier) {
        for (int j : lg.neighbours[u]) {
          if (seen[j] == stamp) continue;
          seen[j] = stamp;
          const cv::Point2d v = left[j].pos - a.pos;
          if (v.dot(v) > radius * radius) continue;
          if (std::abs(v.dot(n2)) > p.max_offset_px) continue;
          if (std::abs(left[j].tangent().dot(t2)) < cos_max) continue;
          next.push_back(j);  // walk on through it even if it has no usable 3D primitive
          const int q = of_left[j];
          if (q >= 0 && P[q].depth_reliable) visit(q, j);
        }
      }
      frontier.swap(next);
    }
  };
  // Moves X of primitive k along its left viewing ray to the point nearest the line c + τ·d (C1; the
  // left camera centre is the origin, the ray is s·u).
  auto snap = [&](int k, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
    const Eigen::Vector3d u = P[k].X.normalized();
    const double b = u.dot(d), den = 1 - b * b;
    if (den > 1e-9) {
      const double s_ray = (u.dot(c) - b * d.dot(c)) / den;
      if (s_ray > 0) x_new[k] = s_ray * u;
    }
  };
  for (int k = 0; k < static_cast<int>(P.size()); ++k) {
    if (!P[k].depth_reliable) continue;
    const int i = P[k].left;
    const Primitive2D& a = left[i];
    support.assign(1, k);
    walk(k, p.hops, [&](int q, int) { support.push_back(q); });
    const cv::Point2d t2 = a.tangent();
    double smin = 0, smax = 0;
    for (int q : support) {
      const double s = (left[P[q].left].pos - a.pos).dot(t2);
      smin = std::min(smin, s);
      smax = std::max(smax, s);
    }
    if (static_cast<int>(support.size()) < p.min_points || smax - smin < p.min_extent_px) continue;
    // Disparity as a linear function of the position s along the left tangent (least squares, then
    // once more without the points beyond outlier_factor × the median residual): disparity noise is
    // the same everywhere, while 3D positions are noisy along the rays, which biases a 3D line fit.
    // The 3D line is then the one through the left 2D line with that disparity profile.
    ss.clear();
    ds.clear();
    for (int q : support) {
      ss.push_back((left[P[q].left].pos - a.pos).dot(t2));
      ds.push_back(P[q].left_pos.x - P[q].right_pos.x);
    }
    auto regress = [&](const std::vector<char>& use, double* c0, double* c1) {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (size_t m = 0; m < ss.size(); ++m) {
        if (!use[m]) continue;
        n += 1, sx += ss[m], sy += ds[m], sxx += ss[m] * ss[m], sxy += ss[m] * ds[m];
      }
      const double den = n * sxx - sx * sx;
      if (n < 2 || den <= 1e-9) return false;
      *c1 = (n * sxy - sx * sy) / den;
      *c0 = (sy - *c1 * sx) / n;
      return true;
    };
    std::vector<char> use(ss.size(), 1);
    double c0, c1;
    if (!regress(use, &c0, &c1)) continue;
    res.clear();
    for (size_t m = 0; m < ss.size(); ++m) res.push_back(std::abs(ds[m] - (c0 + c1 * ss[m])));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = p.outlier_factor * std::max(sorted[sorted.size() / 2], 0.05);
    int kept = 0;
    for (size_t m = 0; m < ss.size(); ++m) kept += (use[m] = res[m] <= limit || m == 0) ? 1 : 0;
    if (kept < p.min_points || !regress(use, &c0, &c1)) continue;
    // With enough points, the slope at s = 0 of a quadratic fit: a curved contour's disparity (a rim)
    // is not linear over the support, and a chord would tilt Θ.
    if (p.quadratic_min_points > 0 && kept >= p.quadratic_min_points) {
      Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (size_t m = 0; m < ss.size(); ++m) {
        if (!use[m]) continue;
        const Eigen::Vector3d phi(1, ss[m], ss[m] * ss[m]);
        N += phi * phi.transpose();
        rhs += phi * ds[m];
      }
      const Eigen::FullPivLU<Eigen::Matrix3d> lu(N);
      if (lu.isInvertible() && lu.rcond() > 1e-12) {
        const Eigen::Vector3d c = lu.solve(rhs);
        c0 = c(0);
        c1 = c(1);
      }
    }
    const double half = 0.5 * std::max(smax - smin, 1.0);
    Eigen::Vector3d ends[2];
    bool ok = true;
    for (int e = 0; e < 2 && ok; ++e) {
      const double s_e = e ? half : -half;
      const cv::Point2d xl = a.pos + s_e * t2;
      const double disp = c0 + c1 * s_e;
      ok = disp > 0 && TriangulateRectified(g, xl, disp, &ends[e]);
    }
    if (!ok) continue;
    Eigen::Vector3d d = g.R1.transpose() * (ends[1] - ends[0]);
    if (!(d.norm() > 0)) continue;
    d.normalize();
    // Sign: the left projection of Θ runs along +t of the left primitive (ends[1] is ahead along t2).
    const Eigen::Vector3d c = g.R1.transpose() * (0.5 * (ends[0] + ends[1]));
    t_new[k] = d;
    line_c[k] = c;
    fitted[k] = 1;
    if (p.snap_position) snap(k, c, d);
  }
  // Too little support of its own: the 3D line of the nearest fitted collinear neighbour.
  if (p.borrow_hops > 0) {
    for (int k = 0; k < static_cast<int>(P.size()); ++k) {
      if (!P[k].depth_reliable || fitted[k]) continue;
      const Primitive2D& a = left[P[k].left];
      int best = -1;
      double best_d2 = 0;
      walk(k, p.borrow_hops, [&](int q, int j) {
        if (fitted[q] != 1) return;
        const cv::Point2d v = left[j].pos - a.pos;
        if (best < 0 || v.dot(v) < best_d2) best = q, best_d2 = v.dot(v);
      });
      if (best < 0) continue;
      // The neighbour's Θ runs along +t of its own left primitive; tangents are defined mod π.
      const double sign = left[P[best].left].tangent().dot(a.tangent()) < 0 ? -1.0 : 1.0;
      t_new[k] = sign * t_new[best];
      fitted[k] = 2;
      if (p.snap_position) snap(k, line_c[best], t_new[best]);
    }
  }
  for (int k = 0; k < static_cast<int>(P.size()); ++k) {
    if (!fitted[k]) continue;
    P[k].t = t_new[k];
    P[k].orientation_source = fitted[k];
    if (x_new[k].allFinite()) P[k].X = x_new[k];
    Eigen::Vector3d gm = P[k].gamma - P[k].gamma.dot(P[k].t) * P[k].t;
    if (gm.norm() > 1e-12) P[k].gamma = gm.normalized();
  }
}

}  // namespace tb
