#include "evaluation/png_output.h"

#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace tb {

void AddPng(reporting::OutputFiles* files, const std::string& path, const cv::Mat& image) {
  std::vector<uchar> buf;
  if (image.empty() || !cv::imencode(".png", image, buf)) {
    throw std::runtime_error(path + ": cannot encode the image as PNG");
  }
  files->Add(path, std::string(buf.begin(), buf.end()));
}

}  // namespace tb
