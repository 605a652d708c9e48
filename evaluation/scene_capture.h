// Captures rectified stereo pairs (and, for scoring, their rendered ground truth) of a simulated scene,
// optionally after randomising the layout of its free objects.
//
// One SceneCapturer per scene: it loads the MJCF into a SimWorld, makes the SimStereoCamera (one GL
// context, ≈ 0.5 s) and reuses both for every layout. Capture(seed, settle) = world reset → layout
// randomisation (LayoutRandomiser, sim/layout_randomiser.h) if a seed is given → `settle` seconds of
// physics → render (the camera's realism stage, if on, reseeded with the layout seed, 0 without one,
// so every capture of a layout gets the same light and noise). The world is a bare SimWorld (no device
// drivers): the parked gripper hangs from its mocap weld and is out of view in the kitchen scenes.
// Errors: a missing or broken MJCF throws tb::MujocoError / std::runtime_error naming the file; a
// camera or GL failure throws std::runtime_error with the device's reason.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/layout_randomiser.h"  // DefaultRandomisation, ObjectRandomisation
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"

namespace tb {

class LayoutRandomiser;

// NOLINTNEXTLINE(bugprone-exception-escape): implicit move; the throw is inside nlohmann::json's noexcept move
struct SceneCapture {
  StereoFrame frame;             // rectified BGR pair (the sim rig is parallel: raw = rectified)
  StereoTruth truth;             // empty Mats unless asked for
  double sim_time = 0;           // s, at the capture
  std::optional<uint64_t> seed;  // layout seed, if randomised
  nlohmann::json layout;         // per randomised body: name, x, y, z [m], yaw [rad], rgb
};

class SceneCapturer {
 public:
  // randomise: empty = DefaultRandomisation(world). Throws as described above.
  explicit SceneCapturer(const std::string& scene_path, const SimStereoCameraOptions& camera = {},
                         std::vector<ObjectRandomisation> randomise = {});
  ~SceneCapturer();
  SceneCapture Capture(std::optional<uint64_t> layout_seed, double settle_time, bool with_truth);
  // Replaces the randomisation (throws like the constructor for an unknown or non-free body).
  void SetRandomisation(std::vector<ObjectRandomisation> randomise);

  const StereoCalibration& calibration() const { return camera_->calibration(); }
  const SimWorld& world() const { return *world_; }
  const std::string& scene_path() const { return path_; }
  const std::vector<ObjectRandomisation>& randomisation() const { return randomise_; }

 private:
  std::string path_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<SimStereoCamera> camera_;
  std::vector<ObjectRandomisation> randomise_;
  std::unique_ptr<LayoutRandomiser> layout_;
  std::vector<float> original_rgba_;
};

// A scene argument: an existing path, or a name under models/scenes/ ("cup" or "cup.xml").
// Throws std::runtime_error naming the argument if neither exists.
std::string ResolveScenePath(const std::string& scene);

}  // namespace tb
