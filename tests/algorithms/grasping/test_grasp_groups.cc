// 3D grouping of grasp primitives (algorithms/grasping/grasp_groups.h) on hand-made contours: the
// closed-form collinearity, a straight line, a corner, a circle cut into arcs, and the input checks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "algorithms/grasping/grasp_groups.h"

namespace tb {
namespace {

using Catch::Matchers::WithinAbs;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

struct Contour {
  std::vector<Vector3d> X, t;
  std::vector<std::pair<int, int>> links;
  void Chain(int from, int to) {  // links between consecutive primitives from..to
    for (int i = from; i < to; ++i) links.emplace_back(i, i + 1);
  }
};

// n primitives 8 mm apart along direction d from p.
void Line(Contour* c, const Vector3d& p, const Vector3d& d, int n) {
  const int first = static_cast<int>(c->X.size());
  for (int i = 0; i < n; ++i) {
    c->X.push_back(p + 0.008 * i * d.normalized());
    c->t.push_back(d.normalized());
  }
  c->Chain(first, first + n - 1);
}

// The largest angle between the lines of two members of one group [deg].
double MaxSpreadDeg(const Contour& c, const GraspGroups& g, int group) {
  double worst = 0;
  for (size_t a = 0; a < c.X.size(); ++a) {
    for (size_t b = 0; b < c.X.size(); ++b) {
      if (g.group[a] != group || g.group[b] != group) continue;
      const double cs = std::min(1.0, std::abs(c.t[a].normalized().dot(c.t[b].normalized())));
      worst = std::max(worst, std::acos(cs) * 180.0 / kPi);
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("3D collinearity: closed-form cases", "[grasping][groups]") {
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY();
  // Both on the joining line: 1. One perpendicular to it, the other along it: 1 − sin 45°.
  CHECK_THAT(Collinearity3D({0, 0, 0}, x, {1, 0, 0}, -2 * x), WithinAbs(1.0, 1e-12));
  CHECK_THAT(Collinearity3D({0, 0, 0}, y, {1, 0, 0}, x), WithinAbs(1.0 - std::sin(kPi / 4), 1e-12));
  // Parallel lines side by side (both ⊥ v): 0.
  CHECK_THAT(Collinearity3D({0, 0, 0}, x, {0, 1, 0}, x), WithinAbs(0.0, 1e-12));
  // Both tilted 10° off v to the same side (α = 10° each): 1 − sin 10°.
  const Vector3d t(std::cos(10 * kPi / 180), std::sin(10 * kPi / 180), 0);
  CHECK_THAT(Collinearity3D({0, 0, 0}, t, {1, 0, 0}, t), WithinAbs(1.0 - std::sin(10 * kPi / 180), 1e-12));
  // Zero direction: 0; coincident points: |cos| of the directions.
  CHECK(Collinearity3D({0, 0, 0}, Vector3d::Zero(), {1, 0, 0}, x) == 0.0);
  CHECK_THAT(Collinearity3D({0, 0, 0}, x, {0, 0, 0}, y), WithinAbs(0.0, 1e-12));
}

TEST_CASE("a straight contour is one group, a corner splits it in two", "[grasping][groups]") {
  Contour c;
  Line(&c, {0, 0, 0}, {1, 0, 0}, 10);
  GraspGroups g = GroupGraspPrimitives(c.X, c.t, c.links);
  CHECK(g.num_groups == 1);
  CHECK(g.group_size[0] == 10);
  CHECK(g.links_kept == 9);
  CHECK(g.small[0] == std::vector<int>{1});
  CHECK(g.small[5] == (std::vector<int>{4, 6}));

  // An L: the second leg starts 8 mm beyond the first leg's end, turned by 90°. By default the link
  // across the corner fails the 3D collinearity test (col3 = 1 − sin 45° ≈ 0.29 < 0.7) and is dropped
  // before any union is tried: two groups, and the small groups do not see across the corner.
  Line(&c, {0.08, 0.0, 0}, {0, 1, 0}, 10);
  c.links.emplace_back(9, 10);
  g = GroupGraspPrimitives(c.X, c.t, c.links);
  CHECK(g.num_groups == 2);
  CHECK(g.group[0] == g.group[9]);
  CHECK(g.group[10] == g.group[19]);
  CHECK(g.group[0] != g.group[10]);
  CHECK(g.links_kept == 18);
  CHECK(g.unions_refused == 0);
  CHECK(std::find(g.small[9].begin(), g.small[9].end(), 10) == g.small[9].end());

  // With the 3D test off the corner link is a candidate, and the per-link turn limit (20° by
  // default) refuses the union; the small groups then see across the corner (they are
  // neighbourhoods, not groups).
  GraspGroupParams p;
  p.min_collinearity = 0.0;
  g = GroupGraspPrimitives(c.X, c.t, c.links, p);
  CHECK(g.num_groups == 2);
  CHECK(g.links_kept == 19);
  CHECK(g.unions_refused == 1);
  CHECK(std::find(g.small[9].begin(), g.small[9].end(), 10) != g.small[9].end());
  // The cumulative limit alone refuses it as well; with neither limit (both 90°) the corner joins them.
  p.max_link_turn_deg = 90.0;
  p.max_turn_deg = 60.0;
  CHECK(GroupGraspPrimitives(c.X, c.t, c.links, p).num_groups == 2);
  p.max_turn_deg = 90.0;
  CHECK(GroupGraspPrimitives(c.X, c.t, c.links, p).num_groups == 1);
}

TEST_CASE("a circle is cut into arcs that each turn by at most max_turn", "[grasping][groups]") {
  // A 40 mm rim (a cup) sampled every 10°: 36 primitives, tangent directions, a closed chain.
  Contour c;
  const double r = 0.04;
  for (int k = 0; k < 36; ++k) {
    const double a = k * 10.0 * kPi / 180;
    c.X.emplace_back(r * std::cos(a), r * std::sin(a), 0.1);
    c.t.emplace_back(-std::sin(a), std::cos(a), 0.0);
  }
  c.Chain(0, 35);
  c.links.emplace_back(35, 0);
  for (double turn : {30.0, 60.0, 90.0}) {
    INFO("max_turn " << turn);
    GraspGroupParams p;
    p.max_turn_deg = turn;
    const GraspGroups g = GroupGraspPrimitives(c.X, c.t, c.links, p);
    // Below 90° an arc spans at most max_turn of the circle (+ one 10° step), so there are at least
    // 360/(turn + 10°) arcs; two lines never differ by more than 90°, so 90° cuts nothing.
    const int at_least = turn < 90.0 ? static_cast<int>(std::ceil(360.0 / (turn + 10.0))) : 1;
    CHECK(g.num_groups >= at_least);
    CHECK(g.num_groups <= 36);
    for (int k = 0; k < g.num_groups; ++k) CHECK(MaxSpreadDeg(c, g, k) <= turn + 1e-9);
    int total = 0;
    for (int s : g.group_size) total += s;
    CHECK(total == 36);  // a partition
  }
}

TEST_CASE("with the defaults a smooth rim is one group and a square's corners cut it in four", "[grasping][groups]") {
  // A 100 mm rim (a plate) sampled every 5°: the tangent turns 5° per link, below the 20° corner limit.
  Contour rim;
  for (int k = 0; k < 72; ++k) {
    const double a = k * 5.0 * kPi / 180;
    rim.X.emplace_back(0.1 * std::cos(a), 0.1 * std::sin(a), 0.0);
    rim.t.emplace_back(-std::sin(a), std::cos(a), 0.0);
  }
  rim.Chain(0, 71);
  rim.links.emplace_back(71, 0);
  const GraspGroups g = GroupGraspPrimitives(rim.X, rim.t, rim.links);
  CHECK(g.num_groups == 1);
  CHECK(g.unions_refused == 0);
  // A square of four 10-primitive sides, each corner link turning by 90°.
  Contour sq;
  Line(&sq, {0, 0, 0}, {1, 0, 0}, 10);
  Line(&sq, {0.08, 0, 0}, {0, 1, 0}, 10);
  Line(&sq, {0.08, 0.08, 0}, {-1, 0, 0}, 10);
  Line(&sq, {0, 0.08, 0}, {0, -1, 0}, 10);
  for (int side = 0; side < 4; ++side) sq.links.emplace_back(side * 10 + 9, ((side + 1) % 4) * 10);
  GraspGroupParams p;
  p.max_link_distance = 0.02;
  // With the defaults, a corner link fails the 3D test first: each of its lines makes 45° with the line
  // joining them (col3 = 1 − sin 45° ≈ 0.29 < 0.7), so only the 4 × 9 links along the sides are kept.
  const GraspGroups s4 = GroupGraspPrimitives(sq.X, sq.t, sq.links, p);
  CHECK(s4.num_groups == 4);
  CHECK(s4.links_kept == 36);
  CHECK(s4.unions_refused == 0);
  for (int side = 0; side < 4; ++side)
    CHECK(s4.group_size[static_cast<size_t>(s4.group[static_cast<size_t>(side) * 10])] == 10);
  // With the 3D test off, the corner rule (max_link_turn_deg) cuts the same four corners.
  p.min_collinearity = 0.0;
  const GraspGroups c4 = GroupGraspPrimitives(sq.X, sq.t, sq.links, p);
  CHECK(c4.num_groups == 4);
  CHECK(c4.links_kept == 40);
  CHECK(c4.unions_refused == 4);
  CHECK(c4.group == s4.group);
}

TEST_CASE("grouping is independent of the order of the candidate links", "[grasping][groups]") {
  Contour c;
  for (int k = 0; k < 24; ++k) {
    const double a = k * 15.0 * kPi / 180;
    c.X.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a), 0);
    c.t.emplace_back(-std::sin(a), std::cos(a), 0);
  }
  c.Chain(0, 23);
  GraspGroupParams p;
  p.max_turn_deg = 60.0;  // the cumulative cut: the one rule whose outcome could depend on link order
  const GraspGroups ref = GroupGraspPrimitives(c.X, c.t, c.links, p);
  REQUIRE(ref.num_groups > 1);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<std::pair<int, int>> shuffled = c.links;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (auto& l : shuffled)
      if (rng() % 2) std::swap(l.first, l.second);
    const GraspGroups g = GroupGraspPrimitives(c.X, c.t, shuffled, p);
    CHECK(g.group == ref.group);
    CHECK(g.small == ref.small);
  }
}

TEST_CASE("links that are long, not 3D collinear, or bad input", "[grasping][groups]") {
  Contour c;
  Line(&c, {0, 0, 0}, {1, 0, 0}, 3);
  c.X.emplace_back(0.016, 0.0, 0.05);  // linked in the images, but 5 cm deeper: a stereo mismatch
  c.t.emplace_back(1, 0, 0);
  c.links.emplace_back(2, 3);
  GraspGroups g = GroupGraspPrimitives(c.X, c.t, c.links);
  CHECK(g.num_groups == 2);
  CHECK(g.group_size[g.group[0]] == 3);
  // With the 3D test on, a link between parallel side-by-side edges is refused.
  Contour s;
  s.X = {{0, 0, 0}, {0, 0.008, 0}};
  s.t = {{1, 0, 0}, {1, 0, 0}};
  s.links = {{0, 1}};
  GraspGroupParams p;
  CHECK(GroupGraspPrimitives(s.X, s.t, s.links, p).num_groups == 2);  // on by default (0.7)
  p.min_collinearity = 0.0;
  CHECK(GroupGraspPrimitives(s.X, s.t, s.links, p).num_groups == 1);  // off: the 2D link alone joins them

  CHECK_THROWS_WITH(GroupGraspPrimitives(s.X, s.t, {{0, 2}}), Catch::Matchers::Contains("candidates[0]"));
  CHECK_THROWS_AS(GroupGraspPrimitives(s.X, {s.t[0]}, {}), std::invalid_argument);
  GraspGroupParams bad;
  bad.max_turn_deg = 120;
  CHECK_THROWS_WITH(GroupGraspPrimitives(s.X, s.t, {}, bad), Catch::Matchers::Contains("max_turn_deg"));
  bad.max_turn_deg = 90;
  bad.max_link_turn_deg = -1;
  CHECK_THROWS_WITH(GroupGraspPrimitives(s.X, s.t, {}, bad), Catch::Matchers::Contains("max_link_turn_deg"));
}

}  // namespace tb
