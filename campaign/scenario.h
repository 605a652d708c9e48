// A campaign scenario: which scene, how to randomise it, which grasps to try, how to execute and
// judge them. Loaded from YAML (campaign/scenario_yaml.h), validated, and written back out fully
// resolved (every default filled in) next to the results so a logged run can be reproduced.
// Units: metres, seconds, newtons; angles in the YAML are degrees, here radians.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "algorithms/grasping/execution_params.h"  // header only: a plain struct
#include "sim/object_randomisation.h"              // header only: a plain struct, no simulator dependency
#include "sim/render/image_realism_params.h"       // header only: a plain struct, no simulator dependency

namespace tb {

// One scripted grasp: the TCP pose at grasp time (see devices/types.h for the TCP frame) and the
// jaw opening to start from. `frame` is "world" or the name of an object body: the grasp is then
// given in that body's frame and follows the randomised pose (the experimenter places the grasp
// with ground truth, as a human would; the robot's verdict still uses only its own signals).
struct ScriptedGrasp {
  std::string name;
  std::string type = "pinch";  // free label, reported per type: pinch, wide, top, side, ...
  std::string frame = "world";
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Vector3d approach{0, 0, -1};
  Eigen::Vector3d closing{0, 1, 0};
  double opening = 0.08;  // m, initial jaw width
  // "close": start at `opening` and close on the object (pinch, wide grasp);
  // "open": start at `opening` (small) and open against the object from inside (EGA2/EGA4 style).
  std::string mode = "close";
  std::string target;  // object body the grasp is meant to lift ("" = frame if an object)
};

// A plug-in grasp source (see campaign/grasp_source.h), e.g. "scripted" or, later, "ega".
struct GeneratorSpec {
  std::string name;
  std::map<std::string, std::string> params;
};

// Ground-truth success: the target rose at least min_lift above its start at the end of the lift
// and was still at least min_lift up, having slipped less than max_slip relative to the TCP, at the
// end of the hold (and shake).
struct SuccessCriteria {
  double min_lift = 0.10;  // m
  double max_slip = 0.02;  // m
};

// The robot's stereo camera, for grasp sources that need one (campaign/grasp_source.h). The scene's
// <visual><global offwidth offheight> bounds the size; the intrinsics follow from the model's fovy.
// `realism` (default off) turns the clean renders into a real camera's images (docs/realistic_renders.md).
struct CameraSettings {
  int width = 640;   // px
  int height = 480;  // px
  ImageRealism realism;
};

struct Scenario {
  std::string name;
  std::string source_path;  // the YAML file it came from ("" if built in code)
  std::string scene;        // MJCF path, resolved to absolute when loaded
  uint64_t seed = 1;
  // Randomised layouts; each grasp is tried once on each layout (a trial = one grasp on one layout).
  // YAML key `layouts`; the former key `trials` (which meant the same) is still read, with a warning.
  int layouts = 10;
  double settle_time = 0.3;  // s of physics after randomising, before the trial starts
  double timestep = 0.0;     // s; 0 = the scene's own
  // The fingertip sensor model of the rig (sim/sim_rig.h SimRigOptions::fingertips): "load_cell"
  // (ideal four-cell pads, newtons), "microjoystick" or "micronav" (the paper's FSR tips, raw counts
  // that the robot turns into newtons through their calibrated inverse).
  std::string fingertips = "load_cell";
  // The camera pose the robot's perception uses: "model" (copied from the scene, a perfect hand-eye
  // calibration) or "estimated" (the robot calibrates itself first, docs/objectbirth.md).
  std::string camera_calibration = "model";
  std::vector<ObjectRandomisation> randomise;
  std::vector<ScriptedGrasp> grasps;
  std::optional<GeneratorSpec> generator;
  // The executor's settings, every one of them (readout aside: the trial runner sets it from the
  // rig). YAML `execution:`, except the thresholds of the robot's own verdict (empty_width,
  // max_pinch_width, drop_width_delta; campaign/outcome.h), which are YAML `verdict:`.
  ExecutionParams execution;
  SuccessCriteria success;
  CameraSettings camera;

  int grasp_count() const { return static_cast<int>(grasps.size()); }
  int total_trials() const { return layouts * grasp_count(); }
  // Notes for the user from the parser (a deprecated key), printed by the tools; not part of the
  // resolved scenario, its YAML or its hash.
  std::vector<std::string> warnings;
};

}  // namespace tb
