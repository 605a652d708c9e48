// Mechanical part of the fingertip model: contact forces on one pad → four quadrant loads (N).
//
// Input: contact points in the tip frame T (z out of the pad, x north, y east; see tactile_config.h).
// For each contact i with position (x_i, y_i), compression fz_i ≥ 0 and tangential force (fx_i, fy_i):
//   F   = Σ fz_i                         resultant compression (the paper's z, eq. 6)
//   T   = Σ (fx_i, fy_i)                 resultant tangential force (the paper's (x, y) in our axes)
//   φ   = atan(|T| / F)                  angle of the resultant from the pad normal
//   g   = transfer(φ)                    dead zone / knee of the preset (PadMechanicsConfig)
//   u   = σ·2α·tan(g)·T/|T|  +  position_gain·Σ fz_i (x_i, y_i) / (F·r)
// u is the normalised centre of pressure on the supports (dimensionless, components (north, east)); the
// first term is the paper's eq. 7 (each quadrant ±α·T), the second the load-cell term F/4 ± moment/(2r).
// Quadrant loads are those of a rigid plate on four equal unilateral supports at (±r, 0), (0, ±r):
//   |u_N|, |u_E| ≤ 1/2 : q = F·(1/4 + u_N/2, 1/4 − u_N/2, 1/4 + u_E/2, 1/4 − u_E/2)   (N, S, E, W)
//   |u_N| > 1/2        : the far quadrant lifts off (0); the near one carries F·|u_N|; E, W = F/2·(1 − |u_N|
//   ± u_E) (and symmetrically for |u_E| > 1/2); u outside the support diamond |u_N| + |u_E| ≤ 1 is scaled
//   back onto it (the cap would tip about an edge).
// Invariants: every q ≥ 0; Σq = F; N − S = F·u_N and E − W = F·u_E (so P = u exactly, for u in the diamond).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "sim/tactile/tactile_config.h"

namespace tb::tactile {

// One contact point on the pad. Units: m and N, tip frame T.
struct PadContact {
  double x = 0.0;   // m, contact position along x_T (north) from the pad centre
  double y = 0.0;   // m, contact position along y_T (east)
  double fx = 0.0;  // N, tangential force the object exerts on the pad along +x_T (towards north)
  double fy = 0.0;  // N, tangential force the object exerts on the pad along +y_T (towards east)
  double fz = 0.0;  // N, compression ≥ 0: minus the z_T component of the force the object exerts on the pad
};

// Builds a PadContact from a point and the force the object exerts on the pad, both in T:
// (fx, fy) = (f.x, f.y), fz = −f.z (the pad is pressed along −z_T). p.z is ignored.
PadContact ContactFromForceOnPad(const Eigen::Vector3d& p_T, const Eigen::Vector3d& f_on_pad_T);

struct PadLoad {
  std::array<double, 4> q{0.0, 0.0, 0.0, 0.0};  // N, indexed by tb::Quadrant (N, S, E, W)
  double normal_n = 0.0;                        // N, F = Σ fz
  Eigen::Vector2d u = Eigen::Vector2d::Zero();  // normalised centre of pressure (north, east), after clamping
  bool tipped = false;                          // u was outside the support diamond and was scaled back
  bool valid = true;  // false for NaN/inf, fz < 0, a contact beyond max_contact_offset_m, |F| > max_force_n
};

// Stateless; precomputes the trigonometry of the transfer function.
class PadMechanics {
 public:
  explicit PadMechanics(const PadMechanicsConfig& config);

  // The loads for a set of contacts (empty = no load). An invalid input gives valid = false and q = 0.
  PadLoad Distribute(const std::vector<PadContact>& contacts) const;
  void Distribute(const std::vector<PadContact>& contacts, PadLoad* out) const;

  // tan(g(φ)) for tan φ = ratio ≥ 0: the transmitted tangential-to-normal ratio.
  double TransferredRatio(double ratio) const;

  // Quadrant loads for a resultant compression F ≥ 0 and normalised centre of pressure u (see above).
  static void SupportLoads(double normal_n, Eigen::Vector2d u, PadLoad* out);

  const PadMechanicsConfig& config() const { return config_; }

 private:
  PadMechanicsConfig config_;
  double tan_dead_ = 0.0;
  double tan_knee_ = 0.0;  // +inf when knee = π/2
};

}  // namespace tb::tactile
