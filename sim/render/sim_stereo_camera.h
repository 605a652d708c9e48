// The simulated stereo camera: tb::StereoCamera on a SimWorld's two model cameras.
//
// capture() renders the world's CURRENT state (it never steps), left then right; both stamps are the
// simulation time. calibration() is derived from the model's camera poses and fovy at construction
// (see camera_model.h for the conventions), in OpenCV's format, rectification included.
// RenderTruth() gives per-pixel metric depth and geom/body ids of both views: ground truth for SCORING
// perception, never an input to it.
//
// Lifecycle: the constructor validates (camera names, fixed cameras, size vs the off-screen buffer) and
// throws std::runtime_error / tb::MujocoError naming the model file; configure() creates the GL context
// (fails with the back-end's reason); cleanup() releases it. The world must outlive the camera.
#pragma once

#include <memory>
#include <string>

#include "devices/stereo_camera.h"
#include "sim/render/renderer.h"
#include "sim/world.h"

namespace tb {

struct SimStereoCameraOptions {
  std::string left_camera = "stereo_left";
  std::string right_camera = "stereo_right";
  RenderOptions render;  // size (default 640x480), shadows, MSAA, GL back-end
};

// Per-pixel ground truth of one stereo pair, top row first.
struct StereoTruth {
  Timestamp stamp = 0.0;            // simulation time, s
  cv::Mat depth_left, depth_right;  // CV_32FC1, metres along each optical axis, +inf = nothing
  cv::Mat geom_left, geom_right;    // CV_32SC1, model geom id, -1 = background
  cv::Mat body_left, body_right;    // CV_32SC1, model body id, -1 = background
};

class SimStereoCamera : public StereoCamera {
 public:
  explicit SimStereoCamera(const SimWorld& world, SimStereoCameraOptions options = {},
                           std::string name = "sim_stereo_camera");
  ~SimStereoCamera() override;

  const StereoCalibration& calibration() const override { return calibration_; }
  int left_camera_id() const { return left_id_; }
  int right_camera_id() const { return right_id_; }
  const SimStereoCameraOptions& options() const { return options_; }
  // The renderer, once configured (nullptr before): its GL strings, clip planes.
  MujocoRenderer* renderer() { return renderer_.get(); }

  // Ground truth for scoring only: renders depth + segmentation of both views of the current state.
  // Works when configured (Inactive or Active); kNotActive before configure(), kFault if rendering fails.
  Result<StereoTruth> RenderTruth();

 protected:
  Status on_configure() override;
  Status on_cleanup() override;
  Status on_shutdown() override;
  Result<StereoFrame> do_capture() override;

 private:
  const SimWorld& world_;
  SimStereoCameraOptions options_;
  int left_id_ = -1, right_id_ = -1;
  StereoCalibration calibration_;
  std::unique_ptr<MujocoRenderer> renderer_;
};

}  // namespace tb
