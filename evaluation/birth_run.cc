#include "evaluation/birth_run.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "algorithms/grasping/outcome.h"
#include "algorithms/objectbirth/model_alignment.h"
#include "campaign/campaign_spec.h"
#include "campaign/trial_runner.h"
#include "evaluation/birth_coverage.h"
#include "evaluation/edge_truth.h"
#include "evaluation/png_output.h"
#include "evaluation/scoring.h"
#include "evaluation/surface_truth.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"

namespace tb {
namespace {

using json = nlohmann::json;
using objectbirth::AccumulatedPrimitive;
using objectbirth::Accumulator;
using objectbirth::FrameUpdate;

// Distance from a point in a geom's frame to its surface.
double GeomSurfaceDistance(int type, const double* size, const Eigen::Vector3d& q) {
  switch (type) {
    case mjGEOM_BOX: {
      const Eigen::Vector3d h(size[0], size[1], size[2]);
      const Eigen::Vector3d e = q.cwiseAbs() - h;
      if ((e.array() <= 0).all()) return -e.maxCoeff();  // inside: to the nearest face
      return e.cwiseMax(0.0).norm();
    }
    case mjGEOM_SPHERE:
      return std::abs(q.norm() - size[0]);
    case mjGEOM_CAPSULE: {
      const double z = std::clamp(q.z(), -size[1], size[1]);
      return std::abs((q - Eigen::Vector3d(0, 0, z)).norm() - size[0]);
    }
    case mjGEOM_CYLINDER: {
      const double r = q.head<2>().norm(), R = size[0], h = size[1];
      const double dr = r - R, dz = std::abs(q.z()) - h;
      if (dr <= 0 && dz <= 0) return std::min(-dr, -dz);
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    }
    case mjGEOM_ELLIPSOID: {
      const Eigen::Vector3d s(size[0], size[1], size[2]);
      const double k = q.cwiseQuotient(s).norm();
      if (k < 1e-12) return s.minCoeff();
      return (q - q / k).norm();  // to the radial projection onto the surface
    }
    default:
      return std::numeric_limits<double>::infinity();
  }
}

// Bodies whose name starts with "gripper".
std::vector<int> GripperBodies(const mjModel* m) {
  std::vector<int> out;
  for (int b = 0; b < m->nbody; ++b) {
    const char* n = mj_id2name(m, mjOBJ_BODY, b);
    if (n != nullptr && std::string(n).rfind("gripper", 0) == 0) out.push_back(b);
  }
  return out;
}

uint64_t VoxelKey(const Eigen::Vector3d& p, double cell) {
  auto c = [&](double v) {
    return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / cell)) + (1 << 20)) & 0x1fffff;
  };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

// Points hashed in cells of `cell`: is any within `cell` of a query?
class PointHash {
 public:
  explicit PointHash(double cell) : cell_(cell) {}
  void Add(const Eigen::Vector3d& p) { cells_[VoxelKey(p, cell_)].push_back(p); }
  bool AnyWithin(const Eigen::Vector3d& q, double r) const {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(VoxelKey(q + cell_ * Eigen::Vector3d(dx, dy, dz), cell_));
          if (it == cells_.end()) continue;
          for (const Eigen::Vector3d& p : it->second)
            if ((p - q).norm() <= r) return true;
        }
    return false;
  }

 private:
  double cell_;
  std::unordered_map<uint64_t, std::vector<Eigen::Vector3d>> cells_;
};

// Median, 75th and 90th percentile (and the count) of v, times `scale`.
json Quantiles(std::vector<double> v, double scale) {
  std::sort(v.begin(), v.end());
  auto q = [&](double f) { return v.empty() ? 0.0 : scale * v[static_cast<size_t>(f * (v.size() - 1))]; };
  return {{"n", v.size()}, {"p50", q(0.5)}, {"p75", q(0.75)}, {"p90", q(0.9)}};
}
std::vector<double> Abs(std::vector<double> v) {
  for (double& x : v) x = std::abs(x);
  return v;
}

enum Label : char { kObject = 'o', kGripper = 'g', kBackground = 'b' };

json ToJson(const BirthFrameScore& s) {
  return {{"frame", s.frame},
          {"model", s.model},
          {"on_object", s.on_object},
          {"precision", s.precision},
          {"background_in_model", s.background_in_model},
          {"background_decided", s.background_decided},
          {"background_rejection", s.background_rejection},
          {"gripper_residue", s.gripper_in_model},
          {"coverage", s.coverage},
          {"truth_edges", s.truth_edges},
          {"round_edges", s.round_edges},
          {"coverage_round", s.coverage_round},
          {"coverage_rigid", s.coverage_rigid},
          {"coverage_segment", s.coverage_segment}};
}

json ToJson(const FrameUpdate& u) {
  return {{"frame", u.frame},         {"extracted", u.extracted},   {"predicted", u.predicted},
          {"confirmed", u.confirmed}, {"explained", u.explained},   {"added", u.added},
          {"forgotten", u.forgotten}, {"generators", u.generators}, {"gripper_removed", u.gripper_removed},
          {"size", u.size},           {"model", u.model},           {"ms", u.ms}};
}

// A box geom's half sizes: less than 1 cm wide in both horizontal axes and over 4 cm tall.
bool ThinTallBox(const double* size) { return std::min(size[0], size[1]) < 0.005 && size[2] > 0.02; }

// Per geom: a segment of a polygonal wall standing in for a round one (the cup's): a ThinTallBox, one of
// at least 8 of the same size in its body. (Size
// alone also took the cup's handle grip, a single 8 x 10 x 58 mm bar with fixed edges.)
std::vector<bool> WallSegments(const mjModel* m) {
  std::vector<bool> out(static_cast<size_t>(m->ngeom), false);
  auto size_of = [m](int g) {
    return Eigen::Map<const Eigen::Vector3d>(m->geom_size + 3 * static_cast<std::ptrdiff_t>(g));
  };
  for (int g = 0; g < m->ngeom; ++g) {
    const Eigen::Vector3d sz = size_of(g);
    if (m->geom_type[g] != mjGEOM_BOX || !ThinTallBox(sz.data())) continue;
    int same = 0;
    for (int h = 0; h < m->ngeom; ++h)
      same += m->geom_bodyid[h] == m->geom_bodyid[g] && m->geom_type[h] == mjGEOM_BOX &&
              (size_of(h) - sz).cwiseAbs().maxCoeff() < 1e-6;
    out[static_cast<size_t>(g)] = same >= 8;
  }
  return out;
}

