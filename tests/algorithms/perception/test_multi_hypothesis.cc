// Multiple stereo hypotheses per left primitive (stereo_matching.h MultiHypothesisParams,
// docs/primitives_stereo.md §Multiple hypotheses) on a pair that is ambiguous by construction.
#include <algorithm>
#include <cmath>
#include <map>

#include <catch2/catch.hpp>

#include "algorithms/perception/stereo_front_end.h"
#include "tests/algorithms/perception/synthetic_images.h"

namespace tb {
namespace {

// Four identical dark vertical bars (width 8 px, period P) on a bright background, shifted by d in the
// right image. A left bar edge j sees the right edges of bars k at disparity d + (j − k)·P: with
// max_disparity below d + 2P, the edges of bars 1..3 have exactly two candidates (d and d + P, equally
// good in every cue: the windows are identical), bar 0's only one (d).
constexpr double kD = 20.0, kP = 24.0, kF = 300.0, kB = 0.12;
constexpr double kBar0 = 70.0, kWidth = 8.0;

cv::Mat Bars(cv::Size size, double shift, const cv::Vec3d& bar = {0.15, 0.2, 0.25}) {
  return testing::Render(size, [=](double x, double y) {
    if (y < 25 || y > 125) return cv::Vec3d(0.8, 0.8, 0.8);
    for (int k = 0; k < 4; ++k) {
      const double x0 = kBar0 + k * kP + shift;
      if (x >= x0 && x < x0 + kWidth) return bar;
    }
    return cv::Vec3d(0.8, 0.8, 0.8);
  });
}

StereoCalibration Calib(cv::Size size) {
  StereoCalibration c;
  c.image_size = size;
  c.P1 = (cv::Mat_<double>(3, 4) << kF, 0, 99.5, 0, 0, kF, 74.5, 0, 0, 0, 1, 0);
  c.P2 = (cv::Mat_<double>(3, 4) << kF, 0, 99.5, -kF * kB, 0, kF, 74.5, 0, 0, 0, 1, 0);
  return c;
}

// Which bar (0..3) a left x lies on an edge of, −1 if none within 2 px.
int BarOf(double x) {
  for (int k = 0; k < 4; ++k) {
    const double a = kBar0 + k * kP - 0.5, b = a + kWidth;
    if (std::abs(x - a) < 2 || std::abs(x - b) < 2) return k;
  }
  return -1;
}

struct Run {
  StereoPerception per;
  std::map<int, std::vector<Primitive3D>> by_left;  // vertical-edge left primitives only
};

// recolour: the right image's bars get another colour, so that the colour cue of every candidate is
// the same non-zero distance (a ratio test can then see the tie; with d_m = 0 it cannot).
Run Perceive(const StereoFrontEndParams& params, bool recolour = false) {
  const cv::Size size(200, 150);
  const cv::Mat left = Bars(size, 0.0);
  const cv::Mat right = recolour ? Bars(size, -kD, {0.3, 0.2, 0.15}) : Bars(size, -kD);
  Run r;
  r.per = StereoFrontEnd(Calib(size), params).Process(left, right);
  for (const Primitive3D& p : r.per.primitives) {
    const Primitive2D& l = r.per.left[static_cast<size_t>(p.left)];
    if (std::abs(std::sin(l.theta)) < 0.95 || l.pos.y < 40 || l.pos.y > 110) continue;  // vertical, inside
    r.by_left[p.left].push_back(p);
  }
  return r;
}

StereoFrontEndParams Base() {
  StereoFrontEndParams p;
  p.matching.max_disparity = kD + 1.5 * kP;  // d and d + P in range, d + 2P not
  // Rank 0 unsmoothed: along one edge the tie between d and d + P may fall either way, and smoothing
  // would mix the two depths (the closed-form checks below are per hypothesis).
  p.smoothing_iterations = 0;
  p.contour_orientation.enabled = false;
  // The external confidence resolves this pattern ([G]'s point: the bars' grouped top and bottom
  // edges and the end bars break the symmetry) and rejects the alias; without it the pair is
  // ambiguous in every cue.
  p.use_external_confidence = false;
  return p;
}

// The (refined) disparity a 3D primitive was triangulated from.
double Disparity(const StereoPerception&, const Primitive3D& p) { return p.left_pos.x - p.right_pos.x; }

}  // namespace

TEST_CASE("Multiple hypotheses: K = 1 keeps one, K = 2 keeps both candidates of a repeated pattern",
          "[perception][front_end][hypotheses]") {
  StereoFrontEndParams p1 = Base();
  p1.matching.uniqueness_ratio = 1.0;  // off: the two candidates are equally good
  StereoFrontEndParams p2 = p1;
  p2.hypotheses.max_hypotheses = 2;
  const Run a = Perceive(p1), b = Perceive(p2);
  REQUIRE(a.by_left.size() >= 20);
  for (const auto& [left, v] : a.by_left) {
    CHECK(v.size() == 1);
    CHECK(v[0].hypothesis_rank == 0);
  }
  // Closed form: the true disparity d, the alias d + P; z = f B / disparity.
  int interior = 0, both = 0, bar0 = 0, bar0_single = 0;
  for (const auto& [left, v] : b.by_left) {
    const int bar = BarOf(b.per.left[static_cast<size_t>(left)].pos.x);
    if (bar < 0) continue;
    std::vector<int> ranks;
    for (const Primitive3D& q : v) ranks.push_back(q.hypothesis_rank);
    std::sort(ranks.begin(), ranks.end());
    if (bar == 0) {
      ++bar0;
      bar0_single += v.size() == 1 && std::abs(Disparity(b.per, v[0]) - kD) < 0.5;
      continue;
    }
    ++interior;
    if (v.size() != 2 || ranks != std::vector<int>{0, 1}) continue;
    bool true_one = false, alias = false;
    for (const Primitive3D& q : v) {
      const double d = Disparity(b.per, q);
      CHECK(q.left == left);
      if (std::abs(d - kD) < 0.5) {
        true_one = true;
        CHECK(q.X.z() == Approx(kF * kB / kD).epsilon(0.03));
      }
      if (std::abs(d - (kD + kP)) < 0.5) {
        alias = true;
        CHECK(q.X.z() == Approx(kF * kB / (kD + kP)).epsilon(0.03));
      }
    }
    both += true_one && alias;
  }
  INFO("interior edges " << interior << ", with both hypotheses " << both << "; bar 0 " << bar0 << ", single "
                         << bar0_single);
  REQUIRE(interior >= 15);
  CHECK(both >= 0.9 * interior);
  REQUIRE(bar0 >= 4);
  CHECK(bar0_single >= 0.9 * bar0);

  // Rank 0 of K = 2 is exactly the K = 1 output, in the same order, and BestHypotheses() gives it.
  const StereoPerception best = BestHypotheses(b.per);
  REQUIRE(best.primitives.size() == a.per.primitives.size());
  CHECK(CountBestHypotheses(b.per.primitives) == static_cast<int>(a.per.primitives.size()));
  CHECK(b.per.primitives.size() > a.per.primitives.size());
  for (size_t k = 0; k < best.primitives.size(); ++k) {
    CHECK(best.primitives[k].left == a.per.primitives[k].left);
    CHECK(best.primitives[k].right == a.per.primitives[k].right);
    CHECK(best.primitives[k].X == a.per.primitives[k].X);
    CHECK(best.primitives[k].t == a.per.primitives[k].t);
    CHECK(b.per.primitives[k].hypothesis_rank == 0);  // rank 0 first
  }
}

TEST_CASE("Multiple hypotheses: an ambiguous primitive the uniqueness check drops keeps alternatives only",
          "[perception][front_end][hypotheses]") {
  // Uniqueness on (default 0.9): the interior edges' two candidates have equal d_m > 0 (recoloured
  // right bars), so the check leaves them unmatched.
  StereoFrontEndParams p1 = Base();
  StereoFrontEndParams p2 = p1;
  p2.hypotheses.max_hypotheses = 2;
  const Run a = Perceive(p1, true), b = Perceive(p2, true);
  int interior_a = 0, interior_b = 0, both = 0;
  for (const auto& [left, v] : a.by_left) interior_a += BarOf(a.per.left[static_cast<size_t>(left)].pos.x) > 0;
  for (const auto& [left, v] : b.by_left) {
    if (BarOf(b.per.left[static_cast<size_t>(left)].pos.x) <= 0) continue;
    ++interior_b;
    bool rank0 = false, d = false, alias = false;
    for (const Primitive3D& q : v) {
      rank0 |= q.hypothesis_rank == 0;
      d |= q.hypothesis_rank >= 1 && std::abs(Disparity(b.per, q) - kD) < 0.5;
      alias |= q.hypothesis_rank >= 1 && std::abs(Disparity(b.per, q) - (kD + kP)) < 0.5;
    }
    CHECK_FALSE(rank0);
    both += d && alias;
  }
  CHECK(interior_a == 0);  // K = 1: the uniqueness check leaves them unmatched
  REQUIRE(interior_b >= 15);
  CHECK(both >= 0.9 * interior_b);
  CHECK(BestHypotheses(b.per).primitives.size() == a.per.primitives.size());
  // Without include_unmatched they stay unmatched at K = 2 too.
  p2.hypotheses.include_unmatched = false;
  const Run c = Perceive(p2, true);
  int interior_c = 0;
  for (const auto& [left, v] : c.by_left) interior_c += BarOf(c.per.left[static_cast<size_t>(left)].pos.x) > 0;
  CHECK(interior_c == 0);
  CHECK(CountBestHypotheses(c.per.primitives) == static_cast<int>(a.per.primitives.size()));
}

TEST_CASE("Multiple hypotheses: the default is one hypothesis and bad parameters name the field",
          "[perception][front_end][hypotheses]") {
  const StereoFrontEndParams def;
  CHECK(def.hypotheses.max_hypotheses == 1);
  const Run a = Perceive(Base());
  for (const Primitive3D& p : a.per.primitives) CHECK(p.hypothesis_rank == 0);
  const cv::Size size(200, 150);
  StereoFrontEndParams p = Base();
  p.hypotheses.max_hypotheses = 0;
  CHECK_THROWS_WITH(StereoFrontEnd(Calib(size), p), Catch::Contains("MultiHypothesisParams.max_hypotheses"));
  p.hypotheses.max_hypotheses = 17;
  CHECK_THROWS_WITH(StereoFrontEnd(Calib(size), p), Catch::Contains("MultiHypothesisParams.max_hypotheses"));
  p = Base();
  p.hypotheses.margin = -0.1;
  CHECK_THROWS_WITH(StereoFrontEnd(Calib(size), p), Catch::Contains("MultiHypothesisParams.margin"));
  p = Base();
  p.hypotheses.min_separation = std::nan("");
  CHECK_THROWS_WITH(StereoFrontEnd(Calib(size), p), Catch::Contains("MultiHypothesisParams.min_separation"));
}

}  // namespace tb
