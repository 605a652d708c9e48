#include "algorithms/grasping/reflex.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>

namespace tb {
namespace {

Eigen::Vector3d ToEigen(const cv::Vec3d& c) { return Eigen::Vector3d(c[0], c[1], c[2]); }

// Lowest world z of an axis-aligned box [lo, hi] given in the TCP frame of pose X.
double LowestZ(const Pose& X, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double z = 1e300;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
    z = std::min(z, (X * c).z());
  }
  return z;
}

}  // namespace

const char* ToString(EgaChoice c) { return c == EgaChoice::kFirst ? "first" : "fit"; }

bool ParseEgaChoice(const std::string& text, EgaChoice* out) {
  if (text == "fit") {
    *out = EgaChoice::kFit;
  } else if (text == "first") {
    *out = EgaChoice::kFirst;
  } else {
    return false;
  }
  return true;
}

const std::array<FilterMode, 8>& TableTwoModes() {
  static const std::array<FilterMode, 8> modes{FilterMode{false, false, false}, FilterMode{false, true, false},
                                               FilterMode{false, false, true},  FilterMode{false, true, true},
                                               FilterMode{true, false, false},  FilterMode{true, true, false},
                                               FilterMode{true, false, true},   FilterMode{true, true, true}};
  return modes;
}

void ReflexParams::ValidateOrThrow() const {
  ega.ValidateOrThrow();
  filter.ValidateOrThrow();
  groups.ValidateOrThrow();
  auto fail = [](const char* field, double v, const char* expected) {
    std::ostringstream s;
    s << "ReflexParams." << field << " = " << v << ": expected " << expected;
    throw std::invalid_argument(s.str());
  };
  if (min_group_size < 1) fail("min_group_size", min_group_size, "an integer >= 1");
  if (!(wide_min >= 0 && std::isfinite(wide_min))) fail("wide_min", wide_min, "a finite width >= 0 [m]");
  if (!(wide_max >= wide_min && std::isfinite(wide_max))) fail("wide_max", wide_max, "a finite width >= wide_min [m]");
  if (!std::isfinite(floor_z)) fail("floor_z", floor_z, "a finite height [m]");
  if (!(floor_clearance >= 0 && std::isfinite(floor_clearance)))
    fail("floor_clearance", floor_clearance, "a finite distance >= 0 [m]");
  if (!(pregrasp_distance >= 0 && std::isfinite(pregrasp_distance)))
    fail("pregrasp_distance", pregrasp_distance, "a finite distance >= 0 [m]");
}

ReflexInput ReflexInputFromStereo(const StereoPerception& per, const StereoCalibration& calibration,
                                  const std::optional<Eigen::AlignedBox3d>& workspace, bool reliable_depth_only) {
  ReflexInput in;
  // The kept 3D primitive of each left 2D primitive (best hypotheses only: at most one each).
  std::vector<int> of_left(per.left.size(), -1);
  for (size_t k = 0; k < per.primitives.size(); ++k) {
    if (!IsBestHypothesis(per.primitives[k])) continue;  // alternatives are for accumulation only
    const Primitive3D w = ToWorld(per.primitives[k], calibration);
    if (!w.X.allFinite() || !w.t.allFinite()) continue;
    if (reliable_depth_only && !w.depth_reliable) continue;
    if (workspace && !workspace->contains(w.X)) continue;
    GraspPrimitive g;
    g.X = w.X;
    g.t = w.t;
    g.side = w.gamma;  // towards c_left, as GraspPrimitive::colour[0]
    g.colour = {ToEigen(w.c_left), ToEigen(w.c_middle), ToEigen(w.c_right)};
    g.id = static_cast<int>(in.primitives.size());
    const int l = w.left;
    if (l >= 0 && l < static_cast<int>(of_left.size())) of_left[static_cast<size_t>(l)] = g.id;
    in.primitives.push_back(g);
    in.source.push_back(static_cast<int>(k));
    const double th = (l >= 0 && l < static_cast<int>(per.left.size())) ? per.left[static_cast<size_t>(l)].theta : 0.0;
    in.image_direction.emplace_back(std::cos(th), std::sin(th), 0.0);
  }
  // Candidate links: linked in the left image AND the right one (or the same right primitive).
  const auto& lg = per.left_groups;
  const auto& rg = per.right_groups;
  for (size_t a = 0; a < in.primitives.size(); ++a) {
    const Primitive3D& pa = per.primitives[static_cast<size_t>(in.source[a])];
    if (pa.left < 0 || pa.left >= static_cast<int>(lg.neighbours.size())) continue;
    for (int nl : lg.neighbours[static_cast<size_t>(pa.left)]) {
      if (nl < 0 || nl >= static_cast<int>(of_left.size())) continue;
      const int b = of_left[static_cast<size_t>(nl)];
      if (b < 0 || b <= static_cast<int>(a)) continue;
      const Primitive3D& pb = per.primitives[static_cast<size_t>(in.source[static_cast<size_t>(b)])];
      const bool right_ok = pa.right >= 0 && pb.right >= 0 &&
                            (pa.right == pb.right ||
                             (pa.right < static_cast<int>(rg.neighbours.size()) && rg.Linked(pa.right, pb.right)));
      if (right_ok) in.links.emplace_back(static_cast<int>(a), b);
    }
  }
  return in;
}

