#include "algorithms/surfaces/voting.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "algorithms/relations/primitive_relations.h"

namespace tb::surfaces {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

Eigen::Vector3d TowardsCamera(const Eigen::Vector3d& n, const Ray& ray) {
  return n.dot(ray.dir) > 0 ? Eigen::Vector3d(-n) : n;
}

}  // namespace

void VotingParams::ValidateOrThrow() const {
  auto bad = [](const std::string& f, const std::string& e) {
    throw std::invalid_argument("VotingParams." + f + ": expected " + e);
  };
  if (n_directions < 1 || n_directions > 360) bad("n_directions", "1..360");
  if (!(r_min >= 0)) bad("r_min", ">= 0 px");
  if (!(r_max > r_min)) bad("r_max", "> r_min");
  if (n_steps < 1) bad("n_steps", ">= 1");
  if (!(omega > 0)) bad("omega", "> 0 px");
  if (!(min_cocolority >= 0 && min_cocolority <= 1)) bad("min_cocolority", "0..1");
  if (!(max_coplanarity_angle > 0 && max_coplanarity_angle <= kPi / 2)) bad("max_coplanarity_angle", "(0, pi/2] rad");
  if (!(linear_dependence > 0 && linear_dependence <= 1)) bad("linear_dependence", "(0, 1]");
  if (!(min_pair_distance >= 0)) bad("min_pair_distance", ">= 0 m");
  if (!(max_ray_plane_sine >= 0 && max_ray_plane_sine < 1)) bad("max_ray_plane_sine", "[0, 1)");
  if (!(reliability_sigma > 0)) bad("reliability_sigma", "> 0 px");
  if (histogram_bins < 1) bad("histogram_bins", ">= 1");
  if (!(min_bin_width > 0)) bad("min_bin_width", "> 0 m");
  if (!(max_depth > 0)) bad("max_depth", "> 0 m");
  if (!(max_normal_angle > 0 && max_normal_angle <= kPi / 2)) bad("max_normal_angle", "(0, pi/2] rad");
  if (!(max_distance_ratio > 0)) bad("max_distance_ratio", "> 0");
  if (min_support < 9) bad("min_support", ">= 9 (the quadric has 9 coefficients)");
  if (!(plane_tolerance >= 0)) bad("plane_tolerance", ">= 0 m");
}

Ray BackProject(const Eigen::Matrix<double, 3, 4>& P, cv::Point2d x) {
  const Eigen::Matrix3d M = P.leftCols<3>();
  const Eigen::Matrix3d Minv = M.inverse();
  Ray r;
  r.origin = -Minv * P.col(3);
  r.dir = (Minv * Eigen::Vector3d(x.x, x.y, 1.0)).normalized();
  // The ray must look forward: P's third row (principal axis) decides the sign.
  if (M.row(2).dot(r.dir) * M.determinant() < 0) r.dir = -r.dir;
  return r;
}

