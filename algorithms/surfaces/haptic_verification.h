// Vision-guided haptic surface verification (docs/haptics_surfaces.md): every predicted surface is a group
// of visual monos; the robot picks a mono (M, n), puts the probe's tip `start_offset` off the surface along
// n, and moves in a straight line parallel to n through M, up to `overshoot` past it, guarded by the
// fingertip's force in newtons (the calibrated inverse of the FSR model, a TouchReadout).
//   contact     stop; a tactile primitive Πt (X from the end-effector pose, n from the P vector) is paired
//               with the visual mono as a multi-sensorial primitive; the surface is validated;
//   no contact  by the end of the move: the surface does not exist; its whole mono group is rejected;
//   unreachable the start pose is outside the workspace, or the transfer to it was stopped (something in
//               the way): recorded as such, never counted as "no contact"; the next mono is tried.
// Device layer only (devices/robot.h): the same code drives a real arm and fingertip.
// Frames: world W; monos in W (convert from the camera frame with the hand-eye calibration first).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "algorithms/haptics/multisensorial_primitive.h"
#include "algorithms/haptics/quadrant_readout.h"
#include "algorithms/haptics/tip_response.h"
#include "devices/fingertip_sensor.h"
#include "devices/robot.h"

namespace tb::surfaces {

// One collision box of the probe tool, in the TCP frame (the tool geometry the host knows).
struct ToolBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();  // m
  bool sensor = false;  // the probe cap (or its stalk): it leads the approach and is meant to touch
  std::string name;
};

struct ProbeParams {
  double start_offset = 0.03;         // m, tip start point off M along n
  double overshoot = 0.015;           // m, how far past M the move goes before "no contact"
  double approach_speed = 0.005;      // m/s, guarded straight move along −n
  double transfer_speed = 0.10;       // m/s, free moves between probes
  double clearance = 0.08;            // m, via point this far beyond the start point along n
  double touch_threshold_n = 1.2;     // N, probe tip force that counts as contact (through the readout)
  double max_wrist_force_n = 8.0;     // N, wrist guard during the approach (a collision of the tool body)
  double max_transfer_force_n = 2.0;  // N, wrist guard of the free moves (≈ 2× the inertial reading at 0.1 m/s)
  double safe_height = 0.35;  // m, TCP height of the transfer moves (the pointing-down probe tip then clears 28 cm)
  double hold_s = 0.3;        // s, hold after the stop before the tactile sample is taken
  int tip = 0;                // index of the probe tip in FingertipSensor::tips()
  Eigen::Isometry3d X_ET = Eigen::Isometry3d::Identity();  // probe tip frame in the TCP frame
  int probes_per_surface = 3;                              // contacts wanted on a validated surface
  int max_candidates = 8;                                  // monos tried per surface (unreachable ones are skipped)
  double min_probe_spacing = 0.02;                         // m, between the probe points of one surface
  // m: a contact confirms the mono only if it lies within this distance of M along the line (beyond the
  // paper, which validates on any contact); a contact farther away found *a* surface, not the predicted
  // one, and counts against it. 0 disables (any contact confirms, as in the paper).
  double agree_tolerance = 0.01;
  // true: the first no-contact rejects the surface (the paper's rule). false: only before any confirming
  // contact; after one, probing goes on to probes_per_surface decisive probes (contact or not) and the
  // confirming contacts must outnumber the rest — a probe can move a light object (a 100 g box slides at
  // 0.6 N, below the 1.2 N touch threshold), so a later no-contact on a surface already touched where
  // vision put it is weaker evidence than the first.
  bool first_no_contact_rejects = false;
  // A lower bound of the friction coefficient between the objects and what they rest on (wood, cardboard,
  // plastic: 0.3 to 0.6). A push along a direction a cannot slide a resting object, whatever its weight,
  // when its sideways part is at most min_friction times its downward part (PushCannotSlide). With
  // min_friction > 0, a no-contact after confirming contacts rejects the surface (as the paper's rule) when
  // every earlier probe of that surface was a contact whose approach could not slide it: nothing can have
  // moved the surface away, so the majority's excuse does not apply. 0: off (every later no-contact is one
  // vote against, the rule before).
  double min_friction = 0.3;
  // Probe planning (PlanApproach; docs/haptics_surfaces.md, "Choosing the approach"). With `tool` set and
  // a ProbeScene given, every candidate approach of a mono is checked against what vision saw before the
  // arm moves; the first clear one is used.
  std::vector<ToolBox> tool;   // empty: no check, every mono is approached straight along −n
  double plan_margin = 0.005;  // m, the boxes are inflated by this for the check
  int plan_min_points = 2;     // seen points inside the swept tool that block an approach (1 = any)
  double max_tilt_deg = 20;    // approaches tilted up to this from −n (below the MicroJoystick's ≈ 22° dead zone)
  void ValidateOrThrow() const;  // throws std::invalid_argument naming "ProbeParams.<field>"
};

