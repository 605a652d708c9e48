#include "sim/render/render_convert.h"

#include <cstddef>
#include <limits>

namespace tb {

cv::Mat GlRgbToBgr(const unsigned char* rgb, int width, int height) {
  cv::Mat out(height, width, CV_8UC3);
  const size_t row_bytes = static_cast<size_t>(3) * width;
  for (int r = 0; r < height; ++r) {
    const unsigned char* src = rgb + row_bytes * (height - 1 - r);
    unsigned char* dst = out.ptr<unsigned char>(r);
    for (int c = 0; c < width; ++c) {
      dst[3 * c + 0] = src[3 * c + 2];
      dst[3 * c + 1] = src[3 * c + 1];
      dst[3 * c + 2] = src[3 * c + 0];
    }
  }
  return out;
}

cv::Mat GlDepthToMetric(const float* depth, int width, int height, double near_m, double far_m) {
  cv::Mat out(height, width, CV_32FC1);
  const double k = 1.0 - near_m / far_m;
  const float inf = std::numeric_limits<float>::infinity();
  for (int r = 0; r < height; ++r) {
    const float* src = depth + static_cast<size_t>(width) * (height - 1 - r);
    float* dst = out.ptr<float>(r);
    for (int c = 0; c < width; ++c) {
      const double d = src[c];
      dst[c] = d >= 1.0 ? inf : static_cast<float>(near_m / (1.0 - d * k));
    }
  }
  return out;
}

void DecodeSegmentation(const unsigned char* rgb, int width, int height, const std::vector<int>& segid_to_geom,
                        const int* geom_bodyid, int ngeom, cv::Mat* geom_id, cv::Mat* body_id) {
  geom_id->create(height, width, CV_32SC1);
  body_id->create(height, width, CV_32SC1);
  const int nseg = static_cast<int>(segid_to_geom.size());
  for (int r = 0; r < height; ++r) {
    const unsigned char* src = rgb + static_cast<size_t>(3) * width * (height - 1 - r);
    int* g = geom_id->ptr<int>(r);
    int* b = body_id->ptr<int>(r);
    for (int c = 0; c < width; ++c) {
      const unsigned char* px = src + 3 * static_cast<std::ptrdiff_t>(c);
      const int segid = (px[0] | (px[1] << 8) | (px[2] << 16)) - 1;
      const int geom = (segid >= 0 && segid < nseg) ? segid_to_geom[segid] : -1;
      const bool valid = geom >= 0 && geom < ngeom;
      g[c] = valid ? geom : -1;
      b[c] = valid ? geom_bodyid[geom] : -1;
    }
  }
}

}  // namespace tb
