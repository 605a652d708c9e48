#include "devices/drivers/video_stereo_camera.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "devices/drivers/stereo_calibration_io.h"

namespace tb {
namespace {
double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

VideoStereoCamera::VideoStereoCamera(VideoStereoCameraConfig config, std::string name)
    : StereoCamera(std::move(name)), config_(std::move(config)) {}

Status VideoStereoCamera::OnConfigure() {
  sbs_ = !config_.side_by_side.empty();
  if (sbs_ == (!config_.left.empty() || !config_.right.empty())) {
    return {StatusCode::kInvalidArgument, name() + ": give either left and right, or side_by_side"};
  }
  if (!sbs_ && (config_.left.empty() || config_.right.empty())) {
    return {StatusCode::kInvalidArgument, name() + ": left and right sources are both needed"};
  }
  if (!(config_.pair_tolerance >= 0.0) || config_.max_skips < 0) {
    return {StatusCode::kInvalidArgument, name() + ": pair_tolerance and max_skips must be >= 0"};
  }
  try {
    calibration_ = ReadStereoCalibration(config_.calibration_file);
  } catch (const std::exception& e) {
    return {StatusCode::kInvalidArgument, e.what()};
  }
  CompleteRectification(calibration_);
  rectifier_ = config_.already_rectified ? StereoRectifier() : StereoRectifier(calibration_);
  if (Status s = OpenSources(); !s.ok()) return s;
  // The sources' frame size must be the calibration's (each half of a side-by-side frame).
  const cv::Size cal = calibration_.image_size;
  const cv::Size want = sbs_ ? cv::Size(2 * cal.width, cal.height) : cal;
  for (Source* src : {&left_, &right_}) {
    if (!src->cap.isOpened()) continue;
    const cv::Size got(static_cast<int>(src->cap.get(cv::CAP_PROP_FRAME_WIDTH)),
                       static_cast<int>(src->cap.get(cv::CAP_PROP_FRAME_HEIGHT)));
    if (got != want) {
      return {StatusCode::kInvalidArgument, name() + ": " + src->name + ": frames are " + std::to_string(got.width) +
                                                "x" + std::to_string(got.height) + ", the calibration needs " +
                                                std::to_string(want.width) + "x" + std::to_string(want.height)};
    }
  }
  return Status::Ok();
}

Status VideoStereoCamera::OnActivate() { return OpenSources(); }

Status VideoStereoCamera::OpenSources() {
  // (Re)open the sources so a file plays from its start and a device from now.
  auto open = [&](Source& s, const std::string& src) -> Status {
    s.name = src;
    s.file = std::filesystem::is_regular_file(src);
    if (!s.file && !std::filesystem::exists(src)) {
      return {StatusCode::kInvalidArgument, name() + ": " + src + ": no such video file or device"};
    }
    s.cap.release();
    if (!s.cap.open(src, cv::CAP_ANY) || !s.cap.isOpened()) {
      return {StatusCode::kInvalidArgument, name() + ": " + src + ": cv::VideoCapture cannot open it"};
    }
    return Status::Ok();
  };
  if (Status s = open(left_, sbs_ ? config_.side_by_side : config_.left); !s.ok()) return s;
  if (!sbs_) {
    if (Status s = open(right_, config_.right); !s.ok()) return s;
  }
  t0_ = MonotonicSeconds();
  return Status::Ok();
}

Status VideoStereoCamera::OnCleanup() {
  left_.cap.release();
  right_.cap.release();
  return Status::Ok();
}

bool VideoStereoCamera::Next(Source& s, cv::Mat* frame, double* stamp) {
  if (!s.cap.grab()) return false;
  // A file's frame: its presentation time; a device's: when it was grabbed.
  const double t = s.file ? s.cap.get(cv::CAP_PROP_POS_MSEC) * 1e-3 : MonotonicSeconds() - t0_;
  if (!s.cap.retrieve(*frame) || frame->empty()) return false;
  *stamp = t;
  return true;
}

Status VideoStereoCamera::CheckSize(const cv::Mat& m, const std::string& what) const {
  if (m.size() == calibration_.image_size && m.type() == CV_8UC3) return Status::Ok();
  return {StatusCode::kFault, name() + ": " + what + ": frame is " + std::to_string(m.cols) + "x" +
                                  std::to_string(m.rows) + " (type " + std::to_string(m.type()) +
                                  "), the calibration expects " + std::to_string(calibration_.image_size.width) + "x" +
                                  std::to_string(calibration_.image_size.height) + " BGR"};
}

Result<StereoFrame> VideoStereoCamera::DoCapture() {
  StereoFrame f;
  cv::Mat l, r;
  if (sbs_) {
    cv::Mat both;
    double t = 0.0;
    if (!Next(left_, &both, &t))
      return {{StatusCode::kUnavailable, name() + ": " + left_.name + ": no more frames"}, {}};
    if (both.cols % 2 != 0) return {{StatusCode::kFault, name() + ": side-by-side frame of odd width"}, {}};
    l = both.colRange(0, both.cols / 2).clone();
    r = both.colRange(both.cols / 2, both.cols).clone();
    f.stamp_left = f.stamp_right = t;
  } else {
    double tl = 0.0, tr = 0.0;
    if (!Next(left_, &l, &tl)) return {{StatusCode::kUnavailable, name() + ": " + left_.name + ": no more frames"}, {}};
    if (!Next(right_, &r, &tr))
      return {{StatusCode::kUnavailable, name() + ": " + right_.name + ": no more frames"}, {}};
    int skips = 0;
    while (std::abs(tl - tr) > config_.pair_tolerance) {
      if (++skips > config_.max_skips) {
        return {{StatusCode::kFault, name() + ": no frame pair within " + std::to_string(config_.pair_tolerance) +
                                         " s after " + std::to_string(config_.max_skips) + " frames (left " +
                                         std::to_string(tl) + " s, right " + std::to_string(tr) + " s)"},
                {}};
      }
      Source& older = tl < tr ? left_ : right_;
      cv::Mat& frame = tl < tr ? l : r;
      double& stamp = tl < tr ? tl : tr;
      if (!Next(older, &frame, &stamp)) {
        return {{StatusCode::kUnavailable, name() + ": " + older.name + ": no more frames"}, {}};
      }
    }
    f.stamp_left = tl;
    f.stamp_right = tr;
  }
  if (Status s = CheckSize(l, "left"); !s.ok()) return {s, {}};
  if (Status s = CheckSize(r, "right"); !s.ok()) return {s, {}};
  rectifier_.Apply(l, r, f.left, f.right);
  return {Status::Ok(), f};
}

}  // namespace tb
