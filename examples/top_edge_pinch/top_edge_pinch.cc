#include "examples/top_edge_pinch/top_edge_pinch.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace tb::examples {

TopEdgePinchParams TopEdgePinchParams::FromParams(const std::map<std::string, std::string>& params,
                                                  const std::string& where) {
  TopEdgePinchParams p;
  const std::map<std::string, double*> lengths{
      {"grasp_depth", &p.grasp_depth},   {"tip_offset", &p.tip_offset},
      {"opening", &p.opening},           {"max_pinch_width", &p.max_pinch_width},
      {"max_tilt_deg", &p.max_tilt_deg}, {"min_separation", &p.min_separation},
      {"floor_z", &p.floor_z},           {"floor_clearance", &p.floor_clearance}};
  for (const auto& [key, value] : params) {
    const std::string field = where + ": generator.params." + key + ": ";
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    const bool number = !value.empty() && *end == '\0' && std::isfinite(v);
    if (key == "pinches") {
      if (!number || v != std::floor(v) || v < 1 || v > 100)
        throw std::runtime_error(field + "expected an integer in [1, 100], got '" + value + "'");
      p.pinches = static_cast<int>(v);
    } else if (lengths.count(key)) {
      if (!number || (key != "floor_z" && v < 0))
        throw std::runtime_error(field + "expected a finite number" + (key != "floor_z" ? " >= 0" : "") + ", got '" +
                                 value + "'");
      *lengths.at(key) = v;
    } else {
      std::string known = "pinches";
      for (const auto& kv : lengths) known += ", " + kv.first;
      throw std::runtime_error(field + "unknown parameter of the top_edge_pinch generator; allowed: " + known);
    }
  }
  if (p.max_tilt_deg > 90) throw std::runtime_error(where + ": generator.params.max_tilt_deg: expected <= 90");
  return p;
}

std::vector<EdgePinch> PlanTopEdgePinches(const std::vector<GraspPrimitive>& edges, const TopEdgePinchParams& p) {
  const double min_horizontal = std::cos(p.max_tilt_deg * M_PI / 180.0);  // |t_h| / |t| of the steepest edge kept
  std::vector<EdgePinch> out;
  std::vector<bool> used(edges.size(), false);
  while (static_cast<int>(out.size()) < p.pinches) {
    int best = -1;
    for (size_t k = 0; k < edges.size(); ++k) {
      const GraspPrimitive& e = edges[k];
      const double norm = e.t.norm(), horizontal = e.t.head<2>().norm();
      if (used[k] || !e.X.allFinite() || !(norm > 0) || horizontal < std::max(min_horizontal * norm - 1e-12, 1e-9))
        continue;
      bool apart = true;
      for (const EdgePinch& q : out)
        apart = apart && (e.X - edges[static_cast<size_t>(q.primitive)].X).head<2>().norm() >= p.min_separation;
      if (apart && (best < 0 || e.X.z() > edges[static_cast<size_t>(best)].X.z())) best = static_cast<int>(k);
    }
    if (best < 0) break;
    used[static_cast<size_t>(best)] = true;
    const GraspPrimitive& e = edges[static_cast<size_t>(best)];
    const Vec3 t_h = Vec3(e.t.x(), e.t.y(), 0.0).normalized();
    const double tips_z = std::max(e.X.z() - p.grasp_depth, p.floor_z + p.floor_clearance);
    EdgePinch pinch;
    pinch.primitive = best;
    MakeToolPose(Vec3(e.X.x(), e.X.y(), tips_z + p.tip_offset), -Vec3::UnitZ(), Vec3::UnitZ().cross(t_h), &pinch.X_WE);
    out.push_back(pinch);
  }
  return out;
}

}  // namespace tb::examples