// The referee of one birth run: labels each primitive at its birth by ground truth (object surface
// within tolerance, gripper surface within tolerance, else background), scores both accumulators
// after every frame, collects the object's true visible edges, and draws the frame picture.
class BirthReferee : public objectbirth::BirthObserver {
 public:
  // segment_half_px: the half-length of a primitive's segment in the segment reading of coverage [px
  // at the primitive's depth].
  BirthReferee(const ExperimenterView& view, const std::string& target, const Accumulator* baseline,
               const StereoCalibration& believed, double tolerance, bool images, double segment_half_px,
               bool pixel_truth_edges)
      : view_(view),
        target_(target),
        baseline_(baseline),
        believed_(believed),
        tol_(tolerance),
        images_(images),
        segment_half_px_(segment_half_px),
        pixel_truth_edges_(pixel_truth_edges),
        oracle_2d_(tolerance),
        oracle_2d_segment_(tolerance),
        oracle_stereo_(tolerance),
        oracle_reliable_(tolerance),
        reconstructed_(tolerance) {
    camera_ = view.truth_camera();
    const SimWorld* w = view.world();
    if (camera_ == nullptr || w == nullptr) throw std::runtime_error("birth: the referee needs the simulated camera");
    m_ = w->model();
    d_ = w->data();
    body_ = mj_name2id(m_, mjOBJ_BODY, target.c_str());
    if (body_ < 0) throw std::runtime_error("birth: no body '" + target + "' to score against");
    gripper_ = GripperBodies(m_);
    wall_segment_ = WallSegments(m_);
    geometry_ = RectifiedGeometry::FromCalibration(believed);
  }

  void OnFrame(int frame, const StereoFrame& images, const StereoPerception& perception, const Accumulator& acc,
               const FrameUpdate& /*update*/) override {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;  // truth (the simulated rig)
    Label(acc, &labels_);
    if (baseline_ != nullptr) Label(*baseline_, &labels_base_);
    labels_var_.resize(variants_.size());
    for (size_t k = 0; k < variants_.size(); ++k) Label(*variants_[k], &labels_var_[k]);
    const Eigen::Isometry3d X_OW = view_.ObjectPose(target_).inverse();
    CollectEdges(X_WC1, X_OW, perception, frame);
    scores_var_.clear();
    for (size_t k = 0; k < variants_.size(); ++k)
      scores_var_.push_back(Score(*variants_[k], labels_var_[k], frame, X_WC1, X_OW));
    scores_.push_back(Score(acc, labels_, frame, X_WC1, X_OW));
    if (baseline_ != nullptr) scores_base_.push_back(Score(*baseline_, labels_base_, frame, X_WC1, X_OW));
    if (images_) pictures_.push_back(Draw(images.left, acc, frame, scores_.back()));
  }

  const std::vector<BirthFrameScore>& scores() const { return scores_; }
  // Accumulators of a parameter study fed the same frames (BirthOptions::variants), and their scores
  // after the last frame, in that order.
  void set_variants(std::vector<const Accumulator*> v) { variants_ = std::move(v); }
  const std::vector<BirthFrameScore>& variant_scores() const { return scores_var_; }
  const std::vector<BirthFrameScore>& baseline_scores() const { return scores_base_; }
  const std::vector<cv::Mat>& pictures() const { return pictures_; }
  // Per model primitive of `acc` (in order of Model()): its label at birth ('o', 'g', 'b') and the true
  // distance to the gripper now [m].
  std::string ModelLabels(const Accumulator& acc) const {
    std::string out;
    for (const AccumulatedPrimitive& a : acc.Model()) {
      auto it = labels_.find(a.id);
      out.push_back(it == labels_.end() ? '?' : it->second);
    }
    return out;
  }
  // The confirmation rates of eq. 12 as the referee sees them: of `acc`'s primitives frozen now (every
  // decided one if its pruning is off), how many had m = 0 … window confirmations, by label at birth
  // (object, or anything else: background, gripper, a wrong depth off the object); and the births by
  // label. variant: index into the variants, −1 for `acc` = the main accumulator.
  json FrozenConfirmations(const Accumulator& acc, int variant) const {
    const std::unordered_map<int64_t, char>& labels = variant < 0 ? labels_ : labels_var_[static_cast<size_t>(variant)];
    const int w = acc.params().bayes.window;
    std::vector<int> obj(static_cast<size_t>(w) + 1, 0), other(static_cast<size_t>(w) + 1, 0);
    for (const AccumulatedPrimitive& a : acc.primitives()) {
      if (!a.frozen || a.m < 0 || a.m > w) continue;
      auto it = labels.find(a.id);
      if (it == labels.end()) continue;
      (it->second == kObject ? obj : other)[static_cast<size_t>(a.m)]++;
    }
    int born_obj = 0, born_other = 0;
    for (const auto& [id, l] : labels) (l == kObject ? born_obj : born_other)++;
    return {{"frozen_m_object", obj}, {"frozen_m_other", other}, {"born_object", born_obj}, {"born_other", born_other}};
  }
  std::vector<double> ModelGripperDistances(const Accumulator& acc) const {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;
    std::vector<double> out;
    for (const AccumulatedPrimitive& a : acc.Model()) out.push_back(GripperDistance(X_WC1 * a.p.X));
    return out;
  }
  // Per model primitive of `acc` (in order of Model()): its true distance to the object now.
  std::vector<double> ModelDistances(const Accumulator& acc) const {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;
    std::vector<double> out;
    for (const AccumulatedPrimitive& a : acc.Model()) out.push_back(BodySurfaceDistance(m_, d_, body_, X_WC1 * a.p.X));
    return out;
  }

 private:
  double GripperDistance(const Eigen::Vector3d& p_W) const {
    double best = std::numeric_limits<double>::infinity();
    for (int b : gripper_) best = std::min(best, BodySurfaceDistance(m_, d_, b, p_W));
    return best;
  }

  void Label(const Accumulator& acc, std::unordered_map<int64_t, char>* labels) {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;
    std::unordered_set<int64_t> born(acc.born_last().begin(), acc.born_last().end());
    for (const AccumulatedPrimitive& a : acc.primitives()) {
      if (!born.count(a.id)) continue;
      const Eigen::Vector3d p = X_WC1 * a.p.X;
      char l = kBackground;
      if (BodySurfaceDistance(m_, d_, body_, p) <= tol_)
        l = kObject;
      else if (GripperDistance(p) <= tol_)
        l = kGripper;
      (*labels)[a.id] = l;
      if (l == kBackground) ++background_born_[&acc][a.born];
    }
  }

