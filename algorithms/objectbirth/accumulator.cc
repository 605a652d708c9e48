#include "algorithms/objectbirth/accumulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace tb::objectbirth {
namespace {

// Uniform grid over one image's 2D primitives, cell = the search radius, for the confirmation test.
class Grid {
 public:
  Grid(const std::vector<Primitive2D>& prims, cv::Size size, double cell) : prims_(prims), cell_(cell) {
    cols_ = std::max(1, static_cast<int>(std::ceil(size.width / cell)));
    rows_ = std::max(1, static_cast<int>(std::ceil(size.height / cell)));
    start_.assign(static_cast<size_t>(cols_) * static_cast<size_t>(rows_) + 1, 0);
    std::vector<int> cell_of(prims.size());
    for (size_t i = 0; i < prims.size(); ++i) {
      cell_of[i] = CellOf(prims[i].pos);
      ++start_[static_cast<size_t>(cell_of[i]) + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    index_.resize(prims.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < prims.size(); ++i)
      index_[static_cast<size_t>(fill[static_cast<size_t>(cell_of[i])]++)] = static_cast<int>(i);
  }
  // Calls f(i) for every primitive within r px of p whose orientation is within t of theta.
  template <typename F>
  void ForMatches(cv::Point2d p, double theta, double r, double t, F f) const {
    const int cx = Clamp(static_cast<int>(std::floor(p.x / cell_)), cols_),
              cy = Clamp(static_cast<int>(std::floor(p.y / cell_)), rows_);
    for (int y = std::max(0, cy - 1); y <= std::min(rows_ - 1, cy + 1); ++y) {
      for (int x = std::max(0, cx - 1); x <= std::min(cols_ - 1, cx + 1); ++x) {
        const int c = y * cols_ + x;
        for (int k = start_[static_cast<size_t>(c)]; k < start_[static_cast<size_t>(c) + 1]; ++k) {
          const int i = index_[static_cast<size_t>(k)];
          const Primitive2D& q = prims_[static_cast<size_t>(i)];
          const double dx = q.pos.x - p.x, dy = q.pos.y - p.y;
          if (dx * dx + dy * dy < r * r && OrientationDistance(q.theta, theta) < t) f(i);
        }
      }
    }
  }

 private:
  static int Clamp(int v, int n) { return std::min(std::max(v, 0), n - 1); }
  int CellOf(cv::Point2d p) const {
    return Clamp(static_cast<int>(std::floor(p.y / cell_)), rows_) * cols_ +
           Clamp(static_cast<int>(std::floor(p.x / cell_)), cols_);
  }
  const std::vector<Primitive2D>& prims_;
  double cell_;
  int cols_ = 1, rows_ = 1;
  std::vector<int> start_, index_;
};

bool InImage(cv::Point2d p, cv::Size s) { return p.x >= 0 && p.y >= 0 && p.x <= s.width - 1 && p.y <= s.height - 1; }

struct Candidate {
  int right;
  double disparity;
};

// Every stereo candidate of each left primitive: all the matcher's hypotheses, those the c_ext filter
// rejected too (when `matches` indexes these left primitives), and every 3D primitive's own (sub-pixel)
// pair.
std::vector<std::vector<Candidate>> StereoCandidates(const StereoPerception& s) {
  std::vector<std::vector<Candidate>> out(s.left.size());
  const StereoMatches& m = s.matches;
  if (m.first.size() == s.left.size() + 1) {
    for (size_t i = 0; i < s.left.size(); ++i) {
      for (int h = m.first[i]; h < m.first[i + 1]; ++h) {
        const StereoHypothesis& H = m.hypotheses[static_cast<size_t>(h)];
        if (H.right >= 0) out[i].push_back({H.right, H.disparity});
      }
    }
  }
  for (const Primitive3D& p : s.primitives) {
    if (p.left >= 0 && static_cast<size_t>(p.left) < out.size() && p.right >= 0)
      out[static_cast<size_t>(p.left)].push_back({p.right, p.left_pos.x - p.right_pos.x});
  }
  return out;
}

// The smallest |disparity − d| over a left primitive's stereo candidates (1e300 if it has none).
double DisparityGap(const std::vector<Candidate>& candidates, double d) {
  double e = 1e300;
  for (const Candidate& c : candidates) e = std::min(e, std::abs(c.disparity - d));
  return e;
}

}  // namespace

bool MotionAxis(const Eigen::Isometry3d& motion, Eigen::Vector3d* direction, Eigen::Vector3d* point) {
  const Eigen::AngleAxisd aa(motion.linear());
  if (std::abs(aa.angle()) < 1e-6) return false;
  const Eigen::Vector3d& u = aa.axis();
  // x = R x + t on the axis: (I - R) x = t, rank 2; the solution nearest the origin (x ⟂ u).
  const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() - motion.linear();
  Eigen::Matrix<double, 4, 3> M;
  M.topRows<3>() = A;
  M.row(3) = u.transpose();
  Eigen::Vector4d b;
  b << motion.translation(), 0.0;
  *point = M.colPivHouseholderQr().solve(b);
  *direction = u;
  return true;
}

double OffTangency(const Eigen::Vector3d& X, const Eigen::Vector3d& c_left, const Eigen::Vector3d& c_right,
                   const Eigen::Vector3d& axis_dir, const Eigen::Vector3d& axis_point) {
  // In the plane across the axis (the axis there is the point O = 0), each view ray is a line; the
  // contour of a surface of revolution about the axis is, in each view, a ray tangent to the circle
  // through its point: both rays' distances to O equal that radius. Moving X along the left ray by δ
  // changes the right ray's distance by about δ sin β (β the angle between the rays), so the offset is
  // (d_right − d_left) / sin β.
  const Eigen::Vector3d u = axis_dir.normalized();
  auto across = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - axis_point;
    return Eigen::Vector3d(q - q.dot(u) * u);
  };
  const Eigen::Vector3d x = across(X), l = across(c_left), r = across(c_right);
  const Eigen::Vector3d vl = x - l, vr = x - r;
  if (vl.norm() < 1e-9 || vr.norm() < 1e-9) return std::numeric_limits<double>::infinity();
  auto distance = [](const Eigen::Vector3d& p, const Eigen::Vector3d& v) { return p.cross(v.normalized()).norm(); };
  const double sin_beta = vl.normalized().cross(vr.normalized()).norm();
  if (sin_beta < 1e-6) return std::numeric_limits<double>::infinity();  // parallel rays: no depth
  const double d_left = distance(x, vl), d_right = distance(x, vr);
  const double along = (d_right - d_left) / sin_beta;
  // Equal distances alone hold on a whole surface (the rays symmetric about O); the two tangents of one
  // circle of radius r meet at r / cos(β/2) from its centre.
  const double cos_half = std::cos(0.5 * std::asin(std::min(1.0, sin_beta)));
  const double radial = x.norm() - 0.5 * (d_left + d_right) / cos_half;
  return std::abs(radial) > std::abs(along) ? radial : along;
}

double OrientationDistance(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}

void ConfirmationParams::ValidateOrThrow() const {
  if (!(r2d_px > 0.0) || !std::isfinite(r2d_px))
    throw std::invalid_argument("ConfirmationParams.r2d_px: expected a radius > 0 px, got " + std::to_string(r2d_px));
  if (!(t_theta_deg > 0.0 && t_theta_deg <= 90.0))
    throw std::invalid_argument("ConfirmationParams.t_theta_deg: expected a value in (0, 90] degrees, got " +
                                std::to_string(t_theta_deg));
  if (!(disparity_px >= 0.0) || !std::isfinite(disparity_px))
    throw std::invalid_argument("ConfirmationParams.disparity_px: expected a tolerance >= 0 px (0: off), got " +
                                std::to_string(disparity_px));
}

BayesParams BirthBayesParams() {
  BayesParams b;
  b.keep = 0.3;
  return b;
}

AccumulatorParams AccumulatorParams::Paper() {
  AccumulatorParams p;
  p.confirm.t_theta_deg = 15.0;
  p.confirm.disparity_px = 0.0;
  p.bayes = BayesParams();
  p.generator_min = 0;
  return p;
}

void AccumulatorParams::ValidateOrThrow() const {
  bayes.ValidateOrThrow();
  confirm.ValidateOrThrow();
  if (generator_min < 0 || generator_min > bayes.window)
    throw std::invalid_argument("AccumulatorParams.generator_min: expected 0 (off) .. BayesParams.window = " +
                                std::to_string(bayes.window) + ", got " + std::to_string(generator_min));
  if (!(generator_ray_tol > 0.0) || !std::isfinite(generator_ray_tol))
    throw std::invalid_argument("AccumulatorParams.generator_ray_tol: expected > 0 m, got " +
                                std::to_string(generator_ray_tol));
  if (depth_rescue < 0 || depth_rescue > bayes.window)
    throw std::invalid_argument("AccumulatorParams.depth_rescue: expected 0 (off) .. BayesParams.window = " +
                                std::to_string(bayes.window) + ", got " + std::to_string(depth_rescue));
  if (!(depth_agree_px >= 0.0) || !std::isfinite(depth_agree_px))
    throw std::invalid_argument("AccumulatorParams.depth_agree_px: expected a tolerance >= 0 px, got " +
                                std::to_string(depth_agree_px));
  if (!(gripper.margin >= 0.0)) throw std::invalid_argument("GripperBoxes.margin: expected >= 0 m");
}

std::array<Eigen::AlignedBox3d, 3> GripperBoxes::AtWidth(double width) const {
  const Eigen::Vector3d m = Eigen::Vector3d::Constant(margin);
  const double h = 0.5 * std::max(0.0, width);
  std::array<Eigen::AlignedBox3d, 3> out;
  out[0] = Eigen::AlignedBox3d(body.min() - m, body.max() + m);
  out[1] =
      Eigen::AlignedBox3d(finger.min() + Eigen::Vector3d(0, h, 0) - m, finger.max() + Eigen::Vector3d(0, h, 0) + m);
  // The right finger mirrors the left one in y.
  out[2] = Eigen::AlignedBox3d(Eigen::Vector3d(finger.min().x(), -finger.max().y() - h, finger.min().z()) - m,
                               Eigen::Vector3d(finger.max().x(), -finger.min().y() - h, finger.max().z()) + m);
  return out;
}

bool GripperBoxes::Contains(const Eigen::Vector3d& p_E, double width) const {
  for (const Eigen::AlignedBox3d& b : AtWidth(width)) {
    if (b.contains(p_E)) return true;
  }
  return false;
}

Accumulator::Accumulator(const RectifiedGeometry& geometry, cv::Size image_size, const AccumulatorParams& params)
    : geometry_(geometry), size_(image_size), params_(params) {
  params_.ValidateOrThrow();
  if (image_size.width <= 0 || image_size.height <= 0)
    throw std::invalid_argument("Accumulator: image_size: expected a positive size, got " +
                                std::to_string(image_size.width) + "x" + std::to_string(image_size.height));
}

bool Accumulator::InModel(const AccumulatedPrimitive& a) const {
  if (!params_.prune) return true;
  return a.frozen && Survives(a);
}

bool Accumulator::Survives(const AccumulatedPrimitive& a) const {
  return a.confidence >= params_.bayes.keep || (params_.depth_rescue > 0 && a.m_depth >= params_.depth_rescue) ||
         a.generator;
}

std::vector<AccumulatedPrimitive> Accumulator::Model() const {
  std::vector<AccumulatedPrimitive> out;
  for (const AccumulatedPrimitive& a : prims_) {
    if (InModel(a)) out.push_back(a);
  }
  return out;
}

int Accumulator::Compete(std::vector<AccumulatedPrimitive>* prims) const {
  // Per source: the best member frozen in the model (most depth-consistent confirmations, then most
  // confirmations, then lower rank, then older).
  std::unordered_map<int64_t, size_t> best;
  auto better = [](const AccumulatedPrimitive& a, const AccumulatedPrimitive& b) {
    if (a.m_depth != b.m_depth) return a.m_depth > b.m_depth;
    if (a.m != b.m) return a.m > b.m;
    if (a.p.hypothesis_rank != b.p.hypothesis_rank) return a.p.hypothesis_rank < b.p.hypothesis_rank;
    return a.id < b.id;
  };
  for (size_t k = 0; k < prims->size(); ++k) {
    const AccumulatedPrimitive& a = (*prims)[k];
    if (a.source < 0 || !a.frozen || !Survives(a)) continue;
    auto [it, fresh] = best.try_emplace(a.source, k);
    if (!fresh && better(a, (*prims)[it->second])) it->second = k;
  }
  if (best.empty()) return 0;
  std::vector<AccumulatedPrimitive> out;
  out.reserve(prims->size());
  int removed = 0;
  for (size_t k = 0; k < prims->size(); ++k) {
    AccumulatedPrimitive& a = (*prims)[k];
    auto it = a.source >= 0 ? best.find(a.source) : best.end();
    if (it != best.end() && it->second != k) {
      ++removed;
      continue;
    }
    out.push_back(std::move(a));
  }
  prims->swap(out);
  return removed;
}

FrameUpdate Accumulator::Update(const StereoPerception& s, const Eigen::Isometry3d& motion_C,
                                const Eigen::Isometry3d& X_C1E, double width) {
  const auto t0 = std::chrono::steady_clock::now();
  // generator_min: the axis of the robot's motion since the last frame (C1), for the tangency test.
  Eigen::Vector3d axis_dir = Eigen::Vector3d::Zero(), axis_point = Eigen::Vector3d::Zero();
  const bool axis_known = params_.generator_min > 0 && frame_ > 0 && MotionAxis(motion_C, &axis_dir, &axis_point);
  // The camera centres in C1 (the geometry gives them in the rectified left frame).
  const Eigen::Vector3d c_left = geometry_.R1.transpose() * geometry_.C1,
                        c_right = geometry_.R1.transpose() * geometry_.C2;
  X_C1E_ = X_C1E;
  width_ = width;
  FrameUpdate u;
  u.frame = frame_;
  u.extracted = params_.all_hypotheses ? static_cast<int>(s.primitives.size()) : CountBestHypotheses(s.primitives);
  const double r = params_.confirm.r2d_px, t = params_.confirm.t_theta_deg * M_PI / 180.0;
  const Grid left(s.left, size_, r), right(s.right, size_, r);
  // 2D primitives of this frame that some confirmed prediction matched (in its image).
  std::vector<uint8_t> explained_l(s.left.size(), 0), explained_r(s.right.size(), 0);
  std::vector<int> hits_l, hits_r, agreeing;
  const double tol_d = params_.confirm.disparity_px;
  const bool need_depth =
      tol_d > 0 || ((params_.compete_hypotheses || params_.depth_rescue > 0) && params_.depth_agree_px > 0);
  const std::vector<std::vector<Candidate>> candidates =
      need_depth ? StereoCandidates(s) : std::vector<std::vector<Candidate>>();

  std::vector<AccumulatedPrimitive> kept;
  kept.reserve(prims_.size() + s.primitives.size());
  // For refine_positions: each confirmed prediction's index in `kept` and its nearest right-image hit,
  // and the confirmed predictions by nearest left-image hit.
  struct Hits {
    size_t kept_index;
    int right;
  };
  std::vector<Hits> confirmed_hits;
  std::unordered_multimap<int, int> left_owner;
  for (AccumulatedPrimitive& a : prims_) {
    if (frame_ > 0) a.p = TransformPrimitive(a.p, motion_C);
    a.predicted = a.confirmed = false;
    cv::Point2d pl, pr;
    double tl = 0, tr = 0;
    const bool in_view = frame_ > 0 && ProjectPrimitive(a.p, geometry_, 0, &pl, &tl) &&
                         ProjectPrimitive(a.p, geometry_, 1, &pr, &tr) && InImage(pl, size_) && InImage(pr, size_);
    if (in_view) {
      a.predicted = true;
      ++u.predicted;
      hits_l.clear();
      hits_r.clear();
      left.ForMatches(pl, tl, r, t, [&](int i) { hits_l.push_back(i); });
      if (!hits_l.empty()) right.ForMatches(pr, tr, r, t, [&](int i) { hits_r.push_back(i); });
      a.confirmed = !hits_l.empty() && !hits_r.empty();
      // Contour generators (generator_min): is there still a 2D primitive at its birth position in both
      // images, at its birth disparity?
      bool still_here = false;
      if (params_.generator_min > 0 && !a.frozen) {
        bool still = false;
        const double d_birth = a.birth_left.x - a.birth_right.x;
        left.ForMatches(a.birth_left, a.birth_theta_left, r, t, [&](int i) {
          still = still || tol_d <= 0 || DisparityGap(candidates[static_cast<size_t>(i)], d_birth) < tol_d;
        });
        if (still) {
          bool right_still = false;
          right.ForMatches(a.birth_right, a.birth_theta_right, r, t, [&](int) { right_still = true; });
          still = right_still;
        }
        a.m_static += still ? 1 : 0;
        still_here = still;
      }
      // The depth test (ConfirmationParams::disparity_px) and the depth-consistent confirmations
      // (m_depth, within AccumulatorParams::depth_agree_px): the smallest difference between the
      // prediction's disparity and a stereo candidate of one of the left hits.
      if (a.confirmed && need_depth) {
        const double d_pred = pl.x - pr.x;
        double best = 1e300, best_dist = 1e300;
        int best_hit = -1;
        agreeing.clear();
        for (int i : hits_l) {
          const double e = DisparityGap(candidates[static_cast<size_t>(i)], d_pred);
          const double dist = cv::norm(s.left[static_cast<size_t>(i)].pos - pl);
          if (e < best || (e == best && dist < best_dist)) best = e, best_dist = dist, best_hit = i;
          if (e < tol_d) agreeing.push_back(i);
        }
        if (tol_d > 0) {
          // Only the left hits whose stereo agrees count; the one that agrees best (then the nearest)
          // is this prediction's observation.
          if (params_.explain_nearest_only && !agreeing.empty()) agreeing.assign(1, best_hit);
          hits_l.swap(agreeing);
          a.confirmed = !hits_l.empty();
        }
        if (a.confirmed && best < params_.depth_agree_px && !a.frozen) ++a.m_depth;
      }
      if (a.confirmed) {
        ++u.confirmed;
        // The nearest hit in each image (a neighbour on the same or a parallel contour may lie within
        // r_2D too).
        auto nearest = [](const std::vector<Primitive2D>& v, const std::vector<int>& hits, cv::Point2d q) {
          int best = hits[0];
          double bd = 1e300;
          for (int i : hits) {
            const double d = cv::norm(v[static_cast<size_t>(i)].pos - q);
            if (d < bd) bd = d, best = i;
          }
          return best;
        };
        if (params_.generator_sweep && still_here && axis_known) {
          // leaves the contour to a new birth
        } else if (params_.explain_nearest_only) {
          explained_l[static_cast<size_t>(nearest(s.left, hits_l, pl))] = 1;
          explained_r[static_cast<size_t>(nearest(s.right, hits_r, pr))] = 1;
        } else {
          for (int i : hits_l) explained_l[static_cast<size_t>(i)] = 1;
          for (int i : hits_r) explained_r[static_cast<size_t>(i)] = 1;
        }
        if (params_.refine_positions) {
          // Only the nearest hit in each image is this primitive's new observation.
          const int k = static_cast<int>(confirmed_hits.size());
          confirmed_hits.push_back({kept.size(), nearest(s.right, hits_r, pr)});
          left_owner.emplace(nearest(s.left, hits_l, pl), k);
        }
      }
      // The paper leaves open whether a frame out of view counts: here only frames in view count.
      if (!a.frozen) {
        ++a.n;
        a.m += a.confirmed ? 1 : 0;
        a.confidence = BayesPosterior(a.n, a.m, params_.bayes);
        if (a.n >= params_.bayes.window) {
          a.frozen = true;
          if (params_.generator_min > 0 && a.confidence < params_.bayes.keep && a.m_static >= params_.generator_min &&
              axis_known &&
              std::abs(OffTangency(a.birth_X, c_left, c_right, axis_dir, axis_point)) <= params_.generator_ray_tol) {
            a.generator = true;
            ++u.generators;
          }
        }
      }
    }
    if (params_.prune && a.frozen && !Survives(a)) {
      ++u.forgotten;
      continue;
    }
    kept.push_back(a);
  }

  const bool compete = params_.all_hypotheses && params_.compete_hypotheses;

  born_last_.clear();
  std::unordered_map<size_t, std::pair<Eigen::Vector3d, int>> obs_sum;  // kept index -> sum, count
  std::unordered_map<int, int64_t> source_of_left;                      // this frame's births
  for (const Primitive3D& p : s.primitives) {
    if (!params_.all_hypotheses && !IsBestHypothesis(p)) continue;
    const bool left_explained =
        p.left >= 0 && static_cast<size_t>(p.left) < explained_l.size() && explained_l[static_cast<size_t>(p.left)];
    const bool explained = (left_explained && p.right >= 0 && static_cast<size_t>(p.right) < explained_r.size() &&
                            explained_r[static_cast<size_t>(p.right)]) ||
                           (compete && params_.explain_siblings && left_explained);
    if (explained) {
      ++u.explained;
      if (params_.refine_positions && p.depth_reliable) {
        auto range = left_owner.equal_range(p.left);
        for (auto it = range.first; it != range.second; ++it) {
          Hits& h = confirmed_hits[static_cast<size_t>(it->second)];
          if (h.right != p.right) continue;
          auto ins = obs_sum.try_emplace(h.kept_index, Eigen::Vector3d::Zero(), 0).first;
          ins->second.first += p.X;
          ins->second.second += 1;
        }
      }
      continue;
    }
    if (params_.skip_unreliable_depth && !p.depth_reliable) continue;
    AccumulatedPrimitive a;
    a.p = p;
    a.id = next_id_++;
    a.born = frame_;
    a.confidence = params_.bayes.alpha;
    a.source = source_of_left.try_emplace(p.left, next_source_).first->second;
    a.birth_left = p.left_pos;
    a.birth_right = p.right_pos;
    a.birth_X = p.X;
    if (p.left >= 0 && static_cast<size_t>(p.left) < s.left.size())
      a.birth_theta_left = s.left[static_cast<size_t>(p.left)].theta;
    if (p.right >= 0 && static_cast<size_t>(p.right) < s.right.size())
      a.birth_theta_right = s.right[static_cast<size_t>(p.right)].theta;
    if (a.source == next_source_) ++next_source_;
    kept.push_back(a);
    born_last_.push_back(a.id);
    ++u.added;
  }

  for (auto& [k, sum] : obs_sum) {
    // The mean of this frame's explained observations counts as one more view.
    AccumulatedPrimitive& a = kept[k];
    const Eigen::Vector3d mean = sum.first / static_cast<double>(sum.second);
    const double w = static_cast<double>(a.observations);
    a.p.X = (w * a.p.X + mean) / (w + 1.0);
    ++a.observations;
  }
  if (compete) u.forgotten += Compete(&kept);  // after the refinement, which indexes `kept`
  if (params_.remove_gripper) {
    const Eigen::Isometry3d X_EC1 = X_C1E.inverse();
    std::vector<AccumulatedPrimitive> out;
    out.reserve(kept.size());
    for (AccumulatedPrimitive& a : kept) {
      if (params_.gripper.Contains(X_EC1 * a.p.X, width)) {
        ++u.gripper_removed;
        continue;
      }
      out.push_back(std::move(a));
    }
    kept.swap(out);
  }
  prims_.swap(kept);
  u.size = static_cast<int>(prims_.size());
  for (const AccumulatedPrimitive& a : prims_) u.model += InModel(a) ? 1 : 0;
  ++frame_;
  u.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return u;
}

}  // namespace tb::objectbirth
