// Elementary grasping actions (EGAs) from a pair of 3D edge primitives (paper [A]; docs/grasping.md).
//
// Input: two primitives (position X [m], line direction t, world frame: z up, cameras at
// (0, −0.6, 0.6) looking at the origin). Output: the plane the pair spans and the 8 grasp hypotheses
// of the pair: EGA1 ×2, EGA2 ×1, EGA3 ×2, EGA4 ×2, EGA5 ×1, each a TCP pose plus an initial opening δ,
// a close/open mode and a pinch flag (for the too-wide test R_ft).
//
// Plane from a pair (the paper's notation, t̂ = t/|t|):
//   d = X2 − X1,  n1 = t̂1 × d,  n2 = t̂2 × d,  s_w = −1 if n1·n2 < 0 else +1,
//   P_p = X1 + d/2,  n_p = ±(n1 + s_w n2)/|n1 + s_w n2|.
// n1 and n2 are NOT normalised before the sum: |n_k| = |d|·sin∠(t_k, d), so the primitive whose
// direction is closer to the joining line (whose normal is the less certain) weighs less, and the
// sum is continuous as one of them becomes parallel to d. The sign ± orients n_p towards the
// viewpoint (the cameras): see PairPlane::n_p.
//
// TCP frame (devices/types.h): z = approach (palm → object), y = closing line, x = y × z = the
// paper's `a`, the normal of the plane in which the fingers move. Hence y = z × a (the closing line
// is n × a, as docs/grasping.md reads the paper). The paper's p_gripper is the point the fingertips grasp; the TCP
// (mid-pad) is placed `grasp_depth − tip_offset` beyond it along z, so the fingertips pass the
// primitive by grasp_depth and the palm face stays 60 mm − grasp_depth short of it.
//
// Units: metres, radians. Nothing here returns a NaN: undefined pairs and EGAs are reported, not made.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>

#include "devices/types.h"

