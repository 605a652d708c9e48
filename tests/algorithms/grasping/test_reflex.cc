// The reflex pipeline (algorithms/grasping/reflex.h) without GL or MuJoCo: the EGA rule on hand-made
// pairs, the embodiment check against the support plane, the normal-sign option, the representative
// pair within the jaws' reach, and a whole Plan() on synthetic contours.
#include <catch2/catch.hpp>

#include <cmath>

#include "algorithms/grasping/reflex.h"

namespace tb {
namespace {

using Eigen::Vector3d;

GraspPrimitive Prim(const Vector3d& X, const Vector3d& t) {
  GraspPrimitive p;
  p.X = X;
  p.t = t;
  return p;
}

// The EGA the rule picks for a pair, and whether it was feasible.
GraspHypothesis Choose(const ReflexPipeline& r, const GraspPrimitive& a, const GraspPrimitive& b, bool* feasible) {
  std::array<GraspHypothesis, kEgasPerPair> h;
  PairStatus st;
  const int n = GenerateEgas(a, b, r.params().ega, &h, &st);
  REQUIRE(st == PairStatus::kOk);
  PairPlane plane;
  REQUIRE(PlaneFromPair(a, b, r.params().ega, &plane) == PairStatus::kOk);
  const int k = r.ChooseEga(a, b, plane, h.data(), n, feasible);
  REQUIRE(k >= 0);
  return h[static_cast<size_t>(k)];
}

// A straight edge of n primitives 8 mm apart, as perception would hand it over, linked in order.
void AddEdge(ReflexInput* in, const Vector3d& p, const Vector3d& d, int n) {
  const int first = static_cast<int>(in->primitives.size());
  for (int i = 0; i < n; ++i) {
    in->primitives.push_back(Prim(p + 0.008 * i * d.normalized(), d));
    if (i > 0) in->links.emplace_back(first + i - 1, first + i);
  }
}

}  // namespace

TEST_CASE("the fit rule: EGA5 across two facing edges that fit the open jaws, from above", "[grasping][reflex]") {
  const ReflexPipeline r{ReflexParams{}};
  bool feasible = false;
  // Two opposite top edges of a 60 mm box, 0.1 m up: a horizontal plane, approach from above.
  const GraspHypothesis h = Choose(r, Prim({0, 0, 0.1}, {1, 0, 0}), Prim({0, 0.06, 0.1}, {1, 0, 0}), &feasible);
  CHECK(h.type == EgaType::kWide);
  CHECK(feasible);
  CHECK(h.X_WE.linear().col(2).z() < -0.99);  // straight down
}

TEST_CASE("the fit rule: EGA1 on the higher edge when the pair is wider than the jaws", "[grasping][reflex]") {
  const ReflexPipeline r{ReflexParams{}};
  bool feasible = false;
  // Two rim points of a 200 mm bowl 4 cm up, the far one 1 mm higher: too far apart for EGA5.
  const GraspPrimitive a = Prim({0, -0.1, 0.039}, {1, 0, 0}), b = Prim({0, 0.1, 0.040}, {1, 0, 0});
  const GraspHypothesis h = Choose(r, a, b, &feasible);
  CHECK(h.type == EgaType::kPinch);
  CHECK(h.variant == 1);  // on b, the higher one
  CHECK(feasible);
  // Close enough, but the two edges run along the joining line (two pieces of one contour, 30° off it):
  // not "facing", so no EGA5 either.
  const Vector3d t(std::cos(0.5236), std::sin(0.5236), 0);
  const GraspHypothesis h2 = Choose(r, Prim({0, 0, 0.1}, t), Prim({0.05, 0.0, 0.1}, {1, 0.01, 0}), &feasible);
  CHECK(h2.type != EgaType::kWide);
}

TEST_CASE("the fit rule avoids grasps whose gripper would reach below the table", "[grasping][reflex]") {
  ReflexParams p;
  const ReflexPipeline r{p};
  // A plane through two edges 2 mm above the table, seen from the front (a vertical plane facing the
  // cameras): every side approach puts the fingers into the table.
  const GraspPrimitive a = Prim({-0.03, 0, 0.002}, {0, 0, 1}), b = Prim({0.03, 0, 0.002}, {0, 0, 1});
  std::array<GraspHypothesis, kEgasPerPair> h;
  const int n = GenerateEgas(a, b, p.ega, &h);
  REQUIRE(n == kEgasPerPair);
  int below = 0;
  for (int k = 0; k < n; ++k) below += r.AboveFloor(h[static_cast<size_t>(k)]) ? 0 : 1;
  CHECK(below > 0);
  bool feasible = true;
  const GraspHypothesis c = Choose(r, a, b, &feasible);
  // Whatever it chose is feasible if any EGA was, and infeasible choices are flagged.
  CHECK(feasible == r.AboveFloor(c));
  // A TCP 1 cm above the table approaching from the side, closing vertically: the lower finger and the
  // palm (±75 mm along the closing line) reach below the table; 9 cm up they clear it.
  GraspHypothesis side;
  side.X_WE.linear() << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // z = +x (approach), x = +y, y = +z
  side.X_WE.translation() = Vector3d(0, 0, 0.01);
  side.opening = 0.04;  // the fingers reach 20 + 18 mm above and below the TCP along y = z_world
  CHECK_FALSE(r.AboveFloor(side));
  side.X_WE.translation().z() = 0.05;
  CHECK_FALSE(r.AboveFloor(side));  // the fingers clear, the palm does not
  side.X_WE.translation().z() = 0.09;
  CHECK(r.AboveFloor(side));
}

TEST_CASE("rule 'first' takes the pair's first EGA whatever the geometry", "[grasping][reflex]") {
  ReflexParams p;
  p.choice = EgaChoice::kFirst;
  const ReflexPipeline r{p};
  bool feasible = false;
  const GraspHypothesis h = Choose(r, Prim({0, 0, 0.1}, {1, 0, 0}), Prim({0, 0.06, 0.1}, {1, 0, 0}), &feasible);
  CHECK(h.type == EgaType::kPinch);
  CHECK(h.variant == 0);
  EgaChoice c;
  CHECK(ParseEgaChoice("first", &c));
  CHECK(c == EgaChoice::kFirst);
  CHECK_FALSE(ParseEgaChoice("best", &c));
}

TEST_CASE("normal sign: the paper's as-computed normal follows the pair order", "[grasping][reflex]") {
  EgaParams cam, raw;
  raw.normal_sign = NormalSign::kAsComputed;
  const GraspPrimitive a = Prim({0, 0, 0.1}, {1, 0, 0}), b = Prim({0, 0.06, 0.1}, {1, 0, 0});
  PairPlane p_ab, p_ba, c_ab, c_ba;
  REQUIRE(PlaneFromPair(a, b, raw, &p_ab) == PairStatus::kOk);
  REQUIRE(PlaneFromPair(b, a, raw, &p_ba) == PairStatus::kOk);
  REQUIRE(PlaneFromPair(a, b, cam, &c_ab) == PairStatus::kOk);
  REQUIRE(PlaneFromPair(b, a, cam, &c_ba) == PairStatus::kOk);
  // As computed: n = t1 × d summed, so swapping the pair flips it; towards the cameras it does not.
  CHECK((p_ab.n_p + p_ba.n_p).norm() < 1e-12);
  CHECK(p_ab.orientation == 1.0);
  CHECK((c_ab.n_p - c_ba.n_p).norm() < 1e-12);
  CHECK(c_ab.n_p.z() > 0.99);  // cameras above: up
  CHECK(std::string(ToString(NormalSign::kAsComputed)) == "as_computed");
}

TEST_CASE("the representative of a group pair lies within the jaws' reach when one does", "[grasping][reflex]") {
  // An L with a gap: 20 cm along x, then 20 cm along y from its end. Conditioning grows with the
  // distance from the corner, so without the reach preference the two far ends win (|d| ≈ 0.28 m).
  std::vector<GraspPrimitive> P;
  for (int i = 0; i < 25; ++i) {
    GraspPrimitive a = Prim({0.008 * i, 0, 0.1}, {1, 0, 0}), b = Prim({0.2, 0.01 + 0.008 * i, 0.1}, {0, 1, 0});
    a.group = 0, b.group = 1;
    a.large_group = b.large_group = true;
    P.push_back(a);
    P.push_back(b);
  }
  FilterParams near;
  FilterParams far;
  far.max_pair_distance = 0;
  HypothesisSet s1, s2;
  HypothesisGenerator(EgaParams{}, near).Generate(P, ParseFilterMode("gr"), &s1);
  HypothesisGenerator(EgaParams{}, far).Generate(P, ParseFilterMode("gr"), &s2);
  REQUIRE(s1.pairs.size() == 1);  // a straight edge with itself is degenerate
  REQUIRE(s2.pairs.size() == 1);
  for (const PairRecord& r : s1.pairs) CHECK((P[r.i].X - P[r.j].X).norm() <= 0.084);
  double farthest = 0;
  for (const PairRecord& r : s2.pairs) farthest = std::max(farthest, (P[r.i].X - P[r.j].X).norm());
  CHECK(farthest > 0.084);
  FilterParams bad;
  bad.max_pair_distance = std::nan("");
  CHECK_THROWS_WITH(bad.ValidateOrThrow(), Catch::Matchers::Contains("max_pair_distance"));
}

TEST_CASE("Plan: the box top's four edges become four groups, every pair gets one EGA", "[grasping][reflex]") {
  // The top of a 60 × 60 mm box at 0.1 m: four straight edges of 8 primitives, not linked at the
  // corners (a corner is a 90° turn), plus one isolated primitive.
  ReflexInput in;
  AddEdge(&in, {0, 0, 0.1}, {1, 0, 0}, 8);
  AddEdge(&in, {0.064, 0.004, 0.1}, {0, 1, 0}, 8);
  AddEdge(&in, {0, 0.064, 0.1}, {1, 0, 0}, 8);
  AddEdge(&in, {-0.004, 0.004, 0.1}, {0, 1, 0}, 8);
  in.primitives.push_back(Prim({0.3, 0.3, 0.1}, {0, 0, 1}));
  const ReflexPipeline r{ReflexParams{}};
  const ReflexPlan plan = r.Plan(in, {ParseFilterMode("gr"), ParseFilterMode("gr+pl")});
  CHECK(plan.groups.num_groups == 5);
  CHECK(plan.large_groups == 4);  // the isolated primitive is below min_group_size
  for (const GraspPrimitive& g : plan.input.primitives) CHECK(g.group >= 0);
  REQUIRE(plan.modes.size() == 2);
  const ModePlan& gr = plan.modes[0];
  // 4 groups: C(4, 2) + 4 same-group pairs, minus the straight edges with themselves (collinear:
  // degenerate): 6 pairs.
  CHECK(gr.set.pairs.size() == 6);
  CHECK(gr.chosen.size() == gr.set.pairs.size());
  int wide = 0;
  for (size_t k = 0; k < gr.chosen.size(); ++k) {
    const PairRecord& pr = gr.set.pairs[k];
    REQUIRE(gr.chosen[k] >= pr.first);
    REQUIRE(gr.chosen[k] < pr.first + pr.count);
    wide += gr.set.hypotheses[static_cast<size_t>(gr.chosen[k])].type == EgaType::kWide;
    CHECK(gr.feasible[k]);
  }
  CHECK(wide >= 2);  // the two pairs of opposite edges
  // Table II counts: the executed modes' counts equal their sets', the others are counted.
  CHECK(plan.counts[4].pairs_emitted == static_cast<std::int64_t>(gr.set.pairs.size()));
  CHECK(plan.counts[0].pairs_examined == 33 * 32 / 2);
}

// Multiple stereo hypotheses (docs/primitives_stereo.md §Multiple hypotheses): the reflex reads one
// 3D primitive per left primitive, rank 0, whatever alternatives the perception carries.
TEST_CASE("reflex input takes rank-0 hypotheses only", "[grasping][reflex][hypotheses]") {
  StereoPerception per;
  per.left.resize(2);
  per.right.resize(3);
  auto prim = [](int left, int right, int rank, double z) {
    Primitive3D p;
    p.X = Vector3d(0.0, 0.0, z);
    p.t = Vector3d(1, 0, 0);
    p.left = left, p.right = right, p.hypothesis_rank = rank;
    return p;
  };
  per.primitives = {prim(0, 0, 0, 0.8), prim(1, 1, 0, 0.9), prim(0, 2, 1, 0.5)};  // the last: an alternative of left 0
  StereoCalibration calib;                                                        // X_WC1 = identity
  const ReflexInput in = ReflexInputFromStereo(per, calib, std::nullopt, false);
  REQUIRE(in.primitives.size() == 2);
  CHECK(in.source == std::vector<int>{0, 1});
  CHECK(in.primitives[0].X.z() == Approx(0.8));
  // With the alternative as the only primitive, nothing reaches the reflex.
  per.primitives = {prim(0, 2, 1, 0.5)};
  CHECK(ReflexInputFromStereo(per, calib, std::nullopt, false).primitives.empty());
}

}  // namespace tb
