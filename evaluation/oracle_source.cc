#include "evaluation/oracle_source.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "evaluation/edge_truth.h"
#include "evaluation/scoring.h"
#include "evaluation/surface_truth.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"

namespace tb {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct OracleStats {
  int replaced = 0, dropped = 0;
  std::vector<double> shift_mm, turn_deg;
};

// Replaces the geometry of `input` by the truth of the left view (see the header).
void ApplyTruth(const StereoPerception& per, const StereoCalibration& calib, const StereoTruth& truth, const mjModel* m,
                const mjData* d, ReflexInput* input, OracleStats* stats) {
  const RigIntrinsics rig = CheckIdentityRectification(calib);
  EdgeTruthInput in;
  in.depth = truth.depth_left;
  in.body = truth.body_left;
  in.geom = truth.geom_left;
  in.normal = SurfaceNormals(m, d, truth.depth_left, truth.geom_left, rig.K1, calib.X_WC1, &in.surface);
  in.geom_rgb = EffectiveGeomColours(m);
  in.K = rig.K1;
  const EdgeTruth edges(in, ScoringParams{}.edges);
  const Eigen::Matrix3d R_WC = calib.X_WC1.linear();
  ReflexInput out;
  std::vector<int> new_index(input->primitives.size(), -1);
  std::vector<Eigen::Vector3d> perceived_t;  // beside out.primitives
  for (size_t k = 0; k < input->primitives.size(); ++k) {
    const Primitive3D& p = per.primitives[static_cast<size_t>(input->source[k])];
    const EdgeTruth::Match e = edges.Nearest(p.left_pos);
    const double z = TrueDepth(edges, truth.depth_left, p.left_pos, ScoringParams{}.foreground_reach);
    if (!e.found || !e.has_direction3d || !std::isfinite(z)) {
      ++stats->dropped;
      continue;
    }
    const Eigen::Vector3d ray((p.left_pos.x - rig.K1(0, 2)) / rig.K1(0, 0),
                              (p.left_pos.y - rig.K1(1, 2)) / rig.K1(1, 1), 1.0);
    GraspPrimitive g = input->primitives[k];
    const Eigen::Vector3d X = calib.X_WC1 * (z * ray);
    Eigen::Vector3d t = R_WC * e.direction3d;
    if (t.dot(g.t) < 0) t = -t;
    stats->shift_mm.push_back(1000.0 * (X - g.X).norm());
    perceived_t.push_back(g.t);
    g.X = X;
    g.t = t;
    g.id = static_cast<int>(out.primitives.size());
    new_index[k] = g.id;
    out.primitives.push_back(g);
    out.source.push_back(input->source[k]);
    if (input->image_direction.size() == input->primitives.size())
      out.image_direction.push_back(input->image_direction[k]);
    ++stats->replaced;
  }
  for (const auto& [a, b] : input->links) {
    const int na = new_index[static_cast<size_t>(a)], nb = new_index[static_cast<size_t>(b)];
    if (na >= 0 && nb >= 0) out.links.emplace_back(na, nb);
  }
  // The crack fit's own 3D direction spans ±3 px and carries several degrees of staircase noise, so
  // Θ is the principal axis of the TRUE positions of the primitive and its linked neighbours up to
  // two links away (≈ 3 cm of contour), where there are at least 3 of them: the truth of what the
  // front end's contour fit estimates. Otherwise the crack direction stays.
  const size_t n = out.primitives.size();
  std::vector<std::vector<int>> adj(n);
  for (const auto& [a, b] : out.links) {
    adj[static_cast<size_t>(a)].push_back(b);
    adj[static_cast<size_t>(b)].push_back(a);
  }
  std::vector<Eigen::Vector3d> t_new(n);
  for (size_t k = 0; k < n; ++k) {
    std::vector<int> near{static_cast<int>(k)};
    for (int a : adj[k]) {
      if (std::find(near.begin(), near.end(), a) == near.end()) near.push_back(a);
      for (int b : adj[static_cast<size_t>(a)])
        if (std::find(near.begin(), near.end(), b) == near.end()) near.push_back(b);
    }
    t_new[k] = out.primitives[k].t;
    if (near.size() < 3) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : near) mean += out.primitives[static_cast<size_t>(i)].X;
    mean /= static_cast<double>(near.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (int i : near) {
      const Eigen::Vector3d dev = out.primitives[static_cast<size_t>(i)].X - mean;
      C += dev * dev.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    Eigen::Vector3d axis = es.eigenvectors().col(2);
    if (axis.dot(out.primitives[k].t) < 0) axis = -axis;
    t_new[k] = axis;
  }
  for (size_t k = 0; k < n; ++k) {
    stats->turn_deg.push_back(
        std::acos(std::min(1.0, std::abs(t_new[k].normalized().dot(perceived_t[k].normalized())))) * 180.0 / M_PI);
    out.primitives[k].t = t_new[k];
  }
  *input = std::move(out);
}

}  // namespace

OracleEgaGraspSource::OracleEgaGraspSource(const Scenario& scenario) : inner_(scenario) {}

std::vector<PlannedGrasp> OracleEgaGraspSource::Plan(Robot& robot, const ExperimenterView& view) {
  SimStereoCamera* camera = view.truth_camera();
  const SimWorld* world = view.world();
  if (camera == nullptr || world == nullptr)
    throw std::runtime_error("ega_oracle grasp source: the trial runner gave no truth camera or world");
  Result<StereoTruth> truth = camera->RenderTruth();
  if (!truth.ok()) throw std::runtime_error("ega_oracle grasp source: truth render failed: " + truth.status.ToString());
  OracleStats stats;
  inner_.set_input_hook([&](const StereoPerception& per, const StereoCalibration& calib, ReflexInput* input) {
    ApplyTruth(per, calib, truth.value, world->model(), world->data(), input, &stats);
  });
  std::vector<PlannedGrasp> out = inner_.Plan(robot);
  inner_.set_input_hook(nullptr);
  nlohmann::json j = nlohmann::json::parse(inner_.LayoutInfo());
  j["oracle"] = {{"replaced", stats.replaced},
                 {"dropped", stats.dropped},
                 {"position_shift_mm_median", Median(stats.shift_mm)},
                 {"direction_change_deg_median", Median(stats.turn_deg)}};
  info_ = j.dump();
  return out;
}

void RegisterOracleGraspSource() {
  static std::once_flag once;
  std::call_once(once, [] {
    RegisterGraspSource("ega_oracle", [](const Scenario& s) { return std::make_unique<OracleEgaGraspSource>(s); });
  });
}

}  // namespace tb
