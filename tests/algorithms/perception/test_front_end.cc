#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "algorithms/perception/primitive_distance.h"
#include "algorithms/perception/stereo_front_end.h"
#include "tests/algorithms/perception/synthetic_images.h"

namespace tb {
namespace {

Primitive2D Edge(double theta, double phase, const cv::Vec3d& left, const cv::Vec3d& right) {
  Primitive2D q;
  q.theta = theta;
  q.phase = phase;
  q.c_left = left;
  q.c_right = right;
  q.rho = 11;
  return q;
}

// Spec 3 §3.5: a dark→bright edge is close to the bright→dark edge of the flipped orientation.
TEST_CASE("Modality distances respect the half-torus topology", "[perception][distance]") {
  const cv::Vec3d red(1, 0, 0), blue(0, 0, 1);
  const Primitive2D a = Edge(1 * M_PI / 180, M_PI / 2, red, blue);
  // Same physical edge, orientation just across the seam: n flips, so phase and sides flip too.
  const Primitive2D b = Edge(179 * M_PI / 180, -M_PI / 2, blue, red);
  const ModalityDistances d = ComputeModalityDistances(a, b);
  CHECK(SeamFlipped(a, b));
  CHECK(d.orientation == Approx(2.0 / 90.0));
  CHECK(d.phase == Approx(0.0).margin(1e-12));
  CHECK(d.colour == Approx(0.0).margin(1e-12));
  CHECK_FALSE(d.has_flow);
  // Without the seam: opposite phase and swapped colours are maximally far.
  const Primitive2D c = Edge(3 * M_PI / 180, -M_PI / 2, blue, red);
  const ModalityDistances e = ComputeModalityDistances(a, c);
  CHECK(e.phase == Approx(1.0));
  CHECK(e.colour == Approx(std::sqrt(2.0) / std::sqrt(3.0)));
  // Bright lines: close to bright lines of any orientation sign, far from dark lines.
  Primitive2D bright1 = Edge(0.1, 0.0, blue, blue), bright2 = Edge(M_PI - 0.1, 0.0, blue, blue);
  const Primitive2D dark = Edge(0.1, -M_PI, blue, blue);
  CHECK(ComputeModalityDistances(bright1, bright2).phase == Approx(0.0).margin(1e-12));
  CHECK(ComputeModalityDistances(bright1, dark).phase == Approx(1.0));
  // Weighted combination renormalises without flow.
  ModalityWeights w;
  const double expect =
      (w.orientation * e.orientation + w.phase * e.phase + w.colour * e.colour) / (w.orientation + w.phase + w.colour);
  CHECK(CombinedDistance(e, w) == Approx(expect));
  // Normal flow: equal normal components → 0 whatever the tangential part.
  Primitive2D f1 = a, f2 = a;
  f1.has_flow = f2.has_flow = true;
  f1.flow = {3.0, 1.0};  // n = (−sin θ, cos θ) ≈ (0, 1): normal flow ≈ 1
  f2.flow = {-2.0, 1.0};
  const ModalityDistances df = ComputeModalityDistances(f1, f2);
  CHECK(df.has_flow);
  CHECK(df.flow == Approx(std::abs(f1.flow.dot(a.normal()) - f2.flow.dot(a.normal())) /
                          (std::abs(f1.flow.dot(a.normal())) + std::abs(f2.flow.dot(a.normal())) + 1.0)));
  CHECK(df.flow < 0.1);
}

TEST_CASE("Stereo front end end to end on a shifted pair", "[perception][front_end]") {
  const cv::Size size(200, 150);
  const double disparity = 16.0, f = 300.0, B = 0.12;
  const testing::PolygonScene scene = testing::PolygonScene::Random(size, 12, 4);
  const cv::Mat left = scene.Render(size, 0.0), right = scene.Render(size, -disparity);
  StereoCalibration calib;
  calib.image_size = size;
  calib.P1 = (cv::Mat_<double>(3, 4) << f, 0, 99.5, 0, 0, f, 74.5, 0, 0, 0, 1, 0);
  calib.P2 = (cv::Mat_<double>(3, 4) << f, 0, 99.5, -f * B, 0, f, 74.5, 0, 0, 0, 1, 0);
  StereoFrontEndParams params;
  params.matching.max_disparity = 60;
  StereoFrontEnd fe(calib, params);
  const StereoPerception out = fe.Process(left, right);
  REQUIRE(out.primitives.size() > 30);
  REQUIRE(out.left_groups.group.size() == out.left.size());
  const double z_true = f * B / disparity;
  int close = 0, counted = 0;
  for (const Primitive3D& p : out.primitives) {
    CHECK(p.group == out.left_groups.group[p.left]);
    CHECK(p.t.norm() == Approx(1.0));
    CHECK(std::isfinite(p.X.z()));
    if (std::abs(std::sin(out.left[p.left].theta)) < 0.34) continue;
    ++counted;
    if (std::abs(p.X.z() - z_true) < 0.05 * z_true) ++close;
  }
  REQUIRE(counted > 20);
  CHECK(close >= 0.9 * counted);
  CHECK(out.timing.total >= out.timing.extract_left);
  // Bad input.
  CHECK_THROWS_WITH(fe.Process(left, cv::Mat(10, 10, CV_8UC3)), Catch::Contains("sizes differ"));
  StereoCalibration unrectified;
  CHECK_THROWS_WITH(StereoFrontEnd(unrectified, params), Catch::Contains("StereoCalibration.P1"));
  params.smoothing_iterations = -1;
  CHECK_THROWS_WITH(StereoFrontEnd(calib, params), Catch::Contains("smoothing_iterations"));
}

// Scales run independently and are concatenated: each scale's slice of the merged result must equal
// that scale run alone (the reference), with every index shifted by what precedes it.
TEST_CASE("Stereo front end with three scales concatenates independent scales", "[perception][front_end]") {
  const cv::Size size(240, 180);
  const double disparity = 12.0, f = 300.0, B = 0.12;
  const testing::PolygonScene scene = testing::PolygonScene::Random(size, 10, 7);
  const cv::Mat left = scene.Render(size, 0.0), right = scene.Render(size, -disparity);
  StereoCalibration calib;
  calib.image_size = size;
  calib.P1 = (cv::Mat_<double>(3, 4) << f, 0, 119.5, 0, 0, f, 89.5, 0, 0, 0, 1, 0);
  calib.P2 = (cv::Mat_<double>(3, 4) << f, 0, 119.5, -f * B, 0, f, 89.5, 0, 0, 0, 1, 0);
  StereoFrontEndParams params;
  params.matching.max_disparity = 40;
  params.scales = {1, 2, 3};
  const StereoPerception all = StereoFrontEnd(calib, params).Process(left, right);

  size_t L = 0, R = 0, H = 0, P = 0;
  int GL = 0;
  for (int s = 1; s <= 3; ++s) {
    StereoFrontEndParams one = params;
    one.scales.clear();
    one.primitives = PrimitiveParams::ForScale(s);
    const StereoPerception ref = StereoFrontEnd(calib, one).Process(left, right);
    INFO("scale " << s);
    REQUIRE(!ref.left.empty());
    REQUIRE(L + ref.left.size() <= all.left.size());
    for (size_t i = 0; i < ref.left.size(); ++i) {
      CHECK(all.left[L + i].scale == s);
      CHECK(all.left[L + i].pos == ref.left[i].pos);
      CHECK(all.left_groups.group[L + i] == ref.left_groups.group[i] + GL);
      CHECK(all.matches.best[L + i] == (ref.matches.best[i] < 0 ? -1 : ref.matches.best[i] + static_cast<int>(H)));
    }
    for (size_t k = 0; k < ref.primitives.size(); ++k) {
      const Primitive3D& a = all.primitives[P + k];
      const Primitive3D& b = ref.primitives[k];
      CHECK(a.left == b.left + static_cast<int>(L));
      CHECK(a.right == b.right + static_cast<int>(R));
      CHECK(a.X.isApprox(b.X));
      CHECK(all.matches.hypotheses[a.hypothesis].left == a.left);
    }
    L += ref.left.size(), R += ref.right.size(), H += ref.matches.hypotheses.size(), P += ref.primitives.size();
    GL += ref.left_groups.num_groups;
  }
  CHECK(all.left.size() == L);
  CHECK(all.right.size() == R);
  CHECK(all.primitives.size() == P);
  CHECK(all.matches.first.size() == L + 1);
  CHECK(all.matches.first.back() == static_cast<int>(H));
  CHECK(all.left_groups.num_groups == GL);
  // Coarser scales see fewer, sparser primitives (d_leb 3, 6, 7.5 px).
  CHECK(std::count_if(all.left.begin(), all.left.end(), [](const Primitive2D& q) { return q.scale == 1; }) >
        std::count_if(all.left.begin(), all.left.end(), [](const Primitive2D& q) { return q.scale == 3; }));
  params.scales = {1, 1};
  CHECK_THROWS_WITH(StereoFrontEnd(calib, params), Catch::Contains("StereoFrontEndParams.scales"));
  params.scales = {4};
  CHECK_THROWS_WITH(StereoFrontEnd(calib, params), Catch::Contains("StereoFrontEndParams.scales"));
}

}  // namespace
}  // namespace tb