EdgeIndex::EdgeIndex(const std::vector<VotingEdge>& edges, double cell) : edges_(&edges), cell_(std::max(cell, 1.0)) {
  if (edges.empty()) return;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  x0_ = y0_ = std::numeric_limits<double>::infinity();
  for (const VotingEdge& e : edges) {
    x0_ = std::min(x0_, e.x.x);
    y0_ = std::min(y0_, e.x.y);
    x1 = std::max(x1, e.x.x);
    y1 = std::max(y1, e.x.y);
  }
  w_ = static_cast<int>((x1 - x0_) / cell_) + 1;
  h_ = static_cast<int>((y1 - y0_) / cell_) + 1;
  buckets_.resize(static_cast<size_t>(w_) * h_);
  for (size_t i = 0; i < edges.size(); ++i) {
    const int bx = static_cast<int>((edges[i].x.x - x0_) / cell_), by = static_cast<int>((edges[i].x.y - y0_) / cell_);
    buckets_[static_cast<size_t>(by) * w_ + bx].push_back(static_cast<int>(i));
  }
  // A point p within cell_ of edge e rounds to a pixel within cell_ + 0.71 of e, itself within 0.71 of e's
  // rounded pixel: discs of radius ceil(cell_ + 1.42) around the rounded edge pixels cover every such p.
  const int r = static_cast<int>(std::ceil(cell_ + 1.42));
  mx0_ = static_cast<int>(std::floor(x0_)) - r - 1;
  my0_ = static_cast<int>(std::floor(y0_)) - r - 1;
  near_ = cv::Mat::zeros(static_cast<int>(std::ceil(y1)) - my0_ + r + 2, static_cast<int>(std::ceil(x1)) - mx0_ + r + 2,
                         CV_8U);
  cv::Mat free(near_.size(), CV_8U, cv::Scalar(1));
  for (const VotingEdge& e : edges) {
    const cv::Point q(static_cast<int>(std::lround(e.x.x)) - mx0_, static_cast<int>(std::lround(e.x.y)) - my0_);
    cv::circle(near_, q, r, cv::Scalar(1), cv::FILLED);
    free.at<uchar>(q) = 0;
  }
  cv::distanceTransform(free, dist_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
}

double EdgeIndex::ClearanceLowerBound(cv::Point2d p) const {
  if (dist_.empty()) return std::numeric_limits<double>::infinity();
  const int u = static_cast<int>(std::lround(p.x)) - mx0_, v = static_cast<int>(std::lround(p.y)) - my0_;
  // Outside the grid: at least the distance to the grid's border, which lies beyond every edge's margin.
  if (u < 0 || v < 0 || u >= dist_.cols || v >= dist_.rows) return 0.0;
  return std::max(0.0, static_cast<double>(dist_.at<float>(v, u)) - 1.42);
}

int EdgeIndex::Nearest(cv::Point2d p, double radius) const {
  if (buckets_.empty()) return -1;
  if (radius <= cell_) {
    const int u = static_cast<int>(std::lround(p.x)) - mx0_, v = static_cast<int>(std::lround(p.y)) - my0_;
    if (u < 0 || v < 0 || u >= near_.cols || v >= near_.rows || near_.at<uchar>(v, u) == 0) return -1;
  }
  const int reach = static_cast<int>(std::ceil(radius / cell_));
  const int bx = static_cast<int>(std::floor((p.x - x0_) / cell_)),
            by = static_cast<int>(std::floor((p.y - y0_) / cell_));
  int best = -1;
  double best_d = radius;
  for (int j = std::max(0, by - reach); j <= std::min(h_ - 1, by + reach); ++j)
    for (int i = std::max(0, bx - reach); i <= std::min(w_ - 1, bx + reach); ++i)
      for (int k : buckets_[static_cast<size_t>(j) * w_ + i]) {
        const double d = std::hypot((*edges_)[k].x.x - p.x, (*edges_)[k].x.y - p.y);
        if (d <= best_d) {
          if (d < best_d || best < 0 || k < best) best = k;
          best_d = d;
        }
      }
  return best;
}

bool EdgeIndex::SegmentHits(cv::Point2d a, cv::Point2d b, double radius) const {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(len / std::max(radius, 0.5))));
  for (int s = 0; s <= n; ++s) {
    const double u = static_cast<double>(s) / n;
    if (Nearest(a + u * (b - a), radius) >= 0) return true;
  }
  return false;
}

