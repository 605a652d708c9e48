#include "devices/drivers/stereo_calibrate.h"

#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "devices/drivers/image_file.h"

namespace tb {

StereoCalibrationResult CalibrateStereo(const std::vector<std::pair<std::string, std::string>>& pairs,
                                        const ChessboardSpec& board) {
  if (board.inner_corners.width < 2 || board.inner_corners.height < 2 || !(board.square > 0)) {
    throw std::runtime_error("chessboard: expected at least 2x2 inner corners and a positive square size");
  }
  std::vector<cv::Point3f> object;
  for (int r = 0; r < board.inner_corners.height; ++r) {
    for (int c = 0; c < board.inner_corners.width; ++c) {
      object.emplace_back(static_cast<float>(c * board.square), static_cast<float>(r * board.square), 0.f);
    }
  }
  StereoCalibrationResult out;
  std::vector<std::vector<cv::Point3f>> objects;
  std::vector<std::vector<cv::Point2f>> left_pts, right_pts;
  cv::Size size;
  for (const auto& [lp, rp] : pairs) {
    const std::string tag = lp + "|" + rp + ": ";
    cv::Mat img[2];
    try {
      img[0] = ReadImageFile(lp, cv::IMREAD_GRAYSCALE);
      img[1] = ReadImageFile(rp, cv::IMREAD_GRAYSCALE);
    } catch (const std::exception& e) {
      out.rejected.push_back(tag + "unreadable image: " + e.what());
      continue;
    }
    if (img[0].size() != img[1].size() || (!size.empty() && img[0].size() != size)) {
      out.rejected.push_back(tag + "image size differs from the others");
      continue;
    }
    std::vector<cv::Point2f> corners[2];
    bool ok = true;
    for (int k = 0; k < 2 && ok; ++k) {
      ok = cv::findChessboardCorners(img[k], board.inner_corners, corners[k],
                                     cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (ok) {
        cv::cornerSubPix(img[k], corners[k], cv::Size(11, 11), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-3));
      }
    }
    if (!ok) {
      out.rejected.push_back(tag + "chessboard not found in both images");
      continue;
    }
    size = img[0].size();
    objects.push_back(object);
    left_pts.push_back(corners[0]);
    right_pts.push_back(corners[1]);
  }
  out.pairs_used = static_cast<int>(objects.size());
  if (out.pairs_used < 3) {
    // Say why the others were skipped: the caller never sees out.rejected when this throws.
    std::string why;
    for (size_t i = 0; i < out.rejected.size() && i < 5; ++i) why += "\n  skipped " + out.rejected[i];
    if (out.rejected.size() > 5) why += "\n  ... and " + std::to_string(out.rejected.size() - 5) + " more";
    throw std::runtime_error("stereo calibration: only " + std::to_string(out.pairs_used) +
                             " pair(s) with the chessboard found in both images; at least 3 are needed" + why);
  }
  StereoCalibration& c = out.calibration;
  c.image_size = size;
  // Each camera alone first, then the pair with the intrinsics as the starting guess.
  c.K1 = cv::initCameraMatrix2D(objects, left_pts, size, 0);
  c.K2 = cv::initCameraMatrix2D(objects, right_pts, size, 0);
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Mat E, F;
  out.rms = cv::stereoCalibrate(objects, left_pts, right_pts, c.K1, c.D1, c.K2, c.D2, size, c.R, c.T, E, F,
                                cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_K3,
                                cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, size, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q, cv::CALIB_ZERO_DISPARITY, 0.0);
  return out;
}

}  // namespace tb
