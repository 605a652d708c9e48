// Depth and normal of monos from their bounding edges: the voting model, with the area-based quadric
// correction (docs/surfaces.md gives the model, every parameter value and why).
//
//   1. bounding edges: from the mono, N_d directions, R_min..R_max in N_s steps; the first edge primitive
//      within Ω of a step is kept (optionally with its whole contour group);
//   2. admissible pairs (i, k): the side of each edge that faces the mono is co-colour with the mono and
//      with the other's facing side, the 3D edges are coplanar (dihedral angle < max_coplanarity_angle),
//      and they are not linearly dependent in 2D;
//   3. one vote per pair: the mono's viewing ray ∩ the pair's plane, normal = the plane's normal, with
//      reliability r = exp(−d̄/σ)·(mean confidence of the pair), d̄ = mean image distance mono–edges;
//   4. the votes of a mono lie on its ray: a depth histogram; the bin with most votes wins;
//   5. areas by region growing over the mono grid (co-colour neighbours, no edge between them), split
//      into surfaces where neighbouring predictions are not coplanar; a quadric
//      S: ax²+by²+cz²+dxy+eyz+fxz+gx+hy+iz = 1 is fitted to every surface with ≥ 9 predictions, and each
//      of its monos becomes X = ray ∩ S (root nearest its vote), n = ∇S/|∇S|.
//
// Frame: everything 3D in one camera frame (the front end's left camera frame C1, metres); `camera` is
// the 3×4 projection from that frame to the mono's image. Normals are oriented towards the camera.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "algorithms/surfaces/monos.h"

namespace tb::surfaces {

// One edge primitive as the voting model needs it: its 2D appearance in the mono's image and its 3D
// line element. Sides as in algorithms/perception/primitive2d.h: c_left on −n, c_right on +n,
// n = (−sin θ, cos θ).
struct VotingEdge {
  cv::Point2d x;                                 // px
  double theta = 0;                              // rad, tangent orientation
  cv::Vec3d c_left, c_right;                     // RGB [0, 1]
  Eigen::Vector3d X = Eigen::Vector3d::Zero();   // m, camera frame
  Eigen::Vector3d t = Eigen::Vector3d::UnitX();  // line direction (any sign)
  int group = -1;                                // contour group, −1 none
  double confidence = 1.0;                       // [0, 1]
  // False for a 2D edge without a trusted 3D reconstruction: it still bounds monos (stops the search,
  // splits areas) but casts no vote.
  bool has_3d = true;
};

struct VotingParams {
  // Bounding-edge search.
  int n_directions = 16;
  double r_min = 3.0;      // px
  double r_max = 100.0;    // px (the statistics paper's 100 px pair neighbourhood)
  int n_steps = 49;        // → 2 px steps from 3 to 99 px
  double omega = 2.5;      // px, neighbourhood of a step
  bool add_group = false;  // add the hit edge's whole group
  // Pairs.
  double min_cocolority = 0.9;                        // coc = 1 − |Δrgb|/√3
  double max_coplanarity_angle = 0.3490658503988659;  // rad, 20° (the statistics paper's Tp)
  double linear_dependence = 0.9396926207859084;      // t_h = cos 20°
  double min_pair_distance = 0.005;                   // m, 3D centres closer than this span no plane
  double max_ray_plane_sine = 0.05;                   // reject planes the ray meets at < ~3°
  // Votes.
  double reliability_sigma = 50.0;  // px
  int histogram_bins = 20;
  double min_bin_width = 0.005;  // m
  double max_depth = 10.0;       // m, votes beyond (or behind the camera) are dropped
  // Areas and the quadric correction.
  double max_normal_angle = 0.3490658503988659;  // rad, Tp = 20°: neighbours' predictions coplanar
  double max_distance_ratio = 0.5;               // Td: d(plane_a, X_b)/|X_a − X_b| below this
  int min_support = 9;                           // predictions per surface (9 quadric coefficients)
  double plane_tolerance = 0.002;                // m, RMS: a plane explains the surface, quadric terms 0
  void ValidateOrThrow() const;                  // throws std::invalid_argument naming "VotingParams.<field>"
};

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir = Eigen::Vector3d::UnitZ();  // unit
};
// The viewing ray of pixel x through the 3×4 projection P = [M | p]: centre −M⁻¹p, direction M⁻¹x̃.
Ray BackProject(const Eigen::Matrix<double, 3, 4>& P, cv::Point2d x);

// Bucketed edge positions for the searches (cell size ≈ Ω), with a pixel mask of where an edge lies
// within `cell` px (conservatively dilated), so that the many empty search steps cost one lookup.
class EdgeIndex {
 public:
  EdgeIndex(const std::vector<VotingEdge>& edges, double cell);
  // Index of the nearest edge within `radius` of p, −1 if none.
  int Nearest(cv::Point2d p, double radius) const;
  // True if an edge lies within `radius` of the segment a–b.
  bool SegmentHits(cv::Point2d a, cv::Point2d b, double radius) const;
  // A lower bound [px] of the distance from p to every edge (0 if unknown): from a distance transform of
  // the rounded edge pixels, less 1.42 px for the two roundings. Lets a search skip empty space.
  double ClearanceLowerBound(cv::Point2d p) const;

