// Geometric ground truth helpers (evaluation/surface_truth.h) against closed forms; the analytic
// normals against a depth image ray-cast with mj_ray (no GL).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>

#include "../sim/sim_test_util.h"
#include "evaluation/edge_truth.h"
#include "evaluation/surface_truth.h"
#include "sim/world.h"

TEST_CASE("point-triangle distance: face, edge and vertex regions", "[evaluation]") {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  CHECK(tb::PointTriangleDistance({0.2, 0.2, 0.5}, a, b, c) == Approx(0.5));         // above the face
  CHECK(tb::PointTriangleDistance({0.5, -0.3, 0.4}, a, b, c) == Approx(0.5));        // beyond edge ab: √(0.3²+0.4²)
  CHECK(tb::PointTriangleDistance({-1, -1, 0}, a, b, c) == Approx(std::sqrt(2.0)));  // nearest vertex a
  CHECK(tb::PointTriangleDistance({1, 1, 0}, a, b, c) == Approx(std::sqrt(0.5)));    // beyond the hypotenuse
}

TEST_CASE("distance to the rendered surface: a fronto-parallel plane", "[evaluation]") {
  const cv::Matx33d K(500, 0, 20, 0, 500, 15, 0, 0, 1);
  cv::Mat depth(31, 41, CV_32FC1, cv::Scalar(1.0f));
  // A point 1 cm behind the plane on the ray through pixel (20, 15) (the principal point): 10 mm.
  CHECK(tb::DistanceToRenderedSurface(depth, K, {20, 15}, {0, 0, 1.01}) == Approx(0.01).margin(1e-7));
  // Off the pixel grid's points but on the plane: the triangles give 0 (the points alone would not).
  CHECK(tb::DistanceToRenderedSurface(depth, K, {20, 15}, {0.0007, 0.0003, 1.0}) == Approx(0.0).margin(1e-7));
  // A depth edge inside the window: the nearer side counts, so a point on the far side is 0 off.
  for (int y = 0; y < 31; ++y)
    for (int x = 21; x < 41; ++x) depth.at<float>(y, x) = 1.2f;
  const Eigen::Vector3d far_point = 1.2 * Eigen::Vector3d((22 - 20) / 500.0, 0, 1);
  CHECK(tb::DistanceToRenderedSurface(depth, K, {21, 15}, far_point) == Approx(0.0).margin(1e-6));
  // Nothing in the window: NaN.
  cv::Mat none(31, 41, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  CHECK(std::isnan(tb::DistanceToRenderedSurface(none, K, {20, 15}, {0, 0, 1})));
}

namespace {

// A small scene (floor, a yawed box, a ball, a can) ray-cast with mj_ray from an oblique camera: the
// depth, geom and body images a renderer would give, without GL.
struct RayCastView {
  std::unique_ptr<tb::SimWorld> world;
  int W = 120, H = 90;
  cv::Matx33d K;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  cv::Mat depth, geom, body;
};

RayCastView MakeView(const std::string& path) {
  RayCastView v;
  v.world = tb::SimWorld::Load(path);
  v.world->Forward();
  const mjModel* m = v.world->model();
  const mjData* d = v.world->data();
  v.K = cv::Matx33d(150, 0, (v.W - 1) / 2.0, 0, 150, (v.H - 1) / 2.0, 0, 0, 1);
  // 0.6 m in front of and 0.5 m above the origin, looking at it (OpenCV optical frame).
  const Eigen::Vector3d eye(0, -0.6, 0.5);
  const Eigen::Vector3d z = (Eigen::Vector3d(0, 0.05, 0.03) - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized(), y = z.cross(x);
  v.X_WC.linear() << x, y, z;
  v.X_WC.translation() = eye;
  v.depth = cv::Mat(v.H, v.W, CV_32FC1);
  v.geom = cv::Mat(v.H, v.W, CV_32SC1);
  v.body = cv::Mat(v.H, v.W, CV_32SC1);
  for (int r = 0; r < v.H; ++r) {
    for (int c = 0; c < v.W; ++c) {
      const Eigen::Vector3d ray_C((c - v.K(0, 2)) / v.K(0, 0), (r - v.K(1, 2)) / v.K(1, 1), 1.0);
      const Eigen::Vector3d ray_W = v.X_WC.linear() * ray_C;  // z component 1 in the camera: t = depth
      int g = -1;
      const double t = mj_ray(m, d, eye.data(), ray_W.data(), nullptr, 1, -1, &g);
      v.geom.at<int>(r, c) = g;
      v.body.at<int>(r, c) = g >= 0 ? m->geom_bodyid[g] : -1;
      v.depth.at<float>(r, c) = t > 0 ? static_cast<float>(t) : std::numeric_limits<float>::infinity();
    }
  }
  return v;
}

const char* kSceneXml = R"(<mujoco>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="box"><geom name="box" type="box" pos="-0.1 0 0.05" size="0.05 0.04 0.05" euler="0 0 0.3"/></body>
    <body name="ball"><geom name="ball" type="sphere" pos="0.1 0 0.05" size="0.05"/></body>
    <body name="can"><geom name="can" type="cylinder" pos="0 0.15 0.04" size="0.04 0.04"/></body>
  </worldbody>
</mujoco>)";

}  // namespace

TEST_CASE("analytic normals: each points out of the face the ray-cast point lies on", "[evaluation]") {
  const tb::testing::TempMjcf xml(kSceneXml);
  const RayCastView view = MakeView(xml.path());
  const mjModel* m = view.world->model();
  const mjData* d = view.world->data();
  const int W = view.W, H = view.H;
  const cv::Matx33d& K = view.K;
  const Eigen::Isometry3d& X_WC = view.X_WC;
  const Eigen::Vector3d eye = X_WC.translation();
  const cv::Mat& depth = view.depth;
  const cv::Mat& geom = view.geom;
  const cv::Mat n = tb::SurfaceNormals(m, d, depth, geom, K, X_WC);
  int checked[4] = {0, 0, 0, 0}, sides = 0, cap = 0, box_faces = 0;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const int g = geom.at<int>(v, u);
      const float zc = depth.at<float>(v, u);
      if (g < 0 || !std::isfinite(zc)) continue;
      const cv::Vec3f& nc = n.at<cv::Vec3f>(v, u);
      const Eigen::Vector3d n_W = X_WC.linear() * Eigen::Vector3d(nc[0], nc[1], nc[2]);
      const Eigen::Vector3d P_W =
          X_WC * Eigen::Vector3d(zc * (u - K(0, 2)) / K(0, 0), zc * (v - K(1, 2)) / K(1, 1), zc);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->geom_xmat +
                                                                             9 * static_cast<std::ptrdiff_t>(g));
      const Eigen::Vector3d c(d->geom_xpos[3 * static_cast<std::ptrdiff_t>(g)],
                              d->geom_xpos[3 * static_cast<std::ptrdiff_t>(g) + 1],
                              d->geom_xpos[3 * static_cast<std::ptrdiff_t>(g) + 2]);
      const Eigen::Vector3d p = R.transpose() * (P_W - c), nl = R.transpose() * n_W;
      const double* s = m->geom_size + 3 * static_cast<std::ptrdiff_t>(g);
      REQUIRE(n_W.norm() == Approx(1.0).margin(1e-5));
      CHECK(n_W.dot((eye - P_W).normalized()) > -1e-4);  // every visible surface faces the camera
      switch (m->geom_type[g]) {
        case mjGEOM_PLANE:
          CHECK(n_W.z() == Approx(1.0).margin(1e-6));
          ++checked[0];
          break;
        case mjGEOM_BOX: {
          // The normal is ±e_k of the box, and the point lies on that face: |p_k| = size_k.
          int k = 0;
          for (int i = 1; i < 3; ++i)
            if (std::abs(nl[i]) > std::abs(nl[k])) k = i;
          CHECK(std::abs(nl[k]) == Approx(1.0).margin(1e-6));
          CHECK(std::abs(p[k]) == Approx(s[k]).margin(2e-4));
          box_faces |= 1 << (2 * k + (nl[k] > 0));
          ++checked[1];
          break;
        }
        case mjGEOM_SPHERE:
          CHECK((n_W - (P_W - c).normalized()).norm() < 1e-4);
          ++checked[2];
          break;
        case mjGEOM_CYLINDER:
          if (std::abs(nl.z()) > 0.5) {
            CHECK(std::abs(p.z()) == Approx(s[1]).margin(2e-4));  // on the cap
            ++cap;
          } else {
            CHECK(std::hypot(p.x(), p.y()) == Approx(s[0]).margin(2e-4));  // on the side, radial normal
            CHECK(std::abs(nl.z()) < 1e-6);
            ++sides;
          }
          ++checked[3];
          break;
        default:
          break;
      }
    }
  }
  CHECK(checked[0] > 1000);
  CHECK(checked[1] > 50);
  CHECK(checked[2] > 50);
  CHECK(cap > 10);
  CHECK(sides > 10);
  // The view shows three faces of the box (top and two sides).
  int faces = 0;
  for (int b = 0; b < 6; ++b) faces += (box_faces >> b) & 1;
  CHECK(faces == 3);
}