ReflexPipeline::ReflexPipeline(const ReflexParams& params)
    : params_(params), generator_((params.ValidateOrThrow(), params.ega), params.filter) {}

bool ReflexPipeline::AboveFloor(const GraspHypothesis& h) const {
  const GripperEnvelope& g = params_.gripper;
  const double half = 0.5 * h.opening;
  const double floor = params_.floor_z + params_.floor_clearance;
  Pose pre = h.X_WE;
  pre.translation() -= params_.pregrasp_distance * h.X_WE.linear().col(2);
  for (const Pose* X : std::initializer_list<const Pose*>{&h.X_WE, &pre}) {
    for (double side : {1.0, -1.0}) {
      const Eigen::Vector3d lo(-g.finger_half_x, side > 0 ? half : -half - g.finger_thickness, -g.palm_face);
      const Eigen::Vector3d hi(g.finger_half_x, side > 0 ? half + g.finger_thickness : -half, g.tip);
      if (LowestZ(*X, lo, hi) < floor) return false;
    }
    const Eigen::Vector3d plo(-g.palm_half_x, -g.palm_half_y, -g.palm_face - g.palm_depth);
    const Eigen::Vector3d phi(g.palm_half_x, g.palm_half_y, -g.palm_face);
    if (LowestZ(*X, plo, phi) < floor) return false;
  }
  return true;
}

