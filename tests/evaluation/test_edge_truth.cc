// True edges from rendered-truth images (evaluation/edge_truth.h) on synthetic label/depth images whose
// edges are known in closed form.
#include <catch2/catch.hpp>
#include <cmath>

#include "evaluation/edge_truth.h"

namespace {

tb::EdgeTruthInput Flat(int w, int h) {
  tb::EdgeTruthInput in;
  in.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(1.0f));
  in.body = cv::Mat(h, w, CV_32SC1, cv::Scalar(0));
  in.geom = cv::Mat(h, w, CV_32SC1, cv::Scalar(0));
  in.K = cv::Matx33d(500, 0, (w - 1) / 2.0, 0, 500, (h - 1) / 2.0, 0, 0, 1);
  return in;
}

}  // namespace

TEST_CASE("edge truth: a vertical body boundary is found where the labels change", "[evaluation]") {
  // Body 1 for pixel centres x > 10.3: the boundary is only known to lie between x = 10 and x = 11,
  // so the cracks are at x = 10.5 and a point on the true line x = 10.3 is 0.2 px from them.
  tb::EdgeTruthInput in = Flat(24, 24);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) in.body.at<int>(y, x) = x > 10.3 ? 1 : 0;
  const tb::EdgeTruth truth(in);
  REQUIRE(truth.cracks().size() == 24u);  // one per row
  for (const auto& c : truth.cracks()) {
    CHECK(c.p.x == Approx(10.5));
    CHECK(c.kind == tb::kEdgeBody);
  }
  const tb::EdgeTruth::Match m = truth.Nearest({10.3, 12.0});
  REQUIRE(m.found);
  REQUIRE(m.has_theta);
  CHECK(m.distance == Approx(0.2).margin(1e-9));
  CHECK(std::abs(std::cos(m.theta)) < 1e-9);  // vertical: θ = π/2
  CHECK(m.kinds == tb::kEdgeBody);
  // Far from any edge: nothing within the search radius (6 px).
  CHECK_FALSE(truth.Nearest({2.0, 12.0}).found);
}

TEST_CASE("edge truth: oblique edges are located to a fraction of the half-pixel quantisation", "[evaluation]") {
  tb::EdgeTruthParams p;
  p.fit_radius = 5.0;
  const tb::EdgeTruthSelfError e = tb::MeasureEdgeTruthError(p, 36, 5);
  CHECK(e.samples == 36 * 5 * 3);
  INFO("distance median " << e.median_px << " p90 " << e.p90_px << " max " << e.max_px << "; deg median "
                          << e.median_deg << " p90 " << e.p90_deg << " max " << e.max_deg);
  // Binary labels sampled at pixel centres pin a straight edge only to within half a pixel of the
  // crack midpoints (axis-aligned edges reach that bound); oblique edges average out along the line.
  CHECK(e.max_px <= 0.5 + 1e-9);
  CHECK(e.median_px < 0.15);
  CHECK(e.p90_deg < 5.0);
  // With each crack moved to where the true line crosses it (what BoundaryRefiner does with the
  // model's geometry), a straight edge is recovered exactly.
  const tb::EdgeTruthSelfError x = tb::MeasureEdgeTruthError({}, 36, 5, true);
  CHECK(x.max_px < 1e-4);
  CHECK(x.max_deg < 1e-3);
}

TEST_CASE("edge truth: depth steps, creases and colour changes are edges of their own kind", "[evaluation]") {
  tb::EdgeTruthInput in = Flat(30, 20);
  in.normal = cv::Mat(20, 30, CV_32FC3, cv::Scalar(0, 0, -1));
  // Geom 3 has geom 0's colour: the step at 4.5 is a depth edge only (one body, two geoms).
  in.geom_rgb = {cv::Vec3f(0.2f, 0.2f, 0.2f), cv::Vec3f(0.25f, 0.2f, 0.2f), cv::Vec3f(0.9f, 0.2f, 0.2f),
                 cv::Vec3f(0.2f, 0.2f, 0.2f)};
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 30; ++x) {
      if (x >= 5) in.depth.at<float>(y, x) = 1.02f;  // +2% step at 4.5: depth edge
      if (x >= 5) in.geom.at<int>(y, x) = 3;
      if (x >= 12) in.normal.at<cv::Vec3f>(y, x) = cv::Vec3f(0.5f, 0.0f, -0.866f);  // 30° crease at 11.5
      if (x >= 18) in.geom.at<int>(y, x) = 1;  // colour step of 0.05 at 17.5: below colour_step, no edge
      if (x >= 24) in.geom.at<int>(y, x) = 2;  // colour step of 0.65 at 23.5: colour edge
    }
  }
  const tb::EdgeTruth truth(in);
  int depth = 0, crease = 0, colour = 0, other = 0;
  for (const auto& c : truth.cracks()) {
    if (c.p.x == 4.5f && c.kind == tb::kEdgeDepth)
      ++depth;
    else if (c.p.x == 11.5f && c.kind == tb::kEdgeCrease)
      ++crease;
    else if (c.p.x == 23.5f && c.kind == tb::kEdgeColour)
      ++colour;
    else
      ++other;
  }
  CHECK(depth == 20);
  CHECK(crease == 20);
  CHECK(colour == 20);
  CHECK(other == 0);
  // The same depth step within one geom is a grazing slope, not an occlusion: no edge.
  tb::EdgeTruthInput one = in;
  one.geom = cv::Mat(20, 30, CV_32SC1, cv::Scalar(0));
  one.normal = cv::Mat();
  const tb::EdgeTruth single(one);
  for (const auto& c : single.cracks()) CHECK(c.p.x != 4.5f);
  // The depth edge's 3D points are at the NEARER depth (1 m), on the crack's ray.
  const tb::EdgeTruth::Match m = truth.Nearest({4.4, 10.0});
  REQUIRE(m.has_direction3d);
  CHECK(std::abs(m.direction3d.y()) == Approx(1.0).margin(1e-6));  // vertical in the camera frame
  for (const auto& c : truth.cracks()) {
    if (c.p.x == 4.5f) CHECK(c.X.z() == Approx(1.0f));
  }
}

TEST_CASE("edge truth: bad images are refused naming the field", "[evaluation]") {
  tb::EdgeTruthInput in = Flat(10, 10);
  in.body = cv::Mat(9, 10, CV_32SC1, cv::Scalar(0));
  CHECK_THROWS_WITH(tb::EdgeTruth(in), Catch::Contains("EdgeTruthInput.body"));
  in = Flat(10, 10);
  in.depth = cv::Mat(10, 10, CV_64FC1, cv::Scalar(1.0));
  CHECK_THROWS_WITH(tb::EdgeTruth(in), Catch::Contains("EdgeTruthInput.depth"));
}
