// 2D monos π^m = (x, c): homogeneous (intrinsically zero-dimensional) image patches, sampled on a
// regular grid ("complete mode" of the front end; docs/surfaces.md).
//
// A grid point (spacing 10 px, the sampling step of the coplanarity statistics) is a mono when
//   - its (2r+1)² patch is homogeneous: the standard deviation of every RGB channel over the patch is
//     at most max_channel_std (RGB in [0, 1]), and
//   - no edge primitive lies within min_edge_distance px (the patch is not part of an i1D structure).
// c is the mean RGB of the patch, in [0, 1]. (row, col) index the grid, so that neighbouring monos can
// be found in O(1) (region growing, voting.h).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace tb::surfaces {

struct Mono2D {
  cv::Point2d x;         // px, patch centre (integer pixel)
  cv::Vec3d c;           // RGB in [0, 1], patch mean
  int row = 0, col = 0;  // grid indices
};

struct MonoParams {
  double spacing = 10.0;           // px, grid step (the statistics paper samples every 10 px)
  int patch_radius = 4;            // px, patch = (2r+1)²
  double max_channel_std = 0.03;   // homogeneity threshold on every channel's std (RGB [0, 1])
  double min_edge_distance = 6.0;  // px, no edge primitive closer than this
  int border = 8;                  // px, no grid point closer than this to the image border
  // Throws std::invalid_argument naming "MonoParams.<field>" and the expected range.
  void ValidateOrThrow() const;
};

struct MonoGrid {
  std::vector<Mono2D> monos;
  int rows = 0, cols = 0;
  std::vector<int> cell;  // rows*cols, index into monos or −1 (not homogeneous / edge nearby)
  int at(int r, int c) const { return (r < 0 || c < 0 || r >= rows || c >= cols) ? -1 : cell[r * cols + c]; }
};

// bgr: CV_8UC3 BGR image; edges: image positions of the edge primitives (px).
// Throws std::invalid_argument on an empty or non-CV_8UC3 image, or bad parameters.
MonoGrid ExtractMonos(const cv::Mat& bgr, const std::vector<cv::Point2d>& edges, const MonoParams& params = {});

}  // namespace tb::surfaces