// What the host believes about the probe tip: electronics, per-tip sum calibration, mechanics.
struct ProbeTip {
  haptics::ReadoutConfig readout;
  haptics::SumCalibration calibration;
  haptics::TipResponseModel model = haptics::TipResponseModel::MicroJoystick();
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();  // zero direction vector
};

enum class ProbeOutcome { kContact, kNoContact, kUnreachable, kFault };
const char* ToString(ProbeOutcome o);

// How the tip approaches a mono: the direction it moves (unit, world; −n straight on), the tool's roll
// about it (0: jaw axis horizontal where possible; π/2: turned a quarter), and the tilt from −n.
struct Approach {
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();
  double roll = 0;      // rad
  double tilt_deg = 0;  // angle between direction and −n
};

// What the host knows of the scene when it plans a probe: points vision saw (e.g. the stereo 3D edges),
// world frame, and the support plane the robot stands on (the table top, known from the set-up; the zero
// calibration touches it).
struct ProbeScene {
  std::vector<Eigen::Vector3d> points;
  // Per point: the id of the predicted surface it belongs to (its own surface never blocks a probe of it);
  // empty or −1: none.
  std::vector<int> point_surface;
  double floor_z = -1e9;  // m, world z of the support plane (-1e9: none)
};

struct ProbeRecord {
  int surface = -1, mono = -1;
  Approach approach;  // the one used
  ProbeOutcome outcome = ProbeOutcome::kFault;
  std::string reason;                                                              // why unreachable / fault
  haptics::VisualMono visual;                                                      // the probed mono (world)
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero();  // tip line, world
  haptics::MultiSensorialPrimitive ms;                                             // tactile set on contact
  double travelled = 0;                                                            // m along the approach
  double approach_peak_wrist_n = 0;  // N, largest wrist force during the approach (tool body or object resisting)
  double offset = 0;                 // m, contact point beyond M along −n (travelled − start_offset)
  bool agrees = false;               // contact within agree_tolerance of M
  double stop_force_n = 0;           // N, tip force at the stop (readout)
  Eigen::Vector2d p_raw = Eigen::Vector2d::Zero();  // direction vector of the hold sample, before p0
  double duration_s = 0;  // device time of the whole probe (transfer, approach, hold, retreat)
};

enum class SurfaceVerdict { kValidated, kRejected, kUnverified };
const char* ToString(SurfaceVerdict v);

struct SurfaceToProbe {
  int id = -1;
  std::vector<int> mono_ids;               // candidate order (caller's ids, reported back)
  std::vector<haptics::VisualMono> monos;  // world frame, same order
};

// Where a surface's tactile normal comes from (docs/haptics_surfaces.md, "The tactile normal of a surface").
enum class TactileNormalSource { kNone, kContactPlane, kPVector };
const char* ToString(TactileNormalSource s);  // "", "contact_plane", "p_vector"

struct SurfaceVerification {
  int surface = -1;
  SurfaceVerdict verdict = SurfaceVerdict::kUnverified;
  std::vector<int> probes;  // indices into VerificationResult::probes
  // Candidate monos skipped without moving: no approach of theirs was clear of what vision saw (not probes,
  // not "no contact").
  int planned_out = 0;
  // Normal of the plane through the contact points (≥ 3 non-collinear contacts), world; zero otherwise.
  Eigen::Vector3d contact_plane_normal = Eigen::Vector3d::Zero();
  // Normalised mean of the contacts' P-vector normals (Πt.n), world; zero without a contact.
  Eigen::Vector3d p_vector_normal = Eigen::Vector3d::Zero();
  // The surface's tactile normal: the contact-plane normal where there is one (it does not depend on the
  // tip's dead zone), else the P-vector normal; zero (kNone) without a contact. Oriented like the visual
  // normal of the surface's first candidate.
  Eigen::Vector3d tactile_normal = Eigen::Vector3d::Zero();
  TactileNormalSource tactile_normal_source = TactileNormalSource::kNone;
};

