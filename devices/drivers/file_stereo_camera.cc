#include "devices/drivers/file_stereo_camera.h"

#include <filesystem>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "devices/drivers/image_file.h"
#include "devices/drivers/stereo_calibration_io.h"

namespace tb {
namespace fs = std::filesystem;

FileStereoCamera::FileStereoCamera(FileStereoCameraConfig config)
    : StereoCamera("file_stereo_camera"), config_(std::move(config)) {}

Status FileStereoCamera::OnConfigure() {
  if (config_.pairs.empty()) return {StatusCode::kInvalidArgument, name() + ": no image pairs given"};
  if (!(config_.frame_period > 0)) return {StatusCode::kInvalidArgument, name() + ": frame_period must be > 0"};
  try {
    calibration_ = ReadStereoCalibration(config_.calibration_file);
  } catch (const std::exception& e) {
    return {StatusCode::kInvalidArgument, e.what()};
  }
  for (const auto& [l, r] : config_.pairs) {
    for (const std::string& f : {l, r}) {
      if (!fs::is_regular_file(f)) return {StatusCode::kInvalidArgument, f + ": image file does not exist"};
    }
  }
  CompleteRectification(calibration_);
  rectifier_ = config_.already_rectified ? StereoRectifier() : StereoRectifier(calibration_);
  return Status::Ok();
}

Status FileStereoCamera::OnActivate() {
  next_ = 0;
  return Status::Ok();
}

Result<StereoFrame> FileStereoCamera::DoCapture() {
  if (next_ >= config_.pairs.size()) {
    if (!config_.loop) return {{StatusCode::kUnavailable, name() + ": no more image pairs"}, {}};
    next_ = 0;
  }
  const size_t index = next_++;
  const auto& [lp, rp] = config_.pairs[index];
  StereoFrame f;
  f.stamp_left = f.stamp_right = static_cast<double>(index) * config_.frame_period;
  cv::Mat raw[2];
  const std::string* paths[2] = {&lp, &rp};
  for (int k = 0; k < 2; ++k) {
    try {
      raw[k] = ReadImageFile(*paths[k], cv::IMREAD_COLOR);
    } catch (const std::exception& e) {
      return {{StatusCode::kFault, e.what()}, {}};
    }
    if (raw[k].size() != calibration_.image_size) {
      return {{StatusCode::kFault, *paths[k] + ": image is " + std::to_string(raw[k].cols) + "x" +
                                       std::to_string(raw[k].rows) + ", the calibration expects " +
                                       std::to_string(calibration_.image_size.width) + "x" +
                                       std::to_string(calibration_.image_size.height)},
              {}};
    }
  }
  rectifier_.Apply(raw[0], raw[1], f.left, f.right);
  return {Status::Ok(), f};
}

std::vector<std::pair<std::string, std::string>> PairImageFiles(const std::string& left_pattern,
                                                                const std::string& right_pattern) {
  auto list = [](const std::string& pattern) {
    std::vector<cv::String> files;
    const std::string p = fs::is_directory(pattern) ? (fs::path(pattern) / "*").string() : pattern;
    const fs::path dir = fs::path(p).parent_path();
    if (!dir.empty() && !fs::is_directory(dir)) {
      throw std::runtime_error(pattern + ": directory " + dir.string() + " does not exist");
    }
    try {
      cv::glob(p, files, false);
    } catch (const cv::Exception& e) {
      throw std::runtime_error(pattern + ": cannot list the images: " + e.msg);
    }
    std::vector<std::string> out(files.begin(), files.end());
    std::sort(out.begin(), out.end());
    return out;
  };
  const std::vector<std::string> l = list(left_pattern), r = list(right_pattern);
  if (l.empty()) throw std::runtime_error(left_pattern + ": no left images match");
  if (r.empty()) throw std::runtime_error(right_pattern + ": no right images match");
  if (l.size() != r.size()) {
    throw std::runtime_error(left_pattern + " and " + right_pattern + ": " + std::to_string(l.size()) + " left but " +
                             std::to_string(r.size()) + " right images");
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (size_t i = 0; i < l.size(); ++i) out.emplace_back(l[i], r[i]);
  return out;
}

}  // namespace tb
