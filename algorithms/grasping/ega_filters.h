// Which primitive pairs become EGA hypotheses (docs/grasping.md, "Limiting the hypotheses"; Table II): the filter
// modes, the grouping rules and the relation measures they use.
//
// Modes (FilterMode): any combination of grouping (gr), co-planarity (pl) and co-colority (col); the
// paper's Table II has the eight, its Table I the four grouped ones; PaperFilterModes() gives the
// brief's five: none, gr, gr+pl, gr+col, gr+pl+col.
//   Without grouping: every unordered pair of valid primitives is a candidate; pl / col test the pair
//     itself: relation(Π_i, Π_j) >= threshold.
//   With grouping (the paper's constraints):
//     1. only primitives with large_group set and group >= 0 take part (MarkLargeGroups sets the flag
//        from the group sizes);
//     2. pl / col are tested between small groups: Π_i and Π_j are related iff every member of g(i) is
//        related to every member of g(j) (a primitive with itself is not tested). g(i) is Π_i's
//        small group, small_groups[i] ∪ {i} (the perception front end's {i} ∪ N(i)); without
//        small_groups, g(i) = {i};
//     3. one_per_group_pair (default, paper [A]'s "one EGA of each type per large group"): for every
//        unordered pair of large groups {G_a, G_b} (a = b too, if include_same_group) ONE
//        representative primitive pair, i ∈ G_a, j ∈ G_b, emits its 8 EGAs: the candidate that is
//        not degenerate, passes the relations, lies within max_pair_distance if any candidate does,
//        and then has the largest PairPlane::Conditioning()
//        (min sine × min perpendicular offset: well-defined plane, edges far apart across their
//        lines, e.g. opposite points of a rim or opposite box edges); ties (within 1e-12) go to the
//        pair whose plane centre P_p is nearest the mean of the two group centroids, then to the
//        lowest indices. Otherwise every candidate pair that passes emits.
// Degenerate pairs (ega.h PairStatus) are tested first and never reach the relations; they are
// counted, never emitted.
//
// Relations are injectable (Relations): each maps a pair to [0, 1] (1 = holds perfectly). The
// defaults, DefaultCoplanarity / DefaultCoColority, are defined below.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "algorithms/grasping/ega.h"

