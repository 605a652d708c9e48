// ROC curves and AUC (evaluation/roc.h) on hand-computed examples.
#include <catch2/catch.hpp>

#include "evaluation/roc.h"

TEST_CASE("ROC: AUC is the probability that a positive outscores a negative", "[evaluation]") {
  // Pairs (P, N): (0.9, 0.8) yes, (0.9, 0.6) yes, (0.7, 0.8) no, (0.7, 0.6) yes -> 3/4.
  const tb::RocCurve c = tb::ComputeRoc("x", {0.9, 0.8, 0.7, 0.6}, {1, 0, 1, 0});
  CHECK(c.positives == 2);
  CHECK(c.negatives == 2);
  CHECK(c.auc == Approx(0.75));
  REQUIRE(c.points.size() == 5u);
  CHECK(c.points.front().fpr == 0.0);
  CHECK(c.points.front().tpr == 0.0);
  CHECK(c.points[1].tpr == Approx(0.5));  // 0.9 accepted
  CHECK(c.points[2].fpr == Approx(0.5));  // then 0.8
  CHECK(c.points.back().fpr == Approx(1.0));
  CHECK(c.points.back().tpr == Approx(1.0));
  CHECK(c.TprAt(0.25) == Approx(0.5));
  // Perfect separation and reversed scores.
  CHECK(tb::ComputeRoc("p", {3, 2, 1}, {1, 1, 0}).auc == Approx(1.0));
  CHECK(tb::ComputeRoc("r", {3, 2, 1}, {0, 0, 1}).auc == Approx(0.0));
}

TEST_CASE("ROC: ties count one half", "[evaluation]") {
  CHECK(tb::ComputeRoc("t", {0.5, 0.5}, {1, 0}).auc == Approx(0.5));
  // P = {1, 0.5}, N = {0.5, 0}: pairs (1,.5) 1, (1,0) 1, (.5,.5) ½, (.5,0) 1 -> 3.5/4.
  CHECK(tb::ComputeRoc("t2", {1, 0.5, 0.5, 0}, {1, 1, 0, 0}).auc == Approx(0.875));
}

TEST_CASE("ROC: items removed beforehand keep the denominators, so the curve ends below (1, 1)", "[evaluation]") {
  // Remove the negative at 0.8: accepted in order 0.9 P, 0.7 P, 0.6 N.
  const tb::RocCurve c = tb::ComputeRoc("f", {0.9, 0.8, 0.7, 0.6}, {1, 0, 1, 0}, {1, 0, 1, 1});
  CHECK(c.kept_positives == 2);
  CHECK(c.kept_negatives == 1);
  CHECK(c.points.back().fpr == Approx(0.5));
  CHECK(c.points.back().tpr == Approx(1.0));
  CHECK(c.auc == Approx(0.5 * 1.0));  // rises to TPR 1 at FPR 0, then flat to FPR 0.5
  CHECK(c.TprAt(0.9) == Approx(1.0));
  // Remove a positive instead: it never counts as found.
  const tb::RocCurve d = tb::ComputeRoc("g", {0.9, 0.8, 0.7, 0.6}, {1, 0, 1, 0}, {0, 1, 1, 1});
  CHECK(d.points.back().tpr == Approx(0.5));
  CHECK_THROWS_AS(tb::ComputeRoc("bad", {1, 2}, {1}), std::invalid_argument);
}

TEST_CASE("ROC: thinning keeps the end points", "[evaluation]") {
  std::vector<tb::RocPoint> pts;
  for (int i = 0; i <= 1000; ++i) pts.push_back({0, i / 1000.0, i / 1000.0});
  const auto t = tb::Thin(pts, 11);
  REQUIRE(t.size() == 11u);
  CHECK(t.front().fpr == 0.0);
  CHECK(t.back().fpr == 1.0);
  CHECK(t[5].fpr == Approx(0.5));
}
