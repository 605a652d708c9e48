// Pairwise relations between edge primitives (docs/primitives_stereo.md §Relations), each in a
// normalised form in [0, 1] where 1 means "the relation holds perfectly". Plain types only (Eigen for
// 3D, OpenCV points for 2D), so that any module can use them; no function here returns NaN, whatever
// the input (zero vectors, coincident points, parallel lines are all defined below).
//
// Conventions: 3D positions M in any common frame and unit (the left camera frame in metres for the
// stereo front end); 3D orientations t are line directions whose sign is irrelevant and whose norm
// need not be 1. 2D primitives: image position in px, tangent angle θ (the sign-free orientation of
// the edge), normal n = (−sin θ, cos θ), colours RGB in [0, 1] with "left" on the −n side and
// "right" on the +n side (algorithms/perception/primitive2d.h).
// Thresholds for the boolean tests are not in the papers; the defaults are ours and are listed in
// docs/primitives_stereo.md §Relations and algorithms/perception/README.md ("Decisions").
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace tb {

// ---------------------------------------------------------------------------------------------
// Co-planarity (3D). The printed cop = 1 − |proj_{t_j×v}(t_i×v)| is unnormalised and inverted
// ([A] §V, [B] §3.3.2). We use the dihedral angle δ ∈ [0, π/2] between the planes (t_i, v) and (t_j, v),
// v = M_i − M_j, which both contain the line joining the centres, and
//     cop = 1 − (2/π)·δ,   δ = atan2(|v|·|det[t_i, t_j, v]|, |(t_i×v)·(t_j×v)|).
// 1: the two line elements lie in one plane; 0: the planes are perpendicular. Monotone in δ, and
// independent of |v|, |t_i|, |t_j|. Degenerate inputs are geometrically coplanar and give 1: parallel
// lines, coincident centres (v = 0), a line through the other centre (t ∥ v), a zero orientation.
// Use DefinesUniquePlane() to reject pairs that are coplanar only trivially.
double Coplanarity(const Eigen::Vector3d& Mi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Mj,
                   const Eigen::Vector3d& tj);
// The dihedral angle δ above [rad, 0..π/2].
double CoplanarityAngle(const Eigen::Vector3d& Mi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Mj,
                        const Eigen::Vector3d& tj);
// True if the pair spans a unique plane: centres at least min_distance apart, and neither
// orientation within min_angle [rad] of the joining line v (the 3D form of paper [D]'s ¬lin()).
// Parallel non-collinear lines do span a unique plane.
bool DefinesUniquePlane(const Eigen::Vector3d& Mi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Mj,
                        const Eigen::Vector3d& tj, double min_angle = 0.1745, double min_distance = 1e-9);

// ---------------------------------------------------------------------------------------------
// Parallelism (3D or 2D directions). Printed test 1 − (2/π)acos|t_i·t_j| < τ accepts perpendicular
// pairs ([W], [R] §3.3); we use par = 1 − (2/π)·acos(|t̂_i·t̂_j|) ∈ [0, 1] (1 = parallel) and the test
// IsParallel ⇔ (2/π)·acos(|t̂_i·t̂_j|) < tau, tau in the same normalised units (10° → 1/9).
// A zero vector has no direction: par = 0, not parallel.
double Parallelism(const Eigen::Vector3d& ti, const Eigen::Vector3d& tj);
bool IsParallel(const Eigen::Vector3d& ti, const Eigen::Vector3d& tj, double tau = 1.0 / 9.0);

// ---------------------------------------------------------------------------------------------
// 2D good-continuation terms (docs/primitives_stereo.md §Grouping). α_i is the signed angle from the tangent
// t_i to v_ij = m_j − m_i, reduced modulo π to (−π/2, π/2] (orientations have no sign); likewise α_j
// from t_j to v_ij. For coincident centres (v = 0) we take α_i = 0 and α_j = the signed orientation
// difference θ_j − θ_i reduced to (−π/2, π/2].
struct ContinuationAngles {
  double alpha_i = 0, alpha_j = 0;
};
ContinuationAngles ComputeContinuationAngles(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j);
// Collinearity c_co = 1 − |sin((|α_i| + |α_j|)/2)| ∈ [0, 1].
double Collinearity2D(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j);
// Co-circularity c_ci = 1 − |sin((α_i + α_j)/2)| ∈ [0, 1] (1 for two tangents of one circle).
double CoCircularity2D(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j);
// Proximity c_p = 1 − exp(−max(1 − d/ρ_τ, 0)) ∈ [0, 1 − 1/e] as printed ([B] §3.1.1);
// 0 beyond ρ_τ. rho_tau <= 0 gives 0.
double Proximity(double distance, double rho_tau);
// 3D collinearity through both projections ([B] §3.1.2, eq. 10): c = c_left · c_right, with the
// Collinearity2D values of the pair's left-image and right-image projections.
inline double Collinearity3D(double collinearity_left, double collinearity_right) {
  return collinearity_left * collinearity_right;
}
// Linear dependence in 2D ([D] §3.2, eq. 7): |t̂_i·v̂| > t_h and |t̂_j·v̂| > t_h, i.e. both
// primitives point along the joining line. Coincident centres count as dependent. Default t_h = cos 20°.
bool LinearlyDependent2D(cv::Point2d mi, double theta_i, cv::Point2d mj, double theta_j, double t_h = 0.9397);

// ---------------------------------------------------------------------------------------------
// Co-colority (docs/primitives_stereo.md §Relations): coc = 1 − |c_i − c_j| / √3 ∈ [0, 1] for RGB in [0, 1]
// (Euclidean RGB distance normalised by its maximum; inputs outside [0, 1] are clamped first).
double CoColority(const cv::Vec3d& ci, const cv::Vec3d& cj);

struct ColouredEdge2D {
  cv::Point2d pos;        // px
  double theta = 0;       // tangent orientation [rad]
  cv::Vec3d left, right;  // RGB [0, 1] on the −n and +n sides
};
// Which side of edge a faces edge b: +1 right (+n), −1 left (−n), 0 undecided (b lies within
// `min_sine` of a's own line, |v̂·n_a| < min_sine, or the centres coincide).
int FacingSide(const ColouredEdge2D& a, const ColouredEdge2D& b, double min_sine = 0.1);
// 2D co-colority of the facing sides: coc(colour of a facing b, colour of b facing a). If either
// side is undecided (the two edges are roughly collinear, so no sides face each other) we compare
// like sides instead (left with left, right with right, after undoing the 0/π orientation seam) and
// average the two values.
double CoColority2D(const ColouredEdge2D& a, const ColouredEdge2D& b, double min_sine = 0.1);
// 3D co-colority via both projections: holds iff it holds in both images, so we take the minimum
// of the two 2D values.
inline double CoColority3D(double cocolority_left, double cocolority_right) {
  return cocolority_left < cocolority_right ? cocolority_left : cocolority_right;
}

// ---------------------------------------------------------------------------------------------
// Contour level ([R] §4; docs/primitives_stereo.md §Relations).
struct LinePrimitive3D {
  Eigen::Vector3d M;  // position
  Eigen::Vector3d t;  // direction (any sign, any norm > 0)
};
// Symbolic contour C = (x, u, v, p): centre of mass and the principal axes of the member positions,
// each axis scaled by sqrt(eigenvalue), in descending order (u longest; p measures non-planarity).
// Empty input gives zeros.
struct ContourShape {
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(),
                  p = Eigen::Vector3d::Zero();
};
ContourShape DescribeContour(const std::vector<LinePrimitive3D>& members);
// Parallel contours ([R] §4.2): for every a in A with its nearest b in B, the local test
// IsParallel(a, b, tau_par) and the global test |d(a, b) − d(A, B)| < tau_e must hold, d(A, B) the
// minimum distance between the contours. Checked from A to B and from B to A ([R] does not say; symmetric
// here). Empty contours are not parallel.
bool ContoursParallel(const std::vector<LinePrimitive3D>& a, const std::vector<LinePrimitive3D>& b, double tau_par,
                      double tau_e);
// Contour coplanarity ([R] §4.3, with "≥ r" as the text intends): the fraction of members of A
// coplanar (Coplanarity ≥ cop_min) with at least ratio r of B is ≥ r, the same from B to A, and the
// contours come closer than tau_e. Empty contours are not coplanar.
bool ContoursCoplanar(const std::vector<LinePrimitive3D>& a, const std::vector<LinePrimitive3D>& b, double cop_min,
                      double tau_e, double r = 0.8);

}  // namespace tb