  // The object's true visible edges in the left view, in the object frame, 2 mm voxels.
  void CollectEdges(const Eigen::Isometry3d& X_WC1, const Eigen::Isometry3d& X_OW, const StereoPerception& s,
                    int frame) {
    Result<StereoTruth> t = camera_->RenderTruth();
    if (!t.ok()) throw std::runtime_error("birth: ground truth render: " + t.status.ToString());
    const RigIntrinsics rig = CheckIdentityRectification(camera_->calibration());
    EdgeTruthInput in;
    in.depth = t.value.depth_left;
    in.body = t.value.body_left;
    in.geom = t.value.geom_left;
    in.normal = SurfaceNormals(m_, d_, in.depth, in.geom, rig.K1, X_WC1, &in.surface);
    in.K = rig.K1;
    // Each boundary point is refined onto the exact geometry by ray casting, as the perception report's
    // referee does: a pixel-centre point, backprojected at its pixel's depth, lies up to a pixel's
    // footprint off the edge (on a face seen at a grazing angle, several mm), so it lands in a new voxel
    // in each view and no model primitive on the edge covers it (docs/objectbirth.md "Scoring").
    const BoundaryRefiner refiner(m_, d_, rig.K1, X_WC1);
    if (!pixel_truth_edges_)
      in.refine = [&refiner](cv::Point2d a, cv::Point2d b, cv::Point2d* q, Eigen::Vector3d* X) {
        return refiner.Refine(a, b, q, X);
      };
    const EdgeTruth edges(in);
    const Eigen::Isometry3d X_OC1 = X_OW * X_WC1;
    std::unordered_set<uint64_t> seen_now;
    for (const EdgeTruth::Crack& c : edges.cracks()) {
      if (c.geom < 0 || m_->geom_bodyid[c.geom] != body_ || !c.X.allFinite()) continue;
      if (!pixel_truth_edges_) {
        const Eigen::Vector3d p_W = X_WC1 * c.X.cast<double>();
        // Where a finger touches the object, the boundary between them is the finger's outline on the
        // object's face, not an edge of the object: left out. So is a refined point that is not on the
        // object's surface (the ray met another geom first: a referee artefact, counted).
        if (GripperDistance(p_W) <= kContactMm * 1e-3) {
          ++truth_contact_;
          continue;
        }
        if (BodySurfaceDistance(m_, d_, body_, p_W) > kContactMm * 1e-3) {
          ++truth_off_surface_;
          continue;
        }
      }
      ++truth_cracks_;
      if (c.refined) ++truth_refined_;
      const Eigen::Vector3d p_O = X_OC1 * c.X.cast<double>();
      const uint64_t k = VoxelKey(p_O, 0.002);
      if (seen_now.insert(k).second) {
        auto known = edge_keys_.find(k);
        if (known != edge_keys_.end()) ++edge_frames_[known->second];
      }
      if (!edge_keys_.emplace(k, edge_points_.size()).second) continue;
      edge_points_.push_back(p_O);
      edge_frames_.push_back(1);
      edge_first_.push_back(frame);
      edge_round_.push_back(pixel_truth_edges_ ? RoundContourBefore(c) : RoundContour(c, X_WC1 * c.X.cast<double>()));
    }
    CollectOracles(edges, rig.K1, X_OC1, s, frame);
  }

