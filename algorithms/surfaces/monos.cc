#include "algorithms/surfaces/monos.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace tb::surfaces {

void MonoParams::ValidateOrThrow() const {
  auto bad = [](const std::string& f, const std::string& e) {
    throw std::invalid_argument("MonoParams." + f + ": expected " + e);
  };
  if (!(spacing >= 1.0)) bad("spacing", ">= 1 px");
  if (patch_radius < 0 || patch_radius > 50) bad("patch_radius", "0..50 px");
  if (!(max_channel_std >= 0.0)) bad("max_channel_std", ">= 0");
  if (!(min_edge_distance >= 0.0)) bad("min_edge_distance", ">= 0 px");
  if (border < 0) bad("border", ">= 0 px");
}

MonoGrid ExtractMonos(const cv::Mat& bgr, const std::vector<cv::Point2d>& edges, const MonoParams& params) {
  params.ValidateOrThrow();
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("ExtractMonos: expected a CV_8UC3 BGR image");
  const int W = bgr.cols, H = bgr.rows;
  // Integral images of the values and their squares give every patch's mean and variance in O(1).
  cv::Mat f;
  bgr.convertTo(f, CV_64FC3, 1.0 / 255.0);
  cv::Mat sum, sqsum;
  cv::integral(f, sum, sqsum, CV_64F, CV_64F);
  // Edge occupancy: a coarse bucket grid of the edge positions.
  const double reach = params.min_edge_distance;
  const int bucket = std::max(1, static_cast<int>(std::ceil(reach)));
  const int bw = W / bucket + 1, bh = H / bucket + 1;
  std::vector<std::vector<cv::Point2d>> buckets(static_cast<size_t>(bw * bh));
  for (const cv::Point2d& e : edges) {
    const int bx = static_cast<int>(std::floor(e.x / bucket)), by = static_cast<int>(std::floor(e.y / bucket));
    if (bx < 0 || by < 0 || bx >= bw || by >= bh) continue;
    buckets[static_cast<size_t>(by) * static_cast<size_t>(bw) + static_cast<size_t>(bx)].push_back(e);
  }
  auto near_edge = [&](double x, double y) {
    const int bx = static_cast<int>(std::floor(x / bucket)), by = static_cast<int>(std::floor(y / bucket));
    for (int j = by - 1; j <= by + 1; ++j)
      for (int i = bx - 1; i <= bx + 1; ++i) {
        if (i < 0 || j < 0 || i >= bw || j >= bh) continue;
        for (const cv::Point2d& e : buckets[static_cast<size_t>(j) * static_cast<size_t>(bw) + static_cast<size_t>(i)])
          if (std::hypot(e.x - x, e.y - y) < reach) return true;
      }
    return false;
  };

  MonoGrid g;
  const int r = params.patch_radius;
  const int margin = std::max(params.border, r);
  if (W - 2 * margin <= 0 || H - 2 * margin <= 0) return g;
  g.cols = static_cast<int>(std::floor((W - 1 - 2 * margin) / params.spacing)) + 1;
  g.rows = static_cast<int>(std::floor((H - 1 - 2 * margin) / params.spacing)) + 1;
  g.cell.assign(static_cast<size_t>(g.rows) * static_cast<size_t>(g.cols), -1);
  const double n = (2.0 * r + 1) * (2.0 * r + 1);
  const double max_var = params.max_channel_std * params.max_channel_std;
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      const int x = margin + static_cast<int>(std::lround(col * params.spacing));
      const int y = margin + static_cast<int>(std::lround(row * params.spacing));
      const int x0 = x - r, y0 = y - r, x1 = x + r + 1, y1 = y + r + 1;
      const cv::Vec3d s =
          sum.at<cv::Vec3d>(y1, x1) - sum.at<cv::Vec3d>(y0, x1) - sum.at<cv::Vec3d>(y1, x0) + sum.at<cv::Vec3d>(y0, x0);
      const cv::Vec3d q = sqsum.at<cv::Vec3d>(y1, x1) - sqsum.at<cv::Vec3d>(y0, x1) - sqsum.at<cv::Vec3d>(y1, x0) +
                          sqsum.at<cv::Vec3d>(y0, x0);
      bool homogeneous = true;
      cv::Vec3d mean_bgr;
      for (int k = 0; k < 3; ++k) {
        mean_bgr[k] = s[k] / n;
        const double var = q[k] / n - mean_bgr[k] * mean_bgr[k];
        if (var > max_var) homogeneous = false;
      }
      if (!homogeneous || near_edge(x, y)) continue;
      Mono2D m;
      m.x = cv::Point2d(x, y);
      m.c = cv::Vec3d(mean_bgr[2], mean_bgr[1], mean_bgr[0]);  // BGR → RGB
      m.row = row;
      m.col = col;
      g.cell[static_cast<size_t>(row) * static_cast<size_t>(g.cols) + static_cast<size_t>(col)] =
          static_cast<int>(g.monos.size());
      g.monos.push_back(m);
    }
  return g;
}

}  // namespace tb::surfaces
