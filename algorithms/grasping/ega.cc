#include "algorithms/grasping/ega.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "algorithms/grasping/grasp_execution.h"

namespace tb {
namespace {

using Eigen::Vector3d;

// Below this |perp_n t̂| an EGA1 has no closing line (t̂ ⊥ plane); a numerical guard only: whether the
// pair is coplanar is the co-planarity filter's business, not the EGA's.
constexpr double kMinInPlane = 1e-6;

void Require(bool ok, const char* field, const std::string& expected, double value) {
  if (ok) return;
  std::ostringstream s;
  s << "EgaParams." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(s.str());
}

// Writes a hypothesis: TCP at p + shift·z, rotation columns [x, y, z] (orthonormal, x = y × z).
// Plain stores into the matrix: this runs 8 times per pair.
inline void Set(GraspHypothesis* h, const Vector3d& p, double shift, const Vector3d& x, const Vector3d& y,
                const Vector3d& z, double opening, EgaType type, int variant, bool close, bool pinch) {
  double* m = h->X_WE.matrix().data();  // column-major 4 × 4
  m[0] = x.x(), m[1] = x.y(), m[2] = x.z(), m[3] = 0.0;
  m[4] = y.x(), m[5] = y.y(), m[6] = y.z(), m[7] = 0.0;
  m[8] = z.x(), m[9] = z.y(), m[10] = z.z(), m[11] = 0.0;
  m[12] = p.x() + shift * z.x(), m[13] = p.y() + shift * z.y(), m[14] = p.z() + shift * z.z(), m[15] = 1.0;
  h->opening = opening;
  h->pair = -1;
  h->type = type;
  h->variant = static_cast<std::uint8_t>(variant);
  h->close = close;
  h->pinch = pinch;
}

}  // namespace

void EgaParams::ValidateOrThrow() const {
  Require(viewpoint.allFinite(), "viewpoint", "finite coordinates", viewpoint.norm());
  Require(std::isfinite(tip_offset) && tip_offset >= 0, "tip_offset", "a finite length >= 0", tip_offset);
  Require(std::isfinite(grasp_depth) && grasp_depth >= 0, "grasp_depth", "a finite length >= 0", grasp_depth);
  Require(std::isfinite(epsilon) && epsilon >= 0, "epsilon", "a finite length >= 0", epsilon);
  Require(std::isfinite(pinch_opening) && pinch_opening >= 0, "pinch_opening", "a finite width >= 0", pinch_opening);
  Require(std::isfinite(inverted_opening) && inverted_opening >= 0, "inverted_opening", "a finite width >= 0",
          inverted_opening);
  Require(std::isfinite(below_opening) && below_opening >= 0, "below_opening", "a finite width >= 0", below_opening);
  Require(std::isfinite(wide_opening) && wide_opening >= 0, "wide_opening", "a finite width >= 0", wide_opening);
  Require(std::isfinite(max_pinch_width) && max_pinch_width > 0, "max_pinch_width", "a finite width > 0",
          max_pinch_width);
  Require(pinch_opening > max_pinch_width, "pinch_opening",
          "wider than max_pinch_width (a pinch must start open wider than it may stop)", pinch_opening);
  Require(std::isfinite(min_pair_distance) && min_pair_distance > 0, "min_pair_distance", "a finite length > 0",
          min_pair_distance);
  Require(std::isfinite(min_sine) && min_sine > 0 && min_sine < 1, "min_sine", "a sine in (0, 1)", min_sine);
  Require(std::isfinite(min_offset) && min_offset >= 0, "min_offset", "a finite length >= 0", min_offset);
}

double PairPlane::Conditioning() const { return std::min(sin1, sin2) * std::min(n1.norm(), n2.norm()); }

const char* ToString(NormalSign sign) { return sign == NormalSign::kAsComputed ? "as_computed" : "camera"; }

const char* ToString(EgaType type) {
  switch (type) {
    case EgaType::kPinch:
      return "EGA1";
    case EgaType::kInverted:
      return "EGA2";
    case EgaType::kEdgePinch:
      return "EGA3";
    case EgaType::kBelow:
      return "EGA4";
    case EgaType::kWide:
      return "EGA5";
  }
  return "EGA?";
}

const char* ToString(PairStatus status) {
  switch (status) {
    case PairStatus::kOk:
      return "ok";
    case PairStatus::kInvalidPrimitive:
      return "invalid primitive";
    case PairStatus::kCoincident:
      return "coincident";
    case PairStatus::kCollinear:
      return "collinear";
  }
  return "?";
}

PairStatus PlaneFromUnitPair(const Vector3d& X1, const Vector3d& t1, const Vector3d& X2, const Vector3d& t2,
                             const EgaParams& params, PairPlane* plane) {
  const Vector3d d = X2 - X1;
  const double dd = d.squaredNorm();
  if (!(dd >= params.min_pair_distance * params.min_pair_distance)) return PairStatus::kCoincident;
  const Vector3d n1 = t1.cross(d);
  const Vector3d n2 = t2.cross(d);
  // Squared norms against squared thresholds: no sqrt unless the pair is kept.
  const double s1 = n1.squaredNorm(), s2 = n2.squaredNorm();
  const double lim = std::max(params.min_sine * params.min_sine * dd, params.min_offset * params.min_offset);
  if (s1 < lim && s2 < lim) return PairStatus::kCollinear;
  const double s_w = n1.dot(n2) < 0 ? -1.0 : 1.0;
  // |n1 + s_w n2| >= max(|n1|, |n2|) >= max(min_sine |d|, min_offset) > 0: the division is safe.
  Vector3d n = n1 + s_w * n2;
  n /= n.norm();
  const Vector3d P = X1 + 0.5 * d;
  // Orient towards the cameras: the space between them and the edges they saw is free.
  const double towards = n.dot(params.viewpoint - P);
  double orientation = 1.0;
  if (params.normal_sign == NormalSign::kAsComputed) {
    // The paper's ∇(p) as printed: the sign the cross products give (pair order and signs of t).
  } else if (towards < 0) {
    orientation = -1.0;
  } else if (towards == 0) {
    const double up = n.z() != 0 ? n.z() : (n.x() != 0 ? n.x() : n.y());
    if (up < 0) orientation = -1.0;
  }
  const double inv_d = 1.0 / std::sqrt(dd);
  plane->d = d;
  plane->n1 = n1;
  plane->n2 = n2;
  plane->s_w = s_w;
  plane->P_p = P;
  plane->n_p = orientation * n;
  plane->orientation = orientation;
  plane->sin1 = std::sqrt(s1) * inv_d;
  plane->sin2 = std::sqrt(s2) * inv_d;
  return PairStatus::kOk;
}

PairStatus PlaneFromPair(const GraspPrimitive& p1, const GraspPrimitive& p2, const EgaParams& params,
                         PairPlane* plane) {
  const double l1 = p1.t.norm(), l2 = p2.t.norm();
  if (!p1.X.allFinite() || !p2.X.allFinite() || !(l1 > 1e-12) || !(l2 > 1e-12) || !std::isfinite(l1) ||
      !std::isfinite(l2)) {
    return PairStatus::kInvalidPrimitive;
  }
  return PlaneFromUnitPair(p1.X, p1.t / l1, p2.X, p2.t / l2, params, plane);
}

int MakeEgas(const PairPlane& plane, const Vector3d& X1, const Vector3d& t1, const Vector3d& X2, const Vector3d& t2,
             const EgaParams& params, GraspHypothesis* out) {
  // The frames in closed form, from n = n_p and d̂ (n ⊥ d̂, both unit), with a_d = d̂ × n:
  //   EGA1(i):        z = −n, x = a_i = perp_n(t̂_i)/|…|, y = z × a_i = a_i × n
  //   EGA2, EGA5:     z = −n, x = z × d̂ = a_d,         y = z × a_d = −d̂
  //   EGA3/4 (1→2):   z = d̂,  x = d̂ × n = a_d,         y = d̂ × a_d = −n
  //   EGA3/4 (2→1):   z = −d̂, x = −d̂ × n = −a_d,       y = (−d̂) × (−a_d) = −n
  const Vector3d& n = plane.n_p;
  const double shift = params.grasp_depth - params.tip_offset;
  const Vector3d dhat = plane.d / plane.d.norm();
  const Vector3d down = -n, a_d = dhat.cross(n), minus_a_d = -a_d, minus_d = -dhat;
  int k = 0;

  // EGA1 (i = 1, 2): pinch across the edge, in the plane. |perp_n t̂_i| >= 1/√2 for every valid
  // plane (README "Decisions"), so the guard below is a safety net only.
  for (int i = 0; i < 2; ++i) {
    const Vector3d& t = i == 0 ? t1 : t2;
    Vector3d a = t - t.dot(n) * n;
    const double la = a.norm();
    if (!(la >= kMinInPlane)) continue;
    a /= la;
    Set(&out[k++], i == 0 ? X1 : X2, shift, a, a.cross(n), down, params.pinch_opening, EgaType::kPinch, i, true, true);
  }
  // EGA2: inside the two edges, closing line along d; starts closed, opens.
  Set(&out[k++], plane.P_p, shift, a_d, minus_d, down, params.inverted_opening, EgaType::kInverted, 0, false, false);
  // EGA3 (1→2, 2→1): approach in the plane towards the other edge, close across the plane.
  Set(&out[k++], X1, shift, a_d, down, dhat, params.pinch_opening, EgaType::kEdgePinch, 0, true, true);
  Set(&out[k++], X2, shift, minus_a_d, down, minus_d, params.pinch_opening, EgaType::kEdgePinch, 1, true, true);
  // EGA4 (1→2, 2→1): as EGA3 but ε below the plane; starts closed, opens.
  Set(&out[k++], X1 - params.epsilon * n, shift, a_d, down, dhat, params.below_opening, EgaType::kBelow, 0, false,
      false);
  Set(&out[k++], X2 - params.epsilon * n, shift, minus_a_d, down, minus_d, params.below_opening, EgaType::kBelow, 1,
      false, false);
  // EGA5: as EGA2, fully open, closing on the two edges.
  Set(&out[k++], plane.P_p, shift, a_d, minus_d, down, params.wide_opening, EgaType::kWide, 0, true, false);
  return k;
}

GraspPlan ToGraspPlan(const GraspHypothesis& h) {
  GraspPlan plan;
  plan.X_WE = h.X_WE;
  plan.opening = h.opening;
  plan.close = h.close;
  plan.pinch = h.pinch;
  plan.side_contact = h.type == EgaType::kBelow;  // R_fc: EGA4 must touch with a finger's outer side
  return plan;
}

int GenerateEgas(const GraspPrimitive& p1, const GraspPrimitive& p2, const EgaParams& params,
                 std::array<GraspHypothesis, kEgasPerPair>* out, PairStatus* status) {
  PairPlane plane;
  const PairStatus s = PlaneFromPair(p1, p2, params, &plane);
  if (status != nullptr) *status = s;
  if (s != PairStatus::kOk) return 0;
  return MakeEgas(plane, p1.X, p1.t.normalized(), p2.X, p2.t.normalized(), params, out->data());
}

}  // namespace tb
