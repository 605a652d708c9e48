// Rows of `testbed verify` (surfaces from vision verified by touch, docs/haptics_surfaces.md) as the
// results store keeps them: one VerifyRunRow per run (one scene, one layout), one VerifySurfaceRow per
// predicted surface and one VerifyProbeRow per probe of that run. Plain data, world frame, SI units
// (m, N, s) and degrees; NaN where a value does not exist (no contact, no truth), stored as NULL.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace tb {

struct VerifyRunRow {
  int64_t id = 0;                         // assigned by ResultsStore::InsertVerifyRun
  std::string batch;                      // one `testbed verify` invocation: its start time, ISO 8601 UTC
  std::string created_at;                 // ISO 8601 UTC; filled in when empty
  std::string code_version;               // CodeVersion() of the build that ran it
  std::string scene;                      // the scene's name (file stem)
  std::string scene_path;                 // the MJCF it loaded
  std::optional<uint64_t> seed;           // layout seed; none: the scene as modelled
  bool held_out = false;                  // a held-out scene (never used to choose a parameter)
  std::string fingertips;                 // the probe's sensor model
  double agree_tolerance = 0;             // m (0: the paper's any-contact rule)
  int predicted = 0, predicted_true = 0;  // surfaces before touch
  int accepted = 0, accepted_true = 0;    // surfaces validated by touch
  int probes = 0, contacts = 0, no_contacts = 0, unreachable = 0, faults = 0;
  double precision_before = 0, precision_after = 0;  // NaN after touch when nothing was accepted
  double front_end_ms = 0, surfaces_ms = 0, probe_wall_ms = 0, probe_device_s = 0;
  bool p0_calibrated = false;
  double p0x = 0, p0y = 0;  // zero direction used
  // The rule the run was verified by: a JSON object of every surfaces::ProbeParams field as probed with,
  // and the run options that change the outcome (planning, zero calibration, ...;
  // evaluation/verify_report.h VerifyRuleJson). "": not recorded (a run stored before schema 5).
  std::string probe_params;
};

struct VerifySurfaceRow {
  int64_t run_id = 0;
  int surface = -1;  // id in the run's prediction
  int monos = 0;
  bool is_true = false;  // matches a real surface (ray-cast truth)
  std::string matches;   // "geom/face" or "false"
  double precision = 0;  // fraction of its monos within the tolerance of the real surface
  std::string verdict;   // validated / rejected / unverified / not probed
  bool accepted = false;
  int probes = 0, contacts = 0, no_contacts = 0, unreachable = 0;
  int planned_out = 0;           // candidate monos skipped without moving (no clear approach)
  double visual_normal_deg = 0;  // mean over its monos on the matched surface (NaN: no truth)
  // The surface's tactile normal (docs/haptics_surfaces.md): the contact-plane normal with >= 3
  // non-collinear contacts, else the mean P-vector normal of its contacts; "" and NaN when it has none.
  std::string tactile_normal_source;  // "contact_plane", "p_vector" or ""
  double tnx = 0, tny = 0, tnz = 0;
  double tactile_normal_deg = 0;        // against the truth
  double contact_plane_normal_deg = 0;  // NaN: fewer than 3 non-collinear contacts
  double p_vector_normal_deg = 0;       // mean P-vector normal of its contacts (NaN: none)
};

struct VerifyProbeRow {
  int64_t run_id = 0;
  int probe_index = 0;  // order in the run
  int surface = -1, mono = -1;
  std::string outcome;  // contact / no_contact / unreachable / fault
  std::string reason;
  double mx = 0, my = 0, mz = 0, nx = 0, ny = 0, nz = 0;  // the visual mono
  double ax = 0, ay = 0, az = 0;                          // the approach direction (unit, world; −n unless tilted)
  double tilt_deg = 0, roll_rad = 0;                      // the approach's tilt from −n, and the tool's roll about it
  double travelled = 0, offset = 0;
  bool agrees = false;
  double stop_force_n = 0;
  double cx = 0, cy = 0, cz = 0;     // contact point (NaN: no contact)
  double tnx = 0, tny = 0, tnz = 0;  // tactile (P-vector) normal (NaN: no contact)
  bool dead_zone = false;
  double visual_normal_deg = 0, tactile_normal_deg = 0;  // against the truth at the mono (NaN: none)
  double duration_s = 0;
};

}  // namespace tb
