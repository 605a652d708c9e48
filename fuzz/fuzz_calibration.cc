// Fuzz target: the stereo calibration reader (devices/drivers/stereo_calibration_io.h). The input is
// the file's bytes (OpenCV picks YAML, XML or JSON from the content).
// Contract checked beyond "no crash": a rejected file throws std::runtime_error naming the file; an
// accepted one has a positive image size and camera matrices with positive focal lengths, and
// survives WriteStereoCalibration + ReadStereoCalibration unchanged (exact doubles).
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "devices/drivers/stereo_calibration_io.h"
#include "fuzz/fuzz_target.h"

namespace {

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using tb::fuzz::FuzzViolation;
  static const std::string path = tb::fuzz::ScratchPath("calib") + ".yaml";
  static const std::string copy = tb::fuzz::ScratchPath("calib_copy") + ".yaml";
  tb::fuzz::WriteScratch(path, data, size);
  tb::StereoCalibration c;
  try {
    c = tb::ReadStereoCalibration(path);
  } catch (const std::runtime_error& e) {
    tb::fuzz::ExpectNamedError(e.what(), path);
    return 0;
  } catch (const std::exception& e) {
    FuzzViolation(std::string("ReadStereoCalibration threw a non-runtime_error: ") + e.what());
  } catch (...) {
    FuzzViolation("ReadStereoCalibration threw something that is not a std::exception");
  }
  if (c.image_size.width <= 0 || c.image_size.height <= 0) FuzzViolation("accepted a non-positive image size");
  for (const cv::Mat* K : {&c.K1, &c.K2}) {
    if (!(K->at<double>(0, 0) > 0.0 && K->at<double>(1, 1) > 0.0))
      FuzzViolation("accepted a non-positive focal length");
  }
  tb::StereoCalibration back;
  try {
    tb::WriteStereoCalibration(copy, c);
    back = tb::ReadStereoCalibration(copy);
  } catch (const std::exception& e) {
    FuzzViolation(std::string("an accepted calibration does not survive write + read: ") + e.what());
  }
  const bool same = back.image_size == c.image_size && SameMat(back.K1, c.K1) && SameMat(back.D1, c.D1) &&
                    SameMat(back.K2, c.K2) && SameMat(back.D2, c.D2) && SameMat(back.R, c.R) && SameMat(back.T, c.T) &&
                    SameMat(back.R1, c.R1) && SameMat(back.R2, c.R2) && SameMat(back.P1, c.P1) &&
                    SameMat(back.P2, c.P2) && SameMat(back.Q, c.Q) && back.X_WC1.matrix() == c.X_WC1.matrix();
  if (!same) FuzzViolation("write + read changed an accepted calibration");
  return 0;
}