 private:
  const std::vector<VotingEdge>* edges_;
  double cell_;
  int w_ = 0, h_ = 0;
  double x0_ = 0, y0_ = 0;
  std::vector<std::vector<int>> buckets_;
  cv::Mat near_;  // CV_8U over the edges' bounding box (+ margin): 1 where an edge may be within cell_ px
  cv::Mat dist_;  // CV_32F, same grid: Euclidean distance to the nearest rounded edge pixel
  int mx0_ = 0, my0_ = 0;
};

// Step 1. Bounding edges of a mono at x (sorted, unique indices into edges).
std::vector<int> FindBoundingEdges(cv::Point2d x, const std::vector<VotingEdge>& edges, const EdgeIndex& index,
                                   const VotingParams& params);

// The colour of edge e on the side facing point p (c_right if p is on +n, else c_left).
cv::Vec3d FacingColour(const VotingEdge& e, cv::Point2d p);

struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  // unit
  Eigen::Vector3d X = Eigen::Vector3d::Zero();   // a point on it
};
// The plane of two coplanar line elements: n = mean of the sign-aligned unit normals of (t_i, v) and
// (t_k, v), v = X_i − X_k; through the midpoint. False if both normals are degenerate.
bool PairPlane(const VotingEdge& a, const VotingEdge& b, Plane* plane);

struct Vote {
  double depth = 0;  // m, along the ray from its origin
  Eigen::Vector3d X = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::UnitZ();
  double reliability = 0;
  int edge_a = -1, edge_b = -1;
};
// Steps 2–3: every admissible pair of `bounding` casts one vote.
std::vector<Vote> CastVotes(const Mono2D& mono, const Ray& ray, const std::vector<VotingEdge>& edges,
                            const std::vector<int>& bounding, const VotingParams& params);

struct Combined {
  bool valid = false;
  double depth = 0;
  Eigen::Vector3d X = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::UnitZ();
  int votes_in_bin = 0;
  double reliability = 0;  // mean reliability of the winning bin
};
// Step 4, the adopted method: fixed-count histogram over depth (bin width ≥ min_bin_width), the most
// crowded bin wins (ties: larger reliability sum); X, n = reliability-weighted means within the bin.
Combined CombineHistogram(const std::vector<Vote>& votes, const Ray& ray, const VotingParams& params);
// The weighted average of all votes (fast, outlier-prone), for comparison.
Combined CombineWeightedMean(const std::vector<Vote>& votes, const Ray& ray);

// S(X) = XᵀAX + bᵀX − 1 with coefficients (a, b, c, d, e, f, g, h, i) of the printed form.
struct Quadric {
  std::array<double, 9> k{};                     // a b c d e f g h i
  bool planar = false;                           // a..f are 0 (the plane model was selected)
  double rms = 0;                                // m, RMS point-to-surface distance (first order) of the fit
  double Value(const Eigen::Vector3d& X) const;  // S(X) (0 on the surface)
  Eigen::Vector3d Gradient(const Eigen::Vector3d& X) const;
  // Ray ∩ S: the positive root nearest `hint` (depth along the ray); false if none.
  bool Intersect(const Ray& ray, double hint, double* depth) const;
};
// Least squares over ≥ 9 points; the plane g x + h y + i z = 1 is selected when its RMS distance is at
// most plane_tolerance (for planar data the 9-coefficient system is rank-deficient). Throws
// std::invalid_argument with fewer than 3 points (plane) or than 9 (when the plane does not fit).
Quadric FitQuadric(const std::vector<Eigen::Vector3d>& points, double plane_tolerance);

struct Mono3D {
  Mono2D mono;
  bool predicted = false;                                                               // at least one vote
  Eigen::Vector3d X = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::UnitZ();            // final (corrected if so)
  Eigen::Vector3d X_vote = Eigen::Vector3d::Zero(), n_vote = Eigen::Vector3d::UnitZ();  // histogram
  int n_votes = 0;
  double reliability = 0;
  int area = -1;           // colour area
  int surface = -1;        // predicted surface id (index into SurfacePrediction::surfaces), −1 none
  bool corrected = false;  // X, n from the surface's quadric
};

struct PredictedSurface {
  int id = -1, area = -1;
  std::vector<int> members;  // indices into SurfacePrediction::monos
  Quadric quadric;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  cv::Vec3d colour;  // mean mono colour
};

struct SurfaceTiming {
  double monos_ms = 0, votes_ms = 0, areas_ms = 0, fit_ms = 0, total_ms = 0;
};

struct SurfacePrediction {
  std::vector<Mono3D> monos;  // one per 2D mono of the grid, same order
  std::vector<PredictedSurface> surfaces;
  MonoGrid grid;
  SurfaceTiming timing;
};

// Steps 1–5 for the monos of `grid`. camera: projection of the frame of edges[].X to the image.
SurfacePrediction PredictSurfaces(const MonoGrid& grid, const std::vector<VotingEdge>& edges,
                                  const Eigen::Matrix<double, 3, 4>& camera, const VotingParams& params = {});

}  // namespace tb::surfaces