  // The paper's stated limitation: an occluding contour of a round surface is not a fixed curve on the
  // object, so it cannot move rigidly. Such a boundary point: an occluding (body or depth) boundary
  // whose nearer side is a curved geom (or, for the polygonal cup, a wall segment: one of at least 8
  // identical thin boxes of the body, WallSegments()), away from that geom's fixed edges (a cylinder's or wall
  // segment's end faces: more than 0.5 mm from them along its axis). The crease bit does not exclude it where the far
  // side is another body: the normals differ there because the surfaces do, not because the object has a crease.
  bool RoundContour(const EdgeTruth::Crack& c, const Eigen::Vector3d& p_W) const {
    if ((c.kind & (kEdgeBody | kEdgeDepth)) == 0) return false;
    if ((c.kind & kEdgeCrease) != 0 && (c.kind & kEdgeBody) == 0) return false;  // a crease of the object
    const int type = m_->geom_type[c.geom];
    const double* sz = m_->geom_size + 3 * static_cast<std::ptrdiff_t>(c.geom);
    const std::ptrdiff_t g = c.geom;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d_->geom_xmat + 9 * g);
    const Eigen::Map<const Eigen::Vector3d> pos(d_->geom_xpos + 3 * g);
    const double z_local = std::abs((R.transpose() * (p_W - pos)).z());
    constexpr double kEnd = 0.0005;
    switch (type) {
      case mjGEOM_ELLIPSOID:
      case mjGEOM_SPHERE:
      case mjGEOM_CAPSULE:
        return true;
      case mjGEOM_CYLINDER:
        return z_local < sz[1] - kEnd;
      case mjGEOM_BOX:
        return wall_segment_[static_cast<size_t>(c.geom)] && z_local < sz[2] - kEnd;
      default:
        return false;
    }
  }
  // The classification of the pixel-centre reading (BirthOptions::pixel_truth_edges), as it was: any
  // crease bit excluded the point, so silhouettes against a background with normals were not counted.
  bool RoundContourBefore(const EdgeTruth::Crack& c) const {
    const int type = m_->geom_type[c.geom];
    const double* sz = m_->geom_size + 3 * static_cast<std::ptrdiff_t>(c.geom);
    const bool curved = type == mjGEOM_CYLINDER || type == mjGEOM_ELLIPSOID || type == mjGEOM_SPHERE ||
                        type == mjGEOM_CAPSULE || (type == mjGEOM_BOX && ThinTallBox(sz));
    return curved && (c.kind & (kEdgeBody | kEdgeDepth)) != 0 && (c.kind & kEdgeCrease) == 0;
  }

  // The oracle point sets of the coverage decomposition (birth_coverage.h), object frame: each left 2D
  // primitive within 3 px of a true edge of the object, backprojected at that edge's true depth (all of
  // them; those with a rank-0 stereo match; those whose match is depth_reliable), and the positions
  // stereo actually reconstructed for the reliable ones.
  void CollectOracles(const EdgeTruth& edges, const cv::Matx33d& K, const Eigen::Isometry3d& X_OC1,
                      const StereoPerception& s, int frame) {
    std::vector<const Primitive3D*> best(s.left.size(), nullptr);
    for (const Primitive3D& p : s.primitives) {
      if (IsBestHypothesis(p) && p.left >= 0 && static_cast<size_t>(p.left) < best.size())
        best[static_cast<size_t>(p.left)] = &p;
    }
    const cv::Matx33d Kinv = K.inv();
    const double f = K(0, 0);
    std::vector<cv::Point2d> on_object;
    for (size_t i = 0; i < s.left.size(); ++i) {
      const Primitive2D& l = s.left[i];
      const EdgeTruth::Crack* c = edges.NearestCrack(l.pos, 3.0);
      if (c == nullptr || c->geom < 0 || m_->geom_bodyid[c->geom] != body_ || !c->X.allFinite()) continue;
      on_object.push_back(l.pos);
      const double z = c->X.z();
      auto back = [&](cv::Point2d q) {
        const cv::Vec3d r = Kinv * cv::Vec3d(q.x, q.y, 1.0);
        return Eigen::Vector3d(r[0] * z, r[1] * z, z);
      };
      const Eigen::Vector3d X = back(l.pos);
      const Eigen::Vector3d X_O = X_OC1 * X;
      oracle_2d_.AddPoint(X_O);
      // The segment: the 2D primitive's line, fronto-parallel at that depth.
      const Eigen::Vector3d d = X_OC1.linear() * (back(l.pos + l.tangent()) - X).normalized();
      oracle_2d_segment_.Add(EdgeSegment{X_O, d, segment_half_px_ * z / f});
      const Primitive3D* p = best[i];
      if (p == nullptr) continue;
      oracle_stereo_.AddPoint(X_O);
      if (!p->depth_reliable) continue;
      oracle_reliable_.AddPoint(X_O);
      reconstructed_.AddPoint(X_OC1 * p->X);
      // Its stereo error against the true-depth backprojection: 3D, and as a disparity error [px]
      // (d = f B / z; B from the believed rig).
      recon_error_m_.push_back((p->X - X).norm());
      const double fB = -geometry_.P2(0, 3);
      disparity_error_px_.push_back(fB / p->X.z() - fB / z);
    }
    if (frame == 0) {
      // The sampling: each such primitive's distance to its nearest neighbour among them [px].
      for (size_t i = 0; i < on_object.size(); ++i) {
        double best_d = std::numeric_limits<double>::infinity();
        for (size_t j = 0; j < on_object.size(); ++j)
          if (j != i) best_d = std::min(best_d, cv::norm(on_object[i] - on_object[j]));
        if (std::isfinite(best_d)) spacing_px_.push_back(best_d);
      }
    }
  }

  BirthFrameScore Score(const Accumulator& acc, const std::unordered_map<int64_t, char>& labels, int frame,
                        const Eigen::Isometry3d& X_WC1, const Eigen::Isometry3d& X_OW) {
    BirthFrameScore s;
    s.frame = frame;
    PointHash model_O(tol_);
    SegmentIndex segments_O(tol_);
    const int window = acc.params().bayes.window;
    for (const AccumulatedPrimitive& a : acc.primitives()) {
      if (!acc.InModel(a)) continue;
      ++s.model;
      const Eigen::Vector3d p_W = X_WC1 * a.p.X;
      if (BodySurfaceDistance(m_, d_, body_, p_W) <= tol_) ++s.on_object;
      auto it = labels.find(a.id);
      const char l = it == labels.end() ? static_cast<char>(kBackground) : it->second;
      if (l == kBackground && a.born <= frame - window) ++s.background_in_model;
      if (l == kGripper) ++s.gripper_in_model;
      model_O.Add(X_OW * p_W);
      segments_O.Add(Segment(a, X_OW * X_WC1));
    }
    for (const auto& [born, n] : background_born_[&acc]) {
      if (born <= frame - window) s.background_decided += n;
    }
    s.precision = s.model > 0 ? static_cast<double>(s.on_object) / s.model : 0.0;
    s.background_rejection =
        s.background_decided > 0 ? 1.0 - static_cast<double>(s.background_in_model) / s.background_decided : 1.0;
    int covered = 0, round = 0, round_covered = 0;
    for (size_t i = 0; i < edge_points_.size(); ++i) {
      const bool hit = model_O.AnyWithin(edge_points_[i], tol_);
      covered += hit ? 1 : 0;
      if (edge_round_[i]) ++round, round_covered += hit ? 1 : 0;
    }
    s.truth_edges = static_cast<int>(edge_points_.size());
    s.round_edges = round;
    s.coverage_round = round > 0 ? static_cast<double>(round_covered) / round : 0.0;
    const int rigid = s.truth_edges - round;
    s.coverage_rigid = rigid > 0 ? static_cast<double>(covered - round_covered) / rigid : 0.0;
    s.coverage = edge_points_.empty() ? 0.0 : static_cast<double>(covered) / edge_points_.size();
    int covered_segment = 0;
    for (const Eigen::Vector3d& q : edge_points_) covered_segment += segments_O.Covers(q) ? 1 : 0;
    s.coverage_segment = edge_points_.empty() ? 0.0 : static_cast<double>(covered_segment) / edge_points_.size();
    return s;
  }

 public:
  // A model primitive as its local line segment in frame O (X_OC1: C1 → O): centre ± the half-length
  // segment_half_px at its depth along its 3D orientation.
  EdgeSegment Segment(const AccumulatedPrimitive& a, const Eigen::Isometry3d& X_OC1) const {
    const double f = geometry_.P1(0, 0);
    return EdgeSegment{X_OC1 * a.p.X, X_OC1.linear() * a.p.t, segment_half_px_ * std::abs(a.p.X.z()) / f};
  }
  // Truth now: C1 → the object's frame.
  Eigen::Isometry3d TrueObjectFromCamera() const {
    return view_.ObjectPose(target_).inverse() * camera_->calibration().X_WC1;
  }
  // The true distance of an object-frame point to the object's surface now.
  double ObjectDistance(const Eigen::Vector3d& p_O) const {
    return BodySurfaceDistance(m_, d_, body_, view_.ObjectPose(target_) * p_O);
  }
  // The object's true visible edges of every view so far, object frame (2 mm voxels).
  const std::vector<Eigen::Vector3d>& edge_points() const { return edge_points_; }
  const std::vector<int>& edge_frames() const { return edge_frames_; }  // per point: frames it was seen in
  const std::vector<bool>& edge_round() const { return edge_round_; }   // per point: RoundContour()
  // How the true edges were taken (birth.json "truth_edges"): refined or pixel-centre points, and the
  // boundary points of all frames left out as the gripper's contact outline or as off the surface.
  json TruthSummary() const {
    return {{"points", edge_points_.size()},
            {"method", pixel_truth_edges_ ? "pixel-centre" : "refined"},
            {"boundary_points", truth_cracks_},
            {"refined_fraction", truth_cracks_ > 0 ? static_cast<double>(truth_refined_) / truth_cracks_ : 0.0},
            {"left_out_gripper_contact", truth_contact_},
            {"left_out_off_surface", truth_off_surface_}};
  }
  // Per true edge point: inside the gripper's boxes where the accumulator last put them.
  std::vector<bool> GripperHole(const Accumulator& acc) const {
    const Eigen::Isometry3d X_EO = acc.last_tcp().inverse() * TrueObjectFromCamera().inverse();
    std::vector<bool> out;
    for (const Eigen::Vector3d& q : edge_points_)
      out.push_back(acc.params().gripper.Contains(X_EO * q, acc.last_width()));
    return out;
  }
  // The decomposition of the final coverage (birth_coverage.h) of `acc` with `base` (the no-pruning
  // accumulation on the same frames), after the last frame.
  json Diagnose(const Accumulator& acc, const Accumulator& base) const {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;
    const Eigen::Isometry3d X_OW = view_.ObjectPose(target_).inverse();
    const Eigen::Isometry3d X_OC1 = X_OW * X_WC1;
    const int last = acc.frames() - 1, window = acc.params().bayes.window;
    PointHash model(tol_), accumulated(tol_), decided(tol_);
    for (const AccumulatedPrimitive& a : acc.Model()) model.Add(X_OC1 * a.p.X);
    for (const AccumulatedPrimitive& a : base.primitives()) {
      accumulated.Add(X_OC1 * a.p.X);
      if (a.born <= last - window) decided.Add(X_OC1 * a.p.X);
    }
    // The gripper boxes where the accumulator last put them (its measured TCP and width, C1 frame).
    const std::vector<bool> hole = GripperHole(acc);
    const size_t n = edge_points_.size();
    CoverageStages st;
    for (std::vector<bool>* v : {&st.covered, &st.gripper_hole, &st.oracle_2d, &st.oracle_stereo, &st.oracle_reliable,
                                 &st.reconstructed, &st.accumulated, &st.accumulated_decided})
      v->resize(n);
    std::vector<bool> round(n), rigid(n), few(n), late(n);
    int o2d_segment = 0;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& q = edge_points_[i];
      st.covered[i] = model.AnyWithin(q, tol_);
      st.gripper_hole[i] = hole[i];
      st.oracle_2d[i] = oracle_2d_.Covers(q);
      st.oracle_stereo[i] = oracle_stereo_.Covers(q);
      st.oracle_reliable[i] = oracle_reliable_.Covers(q);
      st.reconstructed[i] = reconstructed_.Covers(q);
      st.accumulated[i] = accumulated.AnyWithin(q, tol_);
      st.accumulated_decided[i] = decided.AnyWithin(q, tol_);
      o2d_segment += oracle_2d_segment_.Covers(q) ? 1 : 0;
      round[i] = edge_round_[i];
      rigid[i] = !edge_round_[i];
      few[i] = edge_frames_[i] < window;
      late[i] = edge_first_[i] > last - window;
    }
    const std::vector<CoverageCause> causes = ClassifyCoverage(st);
    auto table = [&](const std::vector<bool>& select) {
      const CoverageBreakdown b = CountCauses(causes, select);
      json j = {{"points", b.points}};
      for (int c = 0; c < static_cast<int>(CoverageCause::kCount); ++c)
        j[ToString(static_cast<CoverageCause>(c))] = b.Fraction(static_cast<CoverageCause>(c));
      return j;
    };
    auto fraction = [&](const std::vector<bool>& v) {
      return n > 0 ? static_cast<double>(std::count(v.begin(), v.end(), true)) / static_cast<double>(n) : 0.0;
    };
    std::vector<double> sp = spacing_px_;
    std::sort(sp.begin(), sp.end());
    return {{"truth_edges", n},
            {"oracle_2d", fraction(st.oracle_2d)},
            {"oracle_2d_segment", n > 0 ? static_cast<double>(o2d_segment) / static_cast<double>(n) : 0.0},
            {"oracle_stereo", fraction(st.oracle_stereo)},
            {"oracle_reliable", fraction(st.oracle_reliable)},
            {"reconstructed", fraction(st.reconstructed)},
            {"accumulated", fraction(st.accumulated)},
            {"accumulated_decided", fraction(st.accumulated_decided)},
            {"covered", fraction(st.covered)},
            {"gripper_hole", fraction(st.gripper_hole)},
            {"seen_in_fewer_than_window_frames", fraction(few)},
            {"first_seen_in_last_window_frames", fraction(late)},
            {"spacing_px_median", sp.empty() ? 0.0 : sp[sp.size() / 2]},
            {"stereo_error_mm", Quantiles(recon_error_m_, 1000.0)},
            {"disparity_error_px", Quantiles(disparity_error_px_, 1.0)},
            {"abs_disparity_error_px", Quantiles(Abs(disparity_error_px_), 1.0)},
            {"segment_half_px", segment_half_px_},
            {"causes", table({})},
            {"causes_round", table(round)},
            {"causes_rigid", table(rigid)},
            {"causes_seen_in_fewer_than_window_frames", table(few)}};
  }

 private:
  // Fig. 13's colours: grey = confidence below the cut, green = confirmed in this frame, red = not; and
  // yellow = kept as a contour generator (beyond the paper).
  cv::Mat Draw(const cv::Mat& left, const Accumulator& acc, int frame, const BirthFrameScore& s) const {
    cv::Mat img = left.clone();
    cv::Mat dim;
    img.convertTo(dim, -1, 0.6, 0);
    img = dim;
    for (const AccumulatedPrimitive& a : acc.primitives()) {
      cv::Point2d p;
      double th = 0;
      if (!ProjectPrimitive(a.p, geometry_, 0, &p, &th)) continue;
      const cv::Point2d dir(4 * std::cos(th), 4 * std::sin(th));
      cv::Scalar col = a.generator                              ? cv::Scalar(0, 220, 255)
                       : a.confidence < acc.params().bayes.keep ? cv::Scalar(150, 150, 150)
                       : a.confirmed                            ? cv::Scalar(0, 230, 0)
                                                                : cv::Scalar(0, 0, 255);
      cv::line(img, p - dir, p + dir, col, 1, cv::LINE_AA);
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "frame %d  model %d  precision %.0f%%  coverage %.0f%%", frame, s.model,
                  100 * s.precision, 100 * s.coverage);
    cv::putText(img, buf, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    cv::putText(img, "green confirmed  red not confirmed  grey low confidence  yellow contour generator",
                {8, img.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    return img;
  }

  const ExperimenterView& view_;
  std::string target_;
  const Accumulator* baseline_;
  StereoCalibration believed_;
  double tol_;
  bool images_;
  double segment_half_px_;
  bool pixel_truth_edges_;          // BirthOptions::pixel_truth_edges
  std::vector<bool> wall_segment_;  // per geom: WallSegments()
  static constexpr double kContactMm = 1.0;
  long truth_cracks_ = 0, truth_refined_ = 0, truth_contact_ = 0, truth_off_surface_ = 0;
  SegmentIndex oracle_2d_, oracle_2d_segment_, oracle_stereo_, oracle_reliable_, reconstructed_;
  std::vector<double> spacing_px_;
  std::vector<double> recon_error_m_, disparity_error_px_;  // reliable matches on the object's edges
  std::vector<int> edge_frames_, edge_first_;               // per true edge point: frames it was seen in, first frame
  SimStereoCamera* camera_ = nullptr;
  const mjModel* m_ = nullptr;
  const mjData* d_ = nullptr;
  int body_ = -1;
  std::vector<int> gripper_;
  RectifiedGeometry geometry_;
  std::unordered_map<int64_t, char> labels_, labels_base_;
  std::vector<const Accumulator*> variants_;
  std::vector<std::unordered_map<int64_t, char>> labels_var_;
  std::vector<BirthFrameScore> scores_var_;
  std::map<const Accumulator*, std::map<int, int>> background_born_;
  std::unordered_map<uint64_t, size_t> edge_keys_;
  std::vector<Eigen::Vector3d> edge_points_;
  std::vector<bool> edge_round_;
  std::vector<BirthFrameScore> scores_, scores_base_;
  std::vector<cv::Mat> pictures_;
};

std::string Ply(const std::vector<AccumulatedPrimitive>& model, const Eigen::Isometry3d& X_EC1) {
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\ncomment graspbed birth of an object: accumulated 3D primitives, TCP frame [m]\n"
    << "element vertex " << model.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "property float tx\nproperty float ty\nproperty float tz\n"
    << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float confidence\nend_header\n";
  o.precision(6);
  for (const AccumulatedPrimitive& a : model) {
    const Eigen::Vector3d X = X_EC1 * a.p.X, t = X_EC1.linear() * a.p.t;
    auto c = [](double v) { return static_cast<int>(std::lround(255 * std::clamp(v, 0.0, 1.0))); };
    const cv::Vec3d& m = a.p.c_middle;
    o << X.x() << " " << X.y() << " " << X.z() << " " << t.x() << " " << t.y() << " " << t.z() << " " << c(m[0]) << " "
      << c(m[1]) << " " << c(m[2]) << " " << a.confidence << "\n";
  }
  return o.str();
}

// The referee's true edge points (object frame, one per 2 mm voxel, ground truth), for viewing beside
// model.ply: x y z, the number of frames each was seen in, and 1 for an occluding contour of a round
// surface (the paper's limitation: not a fixed curve on the object).
std::string TruthPly(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& frames_seen,
                     const std::vector<bool>& round) {
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\ncomment graspbed birth of an object: the referee's true visible edges, object frame "
       "[m] (ground truth)\n"
    << "element vertex " << points.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "property int frames\nproperty uchar round\nend_header\n";
  o.precision(6);
  for (size_t i = 0; i < points.size(); ++i)
    o << points[i].x() << " " << points[i].y() << " " << points[i].z() << " " << frames_seen[i] << " "
      << (round[i] ? 1 : 0) << "\n";
  return o.str();
}

// The frames as a video through cv::VideoWriter: MP4 (mp4v), else Motion-JPEG AVI. Returns the file
// name and its bytes ("" if neither codec is available).
std::pair<std::string, std::string> Video(const std::vector<cv::Mat>& frames) {
  if (frames.empty()) return {};
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("tb_birth_" + std::to_string(::getpid()));
  const std::pair<const char*, int> codecs[] = {{".mp4", cv::VideoWriter::fourcc('m', 'p', '4', 'v')},
                                                {".avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G')}};
  for (const auto& [ext, fourcc] : codecs) {
    const std::string path = tmp.string() + ext;
    cv::VideoWriter w(path, fourcc, 6.0, frames[0].size());
    if (!w.isOpened()) continue;
    for (const cv::Mat& f : frames) w.write(f);
    w.release();
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::filesystem::remove(path);
    if (!bytes.empty()) return {std::string("accumulation") + ext, bytes};
  }
  return {};
}

std::string Slug(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace

double BodySurfaceDistance(const mjModel* m, const mjData* d, int body, const Eigen::Vector3d& p_W) {
  double best = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != body || m->geom_group[g] > 2) continue;
    const mjtNum* xpos = d->geom_xpos + 3 * static_cast<std::ptrdiff_t>(g);
    const Eigen::Vector3d x(xpos[0], xpos[1], xpos[2]);
    Eigen::Matrix3d R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = d->geom_xmat[9 * g + i];
    best = std::min(best, GeomSurfaceDistance(m->geom_type[g], m->geom_size + 3 * static_cast<std::ptrdiff_t>(g),
                                              R.transpose() * (p_W - x)));
  }
  return best;
}

std::vector<BirthRun> RunBirthGrasps(const BirthOptions& o, const Scenario& scenario, reporting::OutputFiles* files) {
  // --calibration estimated: the robot calibrates once, with its hand empty, before the first grasp
  // (the trial runner's camera_calibration: estimated). Calibrating after each grasp instead, as
  // before, carried the held object through the cube corners: a bottle held by its side pressed on
  // the table there (wrist force over the safety limit) and the whole run failed.
  Scenario calibrated = scenario;
  if (o.calibration == "estimated") calibrated.camera_calibration = "estimated";
  TrialRunner runner(calibrated);
  runner.set_hand_eye_params(o.hand_eye);
  const int slots = runner.slots();
  if (slots <= 0) throw std::runtime_error(o.scenario + ": no grasp to start from: the scenario plans no grasps");
  std::vector<std::string> names;
  for (const ScriptedGrasp& g : scenario.grasps) names.push_back(g.name);
  for (const std::string& want : o.grasps) {
    if (std::find(names.begin(), names.end(), want) == names.end())
      throw std::invalid_argument(o.scenario + ": --grasp '" + want + "': no such grasp in the scenario");
  }

  reporting::OutputFiles& out = *files;
  std::vector<BirthRun> runs;
  const std::string stem = std::filesystem::path(scenario.scene).stem().string();
  BirthRun* current = nullptr;
  // BirthOptions::merge: the first born model of each object, robot side (its TCP frame at the end of
  // its run, and the TCP pose at the closure) and truth side (for scoring only).
  struct MergeBase {
    std::string grasp;
    std::vector<EdgeSegment> model_E;                             // the model in the TCP frame (robot side)
    Eigen::Isometry3d X_W_close = Eigen::Isometry3d::Identity();  // measured-by-the-robot TCP at the closure
    std::vector<EdgeSegment> model_O;                             // truth: the model in the object frame
    Eigen::Isometry3d X_OE = Eigen::Isometry3d::Identity();       // truth: TCP frame → object frame
    std::vector<Eigen::Vector3d> edges_O;
    std::vector<bool> hole;  // per true edge point: in the first run's gripper boxes
  };
  std::map<std::string, MergeBase> merge_bases;
  runner.set_after_grasp([&](const TrialRecord& rec, Robot& robot, const ExperimenterView& view) {
    BirthRun& r = *current;
    r.target = rec.target;
    r.outcome = ToString(rec.outcome);
    if (!IsRobotSuccess(rec.outcome)) return;  // a failed grasp: recorded, no birth
    StereoCalibration believed = robot.camera->calibration();
    const StereoCamera* truth_camera = view.truth_camera();  // scoring only
    if (truth_camera == nullptr) throw std::logic_error("birth: the trial runner has no truth camera");
    if (calibrated.camera_calibration == "estimated") {
      // The trial runner calibrated already: robot.camera is seen through its estimate.
      const Eigen::Isometry3d truth = truth_camera->calibration().X_WC1;
      r.calibrated = true;
      r.corners_seen = runner.hand_eye_corners();
      r.calib_mm = 1000 * (believed.X_WC1.translation() - truth.translation()).norm();
      r.calib_deg = Eigen::AngleAxisd(believed.X_WC1.linear() * truth.linear().transpose()).angle() * 180 / M_PI;
      r.calib_rms_mm = runner.hand_eye_rms_mm();
    }
    const RectifiedGeometry geometry = RectifiedGeometry::FromCalibration(believed);
    Accumulator acc(geometry, believed.image_size, o.params.accumulator);
    objectbirth::AccumulatorParams base_params = o.params.accumulator;
    base_params.prune = false;
    Accumulator base(geometry, believed.image_size, base_params);
    BirthReferee referee(view, rec.target, &base, believed, o.surface_tolerance, o.images,
                         0.5 * o.front_end.primitives.rho, o.pixel_truth_edges);
    std::vector<BirthVariant> variant_specs;
    std::vector<std::unique_ptr<Accumulator>> variant_accs;
    std::vector<Accumulator*> variant_ptrs;
    for (const std::string& spec : o.variants) {
      variant_specs.push_back(ParseBirthVariant(spec, o.params.accumulator));
      variant_accs.push_back(std::make_unique<Accumulator>(geometry, believed.image_size, variant_specs.back().params));
      variant_ptrs.push_back(variant_accs.back().get());
    }
    referee.set_variants(std::vector<const Accumulator*>(variant_ptrs.begin(), variant_ptrs.end()));
    const objectbirth::BirthResult b =
        objectbirth::RunObjectBirth(robot, believed, o.front_end, o.params, &acc, &base, &referee, variant_ptrs);
    r.ran = !b.updates.empty();
    r.error = b.error;
    r.frames = b.frames;
    r.turned_deg = b.turned_deg;
    r.front_end_ms = b.front_end_ms;
    r.accumulate_ms = b.accumulate_ms;
    if (!r.ran) return;
    r.model = static_cast<int>(acc.Model().size());
    json dist = json::array();
    for (double v : referee.ModelDistances(acc)) dist.push_back(std::round(v * 1e5) / 100);  // mm, 0.01
    json gdist = json::array();
    for (double v : referee.ModelGripperDistances(acc)) gdist.push_back(std::round(v * 1e5) / 100);
    r.last = referee.scores().back();
    r.last_base = referee.baseline_scores().back();
    json scores = json::array(), base_scores = json::array(), updates = json::array();
    for (const BirthFrameScore& s : referee.scores()) scores.push_back(ToJson(s));
    for (const BirthFrameScore& s : referee.baseline_scores()) base_scores.push_back(ToJson(s));
    for (const FrameUpdate& u : b.updates) updates.push_back(ToJson(u));
    r.detail = {{"grasp", r.grasp},
                {"target", r.target},
                {"outcome", r.outcome},
                {"error", r.error},
                {"frames", r.frames},
                {"turned_deg", r.turned_deg},
                {"max_disparity_px", b.max_disparity},
                {"front_end_ms", r.front_end_ms},
                {"accumulate_ms", r.accumulate_ms},
                {"model", r.model},
                {"calibration", o.calibration},
                {"hand_eye",
                 {{"corners_seen", r.corners_seen},
                  {"error_mm", r.calib_mm},
                  {"error_deg", r.calib_deg},
                  {"rms_mm", r.calib_rms_mm}}},
                {"updates", updates},
                {"scores", scores},
                {"scores_no_pruning", base_scores},
                {"model_distance_mm", dist},
                {"model_gripper_distance_mm", gdist},
                {"model_labels", referee.ModelLabels(acc)},
                {"coverage_diagnosis", referee.Diagnose(acc, base)},
                {"truth_edges", referee.TruthSummary()}};
    if (!variant_specs.empty()) {
      json vs = json::array();
      for (size_t k = 0; k < variant_specs.size(); ++k) {
        json d = referee.Diagnose(*variant_accs[k], base);
        vs.push_back({{"name", variant_specs[k].name},
                      {"spec", variant_specs[k].spec},
                      {"score", ToJson(referee.variant_scores()[k])},
                      {"causes", d["causes"]},
                      {"confirmations", referee.FrozenConfirmations(*variant_accs[k], static_cast<int>(k))}});
      }
      r.detail["variants"] = vs;
    }
    const std::string dir = (std::filesystem::path(o.out_dir) / (stem + "_" + Slug(r.grasp))).string();
    Result<EndEffectorState> ee = robot.arm->Read();
    const Eigen::Isometry3d X_EC1 = (believed.X_WC1.inverse() * ee.value.X_WE).inverse();
    if (o.merge) {
      // Robot side: where its TCP closed on the object (the planned grasp pose, short of it by what the
      // guarded approach did not travel), and the model in its TCP frame now.
      Eigen::Isometry3d X_close = Eigen::Isometry3d::Identity();
      X_close.linear() = Eigen::Quaterniond(rec.grasp_quat[0], rec.grasp_quat[1], rec.grasp_quat[2], rec.grasp_quat[3])
                             .normalized()
                             .toRotationMatrix();
      const Eigen::Vector3d approach = X_close.linear().col(2);
      X_close.translation() =
          rec.grasp_position - (scenario.execution.pregrasp_distance - rec.approach_travel) * approach;
      const Eigen::Isometry3d X_OC1 = referee.TrueObjectFromCamera();
      std::vector<EdgeSegment> model_E, model_O;
      for (const AccumulatedPrimitive& a : acc.Model()) {
        model_E.push_back(referee.Segment(a, X_EC1));
        model_O.push_back(referee.Segment(a, X_OC1));
      }
      auto it = merge_bases.find(rec.target);
      if (it == merge_bases.end()) {
        MergeBase& mb = merge_bases[rec.target];
        mb.grasp = r.grasp;
        mb.model_E = model_E;
        mb.X_W_close = X_close;
        mb.model_O = model_O;
        mb.X_OE = X_OC1 * X_EC1.inverse();
        mb.edges_O = referee.edge_points();
        mb.hole = referee.GripperHole(acc);
      } else {
        const MergeBase& first = it->second;
        // This model in the first grasp's TCP frame: both closures held the object where it stood.
        const Eigen::Isometry3d X_E1E2 = first.X_W_close.inverse() * X_close;
        // Robot side too: the same transform refined by the two models' own primitives (ICP).
        std::vector<objectbirth::OrientedPoint> ref_pts, mov_pts;
        for (const EdgeSegment& e : first.model_E) ref_pts.push_back({e.centre, e.direction});
        for (const EdgeSegment& e : model_E) mov_pts.push_back({e.centre, e.direction});
        const objectbirth::AlignmentResult icp = objectbirth::AlignModels(ref_pts, mov_pts, X_E1E2);
        // Truth: how far a transform puts this model from where it really belongs in the object frame.
        const Eigen::Isometry3d X_OE_true = X_OC1 * X_EC1.inverse();
        const Eigen::Isometry3d err = X_OE_true.inverse() * first.X_OE * X_E1E2;
        const Eigen::Isometry3d err_icp = X_OE_true.inverse() * first.X_OE * icp.X;
        int on_first = 0;
        for (const EdgeSegment& e : first.model_O) on_first += referee.ObjectDistance(e.centre) <= o.surface_tolerance;
        // The first model and this one placed by X (first TCP frame <- this one), and how many of the
        // union lie on the object.
        auto place = [&](const Eigen::Isometry3d& X_E1E2_used, int* on_object) {
          std::vector<EdgeSegment> placed = first.model_O;
          *on_object = on_first;
          const Eigen::Isometry3d X = first.X_OE * X_E1E2_used;
          for (EdgeSegment e : model_E) {
            e.centre = X * e.centre;
            e.direction = X.linear() * e.direction;
            *on_object += referee.ObjectDistance(e.centre) <= o.surface_tolerance;
            placed.push_back(e);
          }
          return placed;
        };
        int on_object = 0, on_object_icp = 0;
        const std::vector<EdgeSegment> merged = place(X_E1E2, &on_object), merged_icp = place(icp.X, &on_object_icp);
        std::vector<EdgeSegment> merged_truth = first.model_O;
        merged_truth.insert(merged_truth.end(), model_O.begin(), model_O.end());
        // The union of both runs' true edges (2 mm voxels, the first run's first).
        std::vector<Eigen::Vector3d> edges = first.edges_O;
        std::vector<bool> hole = first.hole;
        std::unordered_set<uint64_t> keys;
        for (const Eigen::Vector3d& p : edges) keys.insert(VoxelKey(p, 0.002));
        for (const Eigen::Vector3d& p : referee.edge_points()) {
          if (keys.insert(VoxelKey(p, 0.002)).second) {
            edges.push_back(p);
            hole.push_back(false);
          }
        }
        auto coverage = [&](const std::vector<EdgeSegment>& model, bool segments, bool hole_only) {
          SegmentIndex idx(o.surface_tolerance);
          for (EdgeSegment e : model) {
            if (!segments) e.half_length = 0;
            idx.Add(e);
          }
          int n = 0, c = 0;
          for (size_t i = 0; i < edges.size(); ++i) {
            if (hole_only && !hole[i]) continue;
            ++n;
            c += idx.Covers(edges[i]) ? 1 : 0;
          }
          return n > 0 ? static_cast<double>(c) / n : 0.0;
        };
        const int holes = static_cast<int>(std::count(hole.begin(), hole.end(), true));
        r.merge = {{"with", first.grasp},
                   {"model_first", first.model_O.size()},
                   {"model_this", model_E.size()},
                   {"model", merged.size()},
                   {"precision", merged.empty() ? 0.0 : static_cast<double>(on_object) / merged.size()},
                   {"truth_edges", edges.size()},
                   {"coverage_first", coverage(first.model_O, false, false)},
                   {"coverage_this", coverage(model_O, false, false)},
                   {"coverage", coverage(merged, false, false)},
                   {"coverage_truth_aligned", coverage(merged_truth, false, false)},
                   {"coverage_segment_first", coverage(first.model_O, true, false)},
                   {"coverage_segment", coverage(merged, true, false)},
                   {"hole_points", holes},
                   {"hole_coverage_first", coverage(first.model_O, false, true)},
                   {"hole_coverage", coverage(merged, false, true)},
                   {"alignment_error_mm", 1000 * err.translation().norm()},
                   {"alignment_error_deg", Eigen::AngleAxisd(err.linear()).angle() * 180 / M_PI},
                   {"icp",
                    {{"refined", icp.refined},
                     {"reason", icp.reason},
                     {"pairs", icp.pairs},
                     {"rms_before_mm", 1000 * icp.rms_before},
                     {"rms_after_mm", 1000 * icp.rms_after},
                     {"correction_mm", 1000 * icp.shift},
                     {"correction_deg", icp.turn_deg},
                     {"precision", merged_icp.empty() ? 0.0 : static_cast<double>(on_object_icp) / merged_icp.size()},
                     {"coverage", coverage(merged_icp, false, false)},
                     {"hole_coverage", coverage(merged_icp, false, true)},
                     {"alignment_error_mm", 1000 * err_icp.translation().norm()},
                     {"alignment_error_deg", Eigen::AngleAxisd(err_icp.linear()).angle() * 180 / M_PI}}}};
        r.detail["merge"] = r.merge;
      }
    }
    out.Add(dir + "/model.ply", Ply(acc.Model(), X_EC1));
    out.Add(dir + "/truth_edges.ply", TruthPly(referee.edge_points(), referee.edge_frames(), referee.edge_round()));
    out.Add(dir + "/birth.json", r.detail.dump(1) + "\n");
    if (o.images) {
      const std::vector<cv::Mat>& pics = referee.pictures();
      for (size_t k = 0; k < pics.size(); ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "/frames/frame_%02zu.png", k);
        AddPng(&out, dir + name, pics[k]);
      }
      auto [video_name, bytes] = Video(pics);
      if (!video_name.empty()) out.Add(dir + "/" + video_name, std::move(bytes));
    }
  });
  for (int slot = 0; slot < slots; ++slot) {
    const std::string name =
        slot < static_cast<int>(names.size()) ? names[static_cast<size_t>(slot)] : std::to_string(slot);
    if (!o.grasps.empty() && std::find(o.grasps.begin(), o.grasps.end(), name) == o.grasps.end()) continue;
    runs.emplace_back();
    runs.back().grasp = name;
    current = &runs.back();
    const TrialRecord rec = runner.Run(o.layout * slots + slot);
    // A calibration that fails is bad input for the whole run (nothing is written), not one trial's error.
    if (!runner.hand_eye_failure().empty())
      throw std::runtime_error(o.scenario + ": hand-eye calibration: " + runner.hand_eye_failure());
    if (runs.back().outcome.empty()) {  // the hook did not run (simulation error, empty slot)
      runs.back().outcome = ToString(rec.outcome);
      runs.back().error = rec.error;
    }
    std::fprintf(
        stderr, "birth: %s (%s): %s%s\n", name.c_str(), runs.back().target.c_str(), runs.back().outcome.c_str(),
        runs.back().ran ? ""
                        : (", no birth phase" + (runs.back().error.empty() ? "" : ": " + runs.back().error)).c_str());
  }
  return runs;
}

}  // namespace tb
