// Stage 2 of the verify stack (verify_spec.h → verify_run.h → verify_report.h): the runs → SurfaceRun / VerifyRow.
// One run of "surfaces from vision, verified by touch" on a simulated scene (docs/haptics_surfaces.md):
// SimRig (probe gripper, FSR fingertips) → optional layout randomisation → settle → stereo capture →
// front end → monos + voting → surfaces → haptic verification through rig.robot() only → scoring of the
// surfaces before and after touch against the ray-cast truth, and of the tactile vs visual normals.
// The simulator is used for rendering and scoring here; the algorithms see the device layer only.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "algorithms/perception/stereo_front_end.h"
#include "algorithms/surfaces/haptic_verification.h"
#include "algorithms/surfaces/voting.h"
#include "evaluation/surface_scoring.h"
#include "evaluation/verify_spec.h"
#include "sim/render/sim_stereo_camera.h"

namespace tb {

// Per probe with a contact: normals against the truth at the probed mono (degrees, sign-free).
struct ProbeNormalScore {
  int probe = -1, surface = -1;
  double visual_deg = 0;   // visual mono normal
  double tactile_deg = 0;  // Πt.n (P vector; the pad axis inside the dead zone)
  bool dead_zone = false;
  double contact_offset_mm = 0;  // |X_contact − X_true of the mono's pixel| along the true normal
};

// Per probed surface with a contact, normals against the truth under its first contact (degrees, sign-free;
// NaN where the normal does not exist).
struct SurfaceNormalScore {
  int surface = -1;
  double visual_deg = 0;  // mean over the surface's monos that lie on the same true surface
  surfaces::TactileNormalSource source = surfaces::TactileNormalSource::kNone;
  double tactile_deg = 0;        // the surface's tactile normal (contact plane, else P vector)
  double contact_plane_deg = 0;  // NaN: fewer than 3 non-collinear contacts
  double p_vector_deg = 0;       // mean P-vector normal of its contacts
};

struct SurfaceRun {
  StereoCalibration calibration;
  cv::Mat left;                             // rectified left image (BGR)
  std::vector<cv::Point2d> edge_positions;  // left 2D primitives
  surfaces::SurfacePrediction prediction;
  std::vector<MonoTruth> truths;
  std::vector<int> probed_surfaces;  // surface ids in probing order
  surfaces::VerificationResult verification;
  std::vector<char> accepted;  // per surface: validated by touch
  SurfaceScoring before, after;
  std::vector<ProbeNormalScore> normals;
  // Per probed surface with a contact: its tactile normal (SurfaceVerification::tactile_normal) against
  // the truth, beside the visual one (degrees).
  std::vector<SurfaceNormalScore> surface_normals;
  double front_end_ms = 0, surfaces_ms = 0;  // wall time of the two stages
  double probe_wall_ms = 0;                  // wall time of all probes
  std::string scene_path;
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();  // zero direction used (calibrated or 0)
  bool p0_calibrated = false;
  std::map<int, std::string> class_names;  // surface class → "geom/face" (box faces ±x, ±y, ±z)
  // Per predicted surface: the name of the true class it matches, or "false" (not a true surface).
  std::string SurfaceName(int id) const;
};

// Throws std::runtime_error naming the scene, body or device on bad input.
SurfaceRun RunSurfaceVerification(const SurfaceRunOptions& options);

// The ProbeParams RunSurfaceVerification probes with: options.probe_params with X_ET set to the probe
// cap of the probe gripper, and (with options.plan_probes) its collision boxes as the tool.
surfaces::ProbeParams EffectiveProbeParams(const SurfaceRunOptions& options);

// Overlay on the left image: monos coloured by surface (grey: none), probe lines (green contact, red no
// contact, yellow unreachable), haptic monos as red squares with green normals, surface labels.
cv::Mat DrawSurfaceOverlay(const SurfaceRun& run);

// One run of `testbed verify`: its scene (file stem), layout seed (none: as modelled) and what it gave.
struct VerifyRow {
  std::string scene;
  std::optional<uint64_t> seed;
  bool held_out = false;
  SurfaceRun run;
};

// Every run of the command: for each scene of `scenes` (ValidateVerifyOptions), as modelled or in
// options.layouts layouts seeded options.seed, options.seed + 1, ...; one progress line per run on stderr.
std::vector<VerifyRow> RunVerifyRows(const VerifyOptions& options, const std::vector<std::string>& scenes);

}  // namespace tb