TEST_CASE("boundary refinement: refined cracks lie on the analytic silhouettes and creases", "[evaluation]") {
  const tb::testing::TempMjcf xml(kSceneXml);
  const RayCastView view = MakeView(xml.path());
  const mjModel* m = view.world->model();
  const mjData* d = view.world->data();
  const tb::BoundaryRefiner refiner(m, d, view.K, view.X_WC);
  tb::EdgeTruthInput in;
  in.depth = view.depth;
  in.geom = view.geom;
  in.body = view.body;
  in.K = view.K;
  in.normal = tb::SurfaceNormals(m, d, view.depth, view.geom, view.K, view.X_WC, &in.surface);
  in.refine = [&](cv::Point2d a, cv::Point2d b, cv::Point2d* q, Eigen::Vector3d* X) {
    return refiner.Refine(a, b, q, X);
  };
  const tb::EdgeTruth truth(in);
  // The labels are the ray caster's own, so every crack refines.
  CHECK(truth.refined_fraction() == Approx(1.0));
  const int ball = mj_name2id(m, mjOBJ_GEOM, "ball"), box = mj_name2id(m, mjOBJ_GEOM, "box");
  const Eigen::Vector3d c_ball(d->geom_xpos[3 * static_cast<std::ptrdiff_t>(ball)],
                               d->geom_xpos[3 * static_cast<std::ptrdiff_t>(ball) + 1],
                               d->geom_xpos[3 * static_cast<std::ptrdiff_t>(ball) + 2]);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_box(d->geom_xmat +
                                                                             9 * static_cast<std::ptrdiff_t>(box));
  const Eigen::Vector3d c_box(d->geom_xpos[3 * static_cast<std::ptrdiff_t>(box)],
                              d->geom_xpos[3 * static_cast<std::ptrdiff_t>(box) + 1],
                              d->geom_xpos[3 * static_cast<std::ptrdiff_t>(box) + 2]);
  const double* s_box = m->geom_size + 3 * static_cast<std::ptrdiff_t>(box);
  int silhouettes = 0, box_edges = 0;
  for (const tb::EdgeTruth::Crack& c : truth.cracks()) {
    const Eigen::Vector3d X_W = view.X_WC * c.X.cast<double>();
    if (c.geom == ball && (c.kind & tb::kEdgeDepth)) {
      // The ray through the boundary point is tangent to the ball (1/256 px ≈ 0.02 mm here), and the
      // 3D point is on its surface.
      const cv::Vec3d r = view.K.inv() * cv::Vec3d(c.p.x, c.p.y, 1.0);
      const Eigen::Vector3d dir = (view.X_WC.linear() * Eigen::Vector3d(r[0], r[1], r[2])).normalized();
      const double miss = (c_ball - view.X_WC.translation()).cross(dir).norm();
      CHECK(miss == Approx(0.05).margin(1e-4));
      CHECK((X_W - c_ball).norm() == Approx(0.05).margin(1e-5));
      ++silhouettes;
    }
    if (c.geom == box) {
      // Every boundary of the box (silhouette or crease) runs along one of its 12 edges: two of the
      // three coordinates are at the box's half-sizes.
      const Eigen::Vector3d p = R_box.transpose() * (X_W - c_box);
      int on = 0;
      for (int i = 0; i < 3; ++i) on += std::abs(std::abs(p[i]) - s_box[i]) < 2e-4 ? 1 : 0;
      INFO("crack (" << c.p.x << ", " << c.p.y << ") kind " << int(c.kind) << " local " << p.transpose());
      CHECK(on >= 2);
      ++box_edges;
    }
  }
  CHECK(silhouettes > 20);
  CHECK(box_edges > 20);
}
