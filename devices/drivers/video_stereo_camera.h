// A stereo camera read through cv::VideoCapture: two sources (two video files, or two V4L2 devices
// such as /dev/video0 and /dev/video2), or one side-by-side source (left half | right half).
//
// Contract
//  - Configure() reads the calibration (the file `testbed calibrate` writes; stereo_calibration_io.h),
//    opens the sources and checks their frame size against it (each half of a side-by-side frame);
//    any failure is kInvalidArgument naming the source or file.
//  - Capture() returns one pair, rectified as FileStereoCamera does (cv::stereoRectify with alpha 0
//    when the file has no rectification; no remap when `already_rectified`).
//  - Timestamps: a file's frame has its presentation time (CAP_PROP_POS_MSEC, s); a live device's
//    frame the host's monotonic time at grab() (s since activation). Side-by-side halves share one.
//  - Pairing (two sources): the pair is accepted when |stamp_left − stamp_right| <= pair_tolerance;
//    otherwise the older side is read again, up to max_skips frames, so two streams at different
//    rates or with a start offset pair by time. No pair within max_skips is kUnavailable (a stream
//    ended) or kFault (the streams drifted apart); a frame of the wrong size is kFault.
#pragma once

#include <string>

#include <opencv2/videoio.hpp>

#include "devices/drivers/stereo_rectifier.h"
#include "devices/stereo_camera.h"

namespace tb {

struct VideoStereoCameraConfig {
  std::string calibration_file;
  std::string left, right;         // two sources: file paths or device paths
  std::string side_by_side;        // or one source holding both views side by side
  bool already_rectified = false;  // the frames are rectified already
  // s; a pair's two timestamps may differ by at most this. Default: a third of a 30 fps period, well
  // under half of any common frame period, so a pair never straddles two frames of the other side.
  double pair_tolerance = 0.011;
  int max_skips = 10;  // frames one side may be read ahead to find its partner
};

class VideoStereoCamera : public StereoCamera {
 public:
  explicit VideoStereoCamera(VideoStereoCameraConfig config, std::string name = "video_stereo_camera");
  const StereoCalibration& calibration() const override { return calibration_; }

 protected:
  Status OnConfigure() override;
  Status OnActivate() override;
  Status OnCleanup() override;
  Result<StereoFrame> DoCapture() override;

 private:
  struct Source {
    std::string name;
    cv::VideoCapture cap;
    bool file = true;
  };
  // Next frame of `s` and its timestamp; false at the end of the stream or on a read error.
  bool Next(Source& s, cv::Mat* frame, double* stamp);
  Status OpenSources();  // (re)opens: a file plays from its start
  Status CheckSize(const cv::Mat& m, const std::string& what) const;

  VideoStereoCameraConfig config_;
  StereoCalibration calibration_;
  StereoRectifier rectifier_;  // the identity when config_.already_rectified
  Source left_, right_;
  bool sbs_ = false;
  double t0_ = 0.0;  // monotonic time of activation (live devices)
};

}  // namespace tb
