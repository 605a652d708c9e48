// Reading an image file with errors that name the file and say why (cv::imread only returns an
// empty matrix, and prints OpenCV's reason to stderr).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace tb {

// OpenCV's own limit on decoded pixels (CV_IO_MAX_IMAGE_PIXELS, default 2^30).
constexpr double kMaxImagePixels = 1073741824.0;

// cv::imread(path, flags), or std::runtime_error "<path>: ...": missing, not a regular file, empty,
// a PNG whose header claims more than kMaxImagePixels pixels (checked before decoding), or not
// decodable.
cv::Mat ReadImageFile(const std::string& path, int flags);

}  // namespace tb
