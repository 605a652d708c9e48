#include "algorithms/grasping/grasp_groups.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

// |sin| of the angle between the line of t (unit) and the unit vector u.
double SinTo(const Eigen::Vector3d& t, const Eigen::Vector3d& u) { return t.cross(u).norm(); }

}  // namespace

void GraspGroupParams::ValidateOrThrow() const {
  auto fail = [](const char* field, double v, const char* expected) {
    std::ostringstream s;
    s << "GraspGroupParams." << field << " = " << v << ": expected " << expected;
    throw std::invalid_argument(s.str());
  };
  if (!(min_collinearity >= 0.0 && min_collinearity <= 1.0))
    fail("min_collinearity", min_collinearity, "a value in [0, 1]");
  if (!(max_link_distance > 0.0 && std::isfinite(max_link_distance)))
    fail("max_link_distance", max_link_distance, "a positive distance [m]");
  if (!(max_turn_deg >= 0.0 && max_turn_deg <= 90.0)) fail("max_turn_deg", max_turn_deg, "an angle in [0, 90] degrees");
  if (!(max_link_turn_deg >= 0.0 && max_link_turn_deg <= 90.0))
    fail("max_link_turn_deg", max_link_turn_deg, "an angle in [0, 90] degrees");
}

double Collinearity3D(const Eigen::Vector3d& Xi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Xj,
                      const Eigen::Vector3d& tj) {
  const Eigen::Vector3d v = Xj - Xi;
  const double lv = v.norm(), li = ti.norm(), lj = tj.norm();
  if (!(li > 1e-12) || !(lj > 1e-12)) return 0.0;
  if (!(lv > 1e-12)) return std::abs((ti / li).dot(tj / lj));  // coincident: only the directions count
  const Eigen::Vector3d u = v / lv;
  // α_k ∈ [0, π/2]: the angle between the LINE of t_k and v (sign of t irrelevant).
  const double ai = std::asin(std::min(1.0, SinTo(ti / li, u)));
  const double aj = std::asin(std::min(1.0, SinTo(tj / lj, u)));
  return 1.0 - std::abs(std::sin(0.5 * (ai + aj)));
}

GraspGroups GroupGraspPrimitives(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& t,
                                 const std::vector<std::pair<int, int>>& candidates, const GraspGroupParams& params,
                                 const std::vector<Eigen::Vector3d>* turn_directions) {
  params.ValidateOrThrow();
  if (X.size() != t.size()) throw std::invalid_argument("GroupGraspPrimitives: X and t differ in size");
  if (turn_directions != nullptr && turn_directions->size() != t.size())
    throw std::invalid_argument("GroupGraspPrimitives: turn_directions and t differ in size");
  const int n = static_cast<int>(X.size());
  std::vector<Eigen::Vector3d> unit(t.size());
  for (int i = 0; i < n; ++i) {
    const double l = t[i].norm();
    unit[i] = (l > 1e-12 && std::isfinite(l)) ? Eigen::Vector3d(t[i] / l) : Eigen::Vector3d::Zero();
  }

  // Keep the candidates that are collinear in 3D; each unordered pair once.
  std::vector<std::tuple<double, int, int>> links;  // (−col3, i, j) with i < j: sorted = best first
  links.reserve(candidates.size());
  for (size_t k = 0; k < candidates.size(); ++k) {
    int i = candidates[k].first, j = candidates[k].second;
    if (i < 0 || j < 0 || i >= n || j >= n) {
      throw std::invalid_argument("GroupGraspPrimitives: candidates[" + std::to_string(k) + "] = (" +
                                  std::to_string(i) + ", " + std::to_string(j) + "): expected indices in [0, " +
                                  std::to_string(n) + ")");
    }
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    if (!X[i].allFinite() || !X[j].allFinite() || unit[i].isZero() || unit[j].isZero()) continue;
    if ((X[j] - X[i]).norm() > params.max_link_distance) continue;
    const double col = Collinearity3D(X[i], unit[i], X[j], unit[j]);
    if (params.min_collinearity <= 0.0 || col >= params.min_collinearity) links.emplace_back(-col, i, j);
  }
  std::sort(links.begin(), links.end());
  links.erase(std::unique(links.begin(), links.end(),
                          [](const auto& a, const auto& b) {
                            return std::get<1>(a) == std::get<1>(b) && std::get<2>(a) == std::get<2>(b);
                          }),
              links.end());

  GraspGroups out;
  out.small.assign(static_cast<size_t>(n), {});
  out.links_kept = static_cast<int>(links.size());
  for (const auto& [neg, i, j] : links) {
    out.small[static_cast<size_t>(i)].push_back(j);
    out.small[static_cast<size_t>(j)].push_back(i);
  }
  for (auto& s : out.small) std::sort(s.begin(), s.end());

  // Union–find with the turning constraint: members[root] lists the group's primitives.
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::vector<int>> members(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) members[static_cast<size_t>(i)] = {i};
  auto find = [&](int i) {
    while (parent[static_cast<size_t>(i)] != i) {
      parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
      i = parent[static_cast<size_t>(i)];
    }
    return i;
  };
  const double min_cos = std::cos(params.max_turn_deg * kPi / 180.0);
  std::vector<Eigen::Vector3d> turn = unit;
  if (turn_directions != nullptr) {
    for (int i = 0; i < n; ++i) {
      const double l = (*turn_directions)[static_cast<size_t>(i)].norm();
      turn[static_cast<size_t>(i)] =
          l > 1e-12 ? Eigen::Vector3d((*turn_directions)[static_cast<size_t>(i)] / l) : Eigen::Vector3d::Zero();
    }
  }
  const double min_link_cos = std::cos(params.max_link_turn_deg * kPi / 180.0);
  for (const auto& [neg, i, j] : links) {
    int a = find(i), b = find(j);
    if (a == b) continue;
    if (std::abs(turn[static_cast<size_t>(i)].dot(turn[static_cast<size_t>(j)])) < min_link_cos - 1e-12) {
      ++out.unions_refused;
      continue;
    }
    bool ok = true;
    for (int p : members[static_cast<size_t>(a)]) {
      for (int q : members[static_cast<size_t>(b)]) {
        if (std::abs(turn[static_cast<size_t>(p)].dot(turn[static_cast<size_t>(q)])) < min_cos - 1e-12) {
          ok = false;
          break;
        }
      }
      if (!ok) break;
    }
    if (!ok) {
      ++out.unions_refused;
      continue;
    }
    if (members[static_cast<size_t>(a)].size() < members[static_cast<size_t>(b)].size()) std::swap(a, b);
    parent[static_cast<size_t>(b)] = a;
    auto& ma = members[static_cast<size_t>(a)];
    auto& mb = members[static_cast<size_t>(b)];
    ma.insert(ma.end(), mb.begin(), mb.end());
    mb.clear();
  }
  // Group ids in order of each group's lowest primitive index.
  out.group.assign(static_cast<size_t>(n), -1);
  std::vector<int> id_of_root(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (id_of_root[static_cast<size_t>(r)] < 0) {
      id_of_root[static_cast<size_t>(r)] = out.num_groups++;
      out.group_size.push_back(0);
    }
    const int g = id_of_root[static_cast<size_t>(r)];
    out.group[static_cast<size_t>(i)] = g;
    ++out.group_size[static_cast<size_t>(g)];
  }
  return out;
}

}  // namespace tb
