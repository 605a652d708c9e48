// The simulated stereo camera: tb::StereoCamera on a SimWorld's two model cameras.
//
// Capture() renders the world's CURRENT state (it never steps), left then right; both stamps are the
// simulation time. calibration() is derived from the model's camera poses and fovy at construction
// (see camera_model.h for the conventions), in OpenCV's format, rectification included.
// RenderTruth() gives per-pixel metric depth and geom/body ids of both views: ground truth for SCORING
// perception, never an input to it.
//
// Lifecycle: the constructor validates (camera names, fixed cameras, size vs the off-screen buffer) and
// throws std::runtime_error / tb::MujocoError naming the model file; Configure() creates the GL context
// (fails with the back-end's reason); Cleanup() releases it. The world must outlive the camera.
//
// Image realism (options.realism, default OFF; image_realism_params.h, docs/realistic_renders.md): when
// enabled, Capture() passes each rendered image through ApplyImageRealism (exposure of the trial, PSF,
// shot + read noise) and the renderer adds the realism's shadows / MSAA to options.render. The noise of
// frame f of view v comes from (realism.seed, trial seed, f, v): ReseedRealism(trial) sets the trial
// seed (the exposure draw with it) and restarts the frame counter. RenderTruth() stays clean.
#pragma once

#include <memory>
#include <string>

#include "devices/stereo_camera.h"
#include "sim/render/image_realism.h"
#include "sim/render/renderer.h"
#include "sim/world.h"

namespace tb {

struct SimStereoCameraOptions {
  std::string left_camera = "stereo_left";
  std::string right_camera = "stereo_right";
  RenderOptions render;  // size (default 640x480), shadows, MSAA, GL back-end
  ImageRealism realism;  // default off: images exactly as rendered
};

// The render options the camera uses: options.render, plus shadows / MSAA when the realism asks for them.
RenderOptions EffectiveRenderOptions(const SimStereoCameraOptions& options);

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
  // Works when configured (Inactive or Active); kNotActive before Configure(), kFault if rendering fails.
  Result<StereoTruth> RenderTruth();

  // Starts a trial for the realism stage: its exposure draw and noise streams follow from trial_seed;
  // the frame counter restarts at first_frame (a caller with several phases per trial gives each its own
  // range, so their noise differs). No effect on the images when realism is off.
  void ReseedRealism(uint64_t trial_seed, uint64_t first_frame = 0);
  const ExposureDraw& realism_exposure() const { return exposure_; }

 protected:
  Status OnConfigure() override;
  Status OnCleanup() override;
  Status OnShutdown() override;
  Result<StereoFrame> DoCapture() override;

 private:
  const SimWorld& world_;
  SimStereoCameraOptions options_;
  int left_id_ = -1, right_id_ = -1;
  StereoCalibration calibration_;
  std::unique_ptr<MujocoRenderer> renderer_;
  uint64_t realism_trial_ = 0, realism_frame_ = 0;
  ExposureDraw exposure_;
};

}  // namespace tb
