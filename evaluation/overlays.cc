#include "evaluation/overlays.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

namespace tb {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for cv::line
constexpr double kOne = 1 << kShift;

cv::Point Fixed(cv::Point2d p, int scale) {
  // Input pixel centre (x, y) maps to output (scale·x + (scale − 1)/2).
  return {static_cast<int>(std::lround((p.x * scale + 0.5 * (scale - 1)) * kOne)),
          static_cast<int>(std::lround((p.y * scale + 0.5 * (scale - 1)) * kOne))};
}

cv::Mat Dimmed(const cv::Mat& bgr, int scale) {
  cv::Mat grey, out;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey, CV_8U, 0.45, 40);
  cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
  cv::resize(out, out, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return out;
}

cv::Scalar Hsv(double hue_deg, double s = 255, double v = 255) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(std::fmod(hue_deg, 360.0) / 2.0, s, v)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

cv::Scalar RgbToBgr(const cv::Vec3d& rgb) {
  return {255 * std::clamp(rgb[2], 0.0, 1.0), 255 * std::clamp(rgb[1], 0.0, 1.0), 255 * std::clamp(rgb[0], 0.0, 1.0)};
}

void Segment(cv::Mat* img, cv::Point2d c, cv::Point2d t, double half, const cv::Scalar& colour, int scale,
             int thickness) {
  cv::line(*img, Fixed(c - half * t, scale), Fixed(c + half * t, scale), colour, thickness, cv::LINE_AA, kShift);
}

// Turbo colour of v in [0, 1].
cv::Scalar Turbo(double v) {
  cv::Mat g(1, 1, CV_8UC1, cv::Scalar(std::clamp(v, 0.0, 1.0) * 255.0)), c;
  cv::applyColorMap(g, c, cv::COLORMAP_TURBO);
  const cv::Vec3b b = c.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(b[0]), static_cast<double>(b[1]), static_cast<double>(b[2])};
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1))];
}