int ReflexPipeline::ChooseEga(const GraspPrimitive& a, const GraspPrimitive& b, const PairPlane& plane,
                              const GraspHypothesis* h, int count, bool* feasible) const {
  *feasible = false;
  if (count <= 0) return -1;
  if (params_.choice == EgaChoice::kFirst) {
    *feasible = AboveFloor(h[0]);
    return 0;
  }
  auto find = [&](EgaType type, int variant) {
    for (int k = 0; k < count; ++k) {
      if (h[k].type == type && h[k].variant == variant) return k;
    }
    return -1;
  };
  const int higher = a.X.z() >= b.X.z() ? 0 : 1;
  const double sep = plane.d.norm();
  // Two edges "face each other" when both cross the joining line at a large angle (two sides of one
  // thing, e.g. a cup's silhouettes, a box's opposite edges), not when d runs along them (two
  // pieces of one contour).
  const double facing = std::min(plane.sin1, plane.sin2);
  const bool wide = sep >= params_.wide_min && sep <= params_.wide_max && facing >= params_.wide_min_sine;
  std::vector<int> order;
  auto push = [&](int k) {
    if (k >= 0 && std::find(order.begin(), order.end(), k) == order.end()) order.push_back(k);
  };
  // An approach from above (within acos(upright_cos) of straight down) meets the object before
  // anything else: the table is below it and the cameras saw the space above the edges. A side
  // approach sweeps the fingers along the table and past the neighbours.
  auto from_above = [&](int k) { return k >= 0 && -h[k].X_WE.linear().col(2).z() >= params_.upright_cos; };
  const int preference[] = {
      wide ? find(EgaType::kWide, 0) : -1,   find(EgaType::kPinch, higher),
      find(EgaType::kPinch, 1 - higher),     find(EgaType::kEdgePinch, higher),
      find(EgaType::kEdgePinch, 1 - higher), sep <= params_.wide_max ? find(EgaType::kInverted, 0) : -1,
      find(EgaType::kBelow, higher),         find(EgaType::kBelow, 1 - higher)};
  for (int k : preference) {
    if (from_above(k)) push(k);
  }
  // From the side: a wide grasp across two facing edges first, then pinches in the plane.
  const int side[] = {wide ? find(EgaType::kWide, 0) : -1, find(EgaType::kEdgePinch, higher),
                      find(EgaType::kEdgePinch, 1 - higher), find(EgaType::kPinch, higher),
                      find(EgaType::kPinch, 1 - higher)};
  for (int k : side) push(k);
  for (int k : preference) push(k);
  for (int k = 0; k < count; ++k) push(k);
  for (int k : order) {
    if (AboveFloor(h[k])) {
      *feasible = true;
      return k;
    }
  }
  return order.front();  // none feasible: still tested, as the paper tests every emitted pair
}

ReflexPlan ReflexPipeline::Plan(ReflexInput input, const std::vector<FilterMode>& executed) const {
  ReflexPlan plan;
  std::vector<Eigen::Vector3d> X, t;
  X.reserve(input.primitives.size());
  t.reserve(input.primitives.size());
  for (const GraspPrimitive& g : input.primitives) X.push_back(g.X), t.push_back(g.t);
  const bool image = input.image_direction.size() == input.primitives.size();
  plan.groups = GroupGraspPrimitives(X, t, input.links, params_.groups, image ? &input.image_direction : nullptr);
  for (size_t k = 0; k < input.primitives.size(); ++k) input.primitives[k].group = plan.groups.group[k];
  MarkLargeGroups(&input.primitives, params_.min_group_size);
  std::set<int> large;
  for (const GraspPrimitive& g : input.primitives) {
    if (g.large_group) large.insert(g.group);
  }
  plan.large_groups = static_cast<int>(large.size());
  plan.input = std::move(input);
  const auto& all = TableTwoModes();
  const std::vector<GraspPrimitive>& P = plan.input.primitives;
  for (size_t m = 0; m < all.size(); ++m) {
    if (std::find(executed.begin(), executed.end(), all[m]) == executed.end())
      plan.counts[m] = generator_.Count(P, all[m], plan.groups.small);
  }
  for (const FilterMode& mode : executed) {
    ModePlan mp;
    mp.mode = mode;
    generator_.Generate(P, mode, &mp.set, plan.groups.small);
    const auto it = std::find(all.begin(), all.end(), mode);
    if (it != all.end()) plan.counts[static_cast<size_t>(it - all.begin())] = mp.set.counts;
    for (const PairRecord& r : mp.set.pairs) {
      PairPlane pl;
      PlaneFromPair(P[static_cast<size_t>(r.i)], P[static_cast<size_t>(r.j)], params_.ega, &pl);
      bool ok = false;
      const int k = ChooseEga(P[static_cast<size_t>(r.i)], P[static_cast<size_t>(r.j)], pl,
                              mp.set.hypotheses.data() + r.first, r.count, &ok);
      mp.planes.push_back(pl);
      mp.chosen.push_back(k < 0 ? -1 : r.first + k);
      mp.feasible.push_back(ok);
    }
    plan.modes.push_back(std::move(mp));
  }
  return plan;
}

}  // namespace tb
