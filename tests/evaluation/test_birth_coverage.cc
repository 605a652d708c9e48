// The coverage readings of a birth model and the decomposition of its gap (evaluation/birth_coverage.h),
// against closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "evaluation/birth_coverage.h"

namespace {

// Points on the x axis every `step` from 0 to `length` (inclusive).
std::vector<Eigen::Vector3d> Line(double length, double step) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i * step <= length + 1e-12; ++i) out.emplace_back(i * step, 0, 0);
  return out;
}

int CountCovered(const tb::SegmentIndex& idx, const std::vector<Eigen::Vector3d>& pts) {
  int n = 0;
  for (const auto& p : pts) n += idx.Covers(p) ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("segment distance: perpendicular inside the extent, to the end point beyond it", "[birth]") {
  const tb::EdgeSegment s{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::UnitX(), 0.5};
  CHECK(tb::SegmentDistance(s, {1.3, 2.4, 3}) == Approx(0.4));
  CHECK(tb::SegmentDistance(s, {2.5, 2, 3}) == Approx(1.0));          // 1 beyond the end at x = 1.5
  CHECK(tb::SegmentDistance(s, {1.5 + 0.3, 2.4, 3}) == Approx(0.5));  // 3-4-5 from the end
  const tb::EdgeSegment point{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 0.0};
  CHECK(tb::SegmentDistance(point, {0.3, 0.4, 0}) == Approx(0.5));
}

TEST_CASE("a point covers the true edge points within the tolerance, its segment those within the tolerance of it",
          "[birth]") {
  // True edge points every 2 mm along 100 mm of the x axis; tolerance 3 mm.
  const std::vector<Eigen::Vector3d> truth = Line(0.100, 0.002);
  REQUIRE(truth.size() == 51);
  tb::SegmentIndex points(0.003);
  points.AddPoint({0.050, 0.001, 0});
  // Within 3 mm of (50, 1) mm: |x − 50| <= sqrt(8) = 2.83 mm → x = 50 and 48, 52: 3 points.
  CHECK(CountCovered(points, truth) == 3);
  tb::SegmentIndex seg(0.003);
  seg.Add({Eigen::Vector3d(0.050, 0.001, 0), Eigen::Vector3d::UnitX(), 0.010});
  // The segment runs 40..60 mm at 1 mm off the line: 40..60 (11 points) plus 2.83 mm beyond each end (one each).
  CHECK(CountCovered(seg, truth) == 13);
  // Across the line, the segment covers only what its centre does.
  tb::SegmentIndex across(0.003);
  across.Add({Eigen::Vector3d(0.050, 0.001, 0), Eigen::Vector3d::UnitY(), 0.010});
  CHECK(CountCovered(across, truth) == 3);
  // A zero direction is read as a point.
  tb::SegmentIndex degenerate(0.003);
  degenerate.Add({Eigen::Vector3d(0.050, 0.001, 0), Eigen::Vector3d::Zero(), 0.010});
  CHECK(CountCovered(degenerate, truth) == 3);
  // A long segment (kept apart from the hash) covers the whole line it lies on; a non-finite one nothing.
  tb::SegmentIndex long_one(0.003);
  long_one.Add({Eigen::Vector3d(0.050, 0.002, 0), Eigen::Vector3d::UnitX(), 500.0});
  long_one.Add({Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::UnitX(), 0.0});
  long_one.Add({Eigen::Vector3d(0.050, 0, 0), Eigen::Vector3d::UnitX(), INFINITY});
  CHECK(long_one.size() == 1);
  CHECK(CountCovered(long_one, truth) == 51);
}

TEST_CASE("point primitives every 4 mm cover a straight edge fully, every 8 mm only the 2 mm voxels near them",
          "[birth]") {
  const std::vector<Eigen::Vector3d> truth = Line(0.096, 0.002);  // 49 points
  tb::SegmentIndex dense(0.003), sparse(0.003), sparse_segments(0.003);
  for (const auto& p : Line(0.096, 0.004)) dense.AddPoint(p);
  for (const auto& p : Line(0.096, 0.008)) {
    sparse.AddPoint(p);
    sparse_segments.Add({p, Eigen::Vector3d::UnitX(), 0.004});
  }
  CHECK(CountCovered(dense, truth) == 49);
  // Spacing 8 mm: the truth points at 0, 2, 6 mm off a primitive (mod 8) are covered, 4 mm is not: 3 of 4.
  CHECK(CountCovered(sparse, truth) == 49 - 12);
  CHECK(CountCovered(sparse_segments, truth) == 49);
}

TEST_CASE("the first failing stage of the chain names the cause of an uncovered true edge point", "[birth]") {
  // One point per cause: stage flags chosen so that point k fails first at stage k.
  tb::CoverageStages s;
  auto row = [&](bool cov, bool hole, bool o2, bool st, bool rel, bool rec, bool acc, bool dec) {
    s.covered.push_back(cov);
    s.gripper_hole.push_back(hole);
    s.oracle_2d.push_back(o2);
    s.oracle_stereo.push_back(st);
    s.oracle_reliable.push_back(rel);
    s.reconstructed.push_back(rec);
    s.accumulated.push_back(acc);
    s.accumulated_decided.push_back(dec);
  };
  row(true, true, false, false, false, false, false, false);  // covered wins over everything
  row(false, true, true, true, true, true, true, true);       // in the gripper's boxes
  row(false, false, false, true, true, true, true, true);     // no 2D primitive (later flags ignored)
  row(false, false, true, false, true, true, true, true);
  row(false, false, true, true, false, true, true, true);
  row(false, false, true, true, true, false, true, true);
  row(false, false, true, true, true, true, false, true);
  row(false, false, true, true, true, true, true, false);
  row(false, false, true, true, true, true, true, true);  // decided and accumulated, not in the model: forgotten
  const std::vector<tb::CoverageCause> c = tb::ClassifyCoverage(s);
  REQUIRE(c.size() == 9);
  for (int k = 0; k < 9; ++k) CHECK(static_cast<int>(c[static_cast<size_t>(k)]) == k);
  const tb::CoverageBreakdown all = tb::CountCauses(c);
  CHECK(all.points == 9);
  CHECK(all.Fraction(tb::CoverageCause::kForgotten) == Approx(1.0 / 9));
  std::vector<bool> select(9, false);
  select[2] = select[3] = true;
  const tb::CoverageBreakdown part = tb::CountCauses(c, select);
  CHECK(part.points == 2);
  CHECK(part.Fraction(tb::CoverageCause::kNo2D) == Approx(0.5));
  CHECK(part.Fraction(tb::CoverageCause::kCovered) == Approx(0.0));
  s.covered.pop_back();
  CHECK_THROWS_WITH(tb::ClassifyCoverage(s), Catch::Contains("differ in length"));
  CHECK(std::string(tb::ToString(tb::CoverageCause::kUndecided)) == "born_too_late");
}