namespace tb {

struct GraspPlan;  // algorithms/grasping/grasp_execution.h

// The EGA stage's view of a 3D edge primitive. World frame, metres.
struct GraspPrimitive {
  Eigen::Vector3d X = Eigen::Vector3d::Zero();   // position Λ [m]
  Eigen::Vector3d t = Eigen::Vector3d::UnitX();  // line direction Θ (sign irrelevant, norm > 0)
  // RGB in [0, 1]: [0] left (on the side Γ = `side` points to), [1] middle, [2] right (on −Γ).
  std::array<Eigen::Vector3d, 3> colour{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  // Γ: unit vector ⊥ t towards the side of colour[0]. Zero: derived as normalize(t × (X − viewpoint)),
  // the perception front end's convention (Γ = Θ × V_pov points to the left side seen from the cameras).
  Eigen::Vector3d side = Eigen::Vector3d::Zero();
  int group = -1;            // large-group id G (−1: in no group)
  bool large_group = false;  // G passes the minimum size (ega_filters.h MarkLargeGroups)
  int id = -1;               // caller's id, carried into the pair records
};

// The sign of the plane normal n_p, which sets the approach side of EGA1/2/5 and "below" of EGA4.
enum class NormalSign : std::uint8_t {
  kTowardsViewpoint,  // our default: n_p·(viewpoint − P_p) > 0 (README.md decision 2)
  kAsComputed,        // the paper's unsigned ∇(p): (n1 + s_w n2)/|…| with the sign the pair gives
};
const char* ToString(NormalSign sign);  // "camera", "as_computed"

// Every length below is in metres. Defaults are sized for models/gripper (stroke 0–100 mm, pads
// 20 × 30 mm, fingertips 15 mm beyond the TCP, jaws 18 mm thick outside the pad face, palm face
// 45 mm behind the TCP); README.md "Decisions" gives the reasons.
struct EgaParams {
  // n_p is oriented towards this point (the stereo cameras), world frame.
  Eigen::Vector3d viewpoint = Eigen::Vector3d(0.0, -0.6, 0.6);
  NormalSign normal_sign = NormalSign::kTowardsViewpoint;
  double tip_offset = 0.015;       // fingertips beyond the TCP along z (gripper README)
  double grasp_depth = 0.020;      // fingertips pass the grasped primitive by this along the approach
  double epsilon = 0.023;          // ε of EGA4: TCP below the plane; 18 mm closed half-jaw + 5 mm clearance
  double pinch_opening = 0.040;    // δ of EGA1/EGA3: twice max_pinch_width
  double inverted_opening = 0.0;   // δ of EGA2: closed, then opens
  double below_opening = 0.0;      // δ of EGA4: closed, then opens
  double wide_opening = 0.100;     // δ of EGA5: fully open (the stroke)
  double max_pinch_width = 0.020;  // Δ_min: a pinch stopping wider is "too wide" (R_ft); for
                                   // ExecutionParams::max_pinch_width
  // Degenerate pairs: |d| below this (coincident primitives) ...
  double min_pair_distance = 0.001;
  // ... or neither normal n_k usable (collinear primitives), n_k being usable iff its direction is
  // at least asin(min_sine) off the joining line AND the other primitive lies at least min_offset
  // from its line (|n_k| = |d| sin∠(t_k, d) >= min_offset): below ~3 mm the offset is stereo noise
  // (≈ 2 mm depth error per 0.2 px of disparity at 0.85 m, 0.12 m baseline, f ≈ 580 px).
  double min_sine = 0.17364817766693033;  // sin 10°
  double min_offset = 0.003;
  // Throws std::invalid_argument naming "EgaParams.<field>" and what was expected.
  void ValidateOrThrow() const;
};

enum class EgaType : std::uint8_t {
  kPinch = 1,      // EGA1: pinch on a thin edge, approach along −n_p
  kInverted = 2,   // EGA2: fingers inside two edges open against them, approach along −n_p
  kEdgePinch = 3,  // EGA3: pinch on one edge across the plane, approach in the plane along d
  kBelow = 4,      // EGA4: closed jaws go in below one edge (−ε n_p) along d, then open
  kWide = 5,       // EGA5: fully open, contacts on the two edges, approach along −n_p
};
const char* ToString(EgaType type);  // "EGA1" … "EGA5"

constexpr int kEgasPerPair = 8;

enum class PairStatus : std::uint8_t {
  kOk,
  kInvalidPrimitive,  // non-finite X or t, or |t| ≈ 0
  kCoincident,        // |d| < min_pair_distance
  kCollinear,         // neither n_k usable (EgaParams::min_sine, min_offset): no unique plane
};
const char* ToString(PairStatus status);

struct PairPlane {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();    // X2 − X1 [m]
  Eigen::Vector3d n1 = Eigen::Vector3d::Zero();   // t̂1 × d [m]
  Eigen::Vector3d n2 = Eigen::Vector3d::Zero();   // t̂2 × d [m]
  double s_w = 1.0;                               // −1 if n1·n2 < 0 else +1
  Eigen::Vector3d P_p = Eigen::Vector3d::Zero();  // X1 + d/2 [m]
  // Unit normal, ⊥ d, oriented so that n_p·(viewpoint − P_p) > 0; if the plane contains the
  // viewing ray exactly, n_p·z_world > 0 ("up"); if it is also vertical, its first non-zero
  // component is positive.
  Eigen::Vector3d n_p = Eigen::Vector3d::UnitZ();
  double orientation = 1.0;   // +1: n_p = (n1 + s_w n2)/|…| as computed; −1: flipped by the rule above
  double sin1 = 0, sin2 = 0;  // sin∠(t_k, d) = |n_k|/|d|
  // How well the pair fixes its plane and how far apart across the lines its edges are:
  // min(sin1, sin2) · min(|n1|, |n2|) [m]. 0.06 for two opposite parallel edges 60 mm apart.
  double Conditioning() const;
};

// The plane of a pair. Returns the status; *plane is filled only for kOk.
PairStatus PlaneFromPair(const GraspPrimitive& p1, const GraspPrimitive& p2, const EgaParams& params, PairPlane* plane);
// The same on prepared input: t1, t2 must be unit (not checked), X, t finite.
PairStatus PlaneFromUnitPair(const Eigen::Vector3d& X1, const Eigen::Vector3d& t1, const Eigen::Vector3d& X2,
                             const Eigen::Vector3d& t2, const EgaParams& params, PairPlane* plane);

struct GraspHypothesis {
  Pose X_WE = Pose::Identity();  // TCP at grasp time: z = approach, y = closing line, x = a
  double opening = 0.0;          // δ: initial jaw width [m]
  int pair = -1;                 // index of the pair record in a HypothesisSet (−1 outside one)
  EgaType type = EgaType::kPinch;
  std::uint8_t variant = 0;  // 0: Π_i is the pair's first primitive, 1: its second
  bool close = true;         // false: an opening grasp (EGA2, EGA4)
  bool pinch = false;        // EGA1, EGA3: stopping wider than Δ_min is a failure (R_ft)
};

// The EGAs of a pair with a valid plane, in the order EGA1(i=1), EGA1(i=2), EGA2, EGA3(1→2),
// EGA3(2→1), EGA4(1→2), EGA4(2→1), EGA5. Writes up to kEgasPerPair entries to out and returns how
// many: an EGA1 whose edge is perpendicular to the plane (|perp_n t̂_i| < 1e-6) has no closing line
// and is left out. That never happens for a plane from PlaneFromPair, where |perp_n t̂_i| >= 1/√2
// (README.md), so a valid pair always gives 8; the guard is for planes made elsewhere. pair = -1.
//   EGA1(i): p = X_i,   z = −n_p, a = perp_n(t̂_i)/|…|, δ = pinch_opening,    close, pinch
//   EGA2:    p = P_p,   z = −n_p, a = z × d/|d|,       δ = inverted_opening, open
//   EGA3(i→j): p = X_i, z = (X_j − X_i)/|…|, a = z × n_p, δ = pinch_opening, close, pinch
//   EGA4(i→j): p = X_i − ε n_p, z, a as EGA3,          δ = below_opening,    open
//   EGA5:    p, z, a as EGA2,                          δ = wide_opening,     close
// and in each case TCP = p + (grasp_depth − tip_offset)·z, y = z × a.
int MakeEgas(const PairPlane& plane, const Eigen::Vector3d& X1, const Eigen::Vector3d& t1_unit,
             const Eigen::Vector3d& X2, const Eigen::Vector3d& t2_unit, const EgaParams& params, GraspHypothesis* out);
// Plane + EGAs of one pair; returns the number of hypotheses (0 unless *status == kOk).
int GenerateEgas(const GraspPrimitive& p1, const GraspPrimitive& p2, const EgaParams& params,
                 std::array<GraspHypothesis, kEgasPerPair>* out, PairStatus* status = nullptr);

// The executor's plan for a hypothesis (include grasp_execution.h to use it). The executor's
// too-wide test needs ExecutionParams::max_pinch_width = EgaParams::max_pinch_width (Δ_min).
GraspPlan ToGraspPlan(const GraspHypothesis& h);

}  // namespace tb
