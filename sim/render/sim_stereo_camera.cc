#include "sim/render/sim_stereo_camera.h"

#include <algorithm>
#include <stdexcept>

#include "sim/render/camera_model.h"

namespace tb {

RenderOptions EffectiveRenderOptions(const SimStereoCameraOptions& options) {
  RenderOptions r = options.render;
  if (options.realism.enabled) {
    r.shadows = r.shadows || options.realism.shadows;
    r.msaa_samples = std::max(r.msaa_samples, options.realism.msaa_samples);
  }
  return r;
}

SimStereoCamera::SimStereoCamera(const SimWorld& world, SimStereoCameraOptions options, std::string name)
    : StereoCamera(std::move(name)), world_(world), options_(std::move(options)) {
  try {
    ValidateImageRealism(options_.realism);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(world_.path() + ": camera " + e.what());
  }
  options_.render = EffectiveRenderOptions(options_);
  ReseedRealism(0);
  left_id_ = world_.RequireId(mjOBJ_CAMERA, options_.left_camera);
  right_id_ = world_.RequireId(mjOBJ_CAMERA, options_.right_camera);
  CheckRenderOptions(world_.model(), world_.path(), options_.render);
  calibration_ = StereoCalibrationFromModel(world_.model(), world_.data(), left_id_, right_id_,
                                            cv::Size(options_.render.width, options_.render.height), world_.path());
}

SimStereoCamera::~SimStereoCamera() = default;

Status SimStereoCamera::OnConfigure() {
  try {
    renderer_ = std::make_unique<MujocoRenderer>(world_.model(), world_.path(), options_.render);
  } catch (const std::exception& e) {
    return {StatusCode::kFault, name() + ": " + e.what()};
  }
  return Status::Ok();
}

Status SimStereoCamera::OnCleanup() {
  renderer_.reset();
  return Status::Ok();
}

Status SimStereoCamera::OnShutdown() {
  renderer_.reset();
  return Status::Ok();
}

Result<StereoFrame> SimStereoCamera::DoCapture() {
  if (!renderer_) return {{StatusCode::kFault, name() + ": no renderer (not configured)"}, {}};
  StereoFrame frame;
  try {
    frame.left = renderer_->Render(world_.data(), left_id_, kRenderColor).bgr;
    frame.right = renderer_->Render(world_.data(), right_id_, kRenderColor).bgr;
    if (options_.realism.enabled) {
      const ImageRealism& p = options_.realism;
      frame.left =
          ApplyImageRealism(frame.left, p, exposure_, RealismNoiseSeed(p.seed, realism_trial_, realism_frame_, 0));
      frame.right =
          ApplyImageRealism(frame.right, p, exposure_, RealismNoiseSeed(p.seed, realism_trial_, realism_frame_, 1));
      ++realism_frame_;
    }
  } catch (const std::exception& e) {
    return {Fault(std::string("render failed: ") + e.what()), {}};
  }
  frame.stamp_left = frame.stamp_right = world_.time();
  return {Status::Ok(), std::move(frame)};
}

void SimStereoCamera::ReseedRealism(uint64_t trial_seed, uint64_t first_frame) {
  realism_trial_ = trial_seed;
  realism_frame_ = first_frame;
  exposure_ = DrawExposure(options_.realism, trial_seed);
}

Result<StereoTruth> SimStereoCamera::RenderTruth() {
  if (!renderer_) {
    return {{StatusCode::kNotActive, name() + ": ground truth needs a configured camera (call Configure())"}, {}};
  }
  StereoTruth t;
  try {
    constexpr unsigned kTruth = kRenderDepth | kRenderSegmentation;
    RenderedView l = renderer_->Render(world_.data(), left_id_, kTruth);
    RenderedView r = renderer_->Render(world_.data(), right_id_, kTruth);
    t.depth_left = l.depth;
    t.geom_left = l.geom_id;
    t.body_left = l.body_id;
    t.depth_right = r.depth;
    t.geom_right = r.geom_id;
    t.body_right = r.body_id;
  } catch (const std::exception& e) {
    return {{StatusCode::kFault, name() + ": ground-truth render failed: " + e.what()}, {}};
  }
  t.stamp = world_.time();
  return {Status::Ok(), std::move(t)};
}

}  // namespace tb
