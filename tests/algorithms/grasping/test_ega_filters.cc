// Filter modes, grouping rules and default relations (algorithms/grasping/ega_filters.h), with counts
// worked out by hand on a constructed primitive set.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "algorithms/grasping/ega_filters.h"

namespace tb {
namespace {

using Catch::Matchers::WithinAbs;
using Eigen::Vector3d;

GraspPrimitive Prim(const Vector3d& X, const Vector3d& t, int group = -1, int id = -1) {
  GraspPrimitive p;
  p.X = X;
  p.t = t;
  p.group = group;
  p.id = id;
  return p;
}

// ---------------------------------------------------------------------------------------------
// Default relations against hand-computed values.

TEST_CASE("default co-planarity: 1 coplanar, 0 perpendicular planes, 0.5 at 45°", "[ega_filters]") {
  const GraspPrimitive a = Prim(Vector3d(0, 0, 0), Vector3d::UnitX());
  // v = X_a − X_b = (0, −0.1, 0); plane (t_a, v) has normal ∝ z.
  CHECK_THAT(DefaultCoplanarity(a, Prim(Vector3d(0, 0.1, 0), Vector3d(1, 1, 0))), WithinAbs(1.0, 1e-12));
  // t_b = z: plane (t_b, v) has normal ∝ x, perpendicular: δ = 90°.
  CHECK_THAT(DefaultCoplanarity(a, Prim(Vector3d(0, 0.1, 0), Vector3d::UnitZ())), WithinAbs(0.0, 1e-12));
  // t_b = (x + z)/√2: (t_b × v) ∝ (z − x)... at 45° to the normal ∝ z: cop = 1 − (2/π)(π/4) = 0.5.
  CHECK_THAT(DefaultCoplanarity(a, Prim(Vector3d(0, 0.1, 0), Vector3d(1, 0, 1))), WithinAbs(0.5, 1e-12));
  // Independent of |v|, |t| and the sign of t.
  CHECK_THAT(DefaultCoplanarity(Prim(Vector3d::Zero(), -3.0 * Vector3d::UnitX()),
                                Prim(Vector3d(0, 7.0, 0), Vector3d(-2, 0, -2))),
             WithinAbs(0.5, 1e-12));
  // Degenerate (coincident centres, zero direction) counts as coplanar, never NaN.
  CHECK(DefaultCoplanarity(a, Prim(Vector3d::Zero(), Vector3d::UnitZ())) == 1.0);
  CHECK(DefaultCoplanarity(a, Prim(Vector3d(0, 1, 0), Vector3d::Zero())) == 1.0);
}

TEST_CASE("colour similarity: 1 − |Δc|/√3, clamped", "[ega_filters]") {
  CHECK(ColourSimilarity(Vector3d(0.2, 0.4, 0.6), Vector3d(0.2, 0.4, 0.6)) == 1.0);
  CHECK_THAT(ColourSimilarity(Vector3d::Zero(), Vector3d::Ones()), WithinAbs(0.0, 1e-15));
  CHECK_THAT(ColourSimilarity(Vector3d(0.5, 0.5, 0.5), Vector3d(0.6, 0.5, 0.5)),
             WithinAbs(1.0 - 0.1 / std::sqrt(3.0), 1e-12));
  CHECK_THAT(ColourSimilarity(Vector3d(-1, 0, 0), Vector3d(2, 0, 0)), WithinAbs(1.0 - 1.0 / std::sqrt(3.0), 1e-12));
}

TEST_CASE("default co-colority compares the sides that face each other", "[ega_filters]") {
  const Vector3d blue(0.1, 0.2, 0.9), wood(0.6, 0.45, 0.3);
  // Two parallel edges along x, 50 mm apart in y, Γ = +y for both: a's left (+y) side faces b, b's
  // right (−y) side faces a. The strip between them is blue.
  GraspPrimitive a = Prim(Vector3d(0, 0, 0), Vector3d::UnitX()), b = Prim(Vector3d(0, 0.05, 0), Vector3d::UnitX());
  a.side = b.side = Vector3d::UnitY();
  a.colour = {blue, blue, wood};
  b.colour = {wood, wood, blue};
  const Vector3d vp(0, -0.6, 0.6);
  CHECK_THAT(DefaultCoColority(a, b, vp), WithinAbs(1.0, 1e-12));
  // Same-named sides would compare blue with wood.
  CHECK(ColourSimilarity(a.colour[0], b.colour[0]) < 0.7);

  SECTION("Γ derived from the viewpoint when not given") {
    // Γ = normalize(t × (X − vp)) = x × (0, 0.6, −0.6)/|…| = (0, 0.6, 0.6)/|…|: has +y, so the same
    // sides as above face each other.
    GraspPrimitive a2 = a, b2 = b;
    a2.side = b2.side = Vector3d::Zero();
    CHECK_THAT(DefaultCoColority(a2, b2, vp), WithinAbs(1.0, 1e-12));
  }
  SECTION("b on a's own line: no facing sides, like sides averaged") {
    GraspPrimitive c = Prim(Vector3d(0.05, 0, 0), Vector3d::UnitX());
    c.side = Vector3d::UnitY();
    c.colour = {blue, blue, blue};
    // (a.left, c.left) = 1, (a.right = wood, c.right = blue) = 1 − |Δ|/√3.
    const double want = 0.5 * (1.0 + 1.0 - (wood - blue).norm() / std::sqrt(3.0));
    CHECK_THAT(DefaultCoColority(a, c, vp), WithinAbs(want, 1e-12));
    // With c's Γ reversed, c's right is on a's left: (a.left, c.right) = (blue, blue) and
    // (a.right, c.left) = (wood, wood) match, where same-named sides would not.
    c.side = -Vector3d::UnitY();
    c.colour = {wood, blue, blue};
    CHECK_THAT(DefaultCoColority(a, c, vp), WithinAbs(1.0, 1e-12));
  }
}

// ---------------------------------------------------------------------------------------------
// Modes.

TEST_CASE("filter mode names round-trip and bad names are reported", "[ega_filters]") {
  for (const char* name : {"none", "gr", "pl", "col", "gr+pl", "gr+col", "pl+col", "gr+pl+col"}) {
    CHECK(ToString(ParseFilterMode(name)) == name);
  }
  CHECK(ParseFilterMode("col+gr") == (FilterMode{true, false, true}));
  CHECK_THROWS_WITH(ParseFilterMode("gr+cl"), Catch::Contains("\"cl\" unknown"));
  CHECK_THROWS_WITH(ParseFilterMode("gr+gr"), Catch::Contains("repeated"));
  CHECK_THROWS_WITH(ParseFilterMode(""), Catch::Contains("filter mode"));
  const auto& paper = PaperFilterModes();
  CHECK(ToString(paper[0]) == "none");
  CHECK(ToString(paper[4]) == "gr+pl+col");
}

TEST_CASE("MarkLargeGroups applies the minimum size", "[ega_filters]") {
  std::vector<GraspPrimitive> p = {
      Prim(Vector3d::Zero(), Vector3d::UnitX(), 0), Prim(Vector3d::Zero(), Vector3d::UnitX(), 0),
      Prim(Vector3d::Zero(), Vector3d::UnitX(), 1), Prim(Vector3d::Zero(), Vector3d::UnitX(), -1)};
  MarkLargeGroups(&p, 2);
  CHECK(p[0].large_group);
  CHECK(p[1].large_group);
  CHECK_FALSE(p[2].large_group);
  CHECK_FALSE(p[3].large_group);
}

// ---------------------------------------------------------------------------------------------
// The constructed set. All primitives lie in the table plane z = 0 with directions in it, so every
// pair spans that plane and each of its 8 EGAs is defined. Only (4, 5) is degenerate (both along x,
// 30 mm apart on y = 0.12); every other pair has one direction at least 11° off its joining line
// (smallest: (1, 6) with sines 0.056 and 0.263).
//
//   i  X [m]          t         group  plane tag  colour tag  small group g(i)
//   0  (0.00, 0.00)   (1, 0)    0      A          r           {0, 1}
//   1  (0.03, 0.01)   (1, 0.5)  0      A          r           {0, 1, 2}
//   2  (0.06, 0.00)   (1, −0.5) 0      A          r           {1, 2}
//   3  (0.00, 0.10)   (0, 1)    1      A          r           {3, 4}
//   4  (0.05, 0.12)   (1, 0)    1      B          r           {3, 4, 5}
//   5  (0.08, 0.12)   (1, 0)    1      B          g           {4, 5}
//   6  (0.10, 0.05)   (1, 1)    2      B          r           {6, 7}
//   7  (0.12, 0.00)   (0, 1)    2      B          g           {6, 7}
//   8  (0.20, 0.20)   (1, −1)   3      A          g           {8}      group 3 has 1 member: not large
//
// The injected relations are exact: cop = 1 iff the plane tags match, coc = 1 iff the colour tags do.
struct TaggedSet {
  std::vector<GraspPrimitive> primitives;
  SmallGroups small{{1}, {0, 2}, {1}, {4}, {3, 5}, {4}, {7}, {6}, {}};
  std::vector<char> plane_tag{'A', 'A', 'A', 'A', 'B', 'B', 'B', 'B', 'A'};
  std::vector<char> colour_tag{'r', 'r', 'r', 'r', 'r', 'g', 'r', 'g', 'g'};
  TaggedSet() {
    const double xy[9][4] = {{0.00, 0.00, 1, 0}, {0.03, 0.01, 1, 0.5}, {0.06, 0.00, 1, -0.5},
                             {0.00, 0.10, 0, 1}, {0.05, 0.12, 1, 0},   {0.08, 0.12, 1, 0},
                             {0.10, 0.05, 1, 1}, {0.12, 0.00, 0, 1},   {0.20, 0.20, 1, -1}};
    const int group[9] = {0, 0, 0, 1, 1, 1, 2, 2, 3};
    for (int i = 0; i < 9; ++i) {
      primitives.push_back(Prim(Vector3d(xy[i][0], xy[i][1], 0), Vector3d(xy[i][2], xy[i][3], 0), group[i], 100 + i));
    }
    MarkLargeGroups(&primitives, 2);
  }
  // The relations look primitives up by id.
  Relations relations() const {
    Relations r;
    const auto pt = plane_tag, ct = colour_tag;
    r.coplanarity = [pt](const GraspPrimitive& a, const GraspPrimitive& b) {
      return pt[a.id - 100] == pt[b.id - 100] ? 1.0 : 0.0;
    };
    r.cocolority = [ct](const GraspPrimitive& a, const GraspPrimitive& b) {
      return ct[a.id - 100] == ct[b.id - 100] ? 1.0 : 0.0;
    };
    return r;
  }
};

struct Want {
  const char* mode;
  std::int64_t examined, degenerate, rejected, emitted;
};

void CheckCounts(const GenerationCounts& c, const Want& w) {
  INFO("mode " << w.mode);
  CHECK(c.pairs_examined == w.examined);
  CHECK(c.pairs_degenerate == w.degenerate);
  CHECK(c.pairs_rejected == w.rejected);
  CHECK(c.pairs_passing == w.examined - w.degenerate - w.rejected);
  CHECK(c.pairs_emitted == w.emitted);
  CHECK(c.hypotheses == 8 * w.emitted);
  CHECK(c.hypotheses_skipped == 0);
}

TEST_CASE("filter modes reduce the constructed set exactly as hand-counted", "[ega_filters]") {
  const TaggedSet set;
  SECTION("without grouping: every pair of the 9 primitives, relations on the pair itself") {
    const HypothesisGenerator gen({}, {}, set.relations());
    // none: C(9,2) = 36 pairs, (4,5) degenerate → 35 emit, 280 hypotheses (Table II's 8 per pair).
    // pl:   tag A {0,1,2,3,8} → C(5,2) = 10; tag B {4,5,6,7} → 6 − (4,5) = 5; 15 pass, 35 − 15 = 20 rejected.
    // col:  r {0,1,2,3,4,6} → 15; g {5,7,8} → 3; 18 pass, 17 rejected.
    // pl+col: A∩r {0,1,2,3} → 6, A∩g {8} → 0, B∩r {4,6} → 1, B∩g {5,7} → 1; 8 pass, 27 rejected.
    const Want want[] = {
        {"none", 36, 1, 0, 35}, {"pl", 36, 1, 20, 15}, {"col", 36, 1, 17, 18}, {"pl+col", 36, 1, 27, 8}};
    for (const Want& w : want) {
      const GenerationCounts c = gen.Count(set.primitives, ParseFilterMode(w.mode), set.small);
      CHECK(c.eligible == 9);
      CheckCounts(c, w);
    }
  }
  SECTION("grouping, every passing pair (one_per_group_pair = false)") {
    FilterParams fp;
    fp.one_per_group_pair = false;
    const HypothesisGenerator gen({}, fp, set.relations());
    // Eligible: 0–7 (8 is in a group of one). C(8,2) = 28 pairs, (4,5) degenerate, 27 left.
    // Small groups decide (every member of g(i) with every member of g(j)): a small group whose
    // members carry two different tags can never pass. Plane tags: g(3) = {A, B} and g(4) = {A, B, B}
    // are mixed; {0,1,2} are pure A, {5,6,7} pure B.
    //   gr+pl: pairs inside {0,1,2} (3) and inside {5,6,7} (3) → 6 pass, 21 rejected.
    // Colour tags: g(4) = {r, r, g}, g(5) = {r, g}, g(6) = g(7) = {r, g} are mixed; {0,1,2,3} pure r.
    //   gr+col: pairs inside {0,1,2,3} → 6 pass, 21 rejected.
    //   gr+pl+col: both → pairs inside {0,1,2} → 3 pass, 24 rejected.
    const Want want[] = {
        {"gr", 28, 1, 0, 27}, {"gr+pl", 28, 1, 21, 6}, {"gr+col", 28, 1, 21, 6}, {"gr+pl+col", 28, 1, 24, 3}};
    for (const Want& w : want) {
      const GenerationCounts c = gen.Count(set.primitives, ParseFilterMode(w.mode), set.small);
      CHECK(c.eligible == 8);
      CHECK(c.groups == 3);
      CheckCounts(c, w);
    }
    // Without small groups the relations apply to the pair itself: gr+pl passes the same-tag pairs of
    // 0–7: A {0,1,2,3} → 6, B {4,5,6,7} → 6 − 1 degenerate = 5 → 11.
    const GenerationCounts c = gen.Count(set.primitives, ParseFilterMode("gr+pl"));
    CheckCounts(c, {"gr+pl (no small groups)", 28, 1, 16, 11});
  }
  SECTION("grouping, one representative pair per group pair (default)") {
    const HypothesisGenerator gen({}, {}, set.relations());
    // Groups G0 = {0,1,2}, G1 = {3,4,5}, G2 = {6,7}; group pairs (0,0) (0,1) (0,2) (1,1) (1,2) (2,2) = 6.
    // They cover every pair of 0–7 once, so examined / degenerate / rejected are as above; a group
    // pair emits once if any of its pairs passes.
    //   gr: all 6 group pairs have a non-degenerate pair ((1,1) has (3,4), (3,5)) → 6.
    //   gr+pl: passing (0,1) (0,2) (1,2) ∈ (0,0); (5,6) (5,7) ∈ (1,2); (6,7) ∈ (2,2) → 3.
    //   gr+col: (0,1) (0,2) (1,2) ∈ (0,0); (0,3) (1,3) (2,3) ∈ (0,1) → 2.
    //   gr+pl+col: (0,1) (0,2) (1,2) ∈ (0,0) → 1.
    const Want want[] = {
        {"gr", 28, 1, 0, 6}, {"gr+pl", 28, 1, 21, 3}, {"gr+col", 28, 1, 21, 2}, {"gr+pl+col", 28, 1, 24, 1}};
    for (const Want& w : want) {
      HypothesisSet out;
      gen.Generate(set.primitives, ParseFilterMode(w.mode), &out, set.small);
      CHECK(out.counts.group_pairs == 6);
      CheckCounts(out.counts, w);
      CHECK(out.hypotheses.size() == static_cast<size_t>(8 * w.emitted));
    }
    // gr+pl+col's one pair is chosen among (0,1), (0,2), (1,2) by conditioning min(sin) · min(|n|):
    // (0,1): sines 0.3162, 0.1414, |d| = 0.03162 → 0.1414 · 0.004472 = 6.32e-4; (0,2): t_0 ∥ d → 0;
    // (1,2): sines 0.7071, 0.1414 → 6.32e-4. A tie of mirror images (about x = 0.03) whose plane
    // centres are equally far from G0's centroid (0.03, 0.0033): the lower indices win, (0,1).
    HypothesisSet out;
    gen.Generate(set.primitives, ParseFilterMode("gr+pl+col"), &out, set.small);
    REQUIRE(out.pairs.size() == 1);
    CHECK(out.pairs[0].i == 0);
    CHECK(out.pairs[0].j == 1);
    CHECK(out.pairs[0].id_i == 100);
    CHECK(out.pairs[0].id_j == 101);
  }
  SECTION("grouping without same-group pairs") {
    FilterParams fp;
    fp.include_same_group = false;
    const HypothesisGenerator gen({}, fp, set.relations());
    // Group pairs (0,1) (0,2) (1,2); pairs 3·3 + 3·2 + 3·2 = 21, none degenerate ((4,5) is inside G1).
    const GenerationCounts c = gen.Count(set.primitives, ParseFilterMode("gr"), set.small);
    CHECK(c.group_pairs == 3);
    CheckCounts(c, {"gr (cross-group only)", 21, 0, 0, 3});
  }
}

TEST_CASE("hypotheses are grouped per pair", "[ega_filters]") {
  const TaggedSet set;
  const HypothesisGenerator gen({}, {}, set.relations());
  HypothesisSet out;
  gen.Generate(set.primitives, FilterMode{}, &out);
  REQUIRE(out.pairs.size() == 35);
  REQUIRE(out.hypotheses.size() == 280);
  std::set<std::pair<int, int>> seen;
  int next = 0;
  for (size_t p = 0; p < out.pairs.size(); ++p) {
    const PairRecord& r = out.pairs[p];
    CHECK(r.i < r.j);
    CHECK(r.first == next);
    CHECK(r.count == 8);
    CHECK(seen.insert({r.i, r.j}).second);
    for (int k = r.first; k < r.first + r.count; ++k) CHECK(out.hypotheses[k].pair == static_cast<int>(p));
    next += r.count;
  }
  CHECK(seen.count({4, 5}) == 0);  // the degenerate pair is skipped
  // The buffers are reused: a second call into the same set gives the same result.
  gen.Generate(set.primitives, FilterMode{}, &out);
  CHECK(out.hypotheses.size() == 280);
  // Stream hands over the same pairs in the same order.
  int streamed = 0;
  gen.Stream(set.primitives, FilterMode{}, [&](const PairRecord& r, const GraspHypothesis* h, int k) {
    CHECK(r.i == out.pairs[streamed].i);
    CHECK(k == 8);
    CHECK(h[0].X_WE.isApprox(out.hypotheses[r.first].X_WE));
    ++streamed;
  });
  CHECK(streamed == 35);
}

TEST_CASE("the representative of a group pair is its best-conditioned pair", "[ega_filters]") {
  // Two parallel edges along x, 50 mm apart: G0 at y = 0, G1 at y = 0.05, x = 0, 0.02, 0.04.
  // Inside a group every pair is collinear (degenerate). Across, every pair has both perpendicular
  // offsets |n_k| = 0.05; directly opposite pairs have sines 1 (conditioning 0.05), diagonal ones
  // 0.05/√(0.05² + 0.02²) = 0.928 (0.0464) or less. Of the three opposite pairs the one whose centre
  // (0.02, 0.025) is the mean of the centroids wins: (1, 4).
  std::vector<GraspPrimitive> p;
  for (int g = 0; g < 2; ++g) {
    for (int k = 0; k < 3; ++k) p.push_back(Prim(Vector3d(0.02 * k, 0.05 * g, 0), Vector3d::UnitX(), g));
  }
  MarkLargeGroups(&p, 3);
  const HypothesisGenerator gen;
  HypothesisSet out;
  gen.Generate(p, ParseFilterMode("gr"), &out);
  // Group pairs (0,0), (0,1), (1,1): 3 + 9 + 3 = 15 pairs, the 6 inside groups degenerate.
  CHECK(out.counts.pairs_examined == 15);
  CHECK(out.counts.pairs_degenerate == 6);
  REQUIRE(out.pairs.size() == 1);
  CHECK(out.pairs[0].i == 1);
  CHECK(out.pairs[0].j == 4);
  // Its EGA5 straddles both edges: TCP above the middle, closing along y.
  const GraspHypothesis& wide = out.hypotheses[7];
  CHECK(wide.type == EgaType::kWide);
  CHECK((wide.X_WE.translation() - Vector3d(0.02, 0.025, -0.005)).norm() < 1e-12);
  CHECK_THAT(std::abs(wide.X_WE.linear().col(1).y()), WithinAbs(1.0, 1e-12));
}

TEST_CASE("default relations through the generator on a box top and a side edge", "[ega_filters]") {
  // G0: front top edge of a box (y = 0, z = 0.1, along x); G1: back top edge (y = 0.06); G2: a
  // red vertical stick at (0.2, 0.2), z = 0 … 0.04, well away. Colours: box green inside, wood
  // outside; Γ = normalize(t × (X − viewpoint)) for all.
  const Vector3d green(0.2, 0.6, 0.25), wood(0.6, 0.45, 0.3), red(0.8, 0.1, 0.1);
  std::vector<GraspPrimitive> p;
  for (int k = 0; k < 3; ++k) {
    GraspPrimitive a = Prim(Vector3d(0.02 * k, 0, 0.1), Vector3d::UnitX(), 0);
    // Γ of a front edge along +x seen from (0, −0.6, 0.6) has +y/+z: left = the box side (green).
    a.colour = {green, green, wood};
    p.push_back(a);
  }
  for (int k = 0; k < 3; ++k) {
    GraspPrimitive b = Prim(Vector3d(0.02 * k, 0.06, 0.1), Vector3d::UnitX(), 1);
    b.colour = {wood, green, green};  // back edge: the box lies on its −y (right) side
    p.push_back(b);
  }
  for (int k = 0; k < 3; ++k) {
    GraspPrimitive c = Prim(Vector3d(0.2, 0.2, 0.02 * k), Vector3d::UnitZ(), 2);
    c.colour = {red, red, red};
    p.push_back(c);
  }
  MarkLargeGroups(&p, 3);
  FilterParams fp;
  fp.one_per_group_pair = false;
  const HypothesisGenerator gen({}, fp);
  // 9 primitives, C(9,2) = 36 pairs; degenerate: the 3 pairs inside each group (collinear) → 9.
  // Left: 9 front–back pairs, coplanar (z = 0.1) with facing sides green–green (e.g. (0, 5):
  // Γ_0·û = 0.53 > 0.1, the left side), and 18 pairs with the stick, which is skew to both edge lines:
  // for (0, 6), v = (−0.2, −0.2, 0.1), the planes' normals (0, −0.1, −0.2) and (0.2, −0.2, 0) give
  // cos δ = 0.32, δ = 72°, cop = 0.2; the largest cos δ over the 18 is 0.48 ((3, 6): δ = 62°,
  // cop = 0.32), far below 0.9; red against
  // green or wood gives coc <= 0.75 (facing or averaged).
  const GenerationCounts pl = gen.Count(p, ParseFilterMode("gr+pl"));
  CHECK(pl.pairs_degenerate == 9);
  CHECK(pl.pairs_passing == 9);
  const GenerationCounts col = gen.Count(p, ParseFilterMode("gr+col"));
  CHECK(col.pairs_passing == 9);
  const GenerationCounts both = gen.Count(p, ParseFilterMode("gr+pl+col"));
  CHECK(both.pairs_passing == 9);
  CHECK(both.hypotheses == 72);
}

TEST_CASE("bad inputs are reported with the field", "[ega_filters]") {
  const TaggedSet set;
  const HypothesisGenerator gen;
  SmallGroups wrong_size(3);
  CHECK_THROWS_WITH(gen.Count(set.primitives, ParseFilterMode("gr+pl"), wrong_size),
                    Catch::Contains("small_groups has 3 entries"));
  SmallGroups bad = set.small;
  bad[2] = {1, 42};
  CHECK_THROWS_WITH(gen.Count(set.primitives, ParseFilterMode("gr+pl"), bad),
                    Catch::Contains("small_groups[2][1] = 42"));
  FilterParams fp;
  fp.min_coplanarity = 1.5;
  CHECK_THROWS_WITH(HypothesisGenerator({}, fp), Catch::Contains("FilterParams.min_coplanarity"));
}

}  // namespace
}  // namespace tb
