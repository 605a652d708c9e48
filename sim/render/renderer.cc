#include "sim/render/renderer.h"

#include <stdexcept>

#include "sim/mujoco_errors.h"
#include "sim/render/render_convert.h"

namespace tb {
namespace {

constexpr int kMaxSceneGeoms = 4000;

}  // namespace

void CheckRenderOptions(const mjModel* m, const std::string& path, const RenderOptions& o) {
  if (o.width <= 0 || o.height <= 0) {
    throw std::runtime_error(path + ": render size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                             " is not positive");
  }
  if (o.width > m->vis.global.offwidth || o.height > m->vis.global.offheight) {
    throw std::runtime_error(path + ": render size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                             " exceeds the model's off-screen buffer " + std::to_string(m->vis.global.offwidth) + "x" +
                             std::to_string(m->vis.global.offheight) +
                             " (<visual><global offwidth=... offheight=...>); render smaller or enlarge the buffer "
                             "in the model");
  }
  if (o.msaa_samples < 0 || o.msaa_samples > 16) {
    throw std::runtime_error(path + ": msaa_samples = " + std::to_string(o.msaa_samples) +
                             " (expected 0 = off, or 1..16)");
  }
}

namespace {

// mjr_makeContext reads the multisample count from the model. A shallow copy with another count keeps the
// caller's model untouched (mjr_makeContext only reads the model).
void MakeMjrContext(const mjModel* m, int samples, mjrContext* con) {
  mjModel copy = *m;
  copy.vis.quality.offsamples = samples;
  mjr_makeContext(&copy, con, mjFONTSCALE_100);
  if (!con->offFBO) throw MujocoError("mjr_makeContext did not create an off-screen framebuffer");
}

}  // namespace

MujocoRenderer::MujocoRenderer(const mjModel* m, std::string model_path, RenderOptions options)
    : m_(m), path_(std::move(model_path)), options_(std::move(options)) {
  InstallMujocoHandlers();
  CheckRenderOptions(m_, path_, options_);
  gl_ = GlContext::Create(options_.gl_backend);
  options_.gl_backend = gl_->backend();

  mjv_defaultScene(&scene_);
  mjv_defaultOption(&vopt_);
  mjv_defaultCamera(&camera_);
  mjv_defaultPerturb(&pert_);
  mjr_defaultContext(&color_con_);
  mjr_defaultContext(&truth_con_);
  if (!options_.show_sites) {
    for (int g = 0; g < mjNGROUP; ++g) vopt_.sitegroup[g] = 0;
  }
  camera_.type = mjCAMERA_FIXED;
  try {
    gl_->MakeCurrent();
    mjv_makeScene(m_, &scene_, kMaxSceneGeoms);
    MakeMjrContext(m_, options_.msaa_samples, &color_con_);
  } catch (const std::exception& e) {
    mjr_freeContext(&color_con_);
    mjv_freeScene(&scene_);
    throw std::runtime_error(path_ + ": cannot make the MuJoCo render context (GL back-end '" + gl_->backend() + "', " +
                             gl_->renderer() + "): " + e.what());
  }
  viewport_ = {0, 0, options_.width, options_.height};
  near_m_ = m_->vis.map.znear * m_->stat.extent;
  far_m_ = m_->vis.map.zfar * m_->stat.extent;
  rgb_.resize(static_cast<size_t>(3) * options_.width * options_.height);
  depth_.resize(static_cast<size_t>(options_.width) * options_.height);
}

MujocoRenderer::~MujocoRenderer() {
  try {
    gl_->MakeCurrent();
  } catch (const std::exception&) {
    // Freeing GL objects of a context that is not current is harmless to others; nothing else to do.
  }
  if (truth_con_made_) mjr_freeContext(&truth_con_);
  mjr_freeContext(&color_con_);
  mjv_freeScene(&scene_);
}

mjrContext* MujocoRenderer::TruthContext() {
  if (options_.msaa_samples == 0) return &color_con_;
  if (!truth_con_made_) {
    MakeMjrContext(m_, 0, &truth_con_);
    truth_con_made_ = true;
  }
  return &truth_con_;
}

void MujocoRenderer::Draw(const mjData* d, int camera_id, mjrContext* con, bool segmentation) {
  camera_.fixedcamid = camera_id;
  // mjv_updateScene takes a non-const mjData for historical reasons; with these options it only reads it.
  mjv_updateScene(m_, const_cast<mjData*>(d), &vopt_, &pert_, &camera_, mjCAT_ALL, &scene_);
  scene_.flags[mjRND_SHADOW] = (options_.shadows && !segmentation) ? 1 : 0;
  scene_.flags[mjRND_SEGMENT] = segmentation ? 1 : 0;
  scene_.flags[mjRND_IDCOLOR] = segmentation ? 1 : 0;
  // Mirror images, sky, fog and haze would paint ids where there is no geom.
  scene_.flags[mjRND_REFLECTION] = segmentation ? 0 : 1;
  scene_.flags[mjRND_SKYBOX] = segmentation ? 0 : 1;
  scene_.flags[mjRND_FOG] = 0;
  scene_.flags[mjRND_HAZE] = 0;
  if (segmentation) {
    segid_to_geom_.assign(static_cast<size_t>(scene_.ngeom), -1);
    for (int i = 0; i < scene_.ngeom; ++i) {
      const mjvGeom& g = scene_.geoms[i];
      if (g.segid >= 0 && g.segid < scene_.ngeom && g.objtype == mjOBJ_GEOM) segid_to_geom_[g.segid] = g.objid;
    }
  }
  mjr_setBuffer(mjFB_OFFSCREEN, con);
  mjr_render(viewport_, &scene_, con);
}

RenderedView MujocoRenderer::Render(const mjData* d, int camera_id, unsigned outputs) {
  if (camera_id < 0 || camera_id >= m_->ncam) {
    throw std::runtime_error(path_ + ": camera id " + std::to_string(camera_id) + " out of range (model has " +
                             std::to_string(m_->ncam) + " cameras)");
  }
  gl_->MakeCurrent();
  RenderedView out;
  const bool want_color = (outputs & kRenderColor) != 0;
  const bool want_depth = (outputs & kRenderDepth) != 0;
  const bool want_seg = (outputs & kRenderSegmentation) != 0;
  // Depth comes from a single-sample buffer: with the colour pass when MSAA is off, else with the
  // segmentation pass. (MuJoCo's resolved MSAA depth is quantised like a 16-bit buffer: 0.3 mm off at
  // 0.6 m, 3 mm at 2.8 m, measured with llvmpipe; the single-sample one is good to 0.01 mm.)
  const bool depth_in_color_pass = want_depth && want_color && options_.msaa_samples == 0 && !want_seg;
  if (want_color) {
    Draw(d, camera_id, &color_con_, false);
    mjr_readPixels(rgb_.data(), depth_in_color_pass ? depth_.data() : nullptr, viewport_, &color_con_);
    out.bgr = GlRgbToBgr(rgb_.data(), options_.width, options_.height);
  }
  if (want_seg || (want_depth && !depth_in_color_pass)) {
    mjrContext* con = TruthContext();
    Draw(d, camera_id, con, true);
    mjr_readPixels(rgb_.data(), want_depth ? depth_.data() : nullptr, viewport_, con);
    if (want_seg) {
      DecodeSegmentation(rgb_.data(), options_.width, options_.height, segid_to_geom_, m_->geom_bodyid, m_->ngeom,
                         &out.geom_id, &out.body_id);
    }
  }
  if (want_depth) out.depth = GlDepthToMetric(depth_.data(), options_.width, options_.height, near_m_, far_m_);
  return out;
}

}  // namespace tb
