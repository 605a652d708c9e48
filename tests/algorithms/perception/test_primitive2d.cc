#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "algorithms/perception/primitive2d.h"
#include "tests/algorithms/perception/synthetic_images.h"

namespace tb {
namespace {

using testing::OrientationError;
using testing::SignedDistance;

constexpr double kDeg = M_PI / 180.0;
const cv::Size kSize(96, 96);

TEST_CASE("Straight edges: sub-pixel position and orientation", "[perception][primitive2d]") {
  const double angle_deg = GENERATE(0.0, 17.0, 30.0, 45.0, 60.0, 90.0, 111.0, 135.0, 163.0);
  const double offset = GENERATE(0.0, 0.25, 0.5, 0.73);
  const double theta = angle_deg * kDeg;
  // The edge passes through the image centre shifted by `offset` px along its normal.
  const cv::Point2d n(-std::sin(theta), std::cos(theta));
  const cv::Point2d p0 = cv::Point2d(47.5, 47.5) + offset * n;
  const cv::Mat img = testing::RenderEdge(kSize, p0, theta, {0.15, 0.15, 0.15}, {0.85, 0.85, 0.85});
  const std::vector<Primitive2D> prims = ExtractPrimitives(img, PrimitiveParams{});
  INFO("angle " << angle_deg << " deg, offset " << offset << " px, " << prims.size() << " primitives");
  // The edge crosses ~86 px of the valid area; one primitive per d_leb..d_k along it.
  REQUIRE(prims.size() >= 10);
  double sum_err = 0;
  for (const Primitive2D& q : prims) {
    const double d = SignedDistance(q.pos.x, q.pos.y, p0, theta);
    CHECK(std::abs(d) < 0.5);
    CHECK(OrientationError(q.theta, theta) < 3 * kDeg);
    CHECK(q.theta >= 0);
    CHECK(q.theta < M_PI);
    sum_err += std::abs(d);
  }
  // [P] §3 (docs/primitives_stereo.md §Condensation): ≈ 0.1 px mean localisation error
  CHECK(sum_err / prims.size() < 0.1);
}

// Spec 3 §9.1: sub-pixel positioning is about 10× better than the integer (tile-sampled) positions.
TEST_CASE("Sub-pixel positioning beats integer positioning", "[perception][primitive2d]") {
  double err_sub = 0, err_int = 0;
  int n_sub = 0, n_int = 0;
  PrimitiveParams integer;
  integer.subpixel_iterations = 0;
  for (double angle : {8.0, 33.0, 76.0, 122.0}) {
    for (double offset : {0.1, 0.35, 0.6, 0.85}) {
      const double theta = angle * kDeg;
      const cv::Point2d p0 = cv::Point2d(47.5, 47.5) + offset * cv::Point2d(-std::sin(theta), std::cos(theta));
      const cv::Mat img = testing::RenderEdge(kSize, p0, theta, {0.2, 0.2, 0.2}, {0.8, 0.8, 0.8});
      for (const Primitive2D& q : ExtractPrimitives(img, PrimitiveParams{})) {
        err_sub += std::abs(SignedDistance(q.pos.x, q.pos.y, p0, theta));
        ++n_sub;
      }
      for (const Primitive2D& q : ExtractPrimitives(img, integer)) {
        err_int += std::abs(SignedDistance(q.pos.x, q.pos.y, p0, theta));
        ++n_int;
      }
    }
  }
  REQUIRE(n_sub > 100);
  REQUIRE(n_int > 100);
  INFO("mean error sub-pixel " << err_sub / n_sub << " px, integer " << err_int / n_int << " px");
  CHECK(err_sub / n_sub * 5 < err_int / n_int);
}

TEST_CASE("Colour sides follow the orientation convention", "[perception][primitive2d]") {
  const double angle_deg = GENERATE(5.0, 40.0, 90.0, 130.0, 175.0);
  const double theta = angle_deg * kDeg;
  const cv::Vec3d red(0.9, 0.1, 0.1), blue(0.1, 0.2, 0.9);
  // red on the −n side ("left"), blue on +n ("right").
  const cv::Mat img = testing::RenderEdge(kSize, {47.3, 48.1}, theta, red, blue);
  const std::vector<Primitive2D> prims = ExtractPrimitives(img, PrimitiveParams{});
  INFO("angle " << angle_deg);
  REQUIRE(prims.size() >= 10);
  for (const Primitive2D& q : prims) {
    // Our theta may differ from the rendered one by the 0/π seam only for near-horizontal edges,
    // where n flips and so do the sides; check against the primitive's own normal.
    const bool flipped = std::cos(q.theta - theta) < 0;
    const cv::Vec3d expect_left = flipped ? blue : red, expect_right = flipped ? red : blue;
    CHECK(cv::norm(q.c_left - expect_left) < 0.03);
    CHECK(cv::norm(q.c_right - expect_right) < 0.03);
    CHECK_FALSE(q.is_line);
  }
}

TEST_CASE("Phase tells step edges from bright and dark lines", "[perception][primitive2d]") {
  const double theta = GENERATE(10.0, 70.0, 125.0) * kDeg;
  const cv::Point2d p0(47.6, 47.2);
  const cv::Vec3d dark(0.2, 0.2, 0.2), bright(0.8, 0.8, 0.8);
  SECTION("dark to bright along n: +π/2") {
    for (const Primitive2D& q : ExtractPrimitives(testing::RenderEdge(kSize, p0, theta, dark, bright), {})) {
      const double expect = std::cos(q.theta - theta) > 0 ? M_PI / 2 : -M_PI / 2;
      CHECK(q.phase == Approx(expect).margin(0.25));
    }
  }
  SECTION("bright to dark along n: −π/2") {
    for (const Primitive2D& q : ExtractPrimitives(testing::RenderEdge(kSize, p0, theta, bright, dark), {})) {
      const double expect = std::cos(q.theta - theta) > 0 ? -M_PI / 2 : M_PI / 2;
      CHECK(q.phase == Approx(expect).margin(0.25));
    }
  }
  SECTION("bright line: 0, middle colour is the line colour") {
    const auto prims = ExtractPrimitives(testing::RenderLine(kSize, p0, theta, 1.5, bright, dark), {});
    REQUIRE(prims.size() >= 10);
    for (const Primitive2D& q : prims) {
      CHECK(std::abs(q.phase) < 0.35);
      CHECK(q.is_line);
      CHECK(std::abs(SignedDistance(q.pos.x, q.pos.y, p0, theta)) < 0.5);
      CHECK(q.c_middle[0] > q.c_left[0] + 0.2);
      CHECK(cv::norm(q.c_left - dark) < 0.05);
      CHECK(cv::norm(q.c_right - dark) < 0.05);
    }
  }
  SECTION("dark line: ±π") {
    const auto prims = ExtractPrimitives(testing::RenderLine(kSize, p0, theta, 1.5, dark, bright), {});
    REQUIRE(prims.size() >= 10);
    for (const Primitive2D& q : prims) {
      CHECK(std::abs(q.phase) > M_PI - 0.35);
      CHECK(q.is_line);
    }
  }
}

// Spec 3 §12: winner-take-all leaves no two primitives closer than d_leb.
TEST_CASE("Winner-take-all spacing on a cluttered image", "[perception][primitive2d]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const cv::Size size(160, 120);
  const cv::Mat img = testing::PolygonScene::Random(size, 12, seed).Render(size, 0.0);
  const PrimitiveParams params;
  const std::vector<Primitive2D> prims = ExtractPrimitives(img, params);
  REQUIRE(prims.size() > 50);
  double min_d = 1e9;
  for (size_t i = 0; i < prims.size(); ++i)
    for (size_t j = i + 1; j < prims.size(); ++j) min_d = std::min(min_d, cv::norm(prims[i].pos - prims[j].pos));
  CHECK(min_d >= params.d_leb);
  for (size_t i = 1; i < prims.size(); ++i) CHECK(prims[i - 1].amplitude >= prims[i].amplitude);
  for (const Primitive2D& q : prims) {
    CHECK(q.origin_variance > params.min_origin_variance);
    CHECK(q.line_variance < params.max_line_variance);
    CHECK(q.i1d_confidence == Approx(q.origin_variance * (1 - q.line_variance)));
  }
}

// Spec 3 §3.3 / §9.1 (Fig. 13 of [P]): edges closer than a scale's d_leb fuse. Vertical stripes of
// width 5 px: scale 1 (d_leb 3) keeps every edge as a distinct step edge; scale 2 (d_leb 6) sees one
// line per stripe pair; scale 3 drops almost all of them.
TEST_CASE("Scales: narrow stripes are edges at scale 1, lines at scale 2", "[perception][primitive2d]") {
  const double w = 5.0, x0 = 30.0;
  const cv::Mat img = testing::Render({200, 80}, [&](double x, double) {
    if (x < x0 || x >= x0 + 12 * w) return cv::Vec3d(0.5, 0.5, 0.5);
    return static_cast<int>(std::floor((x - x0) / w)) % 2 ? cv::Vec3d(0.9, 0.9, 0.9) : cv::Vec3d(0.1, 0.1, 0.1);
  });
  struct Count {
    int columns = 0, lines = 0, total = 0;
  };
  auto count = [&](int scale) {
    Count c;
    std::vector<double> xs;
    for (const Primitive2D& q : ExtractPrimitives(img, PrimitiveParams::ForScale(scale))) {
      if (q.pos.y < 30 || q.pos.y > 50 || q.pos.x < x0 + 2 * w || q.pos.x > x0 + 10 * w) continue;
      ++c.total;
      c.lines += q.is_line ? 1 : 0;
      xs.push_back(q.pos.x);
    }
    std::sort(xs.begin(), xs.end());
    for (size_t i = 0; i < xs.size(); ++i) c.columns += (i == 0 || xs[i] - xs[i - 1] > 2.0) ? 1 : 0;
    return c;
  };
  const Count s1 = count(1), s2 = count(2), s3 = count(3);
  INFO("scale 1: " << s1.columns << " columns, " << s1.lines << "/" << s1.total << " lines; scale 2: " << s2.columns
                   << " columns, " << s2.lines << "/" << s2.total << " lines; scale 3: " << s3.total);
  CHECK(s1.columns >= 7);  // 9 edges at x0 + 2w … x0 + 10w
  CHECK(s1.lines <= 0.1 * s1.total);
  CHECK(s2.columns <= 5);
  CHECK(s2.columns >= 2);
  CHECK(s2.lines >= 0.8 * s2.total);
  CHECK(s3.total * 2 <= s2.total);
}

TEST_CASE("Homogeneous image gives no primitives", "[perception][primitive2d]") {
  cv::Mat img(64, 64, CV_8UC3, cv::Scalar(90, 120, 200));
  CHECK(ExtractPrimitives(img, {}).empty());
}

TEST_CASE("Optic flow per primitive from a previous frame", "[perception][primitive2d]") {
  // A textured scene moved by (+2, 0) px between frames: normal flow along n must match.
  const cv::Size size(128, 96);
  const testing::PolygonScene scene = testing::PolygonScene::Random(size, 8, 7);
  const cv::Mat prev = scene.Render(size, 0.0), cur = scene.Render(size, 2.0);
  const std::vector<Primitive2D> prims = ExtractPrimitives(cur, {}, &prev);
  REQUIRE(prims.size() > 20);
  int good = 0, counted = 0;
  for (const Primitive2D& q : prims) {
    REQUIRE(q.has_flow);
    const cv::Point2d n = q.normal();
    if (std::abs(n.x) < 0.5) continue;  // aperture problem: only the normal component is observable
    ++counted;
    const double normal_flow = q.flow.dot(n), expect = 2.0 * n.x;
    if (std::abs(normal_flow - expect) < 0.5) ++good;
  }
  REQUIRE(counted > 10);
  CHECK(good >= 0.8 * counted);
}

TEST_CASE("PrimitiveParams validation names the field", "[perception][primitive2d]") {
  PrimitiveParams p;
  p.d_leb = -1;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("PrimitiveParams.d_leb"));
  p = PrimitiveParams{};
  p.max_line_variance = 2;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("max_line_variance"));
  CHECK_THROWS_WITH(PrimitiveParams::ForScale(4), Catch::Contains("scale"));
  for (int s = 1; s <= 3; ++s) CHECK_NOTHROW(PrimitiveParams::ForScale(s).ValidateOrThrow());
  CHECK(PrimitiveParams::ForScale(2).d_k == Approx(13.2));
  CHECK_THROWS_AS(ExtractPrimitives(cv::Mat(32, 32, CV_8UC1), {}), std::invalid_argument);
}

}  // namespace
}  // namespace tb
