// Off-screen rendering of a MuJoCo model's cameras: colour, metric depth and per-pixel segmentation.
//
// One MujocoRenderer owns one GL context (see gl_context.h for the back-end choice), the MuJoCo render
// contexts and a scene. Render() draws the given data as it is (no stepping) from a model camera:
//   GL context current -> mjv_updateScene -> mjr_setBuffer(mjFB_OFFSCREEN) -> mjr_render -> mjr_readPixels.
// Outputs are top-row-first OpenCV images: BGR CV_8UC3; depth CV_32FC1 in metres along the optical
// axis (+inf where nothing is drawn); geom/body id CV_32SC1 (-1 = background or not a model geom).
//
// Passes: colour (+ depth when MSAA is off) is one pass. Segmentation is a second pass (ids painted
// flat, no lighting, no shadows) that also reads depth. With MSAA on, that pass uses a second,
// single-sample MuJoCo context, so ids never blend at edges and depth keeps full precision (the
// resolved MSAA depth is quantised to millimetres); so with MSAA, colour + depth costs two passes.
// Costs: see README.md (bench_render).
//
// Limits: width/height must not exceed the model's <visual><global offwidth offheight> (the off-screen
// buffer is fixed when the MuJoCo context is made); the constructor throws std::runtime_error naming the
// model file otherwise. The model must outlive the renderer. One thread at a time.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/render/gl_context.h"

namespace tb {

struct RenderOptions {
  int width = 640, height = 480;  // pixels; <= the model's offwidth x offheight
  bool shadows = false;           // shadow mapping from shadow-casting lights (~2x the cost)
  int msaa_samples = 0;           // 0 = off; else multisamples for the colour images (~2x the cost)
  bool show_sites = false;        // sites are markers, not things a camera sees
  std::string gl_backend;         // "osmesa", "egl", or "" = $TB_GL_BACKEND, else the build default
};

enum RenderOutput : unsigned {
  kRenderColor = 1u << 0,
  kRenderDepth = 1u << 1,
  kRenderSegmentation = 1u << 2,
};

struct RenderedView {
  cv::Mat bgr;      // CV_8UC3
  cv::Mat depth;    // CV_32FC1, metres
  cv::Mat geom_id;  // CV_32SC1
  cv::Mat body_id;  // CV_32SC1
};

// Throws std::runtime_error naming model_path if the size is not positive or exceeds the model's
// off-screen buffer, or msaa_samples is outside 0..16. MujocoRenderer checks this itself; it is public so
// that devices can fail at construction, before any GL work.
void CheckRenderOptions(const mjModel* m, const std::string& model_path, const RenderOptions& options);

class MujocoRenderer {
 public:
  // model_path is for error messages only. Throws std::runtime_error (bad size, GL failure) or
  // tb::MujocoError (MuJoCo refused the context).
  MujocoRenderer(const mjModel* m, std::string model_path, RenderOptions options = {});
  ~MujocoRenderer();
  MujocoRenderer(const MujocoRenderer&) = delete;
  MujocoRenderer& operator=(const MujocoRenderer&) = delete;

  // Renders camera `camera_id` of the model for data `d`; `outputs` is a set of RenderOutput bits.
  // Throws std::runtime_error for a bad camera id.
  RenderedView Render(const mjData* d, int camera_id, unsigned outputs);

  const RenderOptions& options() const { return options_; }
  GlContext& gl() { return *gl_; }
  // Clip planes in metres (znear·extent, zfar·extent), as used by the depth conversion.
  double near_m() const { return near_m_; }
  double far_m() const { return far_m_; }

 private:
  mjrContext* TruthContext();  // single-sample context for depth/segmentation
  void Draw(const mjData* d, int camera_id, mjrContext* con, bool segmentation);

  const mjModel* m_;
  std::string path_;
  RenderOptions options_;
  std::unique_ptr<GlContext> gl_;
  mjvScene scene_;
  mjvOption vopt_;
  mjvCamera camera_;
  mjvPerturb pert_;
  mjrContext color_con_;
  mjrContext truth_con_;  // made only if msaa_samples > 0 and truth is asked for
  bool truth_con_made_ = false;
  mjrRect viewport_;
  double near_m_ = 0.0, far_m_ = 0.0;
  std::vector<unsigned char> rgb_;
  std::vector<float> depth_;
  std::vector<int> segid_to_geom_;
};

}  // namespace tb
