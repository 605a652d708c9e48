#include "evaluation/scene_capture.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>

#include "sim/layout_randomiser.h"

namespace tb {

std::string ResolveScenePath(const std::string& scene) {
  if (scene.empty()) throw std::runtime_error("scene: no scene given");
  if (std::filesystem::is_regular_file(scene)) return scene;
  std::string name = scene;
  if (name.size() < 4 || name.substr(name.size() - 4) != ".xml") name += ".xml";
  std::string in_tree = std::string(TB_SOURCE_DIR) + "/models/scenes/" + name;
  if (std::filesystem::is_regular_file(in_tree)) return in_tree;
  throw std::runtime_error(scene + ": scene file does not exist (nor " + in_tree + ")");
}

SceneCapturer::SceneCapturer(const std::string& scene_path, const SimStereoCameraOptions& camera,
                             std::vector<ObjectRandomisation> randomise)
    : path_(scene_path) {
  world_ = SimWorld::Load(scene_path);
  randomise_ = randomise.empty() ? DefaultRandomisation(*world_) : std::move(randomise);
  layout_ = std::make_unique<LayoutRandomiser>(world_.get(), randomise_);
  original_rgba_.assign(world_->model()->geom_rgba,
                        world_->model()->geom_rgba + 4 * static_cast<std::ptrdiff_t>(world_->model()->ngeom));
  camera_ = std::make_unique<SimStereoCamera>(*world_, camera);
  if (Status s = camera_->Configure(); !s.ok()) throw std::runtime_error(scene_path + ": camera: " + s.ToString());
  if (Status s = camera_->Activate(); !s.ok()) throw std::runtime_error(scene_path + ": camera: " + s.ToString());
}

void SceneCapturer::SetRandomisation(std::vector<ObjectRandomisation> randomise) {
  layout_ = std::make_unique<LayoutRandomiser>(world_.get(), randomise);
  randomise_ = std::move(randomise);
}

SceneCapturer::~SceneCapturer() {
  if (camera_) (void)camera_->Cleanup();
}

SceneCapture SceneCapturer::Capture(std::optional<uint64_t> layout_seed, double settle_time, bool with_truth) {
  if (!(settle_time >= 0) || !std::isfinite(settle_time)) {
    throw std::runtime_error("settle_time: expected a finite number of seconds >= 0, got " +
                             std::to_string(settle_time));
  }
  world_->Reset();
  // Back to the model's own colours (an earlier layout may have changed them), then randomise.
  std::copy(original_rgba_.begin(), original_rgba_.end(), world_->mutable_model()->geom_rgba);
  if (layout_seed) layout_->Apply(*layout_seed);
  const int steps = static_cast<int>(std::lround(settle_time / world_->timestep()));
  if (steps > 0) {
    if (Status s = world_->Step(steps); !s.ok()) throw std::runtime_error(path_ + ": settling: " + s.ToString());
  } else {
    world_->Forward();
  }
  SceneCapture out;
  out.sim_time = world_->time();
  out.seed = layout_seed;
  // The camera's realism stage (off by default) draws this layout's light and noise from its seed.
  camera_->ReseedRealism(layout_seed.value_or(0));
  Result<StereoFrame> f = camera_->Capture();
  if (!f.ok()) throw std::runtime_error(path_ + ": capture: " + f.status.ToString());
  out.frame = f.value;
  if (with_truth) {
    Result<StereoTruth> t = camera_->RenderTruth();
    if (!t.ok()) throw std::runtime_error(path_ + ": ground truth: " + t.status.ToString());
    out.truth = t.value;
  }
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  out.layout = nlohmann::json::array();
  for (const ObjectRandomisation& r : randomise_) {
    const int b = mj_name2id(m, mjOBJ_BODY, r.body.c_str());
    const double* p = d->xpos + 3 * static_cast<std::ptrdiff_t>(b);
    const double* q = d->xquat + 4 * static_cast<std::ptrdiff_t>(b);
    // Yaw of the body's x axis about world z.
    const double yaw = std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
    nlohmann::json e = {{"body", r.body}, {"x", p[0]}, {"y", p[1]}, {"z", p[2]}, {"yaw", yaw}};
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != b) continue;
      const float* rgba = m->geom_rgba + 4 * static_cast<std::ptrdiff_t>(g);
      e["rgb"] = {rgba[0], rgba[1], rgba[2]};
      break;
    }
    out.layout.push_back(e);
  }
  return out;
}

}  // namespace tb
