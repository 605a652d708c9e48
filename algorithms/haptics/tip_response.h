// Inverse of the fingertip's mechanical response ([F] §3.4, §4.2): four quadrant forces → direction vector P,
// the contact force in the tip frame, and the tilt/roll of the touched surface relative to the pad.
// docs/tactile_model.md §Sensor model and §Host side.
//
// Tip frame T (devices/fingertip_sensor.h): z out of the pad (towards the object), x north, y east.
// Direction vector (eq. 17 with the L1 norm, docs/tactile_model.md §Host side):
// P = (n − s, e − w)/(n + s + e + w), components (P_NS, P_EW) along (x_T, y_T). Sign conventions:
//   * cap sense (σ = +1, MicroNav): a tangential force on the pad towards north raises N, so P_NS > 0;
//     an off-centre press north of the centre also gives P_NS > 0.
//   * lever sense (σ = −1, MicroJoystick): a tangential force towards north raises S, so P_NS < 0.
// Forward response assumed (sim/tactile/pad_mechanics.h): P = σ·2α·tan(g(φ))·û, with φ the angle of the
// force on the pad from −z_T, û its lean direction in the (x_T, y_T) plane, g the dead zone / knee transfer.
// For a frictionless or sliding contact the force is along the surface normal, so φ is the surface tilt and
// û the direction the surface normal leans; surface "tilted towards S" = normal leaning towards S.
// Roll β measures that lean from north towards west: û = (cos β, −sin β), β = 0 north, β = π/2 west
// (the paper's convention, [F] §4.1). Tilt φ ≥ 0.
#pragma once

#include <Eigen/Core>

#include "algorithms/haptics/quadrant_readout.h"

namespace tb::haptics {

// What the host believes about the tip's mechanics (mirrors the sim presets' nominal values).
struct TipResponseModel {
  double alpha = 0.497;                  // paper α = l1/l2, dimensionless; response slope k = 2α
  int sign_sense = +1;                   // +1 cap (MicroNav), −1 lever (MicroJoystick)
  double dead_zone_rad = 0.0;            // force angle below which no tangential share is transmitted
  double knee_rad = 1.5707963267948966;  // beyond it the response falls: estimates assume φ ≤ knee
  double dead_zone_p = 0.0;              // |P| below this is read as "inside the dead zone" (tilt unresolved)

  static TipResponseModel MicroJoystick();  // α 0.835, σ −1, dead zone 22°, |P| < 0.1 treated as dead zone
  static TipResponseModel MicroNav();       // α 0.497, σ +1, knee 22.5°
};

// P = (n − s, e − w)/(n + s + e + w); zero when the sum is ≤ 0 or not finite.
Eigen::Vector2d DirectionVector(const Quad& q);

struct TipForceEstimate {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();  // N, (fx north, fy east, fz compression): force on the pad
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  // P after subtracting the zero offset p0
  double tilt_rad = 0.0;                        // φ, angle of the force from the pad normal (0 inside the dead zone)
  double roll_rad = 0.0;                        // β in (−π, π], lean direction from north towards west
  bool in_dead_zone = false;  // |P| < dead_zone_p: tilt somewhere in [0, dead_zone], tangential reported 0
  bool saturated = false;     // |P| at or past the largest response (φ ≥ knee possible): tilt clamped
  bool valid = false;         // the sum of the quadrant forces is > 0 and finite
};

// Force magnitude F = n + s + e + w (eq. 11: z = n+s+e+w), tangential part by inverting the response.
// p0: the direction vector of a touch exactly normal to the pad (the paper's zero calibration, Exp. 4).
TipForceEstimate EstimateTipForce(const TipResponseModel& model, const Quad& quadrant_force_n,
                                  const Eigen::Vector2d& p0 = Eigen::Vector2d::Zero());

// Outward normal of the touched surface in T (unit): the direction of the force on the pad,
// (sin φ cos β, −sin φ sin β, −cos φ).
Eigen::Vector3d SurfaceNormalInTip(double tilt_rad, double roll_rad);

// The paper's signed convention: tilt ∈ [−π/2, π/2], roll ∈ [0, π) (a lean towards south = β 0, tilt < 0).
void ToPaperConvention(double tilt_rad, double roll_rad, double* signed_tilt_rad, double* roll_0_pi_rad);

}  // namespace tb::haptics
