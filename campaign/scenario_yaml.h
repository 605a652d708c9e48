// Scenario files: YAML -> tb::Scenario (validated), and back out fully resolved.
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

#include <string>

#include "campaign/scenario.h"

namespace tb {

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
