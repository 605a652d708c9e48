// The TRUE edges of a rendered view, for scoring 2D primitives (never an input to perception).
//
// Method. A true edge runs between two 4-neighbour pixels p, q of the rendered ground truth when any of:
//   body   their body ids differ (object vs table, object vs object, anything vs background);
//   depth  their geoms differ (MuJoCo's primitive geoms are convex, so one geom cannot occlude itself;
//          mesh geoms would need this relaxed) and their depths differ by more than depth_jump × the
//          nearer depth and by more than step_ratio × the differences to the next pixels beyond each
//          (a step, not a grazing slope: near a cylinder's silhouette the depth changes by ~1 cm per
//          pixel): occluding contours inside one body, e.g. a cup's rim over its inside, a handle
//          over the wall;
//   crease their surface normals differ by more than crease_deg (box edges, a cylinder's rim) and, if
//          given, their smooth-patch ids differ; normals and patches are analytic, from each pixel's
//          3D point and its geom's shape and pose (SurfaceNormals);
//   colour their geoms' effective colours differ by more than colour_step in some RGB channel (the
//          table top against the floor).
// Each such pair gives one boundary ("crack") point at the midpoint of the two pixel centres:
// (x + ½, y) between horizontal neighbours, (x, y + ½) between vertical ones, with a 3D point: the
// crack back-projected at the NEARER of the two depths (the occluding side), in the view's camera frame.
//
// Scoring a primitive at p (Nearest): the nearest crack point c0 within search_radius; the crack
// points within fit_radius of c0 are fitted with a line (PCA), refitted once on those within 0.75 px
// of the parallel through c0 (dropping the other edge at a junction and a parallel edge nearby); the distance is p's
// perpendicular distance to that line, the orientation the line's; the 3D direction is the principal axis of the 3D
// points of the inliers whose nearer side is the same geom as c0's (a polygonal cylinder's silhouette runs along one
// wall box's edge, then jumps to the next one's: a fit across the jump would tilt the direction). Own error of the
// method (tests/evaluation/test_edge_truth.cc, binary half-plane labels): the labels are sampled at pixel centres, so
// an edge is only known to lie between two centres. For oblique edges the fit averages the staircase out (distance
// error ≲ 0.1 px, orientation ≲ 2°); for edges within a few degrees of the axes it cannot: up to 0.5 px, 0.25 px on
// average. Near junctions the fit mixes two edges (larger orientation errors there).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace tb {

enum EdgeKind : uint8_t { kEdgeBody = 1, kEdgeDepth = 2, kEdgeCrease = 4, kEdgeColour = 8 };

struct EdgeTruthParams {
  double depth_jump = 0.01;    // relative depth step of an occluding edge (1% ≈ 8.5 mm at 0.85 m) ...
  double step_ratio = 2.5;     // ... that is also this many times the depth differences beside it
  double crease_deg = 20.0;    // normal change of a crease [deg]
  double colour_step = 0.1;    // effective-colour change of an appearance edge (RGB in [0, 1])
  double fit_radius = 3.0;     // [px] crack points within this of the nearest define the local line
  double search_radius = 6.0;  // [px] nothing nearer: the primitive has no true edge
};

struct EdgeTruthInput {
  cv::Mat depth;    // CV_32FC1 metres along the optical axis, +inf = nothing
  cv::Mat body;     // CV_32SC1, −1 = background
  cv::Mat geom;     // CV_32SC1, −1 = background
  cv::Mat normal;   // optional CV_32FC3 unit surface normals (camera frame), zero = unknown; empty = no creases
  cv::Mat surface;  // optional CV_32SC1 smooth-patch id (SurfaceNormals' surface_class): a crease needs two
                    // patches (near a curved silhouette the normal turns by > 20° within one pixel)
  std::vector<cv::Vec3f> geom_rgb;     // optional effective RGB per geom id; empty = no colour edges
  cv::Matx33d K = cv::Matx33d::eye();  // intrinsics of this view
  // Optional sub-pixel refinement of each crack (e.g. BoundaryRefiner::Refine, surface_truth.h): given
  // the pixel centres on the nearer and the other side, the boundary point between them and the
  // nearer surface's 3D point there (camera frame); false keeps the midpoint and pixel depth.
  std::function<bool(cv::Point2d near, cv::Point2d far, cv::Point2d* boundary, Eigen::Vector3d* X)> refine;
};

class EdgeTruth {
 public:
  // Throws std::invalid_argument if the images are missing, of the wrong type, or of different sizes.
  explicit EdgeTruth(const EdgeTruthInput& input, const EdgeTruthParams& params = {});

  struct Crack {
    cv::Point2f p;      // image position [px]
    Eigen::Vector3f X;  // camera frame [m] at the nearer depth (NaN if neither side has depth)
    uint8_t kind;       // EdgeKind bits
    bool refined;       // p and X come from EdgeTruthInput::refine
    int geom;           // geom id on the nearer side (−1: background)
  };
  struct Match {
    bool found = false;      // a crack point within search_radius
    double distance = 0;     // [px] perpendicular distance to the fitted local line (or to c0 if support < 3)
    bool has_theta = false;  // the fit had >= 3 points
    double theta = 0;        // local boundary tangent orientation [rad], [0, π)
    int support = 0;         // inliers of the fit
    uint8_t kinds = 0;       // EdgeKind bits of the inliers
    bool has_direction3d = false;
    Eigen::Vector3d direction3d = Eigen::Vector3d::UnitX();  // unit, camera frame, sign arbitrary
  };
  Match Nearest(cv::Point2d p) const;
  // The crack point nearest to p within `radius` px whose kind shares a bit with kind_mask; nullptr if none.
  const Crack* NearestCrack(cv::Point2d p, double radius, uint8_t kind_mask = 0xff) const;

  const std::vector<Crack>& cracks() const { return cracks_; }
  cv::Size size() const { return size_; }
  const EdgeTruthParams& params() const { return params_; }
  double refined_fraction() const;  // of the cracks
  // CV_8UC1: the OR of the kinds of the cracks in each pixel cell (for pictures).
  cv::Mat KindImage() const;

 private:
  EdgeTruthParams params_;
  cv::Size size_;
  std::vector<Crack> cracks_;    // sorted by cell
  std::vector<int> cell_start_;  // cracks of cell (x, y) are [cell_start_[y*W+x], cell_start_[y*W+x+1])
};

// The method's own error on ideal data: binary half-plane label images (64×64, depth 1 m) for
// `angles` edge orientations in [0°, 180°) × `offsets` sub-pixel offsets; for points ON the true line
// (at −6, 0, +6 px along it from the centre), |distance| and the orientation error of Nearest().
// exact_boundaries: each crack is refined to where the true line crosses its segment (what
// BoundaryRefiner does with the model's geometry), so only the line fit's own error remains.
struct EdgeTruthSelfError {
  int samples = 0;
  double median_px = 0, p90_px = 0, max_px = 0;     // distance error
  double median_deg = 0, p90_deg = 0, max_deg = 0;  // orientation error
};
EdgeTruthSelfError MeasureEdgeTruthError(const EdgeTruthParams& params = {}, int angles = 36, int offsets = 5,
                                         bool exact_boundaries = false);

}  // namespace tb
