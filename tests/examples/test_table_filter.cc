// The example perception stage on a hand-made ReflexInput: which primitives survive, and that links,
// sources and image directions are renumbered with them (expected values worked out by hand).
#include "examples/perception_stage/table_filter.h"

#include <catch2/catch.hpp>

#include <limits>

using tb::ReflexInput;
using tb::examples::FilterByTableHeight;
using tb::examples::TableFilterParams;

TEST_CASE("table filter keeps primitives between min_height and max_height above the table", "[examples]") {
  ReflexInput in;
  const double z[] = {-0.010, 0.001, 0.020, 0.100, 0.500, std::numeric_limits<double>::quiet_NaN()};
  for (int k = 0; k < 6; ++k) {
    tb::GraspPrimitive p;
    p.X = Eigen::Vector3d(0.01 * k, 0.0, z[k]);
    p.id = k;
    in.primitives.push_back(p);
    in.source.push_back(10 + k);
    in.image_direction.emplace_back(1.0, 0.1 * k, 0.0);
  }
  in.links = {{0, 2}, {2, 3}, {3, 4}, {1, 3}, {3, 2}, {5, 3}};
  TableFilterParams params;  // table at 0, keep [3 mm, 400 mm]
  const int dropped = FilterByTableHeight(params, &in);
  CHECK(dropped == 4);  // below the table, on it (1 mm), above 400 mm, NaN
  REQUIRE(in.primitives.size() == 2);
  CHECK(in.primitives[0].id == 2);
  CHECK(in.primitives[1].id == 3);
  CHECK(in.source == std::vector<int>{12, 13});
  REQUIRE(in.image_direction.size() == 2);
  CHECK(in.image_direction[1].y() == Approx(0.3));
  CHECK(in.links == std::vector<std::pair<int, int>>{{0, 1}, {1, 0}});
}

TEST_CASE("table filter follows the table height and rejects a bad range", "[examples]") {
  ReflexInput in;
  tb::GraspPrimitive p;
  p.X = Eigen::Vector3d(0, 0, 0.75);
  in.primitives.push_back(p);
  TableFilterParams params;
  params.table_z = 0.74;  // 10 mm above a table at 0.74 m: kept
  CHECK(FilterByTableHeight(params, &in) == 0);
  CHECK(in.primitives.size() == 1);
  params.min_height = 0.5;
  params.max_height = 0.1;
  CHECK_THROWS_WITH(FilterByTableHeight(params, &in), Catch::Contains("TableFilterParams.min_height/max_height"));
}
