#include "algorithms/perception/stereo_front_end.h"

#include <chrono>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace tb {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

void StereoFrontEndParams::ValidateOrThrow() const {
  primitives.ValidateOrThrow();
  matching.ValidateOrThrow();
  grouping.ValidateOrThrow();
  external.ValidateOrThrow();
  reconstruction.ValidateOrThrow();
  contour_orientation.ValidateOrThrow();
  if (smoothing_iterations < 0 || smoothing_iterations > 100) {
    throw std::invalid_argument("StereoFrontEndParams.smoothing_iterations: expected 0..100 (got " +
                                std::to_string(smoothing_iterations) + ")");
  }
}

StereoFrontEnd::StereoFrontEnd(const StereoCalibration& calibration, const StereoFrontEndParams& params)
    : calibration_(calibration),
      params_(params),
      left_extractor_(params.primitives),
      right_extractor_(params.primitives) {
  params_.ValidateOrThrow();
  geometry_ = RectifiedGeometry::FromCalibration(calibration_);  // fails early on an unrectified calibration
}

StereoPerception StereoFrontEnd::Process(const cv::Mat& left, const cv::Mat& right, const cv::Mat* prev_left,
                                         const cv::Mat* prev_right) {
  if (left.size() != right.size()) throw std::invalid_argument("StereoFrontEnd::Process: left and right sizes differ");
  const cv::Size expect = calibration_.image_size;
  if (expect.area() > 0 && left.size() != expect) {
    throw std::invalid_argument("StereoFrontEnd::Process: image is " + std::to_string(left.cols) + "x" +
                                std::to_string(left.rows) + " but StereoCalibration.image_size is " +
                                std::to_string(expect.width) + "x" + std::to_string(expect.height));
  }
  if ((prev_left == nullptr) != (prev_right == nullptr)) {
    throw std::invalid_argument("StereoFrontEnd::Process: give both previous images or neither");
  }
  StereoPerception out;
  const auto t0 = Clock::now();
  out.left = left_extractor_.Extract(left, prev_left);
  const auto t1 = Clock::now();
  out.right = right_extractor_.Extract(right, prev_right);
  const auto t2 = Clock::now();
  // Grey images for the patch cue (the extractor's own grey image uses the same conversion).
  StereoImages images;
  if (params_.matching.patch_radius > 0) {
    cv::cvtColor(left, images.left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, images.right, cv::COLOR_BGR2GRAY);
  }
  out.matches = MatchStereo(out.left, out.right, params_.matching, images);
  const auto t3 = Clock::now();
  out.left_groups = GroupPrimitives(out.left, params_.grouping);
  out.right_groups = GroupPrimitives(out.right, params_.grouping);
  const auto t4 = Clock::now();
  if (params_.use_external_confidence) {
    ApplyExternalConfidence(out.left_groups, out.right_groups, params_.external, &out.matches);
  }
  const auto t5 = Clock::now();
  FilterMatches(out.left, out.right, params_.matching, images, &out.matches);
  const auto t5b = Clock::now();
  out.primitives = ReconstructPrimitives(out.left, out.right, out.matches, calibration_, params_.reconstruction);
  const auto t6 = Clock::now();
  SmoothAlongGroups(out.left, out.left_groups, params_.smoothing_iterations, &out.primitives);
  const auto t7 = Clock::now();
  FitContourOrientation(out.left, out.left_groups, geometry_, params_.contour_orientation,
                        &out.primitives);
  const auto t8 = Clock::now();
  out.timing = {Ms(t0, t1), Ms(t1, t2), Ms(t2, t3), Ms(t3, t4), Ms(t4, t5), Ms(t5b, t6), Ms(t6, t7), Ms(t0, t8)};
  out.timing.filter = Ms(t5, t5b);
  out.timing.orientation = Ms(t7, t8);
  return out;
}

}  // namespace tb
