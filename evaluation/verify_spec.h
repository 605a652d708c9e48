// Stage 1 of the verify stack (verify_spec.h → verify_run.h → verify_report.h): what `testbed verify` runs.
// Contract: ValidateVerifyOptions() throws std::runtime_error / std::invalid_argument naming the bad option or
// scene before anything runs, and returns the scenes to run (the tuned ones, then the held-out ones).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "algorithms/perception/stereo_front_end.h"
#include "algorithms/surfaces/haptic_verification.h"
#include "algorithms/surfaces/monos.h"
#include "algorithms/surfaces/voting.h"
#include "evaluation/surface_scoring.h"
#include "sim/object_randomisation.h"
#include "sim/render/sim_stereo_camera.h"

namespace tb {

// One run: one scene, as modelled or in one randomised layout (verify_run.h: RunSurfaceVerification).
struct SurfaceRunOptions {
  std::string scene;                           // MJCF path or a name under models/scenes/
  std::optional<uint64_t> layout_seed;         // randomise the free objects (see `randomise`)
  std::vector<ObjectRandomisation> randomise;  // empty: DefaultRandomisation(xy 0.03, full yaw, no colour)
  std::string fingertips = "microjoystick";    // the probe's sensor model (SimRigOptions::fingertips)
  double settle_time = 0.5;                    // s of physics before the capture
  bool probe = true;                           // run the haptic verification
  int max_surfaces = 12;                       // probe at most this many surfaces (largest first)
  // Plan each probe against what vision saw (the 3D edges and the table top): skip monos with no clear
  // approach, tilt or turn the tool where the straight one is blocked (surfaces::ApproachClear).
  bool plan_probes = true;
  // The other surfaces' monos (and the predicted monos on no surface) count as seen points too: the 3D edges
  // alone outline an object, the monos fill it in (a cup's wall has edges only at its silhouette and rim).
  bool plan_with_monos = true;
  // Zero-direction calibration before probing (3 touches straight down on the bare table top at this
  // world point, the reference surface of known normal); off: p0 = 0.
  bool zero_calibration = true;
  Eigen::Vector3d calibration_point = Eigen::Vector3d(0.30, -0.25, 0.0);
  StereoFrontEndParams front_end;
  surfaces::MonoParams monos;
  surfaces::VotingParams voting;
  surfaces::ProbeParams probe_params;  // X_ET is set from the probe gripper's geometry
  SurfaceScoringParams scoring;
  SimStereoCameraOptions camera;
};

// The whole command: every scene, as modelled or over `layouts` randomised layouts each.
struct VerifyOptions {
  std::vector<std::string> scenes{"white_box_mat"};
  std::vector<std::string> held_out;  // scenes reported as separate held-out rows (never tuned on)
  int layouts = 0;                    // 0: each scene as modelled; N: N randomised layouts per scene
  uint64_t seed = 1;                  // first layout seed (seed, seed + 1, ...)
  std::string fingertips = "microjoystick";
  std::string out_dir = "results/verify";
  bool overlays = true;
  std::string db;         // SQLite results store for the rows ("" = none; `testbed verify` defaults to results.sqlite)
  SurfaceRunOptions run;  // scene / layout_seed / fingertips are set per run
};

// Checks the options and every scene (before anything runs); returns options.scenes then options.held_out.
std::vector<std::string> ValidateVerifyOptions(const VerifyOptions& options);

}  // namespace tb