std::vector<int> FindBoundingEdges(cv::Point2d x, const std::vector<VotingEdge>& edges, const EdgeIndex& index,
                                   const VotingParams& params) {
  std::vector<int> out;
  for (int d = 0; d < params.n_directions; ++d) {
    const double a = 2 * kPi * d / params.n_directions;
    const cv::Point2d dir(std::cos(a), std::sin(a));
    const double step = params.n_steps == 1 ? 0.0 : (params.r_max - params.r_min) / (params.n_steps - 1);
    for (int s = 0; s < params.n_steps; ++s) {
      const double r = params.r_min + step * s;
      const cv::Point2d q = x + r * dir;
      // Sphere tracing: no edge lies within `free` px of q, so no step closer than free − Ω to q can hit.
      const double free = index.ClearanceLowerBound(q) - params.omega;
      if (free > 0 && step > 0) {
        s += std::max(0, static_cast<int>(std::floor((free - 1e-9) / step)));
        continue;
      }
      const int hit = index.Nearest(q, params.omega);
      if (hit < 0) continue;
      out.push_back(hit);
      if (params.add_group && edges[hit].group >= 0)
        for (size_t k = 0; k < edges.size(); ++k)
          if (edges[k].group == edges[hit].group) out.push_back(static_cast<int>(k));
      break;  // the first hit only
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

cv::Vec3d FacingColour(const VotingEdge& e, cv::Point2d p) {
  const cv::Point2d n(-std::sin(e.theta), std::cos(e.theta));
  return (p - e.x).dot(n) >= 0 ? e.c_right : e.c_left;
}

bool PairPlane(const VotingEdge& a, const VotingEdge& b, Plane* plane) {
  const Eigen::Vector3d v = a.X - b.X;
  Eigen::Vector3d na = a.t.cross(v), nb = b.t.cross(v);
  const double la = na.norm(), lb = nb.norm();
  const double eps = 1e-9 * std::max(1.0, v.norm() * std::max(a.t.norm(), b.t.norm()));
  if (la <= eps && lb <= eps) return false;
  Eigen::Vector3d n;
  if (la <= eps) {
    n = nb / lb;
  } else if (lb <= eps) {
    n = na / la;
  } else {
    na /= la;
    nb /= lb;
    if (na.dot(nb) < 0) nb = -nb;
    n = (na + nb).normalized();
  }
  plane->n = n;
  plane->X = 0.5 * (a.X + b.X);
  return true;
}

std::vector<Vote> CastVotes(const Mono2D& mono, const Ray& ray, const std::vector<VotingEdge>& edges,
                            const std::vector<int>& bounding, const VotingParams& params) {
  std::vector<Vote> votes;
  // The per-edge conditions first (3D known, facing side of the mono's colour), once per edge.
  struct Candidate {
    int index;
    cv::Vec3d facing;
  };
  std::vector<Candidate> cand;
  cand.reserve(bounding.size());
  for (int i : bounding) {
    const VotingEdge& e = edges[static_cast<size_t>(i)];
    if (!e.has_3d) continue;
    const cv::Vec3d c = FacingColour(e, mono.x);
    if (CoColority(c, mono.c) >= params.min_cocolority) cand.push_back({i, c});
  }
  for (size_t ia = 0; ia < cand.size(); ++ia) {
    const VotingEdge& a = edges[static_cast<size_t>(cand[ia].index)];
    for (size_t ib = ia + 1; ib < cand.size(); ++ib) {
      const VotingEdge& b = edges[static_cast<size_t>(cand[ib].index)];
      if (CoColority(cand[ia].facing, cand[ib].facing) < params.min_cocolority) continue;
      if ((a.X - b.X).norm() < params.min_pair_distance) continue;
      if (LinearlyDependent2D(a.x, a.theta, b.x, b.theta, params.linear_dependence)) continue;
      if (CoplanarityAngle(a.X, a.t, b.X, b.t) >= params.max_coplanarity_angle) continue;
      Plane p;
      if (!PairPlane(a, b, &p)) continue;
      const double den = p.n.dot(ray.dir);
      if (std::abs(den) <= params.max_ray_plane_sine) continue;
      const double depth = p.n.dot(p.X - ray.origin) / den;
      if (!(depth > 0) || depth > params.max_depth) continue;
      Vote v;
      v.depth = depth;
      v.X = ray.origin + depth * ray.dir;
      v.n = TowardsCamera(p.n, ray);
      const double dbar =
          0.5 * (std::hypot(a.x.x - mono.x.x, a.x.y - mono.x.y) + std::hypot(b.x.x - mono.x.x, b.x.y - mono.x.y));
      v.reliability = std::exp(-dbar / params.reliability_sigma) * 0.5 * (a.confidence + b.confidence);
      v.edge_a = cand[ia].index;
      v.edge_b = cand[ib].index;
      votes.push_back(v);
    }
  }
  return votes;
}

namespace {
Combined FromMembers(const std::vector<Vote>& votes, const std::vector<int>& members, const Ray& ray) {
  Combined c;
  double wsum = 0, dsum = 0;
  Eigen::Vector3d nsum = Eigen::Vector3d::Zero();
  for (int i : members) {
    // A vote with zero reliability still counts (equal weights then).
    const double w = votes[i].reliability > 0 ? votes[i].reliability : 1e-12;
    wsum += w;
    dsum += w * votes[i].depth;
    nsum += w * votes[i].n;  // all oriented towards the camera already
  }
  if (members.empty() || !(wsum > 0) || nsum.norm() == 0) return c;
  c.valid = true;
  c.depth = dsum / wsum;
  c.X = ray.origin + c.depth * ray.dir;
  c.n = nsum.normalized();
  c.votes_in_bin = static_cast<int>(members.size());
  double r = 0;
  for (int i : members) r += votes[i].reliability;
  c.reliability = r / members.size();
  return c;
}
}  // namespace

Combined CombineHistogram(const std::vector<Vote>& votes, const Ray& ray, const VotingParams& params) {
  if (votes.empty()) return {};
  double lo = votes[0].depth, hi = lo;
  for (const Vote& v : votes) {
    lo = std::min(lo, v.depth);
    hi = std::max(hi, v.depth);
  }
  const double width = std::max((hi - lo) / params.histogram_bins, params.min_bin_width);
  const int nbins = std::max(1, static_cast<int>(std::floor((hi - lo) / width)) + 1);
  std::vector<std::vector<int>> bins(static_cast<size_t>(nbins));
  for (size_t i = 0; i < votes.size(); ++i) {
    const int b = std::min(nbins - 1, static_cast<int>(std::floor((votes[i].depth - lo) / width)));
    bins[static_cast<size_t>(b)].push_back(static_cast<int>(i));
  }
  int best = 0;
  double best_r = -1;
  for (int b = 0; b < nbins; ++b) {
    double r = 0;
    for (int i : bins[static_cast<size_t>(b)]) r += votes[i].reliability;
    const size_t nb = bins[static_cast<size_t>(b)].size(), nbest = bins[static_cast<size_t>(best)].size();
    if (nb > nbest || (nb == nbest && r > best_r)) {
      best = b;
      best_r = r;
    }
  }
  return FromMembers(votes, bins[static_cast<size_t>(best)], ray);
}

Combined CombineWeightedMean(const std::vector<Vote>& votes, const Ray& ray) {
  std::vector<int> all(votes.size());
  for (size_t i = 0; i < votes.size(); ++i) all[i] = static_cast<int>(i);
  return FromMembers(votes, all, ray);
}

double Quadric::Value(const Eigen::Vector3d& X) const {
  const double x = X.x(), y = X.y(), z = X.z();
  return k[0] * x * x + k[1] * y * y + k[2] * z * z + k[3] * x * y + k[4] * y * z + k[5] * x * z + k[6] * x + k[7] * y +
         k[8] * z - 1.0;
}

Eigen::Vector3d Quadric::Gradient(const Eigen::Vector3d& X) const {
  const double x = X.x(), y = X.y(), z = X.z();
  return {2 * k[0] * x + k[3] * y + k[5] * z + k[6], 2 * k[1] * y + k[3] * x + k[4] * z + k[7],
          2 * k[2] * z + k[4] * y + k[5] * x + k[8]};
}

bool Quadric::Intersect(const Ray& ray, double hint, double* depth) const {
  Eigen::Matrix3d A;
  A << k[0], k[3] / 2, k[5] / 2, k[3] / 2, k[1], k[4] / 2, k[5] / 2, k[4] / 2, k[2];
  const Eigen::Vector3d b(k[6], k[7], k[8]);
  const Eigen::Vector3d& C = ray.origin;
  const Eigen::Vector3d& d = ray.dir;
  const double qa = d.dot(A * d), qb = 2 * C.dot(A * d) + b.dot(d), qc = C.dot(A * C) + b.dot(C) - 1.0;
  std::vector<double> roots;
  const double scale = std::abs(qb) + std::abs(qc) + 1e-300;
  if (std::abs(qa) <= 1e-12 * scale) {
    if (qb != 0) roots.push_back(-qc / qb);
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) return false;
    const double sq = std::sqrt(disc);
    // Numerically stable pair of roots.
    const double q = -0.5 * (qb + (qb >= 0 ? sq : -sq));
    roots.push_back(q / qa);
    if (q != 0) roots.push_back(qc / q);
  }
  bool found = false;
  double best = 0;
  for (double r : roots)
    if (r > 0 && std::isfinite(r) && (!found || std::abs(r - hint) < std::abs(best - hint))) {
      best = r;
      found = true;
    }
  if (found) *depth = best;
  return found;
}

Quadric FitQuadric(const std::vector<Eigen::Vector3d>& points, double plane_tolerance) {
  const int n = static_cast<int>(points.size());
  if (n < 3) throw std::invalid_argument("FitQuadric: expected at least 3 points, got " + std::to_string(n));
  Quadric q;
  // Plane g x + h y + i z = 1.
  Eigen::MatrixXd L(n, 3);
  Eigen::VectorXd one = Eigen::VectorXd::Ones(n);
  for (int r = 0; r < n; ++r) L.row(r) = points[r].transpose();
  const Eigen::Vector3d g = L.colPivHouseholderQr().solve(one);
  const double gn = g.norm();
  double ss = 0;
  for (int r = 0; r < n; ++r) {
    const double e = (points[r].dot(g) - 1.0) / gn;
    ss += e * e;
  }
  const double plane_rms = std::sqrt(ss / n);
  if (plane_rms <= plane_tolerance || n < 9) {
    if (n < 9 && plane_rms > plane_tolerance)
      throw std::invalid_argument("FitQuadric: the plane does not fit (RMS " + std::to_string(plane_rms) +
                                  " m) and a quadric needs at least 9 points, got " + std::to_string(n));
    q.k = {0, 0, 0, 0, 0, 0, g.x(), g.y(), g.z()};
    q.planar = true;
    q.rms = plane_rms;
    return q;
  }
  Eigen::MatrixXd A(n, 9);
  for (int r = 0; r < n; ++r) {
    const double x = points[r].x(), y = points[r].y(), z = points[r].z();
    A.row(r) << x * x, y * y, z * z, x * y, y * z, x * z, x, y, z;
  }
  const Eigen::VectorXd c = A.completeOrthogonalDecomposition().solve(one);
  for (int j = 0; j < 9; ++j) q.k[static_cast<size_t>(j)] = c[j];
  ss = 0;
  for (int r = 0; r < n; ++r) {
    const double gnorm = q.Gradient(points[r]).norm();
    const double e = gnorm > 0 ? q.Value(points[r]) / gnorm : 0.0;
    ss += e * e;
  }
  q.rms = std::sqrt(ss / n);
  return q;
}

SurfacePrediction PredictSurfaces(const MonoGrid& grid, const std::vector<VotingEdge>& edges,
                                  const Eigen::Matrix<double, 3, 4>& camera, const VotingParams& params) {
  params.ValidateOrThrow();
  const auto t0 = std::chrono::steady_clock::now();
  SurfacePrediction out;
  out.grid = grid;
  const EdgeIndex index(edges, params.omega);
  const size_t N = grid.monos.size();
  out.monos.resize(N);
  std::vector<Ray> rays(N);
  for (size_t m = 0; m < N; ++m) {
    Mono3D& o = out.monos[m];
    o.mono = grid.monos[m];
    rays[m] = BackProject(camera, o.mono.x);
    const std::vector<int> bounding = FindBoundingEdges(o.mono.x, edges, index, params);
    const std::vector<Vote> votes = CastVotes(o.mono, rays[m], edges, bounding, params);
    const Combined c = CombineHistogram(votes, rays[m], params);
    o.n_votes = static_cast<int>(votes.size());
    if (!c.valid) continue;
    o.predicted = true;
    o.X = o.X_vote = c.X;
    o.n = o.n_vote = c.n;
    o.reliability = c.reliability;
  }
  const auto t1 = std::chrono::steady_clock::now();

  // Colour areas: 4-neighbour region growing over the grid, co-colour and no edge between.
  auto neighbours = [&](int m, auto&& fn) {
    const Mono2D& a = grid.monos[static_cast<size_t>(m)];
    const int nb[4][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};
    for (const auto& d : nb) {
      const int j = grid.at(a.row + d[0], a.col + d[1]);
      if (j >= 0) fn(j);
    }
  };
  int n_areas = 0;
  for (size_t s = 0; s < N; ++s) {
    if (out.monos[s].area >= 0) continue;
    std::vector<int> stack{static_cast<int>(s)};
    out.monos[s].area = n_areas;
    while (!stack.empty()) {
      const int m = stack.back();
      stack.pop_back();
      neighbours(m, [&](int j) {
        if (out.monos[static_cast<size_t>(j)].area >= 0) return;
        const Mono2D& a = grid.monos[static_cast<size_t>(m)];
        const Mono2D& b = grid.monos[static_cast<size_t>(j)];
        if (CoColority(a.c, b.c) < params.min_cocolority) return;
        if (index.SegmentHits(a.x, b.x, params.omega)) return;
        out.monos[static_cast<size_t>(j)].area = n_areas;
        stack.push_back(j);
      });
    }
    ++n_areas;
  }
  const auto t2 = std::chrono::steady_clock::now();

  // Surfaces: within an area, predicted neighbours whose local planes are coplanar (Tp, Td).
  auto coplanar = [&](const Mono3D& a, const Mono3D& b) {
    if (std::acos(std::min(1.0, std::abs(a.n.dot(b.n)))) >= params.max_normal_angle) return false;
    const double dist = (a.X - b.X).norm();
    if (dist <= 0) return true;
    const double da = std::abs(a.n.dot(b.X - a.X)), db = std::abs(b.n.dot(a.X - b.X));
    return std::max(da, db) / dist < params.max_distance_ratio;
  };
  std::vector<int> comp(N, -1);
  int n_comp = 0;
  std::vector<std::vector<int>> comps;
  for (size_t s = 0; s < N; ++s) {
    if (!out.monos[s].predicted || comp[s] >= 0) continue;
    std::vector<int> stack{static_cast<int>(s)}, members{static_cast<int>(s)};
    comp[s] = n_comp;
    while (!stack.empty()) {
      const int m = stack.back();
      stack.pop_back();
      neighbours(m, [&](int j) {
        const Mono3D& b = out.monos[static_cast<size_t>(j)];
        if (comp[static_cast<size_t>(j)] >= 0 || !b.predicted || b.area != out.monos[static_cast<size_t>(m)].area)
          return;
        if (!coplanar(out.monos[static_cast<size_t>(m)], b)) return;
        comp[static_cast<size_t>(j)] = n_comp;
        stack.push_back(j);
        members.push_back(j);
      });
    }
    comps.push_back(std::move(members));
    ++n_comp;
  }
  for (std::vector<int>& members : comps) {
    if (static_cast<int>(members.size()) < params.min_support) continue;
    std::sort(members.begin(), members.end());
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(members.size());
    for (int m : members) pts.push_back(out.monos[static_cast<size_t>(m)].X_vote);
    PredictedSurface ps;
    ps.id = static_cast<int>(out.surfaces.size());
    ps.area = out.monos[static_cast<size_t>(members[0])].area;
    ps.quadric = FitQuadric(pts, params.plane_tolerance);
    cv::Vec3d colour(0, 0, 0);
    for (int m : members) {
      Mono3D& o = out.monos[static_cast<size_t>(m)];
      double depth = 0;
      const Ray& ray = rays[static_cast<size_t>(m)];
      if (ps.quadric.Intersect(ray, (o.X_vote - ray.origin).norm(), &depth)) {
        const Eigen::Vector3d X = ray.origin + depth * ray.dir;
        const Eigen::Vector3d grad = ps.quadric.Gradient(X);
        if (grad.norm() > 0) {
          o.X = X;
          o.n = TowardsCamera(grad.normalized(), ray);
          o.corrected = true;
        }
      }
      o.surface = ps.id;
      ps.members.push_back(m);
      ps.centroid += o.X;
      colour += o.mono.c;
    }
    ps.centroid /= static_cast<double>(ps.members.size());
    ps.colour = colour / static_cast<double>(ps.members.size());
    out.surfaces.push_back(std::move(ps));
  }
  const auto t3 = std::chrono::steady_clock::now();
  out.timing.votes_ms = Ms(t0, t1);
  out.timing.areas_ms = Ms(t1, t2);
  out.timing.fit_ms = Ms(t2, t3);
  out.timing.total_ms = Ms(t0, t3);
  return out;
}

}  // namespace tb::surfaces
