#include "algorithms/grasping/ega_filters.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <utility>

namespace tb {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// Γ of a primitive: its own, or t × (X − viewpoint); zero if undefined (t along the viewing ray).
Vector3d SideVector(const GraspPrimitive& p, const Vector3d& viewpoint) {
  const double ls = p.side.norm();
  if (ls > 1e-12 && std::isfinite(ls)) return p.side / ls;
  const Vector3d g = p.t.cross(p.X - viewpoint);
  const double lg = g.norm();
  if (lg > 1e-12 && std::isfinite(lg)) return g / lg;
  return Vector3d::Zero();
}

// 0 = left (colour[0]), 2 = right (colour[2]), -1 = undecided.
int FacingSide(const Vector3d& gamma, const Vector3d& u_unit, double min_sine) {
  const double s = gamma.dot(u_unit);
  if (s > min_sine) return 0;
  if (s < -min_sine) return 2;
  return -1;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Modes.

std::string ToString(const FilterMode& mode) {
  std::string s;
  auto add = [&s](const char* term) {
    if (!s.empty()) s += '+';
    s += term;
  };
  if (mode.grouping) add("gr");
  if (mode.coplanarity) add("pl");
  if (mode.cocolority) add("col");
  return s.empty() ? "none" : s;
}

FilterMode ParseFilterMode(const std::string& text) {
  FilterMode mode;
  if (text == "none") return mode;
  std::stringstream ss(text);
  std::string term;
  int terms = 0;
  while (std::getline(ss, term, '+')) {
    ++terms;
    bool* flag = term == "gr"    ? &mode.grouping
                 : term == "pl"  ? &mode.coplanarity
                 : term == "col" ? &mode.cocolority
                                 : nullptr;
    if (flag == nullptr || *flag) {
      throw std::invalid_argument("filter mode \"" + text + "\": term \"" + term + "\" " +
                                  (flag == nullptr ? "unknown" : "repeated") +
                                  "; expected \"none\" or '+'-separated terms from gr, pl, col");
    }
    *flag = true;
  }
  if (terms == 0) {
    throw std::invalid_argument("filter mode \"\": expected \"none\" or '+'-separated terms from gr, pl, col");
  }
  return mode;
}

const std::array<FilterMode, 5>& PaperFilterModes() {
  static const std::array<FilterMode, 5> modes{FilterMode{false, false, false}, FilterMode{true, false, false},
                                               FilterMode{true, true, false}, FilterMode{true, false, true},
                                               FilterMode{true, true, true}};
  return modes;
}

// ---------------------------------------------------------------------------------------------
// Relations.

double DefaultCoplanarity(const GraspPrimitive& a, const GraspPrimitive& b) {
  const Vector3d v = a.X - b.X;
  const double la = a.t.norm(), lb = b.t.norm();
  if (!(la > 1e-12) || !(lb > 1e-12) || !v.allFinite() || !std::isfinite(la) || !std::isfinite(lb)) return 1.0;
  const Vector3d ta = a.t / la, tb = b.t / lb;
  const double along = std::abs(ta.cross(v).dot(tb.cross(v)));     // |n_a·n_b|
  const double across = v.norm() * std::abs(ta.cross(tb).dot(v));  // |n_a × n_b| = |v| |det[ta, tb, v]|
  const double delta = std::atan2(across, along);                  // atan2(0, 0) = 0: degenerate = coplanar
  return std::clamp(1.0 - 2.0 * delta / kPi, 0.0, 1.0);
}

double ColourSimilarity(const Vector3d& ca, const Vector3d& cb) {
  const Vector3d diff = ca.cwiseMax(0.0).cwiseMin(1.0) - cb.cwiseMax(0.0).cwiseMin(1.0);
  const double dist = diff.norm();
  if (!std::isfinite(dist)) return 0.0;
  return std::clamp(1.0 - dist / std::sqrt(3.0), 0.0, 1.0);
}

double DefaultCoColority(const GraspPrimitive& a, const GraspPrimitive& b, const Vector3d& viewpoint, double min_sine) {
  const Vector3d ga = SideVector(a, viewpoint), gb = SideVector(b, viewpoint);
  const Vector3d u = b.X - a.X;
  const double lu = u.norm();
  int sa = -1, sb = -1;
  if (lu > 1e-12 && std::isfinite(lu)) {
    const Vector3d uh = u / lu;
    sa = FacingSide(ga, uh, min_sine);
    sb = FacingSide(gb, -uh, min_sine);
  }
  if (sa >= 0 && sb >= 0) return ColourSimilarity(a.colour[sa], b.colour[sb]);
  // No facing sides: like with like, as seen along Γ_a.
  const bool same = ga.dot(gb) >= 0;
  const double c1 = ColourSimilarity(a.colour[0], b.colour[same ? 0 : 2]);
  const double c2 = ColourSimilarity(a.colour[2], b.colour[same ? 2 : 0]);
  return 0.5 * (c1 + c2);
}

void FilterParams::ValidateOrThrow() const {
  auto check = [](double v, const char* field) {
    if (!(v >= 0.0 && v <= 1.0)) {
      std::ostringstream s;
      s << "FilterParams." << field << " = " << v << ": expected a relation threshold in [0, 1]";
      throw std::invalid_argument(s.str());
    }
  };
  check(min_coplanarity, "min_coplanarity");
  if (!std::isfinite(max_pair_distance)) {
    throw std::invalid_argument("FilterParams.max_pair_distance: expected a finite distance [m] (<= 0: off)");
  }
  check(min_cocolority, "min_cocolority");
}

void MarkLargeGroups(std::vector<GraspPrimitive>* primitives, int min_size) {
  std::unordered_map<int, int> size;
  for (const GraspPrimitive& p : *primitives) {
    if (p.group >= 0) ++size[p.group];
  }
  for (GraspPrimitive& p : *primitives) p.large_group = p.group >= 0 && size[p.group] >= min_size;
}

// ---------------------------------------------------------------------------------------------
// Generator.

HypothesisGenerator::HypothesisGenerator(const EgaParams& ega, const FilterParams& filter, Relations relations)
    : ega_(ega), filter_(filter), relations_(std::move(relations)) {
  ega_.ValidateOrThrow();
  filter_.ValidateOrThrow();
  if (!relations_.coplanarity) relations_.coplanarity = DefaultCoplanarity;
  if (!relations_.cocolority) {
    const Vector3d viewpoint = ega_.viewpoint;
    relations_.cocolority = [viewpoint](const GraspPrimitive& a, const GraspPrimitive& b) {
      return DefaultCoColority(a, b, viewpoint);
    };
  }
}

namespace {

// Small groups, flattened: g(i) = members[start[i], start[i+1]), i included once. Empty (not used)
// unless the mode groups and filters by a relation and small groups were given.
struct FlatSmallGroups {
  bool used = false;
  std::vector<int> start, members;
};

// Checks small_groups against the primitive count (always) and its indices (when used), and flattens it.
FlatSmallGroups FlattenSmallGroups(const SmallGroups& small, int n, const FilterMode& mode) {
  FlatSmallGroups f;
  f.used = mode.grouping && !small.empty() && (mode.coplanarity || mode.cocolority);
  if (!small.empty() && static_cast<int>(small.size()) != n) {
    throw std::invalid_argument("small_groups has " + std::to_string(small.size()) +
                                " entries: expected one per primitive (" + std::to_string(n) + ")");
  }
  if (!f.used) return f;
  f.start.reserve(n + 1);
  f.start.push_back(0);
  for (int i = 0; i < n; ++i) {
    f.members.push_back(i);
    for (size_t k = 0; k < small[i].size(); ++k) {
      const int m = small[i][k];
      if (m < 0 || m >= n) {
        throw std::invalid_argument("small_groups[" + std::to_string(i) + "][" + std::to_string(k) +
                                    "] = " + std::to_string(m) + ": expected a primitive index in [0, " +
                                    std::to_string(n) + ")");
      }
      if (m != i) f.members.push_back(m);
    }
    f.start.push_back(static_cast<int>(f.members.size()));
  }
  return f;
}

// Positions and unit directions, once per call rather than per pair, and the primitives that take part.
struct UnitPrimitives {
  std::vector<Vector3d> X, T;
  std::vector<int> eligible;  // valid and, with grouping, in a large group; index order
};

UnitPrimitives NormaliseDirections(const std::vector<GraspPrimitive>& P, const FilterMode& mode, GenerationCounts* c) {
  const int n = static_cast<int>(P.size());
  UnitPrimitives u;
  u.X.resize(n);
  u.T.resize(n);
  u.eligible.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double l = P[i].t.norm();
    const bool valid = P[i].X.allFinite() && std::isfinite(l) && l > 1e-12;
    if (!valid) {
      ++c->invalid_primitives;
      continue;
    }
    u.X[i] = P[i].X;
    u.T[i] = P[i].t / l;
    if (!mode.grouping || (P[i].large_group && P[i].group >= 0)) u.eligible.push_back(i);
  }
  c->eligible = static_cast<std::int64_t>(u.eligible.size());
  return u;
}

// The distinct group ids among the eligible primitives.
std::int64_t CountGroups(const std::vector<GraspPrimitive>& P, const std::vector<int>& eligible) {
  std::vector<int> ids;
  ids.reserve(eligible.size());
  for (int i : eligible) ids.push_back(P[i].group);
  std::sort(ids.begin(), ids.end());
  return std::unique(ids.begin(), ids.end()) - ids.begin();
}

// The eligible primitives by group: groups in ascending id order, members in index order.
struct GroupIndex {
  std::vector<std::pair<int, int>> by_group;  // (group id, primitive index)
  std::vector<int> start;                     // group g = by_group[start[g], start[g+1])
  std::vector<Vector3d> centroid;
  int count() const { return static_cast<int>(centroid.size()); }
};

GroupIndex IndexGroups(const std::vector<GraspPrimitive>& P, const UnitPrimitives& u) {
  GroupIndex g;
  g.by_group.reserve(u.eligible.size());
  for (int i : u.eligible) g.by_group.emplace_back(P[i].group, i);
  std::sort(g.by_group.begin(), g.by_group.end());
  for (size_t k = 0; k < g.by_group.size(); ++k) {
    if (k == 0 || g.by_group[k].first != g.by_group[k - 1].first) {
      g.start.push_back(static_cast<int>(k));
      g.centroid.push_back(Vector3d::Zero());
    }
    g.centroid.back() += u.X[g.by_group[k].second];
  }
  const int groups = g.count();
  g.start.push_back(static_cast<int>(g.by_group.size()));
  for (int k = 0; k < groups; ++k) g.centroid[k] /= g.start[k + 1] - g.start[k];
  return g;
}

// The search over candidate pairs of one Run: classifies each pair (counting it), and emits the
// chosen ones with their EGAs.
template <class Emit>
class PairSearch {
 public:
  PairSearch(const std::vector<GraspPrimitive>& P, const FilterMode& mode, const EgaParams& ega,
             const FilterParams& filter, const Relations& relations, const FlatSmallGroups& small,
             const UnitPrimitives& u, GenerationCounts* c, Emit& emit)
      : P_(P), mode_(mode), ega_(ega), filter_(filter), rel_(relations), small_(small), u_(u), c_(*c), emit_(emit) {}

  // Every candidate pair; with grouping, pairs across groups, and within one if include_same_group.
  void EveryPair() {
    PairPlane plane;
    const std::vector<int>& eligible = u_.eligible;
    const int m = static_cast<int>(eligible.size());
    for (int a = 0; a < m; ++a) {
      const int i = eligible[a];
      for (int b = a + 1; b < m; ++b) {
        const int j = eligible[b];
        if (mode_.grouping && !filter_.include_same_group && P_[i].group == P_[j].group) continue;
        if (Classify(i, j, &plane) == 0) EmitPair(i, j, plane);
      }
    }
  }

  // One representative per group pair (see BestPairOf).
  void OnePerGroupPair(const GroupIndex& g) {
    const int groups = g.count();
    for (int ga = 0; ga < groups; ++ga) {
      for (int gb = filter_.include_same_group ? ga : ga + 1; gb < groups; ++gb) {
        ++c_.group_pairs;
        BestPairOf(g, ga, gb);
      }
    }
  }

 private:
  // Emits the best passing pair of groups ga and gb, if any: a pair the open jaws can span
  // (|d| <= max_pair_distance) beats any that they cannot (otherwise the widest pair of two groups
  // would always win and EGA2/EGA5 never fit); then the larger Conditioning(), then the plane point
  // nearer the midpoint of the two centroids, then the smaller (i, j).
  void BestPairOf(const GroupIndex& g, int ga, int gb) {
    const Vector3d mid = 0.5 * (g.centroid[ga] + g.centroid[gb]);
    int best_i = -1, best_j = -1;
    double best_score = -1.0, best_central = 0.0;
    PairPlane plane, best_plane;
    for (int ka = g.start[ga]; ka < g.start[ga + 1]; ++ka) {
      for (int kb = ga == gb ? ka + 1 : g.start[gb]; kb < g.start[gb + 1]; ++kb) {
        const int i = std::min(g.by_group[ka].second, g.by_group[kb].second);
        const int j = std::max(g.by_group[ka].second, g.by_group[kb].second);
        if (Classify(i, j, &plane) != 0) continue;
        const bool spans = filter_.max_pair_distance <= 0 || plane.d.norm() <= filter_.max_pair_distance;
        const double score = plane.Conditioning() + (spans ? 1.0 : 0.0);
        const double central = (plane.P_p - mid).squaredNorm();
        const bool better =
            score > best_score + 1e-12 ||
            (std::abs(score - best_score) <= 1e-12 &&
             (central < best_central - 1e-15 ||
              (std::abs(central - best_central) <= 1e-15 && std::make_pair(i, j) < std::make_pair(best_i, best_j))));
        if (best_i < 0 || better) {
          best_i = i;
          best_j = j;
          best_score = score;
          best_central = central;
          best_plane = plane;
        }
      }
    }
    if (best_i >= 0) EmitPair(best_i, best_j, best_plane);
  }

  // Whether rel >= min holds for (i, j): between the primitives, or with small groups between every
  // two distinct members of g(i) and g(j).
  bool Holds(const RelationFn& rel, double min, int i, int j) const {
    if (!small_.used) return rel(P_[i], P_[j]) >= min;
    const std::vector<int>& start = small_.start;
    const std::vector<int>& members = small_.members;
    for (int ka = start[i]; ka < start[i + 1]; ++ka) {
      for (int kb = start[j]; kb < start[j + 1]; ++kb) {
        const int a = members[ka], b = members[kb];
        if (a != b && !(rel(P_[a], P_[b]) >= min)) return false;
      }
    }
    return true;
  }

  bool Related(int i, int j) const {
    if (mode_.coplanarity && !Holds(rel_.coplanarity, filter_.min_coplanarity, i, j)) return false;
    if (mode_.cocolority && !Holds(rel_.cocolority, filter_.min_cocolority, i, j)) return false;
    return true;
  }

  // Classifies candidate (i, j), i < j: 0 passes (plane filled), 1 degenerate, 2 rejected.
  int Classify(int i, int j, PairPlane* plane) {
    ++c_.pairs_examined;
    if (PlaneFromUnitPair(u_.X[i], u_.T[i], u_.X[j], u_.T[j], ega_, plane) != PairStatus::kOk) {
      ++c_.pairs_degenerate;
      return 1;
    }
    if ((mode_.coplanarity || mode_.cocolority) && !Related(i, j)) {
      ++c_.pairs_rejected;
      return 2;
    }
    ++c_.pairs_passing;
    return 0;
  }

  void EmitPair(int i, int j, const PairPlane& plane) {
    const int k = MakeEgas(plane, u_.X[i], u_.T[i], u_.X[j], u_.T[j], ega_, buf_);
    PairRecord r;
    r.i = i;
    r.j = j;
    r.id_i = P_[i].id;
    r.id_j = P_[j].id;
    r.group_i = P_[i].group;
    r.group_j = P_[j].group;
    r.first = static_cast<int>(c_.hypotheses);
    r.count = k;
    const int index = static_cast<int>(c_.pairs_emitted);
    for (int m = 0; m < k; ++m) buf_[m].pair = index;
    emit_(r, buf_, k);
    ++c_.pairs_emitted;
    c_.hypotheses += k;
    c_.hypotheses_skipped += kEgasPerPair - k;
  }

  const std::vector<GraspPrimitive>& P_;
  const FilterMode& mode_;
  const EgaParams& ega_;
  const FilterParams& filter_;
  const Relations& rel_;
  const FlatSmallGroups& small_;
  const UnitPrimitives& u_;
  GenerationCounts& c_;
  Emit& emit_;
  GraspHypothesis buf_[kEgasPerPair];
};

}  // namespace

template <class Emit>
GenerationCounts HypothesisGenerator::Run(const std::vector<GraspPrimitive>& P, const FilterMode& mode,
                                          const SmallGroups& small, Emit&& emit) const {
  GenerationCounts c;
  c.primitives = static_cast<std::int64_t>(P.size());
  const FlatSmallGroups flat = FlattenSmallGroups(small, static_cast<int>(P.size()), mode);
  const UnitPrimitives units = NormaliseDirections(P, mode, &c);
  PairSearch<std::remove_reference_t<Emit>> search(P, mode, ega_, filter_, relations_, flat, units, &c, emit);
  if (!mode.grouping || !filter_.one_per_group_pair) {
    search.EveryPair();
    if (mode.grouping) c.groups = CountGroups(P, units.eligible);
  } else {
    const GroupIndex groups = IndexGroups(P, units);
    c.groups = groups.count();
    search.OnePerGroupPair(groups);
  }
  return c;
}

void HypothesisGenerator::Generate(const std::vector<GraspPrimitive>& primitives, const FilterMode& mode,
                                   HypothesisSet* out, const SmallGroups& small_groups) const {
  out->mode = mode;
  out->hypotheses.clear();
  out->pairs.clear();
  // Without any filter the count is known (8 per non-degenerate pair): reserve it, so the buffer
  // never reallocates. Filtered modes grow as needed rather than reserve a bound they rarely reach.
  if (!mode.grouping && !mode.coplanarity && !mode.cocolority) {
    const std::size_t np = primitives.size() * (primitives.size() - (primitives.empty() ? 0 : 1)) / 2;
    out->hypotheses.reserve(kEgasPerPair * np);
    out->pairs.reserve(np);
  }
  out->counts = Run(primitives, mode, small_groups, [out](const PairRecord& r, const GraspHypothesis* h, int k) {
    out->pairs.push_back(r);
    out->hypotheses.insert(out->hypotheses.end(), h, h + k);
  });
}

GenerationCounts HypothesisGenerator::Count(const std::vector<GraspPrimitive>& primitives, const FilterMode& mode,
                                            const SmallGroups& small_groups) const {
  return Run(primitives, mode, small_groups, [](const PairRecord&, const GraspHypothesis*, int) {});
}

GenerationCounts HypothesisGenerator::Stream(const std::vector<GraspPrimitive>& primitives, const FilterMode& mode,
                                             const PairSink& sink, const SmallGroups& small_groups) const {
  return Run(primitives, mode, small_groups,
             [&sink](const PairRecord& r, const GraspHypothesis* h, int k) { sink(r, h, k); });
}

}  // namespace tb
