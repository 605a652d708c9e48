// Ground-truth geometry of a rendered view, for scoring (never an input to perception): analytic
// surface normals, effective geom colours, the distance of a 3D point to the rendered surface, and
// the true disparity at a primitive.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace tb {

// Per-pixel unit surface normal in the camera frame (CV_32FC3; zero where unknown: background, mesh
// or height-field geoms). The 3D point of pixel (u, v) is z·K⁻¹(u, v, 1) (z = depth); the normal is
// that of the pixel's geom at the point: box → the face whose slab the point is closest to leaving,
// sphere/ellipsoid → the gradient, capsule → from the axis, cylinder → side or cap (whichever the
// point is relatively nearer), plane → its z axis. X_WC is the camera optical frame in the world.
// surface_class (optional, CV_32SC1): the pixel's smooth surface patch, 8·geom + face (box: 2·axis +
// positive side; cylinder: 0 side, 1 top, 2 bottom; others 0); −1 where unknown.
cv::Mat SurfaceNormals(const mjModel* m, const mjData* d, const cv::Mat& depth, const cv::Mat& geom,
                       const cv::Matx33d& K, const Eigen::Isometry3d& X_WC, cv::Mat* surface_class = nullptr);

// The colour MuJoCo draws each geom with (no lighting): the material's rgba if the geom has a material
// and its own rgba is the default (0.5, 0.5, 0.5, 1), else the geom's rgba. RGB in [0, 1].
std::vector<cv::Vec3f> EffectiveGeomColours(const mjModel* m);

// Distance [m] from X (camera frame) to the rendered surface seen in the window of half-size
// `radius` px around `pixel`: the pixels' 3D points are joined into two triangles per 2×2 cell
// whose depths agree within max_jump × the nearest (a smooth piece of surface; planes exactly),
// and the distance is the minimum over those triangles and over every finite pixel point (so both
// sides of a depth edge count). NaN if the window holds no finite depth.
double DistanceToRenderedSurface(const cv::Mat& depth, const cv::Matx33d& K, cv::Point2d pixel,
                                 const Eigen::Vector3d& X, int radius = 3, double max_jump = 0.01);

// Sub-pixel boundaries by ray casting the model (mj_ray over the geom groups the renderer shows, so
// the bottle's hidden collision geoms are ignored). A pixel's "surface class" is its geom and, for a
// box, the face (as in SurfaceNormals) or, for a cylinder, cap or side; background is −1. Every true
// edge of edge_truth.h separates two classes: MuJoCo's geoms are convex, so a depth step or a body
// change is a geom change, a crease is a face change, a colour change a geom change. Refine()
// bisects the segment between the two pixel centres (14 rays: 1/4096 px) for where the nearer side's
// class ends, and returns that point and the 3D point of the nearer side's surface there (at an
// occluding contour: the contour generator itself, which pixel-centre depths only approximate —
// near a cylinder's silhouette the depth changes by ~1 cm within a pixel).
// The renderer draws curved geoms tessellated, the ray caster intersects them exactly: where the
// two disagree at a pixel centre (within ≈ 0.2 px of a curved silhouette) Refine() returns false.
class BoundaryRefiner {
 public:
  // K: intrinsics of the view; X_WC: its optical frame in the world. m, d must outlive the refiner.
  BoundaryRefiner(const mjModel* m, const mjData* d, const cv::Matx33d& K, const Eigen::Isometry3d& X_WC);
  bool Refine(cv::Point2d near, cv::Point2d far, cv::Point2d* boundary, Eigen::Vector3d* X_C) const;
  // The surface class seen at image point p (and the hit point, camera frame).
  int Class(cv::Point2d p, Eigen::Vector3d* X_C = nullptr) const;

 private:
  const mjModel* m_;
  const mjData* d_;
  cv::Matx33d Kinv_;
  Eigen::Isometry3d X_WC_;
  std::array<mjtByte, mjNGROUP> groups_;
};

// Closest distance from point p to triangle (a, b, c).
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

}  // namespace tb
