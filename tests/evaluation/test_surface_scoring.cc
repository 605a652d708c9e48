// ScoreSurfaces on hand-made predictions and truths: every number below follows from the definitions in
// evaluation/surface_scoring.h by hand.
#include <catch2/catch.hpp>

#include <cmath>

#include "evaluation/surface_scoring.h"

using tb::MonoTruth;
using tb::surfaces::SurfacePrediction;

namespace {
// Adds n monos to surface `sid` (−1: none) with truth class `cls`; the first `good` predictions lie on the
// truth, the others `off` metres behind it along z; normals tilted by `tilt_deg` from the truth.
void Add(SurfacePrediction* p, std::vector<MonoTruth>* t, int sid, int cls, int n, int good, double off,
         double tilt_deg = 0) {
  for (int i = 0; i < n; ++i) {
    tb::surfaces::Mono3D m;
    m.predicted = sid >= 0;
    m.surface = sid;
    MonoTruth tr;
    tr.valid = true;
    tr.surface_class = cls;
    tr.X = Eigen::Vector3d(0.01 * i, 0.02 * cls, 1.0);
    tr.n = Eigen::Vector3d(0, 0, -1);
    m.X = tr.X + Eigen::Vector3d(0, 0, i < good ? 0.0 : off);
    const double a = tilt_deg * M_PI / 180;
    m.n = Eigen::Vector3d(std::sin(a), 0, -std::cos(a));
    if (sid >= 0) {
      while (static_cast<int>(p->surfaces.size()) <= sid) {
        tb::surfaces::PredictedSurface s;
        s.id = static_cast<int>(p->surfaces.size());
        p->surfaces.push_back(s);
      }
      p->surfaces[static_cast<size_t>(sid)].members.push_back(static_cast<int>(p->monos.size()));
    }
    p->monos.push_back(m);
    t->push_back(tr);
  }
}
}  // namespace

TEST_CASE("ScoreSurfaces: precision, recall, depth and normal errors by the definitions", "[surfaces]") {
  SurfacePrediction p;
  std::vector<MonoTruth> t;
  Add(&p, &t, 0, 5, 10, 10, 0.0, 10.0);  // a true surface, normals 10° off
  Add(&p, &t, 1, 6, 10, 3, 0.05, 0.0);   // 3 of 10 within tolerance: a false surface
  Add(&p, &t, -1, 7, 12, 0, 0.0);        // a real surface nobody predicted
  Add(&p, &t, -1, 8, 4, 0, 0.0);         // seen under too few monos to count
  const tb::SurfaceScoring s = tb::ScoreSurfaces(p, t);
  REQUIRE(s.surfaces.size() == 2);
  REQUIRE(s.surfaces[0].is_true);
  REQUIRE(s.surfaces[0].true_class == 5);
  REQUIRE(s.surfaces[0].precision == 1.0);
  REQUIRE_FALSE(s.surfaces[1].is_true);
  REQUIRE(s.surfaces[1].precision == Approx(0.3));
  REQUIRE(s.predicted == 2);
  REQUIRE(s.predicted_true == 1);
  REQUIRE(s.precision == 0.5);
  REQUIRE(s.true_classes == 3);  // 5, 6, 7 (8 has only 4 monos)
  REQUIRE(s.recalled == 1);
  REQUIRE(s.recall == Approx(1.0 / 3));
  // 20 scored monos: 13 with error 0, 7 with 0.05 → median 0, p90 (18th of 20) 0.05.
  REQUIRE(s.scored_monos == 20);
  REQUIRE(s.depth_median == 0.0);
  REQUIRE(s.depth_p90 == Approx(0.05));
  // Normals: 10 at 10°, 10 at 0° → median (10th of 20) 0°, p90 10°.
  REQUIRE(s.normal_median_deg == Approx(0.0).margin(1e-9));
  REQUIRE(s.normal_p90_deg == Approx(10.0));

  // After touch: only surface 0 accepted → precision 1, recall unchanged.
  const std::vector<char> accepted = {1, 0};
  const tb::SurfaceScoring a = tb::ScoreSurfaces(p, t, {}, &accepted);
  REQUIRE(a.predicted == 1);
  REQUIRE(a.precision == 1.0);
  REQUIRE(a.recall == Approx(1.0 / 3));
  REQUIRE(a.depth_p90 == 0.0);
  // Rejecting the true one loses its recall.
  const std::vector<char> wrong = {0, 1};
  const tb::SurfaceScoring w = tb::ScoreSurfaces(p, t, {}, &wrong);
  REQUIRE(w.precision == 0.0);
  REQUIRE(w.recalled == 0);
  REQUIRE_THROWS_AS(tb::ScoreSurfaces(p, {}), std::invalid_argument);
}

TEST_CASE("NormalErrorDeg and Quantile", "[surfaces]") {
  REQUIRE(tb::NormalErrorDeg({0, 0, 1}, {0, 0, -1}) == Approx(0).margin(1e-9));
  REQUIRE(tb::NormalErrorDeg({0, 0, 1}, {0, 1, 1}) == Approx(45));
  REQUIRE(tb::NormalErrorDeg({0, 0, 1}, {0, 0, 0}) == 90);
  REQUIRE(tb::Quantile({}, 0.5) == 0);
  REQUIRE(tb::Quantile({3, 1, 2}, 0.5) == 2);
  REQUIRE(tb::Quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9) == 9);
}