namespace tb {

struct FilterMode {
  bool grouping = false;
  bool coplanarity = false;
  bool cocolority = false;
};
inline bool operator==(const FilterMode& a, const FilterMode& b) {
  return a.grouping == b.grouping && a.coplanarity == b.coplanarity && a.cocolority == b.cocolority;
}
// "none", "gr", "pl", "col", "gr+pl", "gr+col", "pl+col", "gr+pl+col".
std::string ToString(const FilterMode& mode);
// Accepts ToString's names (terms in any order, '+'-separated). Throws std::invalid_argument naming
// the text and the accepted terms.
FilterMode ParseFilterMode(const std::string& text);
// none, gr, gr+pl, gr+col, gr+pl+col.
const std::array<FilterMode, 5>& PaperFilterModes();

// ---------------------------------------------------------------------------------------------
// Default relations.
// Co-planarity: the printed cop = 1 − |proj_{t_j×v}(t_i×v)| is unnormalised and inverted (docs/grasping.md, "Left
// open"). We use the dihedral angle δ ∈ [0, π/2] between the planes (t_i, v) and (t_j, v), v = X_i − X_j,
//   cop = 1 − (2/π) δ,   δ = atan2(|v| |det[t̂_i, t̂_j, v]|, |(t̂_i × v)·(t̂_j × v)|),
// 1 for coplanar line elements, 0 for perpendicular planes; independent of |v| and of the signs and
// norms of t. Pairs without a unique plane give 1 (they are geometrically coplanar; the generator
// skips them as degenerate before asking).
double DefaultCoplanarity(const GraspPrimitive& a, const GraspPrimitive& b);
// Co-colority of the facing sides: coc = 1 − |c_a − c_b|/√3 ∈ [0, 1], RGB clamped to [0, 1].
// The side of a that faces b is its left (colour[0]) if Γ_a·û > min_sine, its right (colour[2]) if
// Γ_a·û < −min_sine, u = X_b − X_a (likewise for b with −u); Γ = side, or if zero
// normalize(t × (X − viewpoint)). If either side is undecided (b lies along a's line, or Γ is
// undefined) no sides face each other: like sides are compared (a's left with b's side on the same
// side of Γ_a, i.e. b's left if Γ_a·Γ_b >= 0, else b's right, and the other pair) and averaged.
double DefaultCoColority(const GraspPrimitive& a, const GraspPrimitive& b, const Eigen::Vector3d& viewpoint,
                         double min_sine = 0.1);
// 1 − |c_a − c_b|/√3 with each channel clamped to [0, 1].
double ColourSimilarity(const Eigen::Vector3d& ca, const Eigen::Vector3d& cb);

using RelationFn = std::function<double(const GraspPrimitive&, const GraspPrimitive&)>;
struct Relations {
  RelationFn coplanarity;  // empty: DefaultCoplanarity
  RelationFn cocolority;   // empty: DefaultCoColority with EgaParams::viewpoint
};

struct FilterParams {
  double min_coplanarity = 0.9;  // pl holds iff cop >= this (0.9: dihedral angle <= 9°)
  double min_cocolority = 0.9;   // col holds iff coc >= this (0.9: RGB distance <= 0.17)
  bool one_per_group_pair = true;
  bool include_same_group = true;
  // The representative of a group pair is taken first among the pairs at most this far apart
  // (|d| [m]; the open jaws' reach: stroke 100 mm less 8 mm clearance per side), then among the
  // rest; <= 0: no preference (the largest Conditioning() alone, as before).
  double max_pair_distance = 0.084;
  void ValidateOrThrow() const;  // throws std::invalid_argument naming FilterParams.<field>
};

// small_groups[i]: the other members of Π_i's small group (indices into the primitive vector); empty
// vector = no small groups (g(i) = {i}); otherwise its size must equal the number of primitives.
using SmallGroups = std::vector<std::vector<int>>;

// Sets large_group = (group >= 0 and at least min_size primitives share the group id).
void MarkLargeGroups(std::vector<GraspPrimitive>* primitives, int min_size);

// ---------------------------------------------------------------------------------------------
// Output.
struct PairRecord {
  int i = -1, j = -1;        // primitive indices (i < j); Π_i is the pair's "first" (variant 0)
  int id_i = -1, id_j = -1;  // their GraspPrimitive::id
  int group_i = -1, group_j = -1;
  int first = 0, count = 0;  // hypotheses[first, first + count) belong to this pair
};

struct GenerationCounts {
  std::int64_t primitives = 0;          // input size
  std::int64_t invalid_primitives = 0;  // non-finite X or t, or |t| ≈ 0: take no part
  std::int64_t eligible = 0;            // valid and (with grouping) in a large group
  std::int64_t groups = 0;              // large groups among the eligible (grouping modes)
  std::int64_t group_pairs = 0;         // group pairs considered (grouping + one_per_group_pair)
  std::int64_t pairs_examined = 0;      // candidate primitive pairs
  std::int64_t pairs_degenerate = 0;    // skipped: coincident or collinear (no unique plane)
  std::int64_t pairs_rejected = 0;      // not degenerate, but a relation filter failed
  std::int64_t pairs_passing = 0;       // examined − degenerate − rejected
  std::int64_t pairs_emitted = 0;       // pairs that produced hypotheses (Table I's "tested" unit)
  std::int64_t hypotheses = 0;          // EGAs emitted (Table II)
  std::int64_t hypotheses_skipped = 0;  // EGAs of emitted pairs left out as undefined (ega.h MakeEgas)
};

struct HypothesisSet {
  FilterMode mode;
  std::vector<GraspHypothesis> hypotheses;  // grouped by pair, in pair order
  std::vector<PairRecord> pairs;
  GenerationCounts counts;
};

// Receives each emitted pair with its hypotheses (pair field = the pair's running index).
using PairSink = std::function<void(const PairRecord&, const GraspHypothesis*, int)>;

class HypothesisGenerator {
 public:
  // Validates both parameter sets (throws std::invalid_argument).
  explicit HypothesisGenerator(const EgaParams& ega = {}, const FilterParams& filter = {}, Relations relations = {});

  // Fills *out (its buffers are reused: clear, keep capacity). Throws std::invalid_argument if
  // small_groups has the wrong size or an index out of range (naming "small_groups[i][k]").
  void Generate(const std::vector<GraspPrimitive>& primitives, const FilterMode& mode, HypothesisSet* out,
                const SmallGroups& small_groups = {}) const;
  // The same counts without storing anything.
  GenerationCounts Count(const std::vector<GraspPrimitive>& primitives, const FilterMode& mode,
                         const SmallGroups& small_groups = {}) const;
  // The same, handing each emitted pair to sink instead of storing it.
  GenerationCounts Stream(const std::vector<GraspPrimitive>& primitives, const FilterMode& mode, const PairSink& sink,
                          const SmallGroups& small_groups = {}) const;

  const EgaParams& ega_params() const { return ega_; }
  const FilterParams& filter_params() const { return filter_; }

 private:
  template <class Emit>
  GenerationCounts Run(const std::vector<GraspPrimitive>& primitives, const FilterMode& mode,
                       const SmallGroups& small_groups, Emit&& emit) const;

  EgaParams ega_;
  FilterParams filter_;
  Relations relations_;
};

}  // namespace tb
