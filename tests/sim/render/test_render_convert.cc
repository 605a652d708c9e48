// Buffer conversions (no GL): flip + RGB->BGR, non-linear -> metric depth, segmentation colour decoding.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/render/render_convert.h"

using tb::DecodeSegmentation;
using tb::GlDepthToMetric;
using tb::GlRgbToBgr;

TEST_CASE("GlRgbToBgr flips rows and swaps channels", "[render]") {
  // 3 wide x 2 high, bottom row first (OpenGL). Pixel (col, gl_row) = (10*col + gl_row, 100 + col, 200 +
  // gl_row).
  const int w = 3, h = 2;
  std::vector<unsigned char> rgb(static_cast<size_t>(3) * w * h);
  for (int gl_row = 0; gl_row < h; ++gl_row) {
    for (int col = 0; col < w; ++col) {
      unsigned char* p = &rgb[3 * (static_cast<size_t>(gl_row) * w + col)];
      p[0] = static_cast<unsigned char>(10 * col + gl_row);
      p[1] = static_cast<unsigned char>(100 + col);
      p[2] = static_cast<unsigned char>(200 + gl_row);
    }
  }
  const cv::Mat bgr = GlRgbToBgr(rgb.data(), w, h);
  REQUIRE(bgr.type() == CV_8UC3);
  REQUIRE(bgr.rows == h);
  REQUIRE(bgr.cols == w);
  for (int row = 0; row < h; ++row) {
    const int gl_row = h - 1 - row;  // top row of the output = last row of the GL buffer
    for (int col = 0; col < w; ++col) {
      const cv::Vec3b& px = bgr.at<cv::Vec3b>(row, col);
      CHECK(px[0] == 200 + gl_row);       // B <- GL blue
      CHECK(px[1] == 100 + col);          // G
      CHECK(px[2] == 10 * col + gl_row);  // R <- GL red
    }
  }
}

TEST_CASE("GlDepthToMetric inverts the perspective depth mapping", "[render]") {
  const double n = 0.02, f = 10.0;
  // The forward mapping of a perspective projection with glDepthRange(0, 1): d(z) = (1 - n/z) / (1 - n/f).
  const std::vector<double> z = {0.02, 0.1, 0.5, 0.849, 1.7, 9.99};
  std::vector<float> d;
  d.reserve(z.size() + 1);
  for (double zi : z) d.push_back(static_cast<float>((1.0 - n / zi) / (1.0 - n / f)));
  d.push_back(1.0f);  // nothing drawn
  const int w = static_cast<int>(d.size());
  const cv::Mat depth = GlDepthToMetric(d.data(), w, 1, n, f);
  REQUIRE(depth.type() == CV_32FC1);
  for (size_t i = 0; i < z.size(); ++i) {
    // float storage of d limits the precision: dz = z^2 / n * (1 - n/f) * 2^-24 (0.2 mm at 1.7 m).
    const double tol = z[i] * z[i] / n * 1.2e-7 + 1e-7;
    CHECK(depth.at<float>(0, static_cast<int>(i)) == Approx(z[i]).margin(tol));
  }
  CHECK(std::isinf(depth.at<float>(0, w - 1)));
}

TEST_CASE("GlDepthToMetric flips rows", "[render]") {
  const float d[2] = {0.0f, 0.5f};  // GL bottom row = 0, top row = 0.5
  const cv::Mat depth = GlDepthToMetric(d, 1, 2, 0.1, 1.0);
  CHECK(depth.at<float>(1, 0) == Approx(0.1));
  CHECK(depth.at<float>(0, 0) == Approx(0.1 / (1.0 - 0.5 * 0.9)));
}

TEST_CASE("DecodeSegmentation maps segid+1 colours to geom and body ids", "[render]") {
  // Scene geoms: 0 -> model geom 4, 1 -> decoration (-1), 2 -> model geom 0, ..., 299 -> model geom 1
  // (needs the green byte: 300 = 0x012C).
  std::vector<int> segid_to_geom(300, -1);
  segid_to_geom[0] = 4;
  segid_to_geom[2] = 0;
  segid_to_geom[299] = 1;
  const int geom_bodyid[5] = {0, 7, 0, 0, 3};
  const auto colour = [](int segid, unsigned char* p) {
    const int c = segid + 1;
    p[0] = static_cast<unsigned char>(c & 0xFF);
    p[1] = static_cast<unsigned char>((c >> 8) & 0xFF);
    p[2] = static_cast<unsigned char>((c >> 16) & 0xFF);
  };
  // 5 x 1 image: background, segid 0, segid 1 (decor), segid 2, segid 299; then a colour beyond the scene.
  std::vector<unsigned char> rgb(static_cast<size_t>(3) * 6, 0);
  colour(0, &rgb[3]);
  colour(1, &rgb[6]);
  colour(2, &rgb[9]);
  colour(299, &rgb[12]);
  colour(5000, &rgb[15]);
  cv::Mat geom, body;
  DecodeSegmentation(rgb.data(), 6, 1, segid_to_geom, geom_bodyid, 5, &geom, &body);
  REQUIRE(geom.type() == CV_32SC1);
  REQUIRE(body.type() == CV_32SC1);
  const int expect_geom[6] = {-1, 4, -1, 0, 1, -1};
  const int expect_body[6] = {-1, 3, -1, 0, 7, -1};
  for (int i = 0; i < 6; ++i) {
    CHECK(geom.at<int>(0, i) == expect_geom[i]);
    CHECK(body.at<int>(0, i) == expect_body[i]);
  }
}