void Label(cv::Mat* img, const std::string& text, cv::Point at) {
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat DrawOrientationOverlay(const cv::Mat& bgr, const std::vector<Primitive2D>& primitives,
                               const OverlayStyle& style) {
  cv::Mat out = Dimmed(bgr, style.scale);
  for (const Primitive2D& p : primitives) {
    Segment(&out, p.pos, p.tangent(), 0.5 * style.segment, Hsv(p.theta / M_PI * 360.0), style.scale, 2);
  }
  Label(&out, std::to_string(primitives.size()) + " primitives, hue = orientation", {8, 20});
  return out;
}

cv::Mat DrawColourOverlay(const cv::Mat& bgr, const std::vector<Primitive2D>& primitives, const OverlayStyle& style) {
  cv::Mat out(bgr.rows * style.scale, bgr.cols * style.scale, CV_8UC3, cv::Scalar(128, 128, 128));
  const double half = 0.5 * style.segment;
  for (const Primitive2D& p : primitives) {
    const cv::Point2d n = p.normal(), t = p.tangent();
    Segment(&out, p.pos - 1.5 * n, t, half, RgbToBgr(p.c_left), style.scale, 2);
    Segment(&out, p.pos + 1.5 * n, t, half, RgbToBgr(p.c_right), style.scale, 2);
    if (p.is_line) Segment(&out, p.pos, t, half, RgbToBgr(p.c_middle), style.scale, 1);
  }
  Label(&out, "sampled colours: c_left (-n side), c_right (+n side)", {8, 20});
  return out;
}

cv::Mat DrawGroupOverlay(const cv::Mat& bgr, const std::vector<Primitive2D>& primitives, const Grouping& groups,
                         const OverlayStyle& style) {
  cv::Mat out = Dimmed(bgr, style.scale);
  int multi = 0;
  for (int g = 0; g < groups.num_groups; ++g) multi += groups.group_size[g] > 1 ? 1 : 0;
  for (size_t i = 0; i < primitives.size(); ++i) {
    const int g = i < groups.group.size() ? groups.group[i] : -1;
    const bool single = g < 0 || groups.group_size[g] <= 1;
    const cv::Scalar c = single ? cv::Scalar(150, 150, 150) : Hsv(std::fmod(0.61803398875 * g, 1.0) * 360.0, 230, 255);
    Segment(&out, primitives[i].pos, primitives[i].tangent(), 0.5 * style.segment, c, style.scale, single ? 1 : 2);
  }
  Label(&out,
        std::to_string(multi) + " groups of 2+ (colours), " + std::to_string(groups.num_groups - multi) +
            " single primitives (grey)",
        {8, 20});
  return out;
}

cv::Mat DrawReprojectionOverlay(const cv::Mat& right_bgr, const std::vector<Primitive3D>& primitives,
                                const StereoCalibration& calibration, const OverlayStyle& style) {
  cv::Mat out = Dimmed(right_bgr, style.scale);
  const RectifiedGeometry geo = RectifiedGeometry::FromCalibration(calibration);
  // Colour range from the well-conditioned primitives (wrong matches of horizontal contours can be
  // metres away and would wash the scene out).
  std::vector<double> z, zg;
  for (const Primitive3D& p : primitives) {
    z.push_back(p.X.z());
    if (p.conditioning > 0.3) zg.push_back(p.X.z());
  }
  if (zg.empty()) zg = z;
  const double z0 = Percentile(zg, 0.02), z1 = std::max(Percentile(zg, 0.98), z0 + 1e-6);
  int drawn = 0;
  for (const Primitive3D& p : primitives) {
    cv::Point2d pos;
    double theta = 0;
    if (!ProjectPrimitive(p, geo, 1, &pos, &theta)) continue;
    const cv::Point2d t(std::cos(theta), std::sin(theta));
    if (cv::norm(pos - p.right_pos) > 1.0) {
      cv::line(out, Fixed(pos, style.scale), Fixed(p.right_pos, style.scale), cv::Scalar(255, 255, 255), 1, cv::LINE_AA,
               kShift);
    }
    Segment(&out, pos, t, 0.5 * style.segment, Turbo(1.0 - (p.X.z() - z0) / (z1 - z0)), style.scale, 2);
    ++drawn;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d 3D primitives reprojected into the right image; red z<=%.3f m, blue z>=%.3f m",
                drawn, z0, z1);
  Label(&out, buf, {8, 20});
  return out;
}

cv::Mat DrawTopDown(const std::vector<Primitive3D>& prims, cv::Size size, double span) {
  cv::Mat out(size, CV_8UC3, cv::Scalar(250, 250, 250));
  std::vector<double> xs, ys, zs;
  for (const Primitive3D& p : prims) {
    xs.push_back(p.X.x());
    ys.push_back(p.X.y());
    zs.push_back(p.X.z());
  }
  // Fixed span centred on the median of the well-conditioned primitives (contours far from the
  // epipolar direction, conditioning > 0.3): wrong matches of horizontal contours, metres away, must
  // neither move the view nor shrink the scene to a dot.
  std::vector<double> gx, gy, gz;
  for (const Primitive3D& p : prims) {
    if (p.conditioning > 0.3) gx.push_back(p.X.x()), gy.push_back(p.X.y()), gz.push_back(p.X.z());
  }
  if (gx.empty()) gx = xs, gy = ys, gz = zs;
  const double cx = gx.empty() ? 0.0 : Percentile(gx, 0.5), cy = gy.empty() ? 0.0 : Percentile(gy, 0.5);
  const double ppm = (std::min(size.width, size.height) - 40) / span;  // pixels per metre
  auto to_px = [&](double x, double y) {
    return cv::Point2d(size.width / 2.0 + (x - cx) * ppm, size.height / 2.0 + 10 - (y - cy) * ppm);
  };
  const double grid = 0.05;
  const double half = 0.5 * span + grid;
  for (double g = std::floor((cx - half) / grid) * grid; g <= cx + half; g += grid) {
    const bool axis = std::abs(g) < 1e-9;
    cv::line(out, to_px(g, cy - half), to_px(g, cy + half),
             axis ? cv::Scalar(120, 120, 120) : cv::Scalar(215, 215, 215), 1);
  }
  for (double g = std::floor((cy - half) / grid) * grid; g <= cy + half; g += grid) {
    const bool axis = std::abs(g) < 1e-9;
    cv::line(out, to_px(cx - half, g), to_px(cx + half, g),
             axis ? cv::Scalar(120, 120, 120) : cv::Scalar(215, 215, 215), 1);
  }
  const double z0 = std::min(0.0, Percentile(gz, 0.05)), z1 = std::max(Percentile(gz, 0.95), z0 + 0.05);
  // Low first, so the tops of objects are drawn over the table.
  std::vector<size_t> order(prims.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return prims[a].X.z() < prims[b].X.z(); });
  int outside = 0;
  const cv::Rect2d inside(0, 0, size.width, size.height);
  for (size_t i : order) {
    const Primitive3D& p = prims[i];
    const cv::Point2d c = to_px(p.X.x(), p.X.y());
    if (!inside.contains(c)) {
      ++outside;
      continue;
    }
    Eigen::Vector2d t(p.t.x(), p.t.y());
    const double len = t.norm();
    const cv::Scalar col = Turbo((p.X.z() - z0) / (z1 - z0));
    if (len < 0.2) {  // nearly vertical in the world: a dot
      cv::circle(out, c, 3, col, -1, cv::LINE_AA);
      continue;
    }
    t /= len;
    const double h = 0.006 * ppm;
    cv::line(out, c - cv::Point2d(t.x() * h, -t.y() * h), c + cv::Point2d(t.x() * h, -t.y() * h), col, 2, cv::LINE_AA);
  }
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "top-down, world x right / y up, grid 5 cm, axes x=0 / y=0 dark; colour = height z, blue %.2f .. red "
                "%.2f m",
                z0, z1);
  cv::putText(out, buf, {8, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::snprintf(buf, sizeof buf,
                "%zu 3D primitives, %d outside this %.2f m view (not drawn); segments = Theta, dots = vertical",
                prims.size(), outside, span);
  cv::putText(out, buf, {8, 34}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return out;
}

}  // namespace tb
