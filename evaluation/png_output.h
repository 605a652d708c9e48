// Images among a report's all-or-nothing output files (reporting::OutputFiles, reporting/output_files.h):
// encoded here, where OpenCV is, so the reporting library itself needs none.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "reporting/output_files.h"

namespace tb {

// Adds the image, encoded as PNG (lossless); throws std::runtime_error naming the path if OpenCV cannot
// encode it.
void AddPng(reporting::OutputFiles* files, const std::string& path, const cv::Mat& image);

}  // namespace tb
