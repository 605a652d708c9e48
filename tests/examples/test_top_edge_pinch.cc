// The top_edge_pinch rule on hand-made edges: which edge is pinched and the TCP pose, both worked out
// by hand from the rule in examples/top_edge_pinch/top_edge_pinch.h.
#include "examples/top_edge_pinch/top_edge_pinch.h"

#include <catch2/catch.hpp>

#include <cmath>

using tb::GraspPrimitive;
using tb::Vec3;
using tb::examples::PlanTopEdgePinches;
using tb::examples::TopEdgePinchParams;

namespace {
GraspPrimitive Edge(const Vec3& X, const Vec3& t) {
  GraspPrimitive e;
  e.X = X;
  e.t = t;
  return e;
}
}  // namespace

TEST_CASE("top_edge_pinch pinches the highest horizontal edge from above, across it", "[examples]") {
  const std::vector<GraspPrimitive> edges{
      Edge({0.00, 0.00, 0.020}, {1, 0, 0}),  // low
      Edge({0.10, 0.05, 0.060}, {1, 1, 0}),  // highest horizontal: the pick
      Edge({-0.10, 0.0, 0.080}, {0, 0, 1}),  // higher but vertical: not pinchable from above
      Edge({0.05, -0.05, 0.040}, {0, 1, 0}),
  };
  TopEdgePinchParams p;  // grasp_depth 8 mm, tip_offset 15 mm, max_tilt 30°
  const auto plan = PlanTopEdgePinches(edges, p);
  REQUIRE(plan.size() == 1);
  CHECK(plan[0].primitive == 1);
  // Fingertips at 0.060 − 0.008 = 0.052, TCP 15 mm above them.
  const Vec3 pos = plan[0].X_WE.translation();
  CHECK(pos.x() == Approx(0.10).margin(1e-12));
  CHECK(pos.y() == Approx(0.05).margin(1e-12));
  CHECK(pos.z() == Approx(0.067).margin(1e-12));
  const Eigen::Matrix3d R = plan[0].X_WE.linear();
  // Approach (TCP z) straight down; closing line (TCP y) = z × t_h = (−1, 1, 0)/√2, up to sign.
  CHECK((R.col(2) - Vec3(0, 0, -1)).norm() < 1e-12);
  CHECK(std::abs(R.col(1).dot(Vec3(-1, 1, 0).normalized())) == Approx(1.0).margin(1e-12));
  CHECK(std::abs(R.col(1).dot(edges[1].t.normalized())) < 1e-12);  // across the edge
}

TEST_CASE("top_edge_pinch: several pinches are the next highest edges far enough apart", "[examples]") {
  const std::vector<GraspPrimitive> edges{
      Edge({0.00, 0.00, 0.050}, {1, 0, 0}),
      Edge({0.01, 0.00, 0.049}, {1, 0, 0}),    // 10 mm from the first: skipped (min_separation 30 mm)
      Edge({0.00, 0.10, 0.030}, {1, 0, 0.5}),  // tilted atan(0.5) = 26.6° < 30°: kept
      Edge({0.00, -0.10, 0.045}, {1, 0, 1}),   // tilted 45°: skipped
  };
  TopEdgePinchParams p;
  p.pinches = 3;
  const auto plan = PlanTopEdgePinches(edges, p);
  REQUIRE(plan.size() == 2);  // only two candidates survive
  CHECK(plan[0].primitive == 0);
  CHECK(plan[1].primitive == 2);
}

TEST_CASE("top_edge_pinch keeps the fingertips above the table", "[examples]") {
  TopEdgePinchParams p;
  p.floor_z = 0.0;
  p.floor_clearance = 0.003;
  const auto plan = PlanTopEdgePinches({Edge({0.0, 0.0, 0.004}, {0, 1, 0})}, p);
  REQUIRE(plan.size() == 1);
  // 0.004 − 0.008 would put the tips 4 mm into the table: they stop at 3 mm, the TCP 15 mm above.
  CHECK(plan[0].X_WE.translation().z() == Approx(0.018).margin(1e-12));
  CHECK(PlanTopEdgePinches({}, p).empty());
}

TEST_CASE("top_edge_pinch params: bad keys and values name the field", "[examples]") {
  const auto p = TopEdgePinchParams::FromParams({{"pinches", "2"}, {"grasp_depth", "0.01"}}, "s.yaml");
  CHECK(p.pinches == 2);
  CHECK(p.grasp_depth == 0.01);
  CHECK_THROWS_WITH(TopEdgePinchParams::FromParams({{"pinch", "2"}}, "s.yaml"),
                    Catch::Contains("s.yaml: generator.params.pinch: unknown parameter") && Catch::Contains("pinches"));
  CHECK_THROWS_WITH(TopEdgePinchParams::FromParams({{"pinches", "0"}}, "s.yaml"),
                    Catch::Contains("generator.params.pinches: expected an integer in [1, 100], got '0'"));
  CHECK_THROWS_WITH(TopEdgePinchParams::FromParams({{"opening", "wide"}}, "s.yaml"),
                    Catch::Contains("generator.params.opening: expected a finite number >= 0, got 'wide'"));
}
