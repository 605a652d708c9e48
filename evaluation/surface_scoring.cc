#include "evaluation/surface_scoring.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "evaluation/scoring.h"
#include "evaluation/surface_truth.h"

namespace tb {

double NormalErrorDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0) || !(nb > 0)) return 90.0;
  const double c = std::min(1.0, std::abs(a.dot(b)) / (na * nb));
  return std::acos(c) * 180.0 / M_PI;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::ceil(q * static_cast<double>(v.size())) - 1;
  const size_t k = static_cast<size_t>(std::clamp(pos, 0.0, static_cast<double>(v.size() - 1)));
  return v[k];
}

std::vector<MonoTruth> MonoTruths(const surfaces::SurfacePrediction& prediction, const StereoTruth& truth,
                                  const StereoCalibration& calibration, const mjModel* m, const mjData* d) {
  if (truth.depth_left.empty() || truth.geom_left.empty() || truth.body_left.empty())
    throw std::runtime_error("surface scoring: the ground truth images are missing");
  const RigIntrinsics rig = CheckIdentityRectification(calibration);
  const cv::Mat normals = SurfaceNormals(m, d, truth.depth_left, truth.geom_left, rig.K1, calibration.X_WC1);
  const BoundaryRefiner refiner(m, d, rig.K1, calibration.X_WC1);
  std::vector<MonoTruth> out(prediction.monos.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const cv::Point2d p = prediction.monos[i].mono.x;
    MonoTruth& t = out[i];
    Eigen::Vector3d X;
    const int cls = refiner.Class(p, &X);
    if (cls < 0 || !X.allFinite()) continue;
    t.valid = true;
    t.surface_class = cls;
    t.X = X;
    const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
    if (x >= 0 && y >= 0 && x < normals.cols && y < normals.rows) {
      const cv::Vec3f& nv = normals.at<cv::Vec3f>(y, x);
      t.n = Eigen::Vector3d(nv[0], nv[1], nv[2]);
      t.body = truth.body_left.at<int>(y, x);
    }
  }
  return out;
}

SurfaceScoring ScoreSurfaces(const surfaces::SurfacePrediction& prediction, const std::vector<MonoTruth>& truths,
                             const SurfaceScoringParams& params, const std::vector<char>* accepted) {
  if (truths.size() != prediction.monos.size())
    throw std::invalid_argument("ScoreSurfaces: one truth per mono expected");
  if (accepted != nullptr && accepted->size() != prediction.surfaces.size())
    throw std::invalid_argument("ScoreSurfaces: one accepted flag per surface expected");
  SurfaceScoring out;
  // True surface classes: seen under at least min_support monos.
  std::map<int, int> class_count;
  for (const MonoTruth& t : truths)
    if (t.valid) class_count[t.surface_class]++;
  std::map<int, bool> recalled;
  for (const auto& [cls, n] : class_count)
    if (n >= params.min_support) recalled[cls] = false;
  out.true_classes = static_cast<int>(recalled.size());
  std::vector<double> depth_all, normal_all;
  for (const surfaces::PredictedSurface& s : prediction.surfaces) {
    SurfaceScore sc;
    sc.id = s.id;
    sc.monos = static_cast<int>(s.members.size());
    std::map<int, int> votes;
    std::vector<double> de, ne;
    for (int m : s.members) {
      const MonoTruth& t = truths[static_cast<size_t>(m)];
      if (!t.valid) continue;
      ++sc.with_truth;
      const surfaces::Mono3D& o = prediction.monos[static_cast<size_t>(m)];
      const double e = (o.X - t.X).norm();
      de.push_back(e);
      if (t.n.norm() > 0) ne.push_back(NormalErrorDeg(o.n, t.n));
      if (e <= params.depth_tolerance) {
        ++sc.correct;
        votes[t.surface_class]++;
      }
    }
    sc.precision = sc.with_truth > 0 ? static_cast<double>(sc.correct) / sc.with_truth : 0.0;
    sc.is_true = sc.with_truth > 0 && sc.precision >= params.min_precision;
    int best = 0;
    for (const auto& [cls, n] : votes)
      if (n > best) {
        best = n;
        sc.true_class = cls;
      }
    sc.median_depth_error = Quantile(de, 0.5);
    sc.median_normal_error_deg = Quantile(ne, 0.5);
    const bool acc = accepted == nullptr || (*accepted)[static_cast<size_t>(s.id)] != 0;
    if (acc) {
      ++out.predicted;
      if (sc.is_true) {
        ++out.predicted_true;
        auto it = recalled.find(sc.true_class);
        if (it != recalled.end()) it->second = true;
      }
      depth_all.insert(depth_all.end(), de.begin(), de.end());
      normal_all.insert(normal_all.end(), ne.begin(), ne.end());
    }
    out.surfaces.push_back(sc);
  }
  for (const auto& [cls, r] : recalled) out.recalled += r ? 1 : 0;
  out.precision = out.predicted > 0 ? static_cast<double>(out.predicted_true) / out.predicted : 0.0;
  out.recall = out.true_classes > 0 ? static_cast<double>(out.recalled) / out.true_classes : 0.0;
  out.scored_monos = static_cast<int>(depth_all.size());
  out.depth_median = Quantile(depth_all, 0.5);
  out.depth_p90 = Quantile(depth_all, 0.9);
  out.normal_median_deg = Quantile(normal_all, 0.5);
  out.normal_p90_deg = Quantile(normal_all, 0.9);
  return out;
}

}  // namespace tb
