// Analytic test images with anti-aliasing by supersampling: each pixel (centre at integer
// coordinates, area [x−½, x+½]×[y−½, y+½]) is the mean of S×S point samples of a colour function.
#pragma once

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

namespace tb::testing {

using ColourFn = std::function<cv::Vec3d(double x, double y)>;  // RGB in [0, 1]

inline cv::Mat Render(cv::Size size, const ColourFn& f, int supersample = 8) {
  cv::Mat img(size, CV_8UC3);
  const int S = supersample;
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      cv::Vec3d acc(0, 0, 0);
      for (int j = 0; j < S; ++j)
        for (int i = 0; i < S; ++i) acc += f(x - 0.5 + (i + 0.5) / S, y - 0.5 + (j + 0.5) / S);
      acc *= 255.0 / (S * S);
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(acc[2]), cv::saturate_cast<uchar>(acc[1]),
                                          cv::saturate_cast<uchar>(acc[0]));
    }
  }
  return img;
}

// Signed distance of (x, y) from the line through p0 with tangent angle theta, positive on the
// side n = (−sin θ, cos θ) (the "right" side in the primitive convention).
inline double SignedDistance(double x, double y, cv::Point2d p0, double theta) {
  return -(x - p0.x) * std::sin(theta) + (y - p0.y) * std::cos(theta);
}

// Straight step edge: `left` on the −n side, `right` on the +n side.
inline cv::Mat RenderEdge(cv::Size size, cv::Point2d p0, double theta, const cv::Vec3d& left, const cv::Vec3d& right) {
  return Render(size, [=](double x, double y) { return SignedDistance(x, y, p0, theta) > 0 ? right : left; });
}

// Straight line (stripe) of the given width [px] on a background.
inline cv::Mat RenderLine(cv::Size size, cv::Point2d p0, double theta, double width, const cv::Vec3d& line,
                          const cv::Vec3d& background) {
  return Render(size, [=](double x, double y) {
    return std::abs(SignedDistance(x, y, p0, theta)) < 0.5 * width ? line : background;
  });
}

// Angle between two orientations (mod π), in [0, π/2].
inline double OrientationError(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}

// A "scene" of random convex polygons with random colours over a smooth background, shifted
// horizontally by `shift` px (content at x in the unshifted scene appears at x + shift).
struct PolygonScene {
  struct Poly {
    std::vector<cv::Point2d> v;  // counter-clockwise in image coordinates is irrelevant: we test both
    cv::Vec3d colour;
  };
  std::vector<Poly> polys;
  cv::Vec3d background{0.45, 0.45, 0.45};

  static PolygonScene Random(cv::Size size, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(0.1 * size.width, 0.9 * size.width);
    std::uniform_real_distribution<double> uy(0.1 * size.height, 0.9 * size.height);
    std::uniform_real_distribution<double> ur(8.0, 0.12 * std::min(size.width, size.height) + 8.0);
    std::uniform_real_distribution<double> uc(0.05, 0.95), ua(0, 2 * M_PI);
    PolygonScene s;
    for (int k = 0; k < count; ++k) {
      Poly p;
      const double cx = ux(rng), cy = uy(rng), r = ur(rng), a0 = ua(rng);
      const int nv = 3 + static_cast<int>(rng() % 4);
      for (int i = 0; i < nv; ++i) {
        const double a = a0 + 2 * M_PI * i / nv;
        p.v.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
      }
      p.colour = {uc(rng), uc(rng), uc(rng)};
      s.polys.push_back(p);
    }
    return s;
  }

  static bool InsideConvex(const std::vector<cv::Point2d>& v, double x, double y) {
    bool pos = false, neg = false;
    for (size_t i = 0; i < v.size(); ++i) {
      const cv::Point2d a = v[i], b = v[(i + 1) % v.size()];
      const double c = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);
      pos |= c > 0;
      neg |= c < 0;
    }
    return !(pos && neg);
  }

  cv::Vec3d At(double x, double y) const {
    cv::Vec3d c = background;
    for (const Poly& p : polys)
      if (InsideConvex(p.v, x, y)) c = p.colour;  // later polygons are on top
    return c;
  }

  cv::Mat Render(cv::Size size, double shift, int supersample = 4) const {
    return tb::testing::Render(
        size, [&](double x, double y) { return At(x - shift, y); }, supersample);
  }
};

}  // namespace tb::testing
