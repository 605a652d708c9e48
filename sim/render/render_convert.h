// Conversions from what mjr_readPixels returns to the images the rest of the testbed uses.
// No GL and no MuJoCo: plain buffers in, cv::Mat out, so they can be tested on synthetic data.
//
// Input layout (OpenGL): rows bottom-up, RGB bytes / float depth in [0, 1], w*h pixels.
// Output layout (OpenCV): rows top-first.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace tb {

// Bottom-up RGB -> top-first BGR, CV_8UC3.
cv::Mat GlRgbToBgr(const unsigned char* rgb, int width, int height);

// Non-linear depth d in [0, 1] -> metric depth along the optical axis (CV_32FC1, metres):
//   z = n / (1 - d (1 - n/f)),   n, f = near/far clip distances in metres (znear·extent, zfar·extent).
// Pixels at the far plane (d >= 1: nothing drawn) get +infinity.
cv::Mat GlDepthToMetric(const float* depth, int width, int height, double near_m, double far_m);

// Segmentation image rendered with mjRND_SEGMENT + mjRND_IDCOLOR. MuJoCo (render_gl3.c) paints each
// scene geom with the colour r + 256 g + 65536 b = segid + 1, segid being the geom's index in
// mjvScene::geoms, and the background black (0). `segid_to_geom[s]` is the model geom id of scene geom
// s (-1 for decorations, sites, skins); `geom_bodyid` maps geom id -> body id (mjModel::geom_bodyid,
// `ngeom` entries). Outputs (top-first, CV_32SC1): geom ids and body ids, -1 where there is no model
// geom (background or non-geom). An out-of-range colour also gives -1.
void DecodeSegmentation(const unsigned char* rgb, int width, int height, const std::vector<int>& segid_to_geom,
                        const int* geom_bodyid, int ngeom, cv::Mat* geom_id, cv::Mat* body_id);

}  // namespace tb
