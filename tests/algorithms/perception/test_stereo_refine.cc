// The sub-pixel search (StereoMatchParams.subpixel_reach) and the disparity vote along the left
// contours (ContourDisparityVote), against independent references: a closed-form texture shifted by
// a known non-integer disparity, and hand-built hypotheses whose right answer is known.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "algorithms/perception/stereo_matching.h"

namespace tb {
namespace {

// A smooth closed-form texture: right(x, y) = left(x + d, y) exactly (before 8-bit rounding).
double Texture(double x, double y) {
  return 128 + 45 * std::sin(0.31 * x + 0.23 * y) + 35 * std::cos(0.19 * x - 0.27 * y) + 20 * std::sin(0.53 * x);
}

StereoImages ShiftedPair(cv::Size size, double d) {
  StereoImages im;
  im.left.create(size, CV_8UC1);
  im.right.create(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      im.left.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(Texture(x, y));
      im.right.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(Texture(x + d, y));
    }
  return im;
}

Primitive2D Prim(double x, double y, double theta = M_PI / 2) {
  Primitive2D p;
  p.pos = {x, y};
  p.theta = theta;
  p.rho = 11;
  p.phase = M_PI / 2;
  return p;
}

StereoHypothesis Hyp(int left, int right, double x_left, double y, double disparity, double distance) {
  StereoHypothesis h;
  h.left = left;
  h.right = right;
  h.disparity = disparity;
  h.right_point = {x_left - disparity, y};
  h.distance = distance;
  h.internal_confidence = 1 - distance;
  return h;
}

// One hypothesis per left primitive.
StereoMatches OnePerLeft(const std::vector<StereoHypothesis>& hyps) {
  StereoMatches m;
  m.first.push_back(0);
  for (const StereoHypothesis& h : hyps) {
    m.hypotheses.push_back(h);
    m.first.push_back(static_cast<int>(m.hypotheses.size()));
    m.best.push_back(static_cast<int>(m.hypotheses.size()) - 1);
  }
  return m;
}

void CheckInvariants(const StereoMatches& m, int nl) {
  REQUIRE(static_cast<int>(m.first.size()) == nl + 1);
  REQUIRE(static_cast<int>(m.best.size()) == nl);
  CHECK(m.first.back() == static_cast<int>(m.hypotheses.size()));
  for (int i = 0; i < nl; ++i) {
    CHECK(m.first[i] <= m.first[i + 1]);
    for (int h = m.first[i]; h < m.first[i + 1]; ++h) {
      CHECK(m.hypotheses[h].left == i);
      if (h > m.first[i]) CHECK(m.hypotheses[h - 1].distance <= m.hypotheses[h].distance);
    }
    if (m.best[i] >= 0) CHECK((m.best[i] >= m.first[i] && m.best[i] < m.first[i + 1]));
  }
}

}  // namespace

TEST_CASE("Sub-pixel search: recovers a known non-integer shift from a start up to 2.5 px off",
          "[perception][stereo][subpixel]") {
  const double d = 17.35;  // the true disparity
  const StereoImages im = ShiftedPair({160, 80}, d);
  const double offset = GENERATE(-2.4, -1.6, 0.3, 1.9, 2.5);
  std::vector<Primitive2D> L = {Prim(80.0, 40.0), Prim(101.6, 31.0)};
  std::vector<StereoHypothesis> hyps;
  hyps.reserve(2);
  for (int i = 0; i < 2; ++i) hyps.push_back(Hyp(i, 0, L[i].pos.x, L[i].pos.y, d + offset, 0.1));
  StereoMatchParams p;
  // The parabola through costs of linearly interpolated windows is biased towards whole pixels
  // (observed up to 0.22 px at this fractional part, 0.35, also from a start 0.3 px off, where the
  // search changes nothing): the bound is 0.25 px, against starts up to 2.5 px off.
  SECTION("reach 3 finds the shift to a quarter of a pixel") {
    p.subpixel_reach = 3;
    p.subpixel_sides = GENERATE(false, true);
    StereoMatches m = OnePerLeft(hyps);
    RefineSubpixel(L, p, im, {0, 1}, &m);
    for (int i = 0; i < 2; ++i) {
      INFO("offset " << offset << " primitive " << i << " refined " << m.hypotheses[i].disparity);
      CHECK(m.hypotheses[i].disparity == Approx(d).margin(0.25));
      // right_point and disparity stay consistent: x_left − x* = disparity.
      CHECK(L[i].pos.x - m.hypotheses[i].right_point.x == Approx(m.hypotheses[i].disparity).margin(1e-9));
    }
  }
  SECTION("reach 1 (the parabola through x* +- 1, moves of at most 0.75 px) cannot reach it") {
    p.subpixel_reach = 1;
    StereoMatches m = OnePerLeft(hyps);
    RefineSubpixel(L, p, im, {0, 1}, &m);
    for (int i = 0; i < 2; ++i) {
      const double moved = std::abs(m.hypotheses[i].disparity - (d + offset));
      CHECK(moved <= 0.75 + 1e-9);
      if (std::abs(offset) > 1.5) CHECK(std::abs(m.hypotheses[i].disparity - d) > 0.5);
    }
  }
}

TEST_CASE("Contour vote: re-selects, drops and rescues by the neighbours' consensus", "[perception][stereo][vote]") {
  // Seven left primitives on one vertical contour at x = 100, y = 40, 43, …, 58, each linked to those
  // up to two places away, plus an isolated one. The contour is at disparity 20.
  std::vector<Primitive2D> L;
  L.reserve(8);
  for (int k = 0; k < 7; ++k) L.push_back(Prim(100, 40 + 3 * k));
  L.push_back(Prim(200, 40));  // isolated
  const int nl = static_cast<int>(L.size());
  std::vector<std::vector<int>> nb(nl);
  for (int k = 0; k < 7; ++k)
    for (int j = k - 2; j <= k + 2; ++j)
      if (j != k && j >= 0 && j < 7) nb[k].push_back(j);
  // Per primitive, hypotheses in ascending d_m. The votes (neighbours within two links; a primitive
  // needs >= 2 agreeing within 1.5 px and more than half): 0 and 3 and 6 see no consensus; 2 sees
  // 20, 20.3, 19.8 (and 41); 4 sees 35, 19.8, 20.1; 5 sees 19.8, 41, 20.1.
  StereoMatches m;
  m.first.push_back(0);
  const auto add = [&](int i, const std::vector<std::pair<double, double>>& disp_dist, int best) {
    for (auto [dd, dm] : disp_dist) m.hypotheses.push_back(Hyp(i, 0, L[i].pos.x, L[i].pos.y, dd, dm));
    m.first.push_back(static_cast<int>(m.hypotheses.size()));
    m.best.push_back(best < 0 ? -1 : m.first[i] + best);
  };
  add(0, {{20.0, 0.1}}, 0);
  add(1, {{20.3, 0.1}}, 0);
  add(2, {{35.0, 0.1}, {20.4, 0.2}}, 0);  // wrong best, a right alternative: re-selected
  add(3, {{19.8, 0.1}}, 0);
  add(4, {{41.0, 0.1}}, 0);                // wrong, nothing near the consensus: dropped
  add(5, {{27.0, 0.1}, {19.9, 0.3}}, -1);  // unmatched by FilterMatches: rescued with 19.9
  add(6, {{20.1, 0.1}}, 0);
  add(7, {{55.0, 0.1}}, 0);  // isolated: no votes, unchanged
  CheckInvariants(m, nl);
  StereoMatchParams p;
  p.contour_vote = true;
  p.vote_min_support = 2;
  SECTION("off: nothing changes") {
    StereoMatches c = m;
    StereoMatchParams off;
    off.contour_vote = false;
    CHECK(ContourDisparityVote(L, {}, nb, off, StereoImages{}, &c) == 0);
    CHECK(c.best == m.best);
  }
  SECTION("re-select, drop, rescue") {
    StereoMatches c = m;
    CHECK(ContourDisparityVote(L, {}, nb, p, StereoImages{}, &c) == 3);
    CheckInvariants(c, nl);
    CHECK(c.best[0] == m.best[0]);
    CHECK(c.best[1] == m.best[1]);
    REQUIRE(c.best[2] >= 0);
    CHECK(c.hypotheses[c.best[2]].disparity == Approx(20.4));
    CHECK(c.best[3] == m.best[3]);
    CHECK(c.best[4] == -1);
    REQUIRE(c.best[5] >= 0);
    CHECK(c.hypotheses[c.best[5]].disparity == Approx(19.9));
    CHECK(c.best[6] == m.best[6]);
    CHECK(c.best[7] == m.best[7]);
  }
  SECTION("vote_drop and vote_rescue off") {
    p.vote_drop = false;
    p.vote_rescue = false;
    StereoMatches c = m;
    CHECK(ContourDisparityVote(L, {}, nb, p, StereoImages{}, &c) == 1);
    CHECK(c.hypotheses[c.best[2]].disparity == Approx(20.4));
    CHECK(c.best[4] == m.best[4]);
    CHECK(c.best[5] == -1);
  }
  SECTION("no majority, no vote: two neighbours at 20 and two at 30") {
    std::vector<std::vector<int>> star(nl);
    star[4] = {0, 1, 2, 3};
    StereoMatches c = m;
    c.hypotheses[c.best[0]].disparity = 30;
    c.hypotheses[c.best[1]].disparity = 30.2;
    c.best[2] = c.first[2] + 1;  // 20.4
    CHECK(ContourDisparityVote(L, {}, star, p, StereoImages{}, &c) == 0);
    CHECK(c.best[4] == m.best[4]);
  }
}

TEST_CASE(
    "Contour vote with vote_search: a primitive without a candidate near the consensus gets one from the "
    "patch cost",
    "[perception][stereo][vote]") {
  const double d = 23.6;
  const StereoImages im = ShiftedPair({200, 100}, d);
  std::vector<Primitive2D> L, R;
  for (int k = 0; k < 5; ++k) {
    L.push_back(Prim(120.3, 30 + 4 * k));
    R.push_back(Prim(120.3 - d + 0.4, 30 + 4 * k));  // right primitives near the true correspondences
  }
  std::vector<std::vector<int>> nb(5);
  for (int k = 0; k < 5; ++k) {
    if (k > 0) nb[k].push_back(k - 1);
    if (k < 4) nb[k].push_back(k + 1);
  }
  std::vector<StereoHypothesis> hyps;
  hyps.reserve(5);
  for (int k = 0; k < 5; ++k) hyps.push_back(Hyp(k, k, L[k].pos.x, L[k].pos.y, k == 2 ? 51.0 : d + 0.1, 0.2));
  StereoMatches m = OnePerLeft(hyps);
  StereoMatchParams p;
  p.contour_vote = true;
  p.vote_search = true;
  p.vote_tolerance = 1.5;
  // Indices the caller keeps (as the front end keeps `best` before FilterMatches for the multiple
  // hypotheses) follow the insertion: the wrong hypothesis of primitive 2 and primitive 3's.
  std::vector<int> kept = {2, 3, -1};
  CHECK(ContourDisparityVote(L, R, nb, p, im, &m, &kept) == 1);
  CheckInvariants(m, 5);
  CHECK(m.hypotheses[kept[0]].disparity == Approx(51.0));
  CHECK(m.hypotheses[kept[0]].left == 2);
  CHECK(m.hypotheses[kept[1]].left == 3);
  CHECK(kept[2] == -1);
  REQUIRE(m.best[2] >= 0);
  const StereoHypothesis& h = m.hypotheses[m.best[2]];
  CHECK(h.from_patch_search);
  CHECK(h.disparity == Approx(d).margin(0.25));
  CHECK(h.right == 2);              // the nearest right primitive
  CHECK(m.CandidateCount(2) == 2);  // the wrong one stays as a hypothesis
  for (int k : {0, 1, 3, 4}) CHECK(m.hypotheses[m.best[k]].disparity == Approx(d + 0.1));
}

}  // namespace tb