struct VerificationResult {
  std::vector<ProbeRecord> probes;
  std::vector<SurfaceVerification> surfaces;  // same order as the input
};

// Probes one mono (world frame) along `approach` (default: straight along −n). The robot ends back at the
// start point (or where it stopped).
ProbeRecord ProbeMono(Robot& robot, const TouchReadout& readout, const ProbeTip& tip, const haptics::VisualMono& mono,
                      const ProbeParams& params, const Approach* approach = nullptr);

// The approaches tried for a mono, in order: straight along −n, then tilted by max_tilt_deg / 2 and
// max_tilt_deg about 8 axes perpendicular to n (the ones that come more from above first: they lift the
// tool body away from the table and over neighbours), each also with the tool turned a quarter about
// the approach (the 150 mm palm then spans the other way).
std::vector<Approach> CandidateApproaches(const Eigen::Vector3d& n, const ProbeParams& params);

// Whether the tool, inflated by plan_margin, stays clear of `scene` along the probe's path for `mono` and
// `approach`: the descent from the safe height to the via point, the move to the start point and the
// approach up to M (there without the sensor boxes, which are meant to touch). Blocked: plan_min_points
// or more seen points inside the swept boxes, or a box below the support plane. *why says which.
// `surface`: the id of the surface being probed (its own points are ignored); −1: none.
bool ApproachClear(const haptics::VisualMono& mono, const Approach& approach, const ProbeScene& scene,
                   const ProbeParams& params, std::string* why = nullptr, int surface = -1);

// The zero-direction calibration of the paper's MicroNav experiments: `touches` probes of a reference
// surface whose normal is known to be `normal` at `point` (e.g. the bare table top, straight down); the
// mean raw direction vector of the contacts is the P of a touch normal to the pad. Returns false (and
// leaves *p0) if fewer than 1 touch made contact.
bool CalibrateZeroDirection(Robot& robot, const TouchReadout& readout, const ProbeTip& tip,
                            const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const ProbeParams& params,
                            int touches, Eigen::Vector2d* p0);

// The verification loop over surfaces, in order: per surface, candidates in order, skipping those closer
// than min_probe_spacing to an earlier probe point; stops at a no-contact that rejects the surface (the
// whole group goes: before any confirming contact; any, with first_no_contact_rejects; or after contacts
// none of which can have slid the surface away, min_friction) or after probes_per_surface decisive probes.
// Then: validated if the confirming contacts outnumber the disagreeing contacts and no-contacts, rejected
// if not (and there was one), unverified if nothing was reachable.
// With `scene` (and params.tool), each candidate mono gets the first approach ApproachClear accepts; one
// with none is planned out (counted, not probed) and the next is taken.
VerificationResult VerifySurfaces(Robot& robot, const TouchReadout& readout, const ProbeTip& tip,
                                  const std::vector<SurfaceToProbe>& surfaces, const ProbeParams& params,
                                  const ProbeScene* scene = nullptr);

// Whether a push along `direction` (world, any length) cannot slide an object resting on a horizontal
// support with friction coefficient `friction` or more, whatever its weight: the push points down and its
// horizontal part is at most friction × its downward part (tilt from straight down ≤ atan(friction)).
// false for friction ≤ 0 or a zero direction.
bool PushCannotSlide(const Eigen::Vector3d& direction, double friction);

// The TCP pose that puts the probe tip at `tip_point` with its axis (z_T) along −n, y_T horizontal
// (world x when n is vertical), then turned by `roll` about z_T.
Eigen::Isometry3d ProbePose(const Eigen::Vector3d& tip_point, const Eigen::Vector3d& n, const Eigen::Isometry3d& X_ET,
                            double roll = 0);

// Candidate order for a surface. clearance[i]: how far point i lies inside its surface (e.g. grid steps to
// the nearest cell that is not on the surface; empty = all equal). The points with clearance ≥ min(max, 2)
// come first, seeded at the largest clearance and then by farthest-point sampling (spread probes, away
// from the surface's borders, where the tool body would meet what bounds it); then the rest the same way.
std::vector<int> ProbeOrder(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& clearance);

}  // namespace tb::surfaces
