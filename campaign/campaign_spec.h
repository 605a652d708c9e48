// Stage 1 of the campaign stack (campaign_spec.h → campaign_run.h → campaign_report.h): the scenario.
// Contract: LoadScenario / ParseScenario give a fully resolved, validated Scenario or throw naming file, line, field.
//
// A campaign scenario: which scene, how to randomise it, which grasps to try, how to execute and
// judge them. Loaded from YAML (LoadScenario, YAML -> tb::Scenario), validated, and written back out fully
// resolved (every default filled in) next to the results so a logged run can be reproduced.
// Units: metres, seconds, newtons; angles in the YAML are degrees, here radians.
//
// Contract
//   LoadScenario / ParseScenario return a Scenario whose every field is set (defaults filled in) and
//   checked, or throw std::runtime_error with a message of the form
//       <file>:<line>: <yaml.path.to.field>: expected <what>, got <what>
//   (":<line>" is left out when yaml-cpp has no position for the node, e.g. a missing required key).
//   Body names are NOT checked against the MJCF here (the trial runner does that once the scene is
//   loaded). Angles are degrees in YAML, radians in the struct. Direction vectors are stored as
//   written (not normalised).
//
//   ResolvedScenarioYaml(s) writes every field, defaults included, so that
//   ParseScenario(ResolvedScenarioYaml(s), s.source_path, any_dir) reproduces s (exactly for a
//   Scenario that came from a file; angles to ~1e-12 relative otherwise, because the degree values
//   are written with 12 significant digits so that the text is a fixed point of parse+write).
//   ScenarioHash(s) is the FNV-1a 64-bit hash of that text as 16 lower-case hex digits. The resolved
//   text contains the absolute scene path, so the same scenario checked out elsewhere hashes
//   differently (resume is meant for the same checkout).
//
// Scene path resolution (decided here, documented in scenarios/README.md): an absolute `scene` is
// used as is; a relative one is tried against the scenario file's directory (`base_dir`), then, if
// the environment variable TB_MODELS_ROOT is set, against that directory. The first existing file
// wins; none existing is an error listing what was tried. The result is absolute and lexically
// normalised (no "." / ".."; symlinks are not resolved).
//
// Schema (every key optional unless marked required; unknown keys are errors):
//   name: string                     default: the file name's stem
//   scene: path                      REQUIRED, MJCF file (see resolution above)
//   seed: unsigned integer           default 1
//   layouts: integer >= 1            default 10 (randomised layouts; every grasp runs on each); the
//                                    former name `trials` is read too, with a warning (Scenario::warnings)
//   settle_time: s >= 0              default 0.3
//   timestep: s >= 0                 default 0 (= the scene's own)
//   (layouts x grasp slots, the timestep and the step count of one trial are bounded too: see
//   campaign/trial_budget.h; the trial runner checks them once the scene is loaded)
//   randomise:                       map: object body name -> settings
//     <body>:
//       xy: [hx, hy]                 m, half-ranges >= 0, default [0, 0]
//       yaw_deg: h                   deg, half-range in [0, 180], default 0
//       colour: bool                 default false
//       colour_range: [lo, hi]       0 <= lo <= hi <= 1, default [0.1, 0.9]
//   grasps:                          list (may be empty only if `generator` is given)
//     - name: string                 REQUIRED, unique
//       type: string                 default "pinch" (free label, reported per type)
//       frame: string                default "world", else an object body name
//       position: [x, y, z]          REQUIRED, m, in `frame`
//       approach: [x, y, z]          default [0, 0, -1], non-zero
//       closing: [x, y, z]           default [0, 1, 0], non-zero, not within ~5.7 deg of parallel
//                                    to approach (|sin(angle)| >= 0.1)
//       opening: m > 0               default 0.08
//       mode: close | open           default close: start at `opening` and close on the object;
//                                    open: start at `opening` (small) and open against it from inside
//       target: string               default "" ; "" with frame != world becomes frame
//   generator:                       optional plug-in grasp source
//     name: string                   REQUIRED
//     params: {key: scalar, ...}     default {}; values kept as their YAML text
//   execution:                       Scenario::execution, the executor's ExecutionParams
//                                    (algorithms/grasping/execution_params.h: meaning and defaults)
//     pregrasp_distance (m >= 0), transfer_speed (m/s > 0), transfer_height (m >= 0),
//     approach_speed (m/s > 0), approach_max_force (N > 0), approach_max_touch (N > 0),
//     grip_force (N > 0), close_speed (m/s > 0), lift_height (m >= 0), lift_speed (m/s > 0),
//     hold_time (s >= 0), shake (bool), shake_amplitude (m >= 0), shake_cycles (int >= 0),
//     shake_speed (m/s > 0), hold_touch (N > 0), side_touch (N > 0); the last two are written to
//     the resolved text only when not the default (so the hashes of older scenarios are unchanged)
//   success:  min_lift (m > 0), max_slip (m > 0)
//   verdict:  ExecutionParams's verdict thresholds: empty_width (m >= 0), max_pinch_width (m >= 0,
//             0 = off), drop_width_delta (m > 0)
//   camera:   width, height (px in [32, 4096]), realism (clean | realistic | a map of
//             sim/render/image_realism_params.h's numbers over the realistic preset)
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

// Reads and parses `path`; errors name `path`. source_path is set to the absolute path of the file and
// relative scene paths are resolved against its directory. The parser's warnings (a deprecated key)
// are printed to stderr as "warning: ..." here, so every tool that reads a scenario file shows them;
// they stay in Scenario::warnings too. ParseScenario prints nothing.
Scenario LoadScenario(const std::string& path);

// Parses YAML text. `source_name` is used in error messages and stored as source_path; `base_dir`
// is the directory relative scene paths are resolved against ("" = the current directory).
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir);

// Every field of `s`, defaults included, as YAML (source_path is not written: it is not a setting).
std::string ResolvedScenarioYaml(const Scenario& s);

// FNV-1a 64 of ResolvedScenarioYaml(s), 16 lower-case hex digits.
std::string ScenarioHash(const Scenario& s);

// FNV-1a 64 of arbitrary bytes (exposed for tests and for hashing other artefacts).
uint64_t Fnv1a64(const std::string& bytes);

}  // namespace tb
