// Off-screen rendering with a real GL context ([gl]). ctest runs every case twice: once with the default
// back-end and once with TB_GL_BACKEND=egl ("egl:" prefix), each case in its own process.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "../sim_test_util.h"
#include "render_test_util.h"
#include "sim/render/camera_model.h"
#include "sim/render/gl_context.h"
#include "sim/render/renderer.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"

#include "tests/test_scratch.h"

using tb::testing::ScenePath;
using tb::testing::TempMjcf;

namespace {

std::string ThisBackend() { return tb::ResolveGlBackendName(""); }
std::string OtherBackend() { return ThisBackend() == "osmesa" ? "egl" : "osmesa"; }

// An active camera on `world` (default options unless given).
std::unique_ptr<tb::SimStereoCamera> ActiveCamera(const tb::SimWorld& world, const tb::SimStereoCameraOptions& o = {}) {
  auto cam = std::make_unique<tb::SimStereoCamera>(world, o);
  const tb::Status configured = cam->Configure();
  INFO(configured.ToString());
  REQUIRE(configured.ok());
  REQUIRE(cam->Activate().ok());
  return cam;
}

tb::Vec3 ToCamera(const tb::Pose& X_WC, const tb::Vec3& p_W) { return X_WC.inverse() * p_W; }

}  // namespace

TEST_CASE("GL context: the chosen back-end gives a compatibility context", "[render][gl]") {
  auto gl = tb::GlContext::Create();
  CHECK(gl->backend() == ThisBackend());
  CHECK(tb::LoadedGlBackend() == ThisBackend());
  INFO("GL_RENDERER = " << gl->renderer() << ", GL_VERSION = " << gl->version());
  CHECK_FALSE(gl->renderer().empty());
  CHECK_FALSE(gl->version().empty());
  // Mesa names the profile in GL_VERSION; MuJoCo fails on a core profile, which the renderer below checks.
  if (gl->renderer().find("llvmpipe") != std::string::npos) {
    CHECK(gl->version().find("Compatibility") != std::string::npos);
  }
  auto world = tb::SimWorld::Load(ScenePath("cup.xml"));
  tb::MujocoRenderer renderer(world->model(), world->path());
  const tb::RenderedView v =
      renderer.Render(world->data(), world->RequireId(mjOBJ_CAMERA, "stereo_left"), tb::kRenderColor);
  CHECK(v.bgr.size() == cv::Size(640, 480));
  CHECK(cv::norm(v.bgr, cv::NORM_L1) > 0.0);
  // A second context of the same back-end is fine.
  auto second = tb::GlContext::Create(ThisBackend());
  REQUIRE_NOTHROW(second->MakeCurrent());
  REQUIRE_NOTHROW(gl->MakeCurrent());
}

TEST_CASE("GL context: the other back-end in the same process is a clear error", "[render][gl]") {
  auto gl = tb::GlContext::Create();
  REQUIRE_THROWS_WITH(tb::GlContext::Create(OtherBackend()),
                      Catch::Contains("'" + OtherBackend() + "' requested") &&
                          Catch::Contains("already uses '" + ThisBackend() + "'") &&
                          Catch::Contains("one back-end per process"));
  // The device path reports it as a configure failure, not a crash.
  auto world = tb::SimWorld::Load(ScenePath("cup.xml"));
  tb::SimStereoCameraOptions o;
  o.render.gl_backend = OtherBackend();
  tb::SimStereoCamera cam(*world, o);
  const tb::Status s = cam.Configure();
  CHECK(s.code() == tb::StatusCode::kFault);
  CHECK_THAT(s.message(), Catch::Contains("already uses"));
  // ... and the loaded back-end still renders.
  auto good = ActiveCamera(*world);
  CHECK(good->Capture().ok());
}

TEST_CASE("GL context: unknown back-end names are refused", "[render][gl]") {
  REQUIRE_THROWS_WITH(tb::GlContext::Create("vulkan"),
                      Catch::Contains("'vulkan'") && Catch::Contains("'osmesa' or 'egl'"));
}

TEST_CASE("Both back-ends give byte-identical images (the other one in a child process)", "[render][gl]") {
  auto world = tb::SimWorld::Load(ScenePath("box_cup_bottle.xml"));
  auto cam = ActiveCamera(*world);
  const tb::Result<tb::StereoFrame> frame = cam->Capture();
  const tb::Result<tb::StereoTruth> truth = cam->RenderTruth();
  REQUIRE(frame.ok());
  REQUIRE(truth.ok());

  const std::string prefix = (tb::testing::ScratchRoot() / "tb_render_xbackend").string();
  const std::string cmd = std::string("'") + TB_RENDER_SCENE_EXE + "' '" + world->path() + "' --backend " +
                          OtherBackend() + " --out '" + prefix + "' > '" + prefix + ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO("command: " << cmd);
  REQUIRE(rc == 0);
  const cv::Mat left = cv::imread(prefix + "_left.png", cv::IMREAD_UNCHANGED);
  const cv::Mat right = cv::imread(prefix + "_right.png", cv::IMREAD_UNCHANGED);
  const cv::Mat ids = cv::imread(prefix + "_geom_left.png", cv::IMREAD_UNCHANGED);
  for (const char* s : {"_left.png", "_right.png", "_depth_left.png", "_depth_left_mm.png", "_seg_left.png",
                        "_geom_left.png", "_calib.yaml", ".log"}) {
    std::filesystem::remove(prefix + s);
  }
  REQUIRE(left.type() == CV_8UC3);
  REQUIRE(left.size() == frame.value.left.size());
  REQUIRE(ids.type() == CV_16U);
  CHECK(cv::norm(left, frame.value.left, cv::NORM_INF) == 0.0);
  CHECK(cv::norm(right, frame.value.right, cv::NORM_INF) == 0.0);
  cv::Mat ids_here;
  truth.value.geom_left.convertTo(ids_here, CV_16U, 1.0, 1.0);  // the tool writes geom id + 1
  CHECK(cv::norm(ids, ids_here, cv::NORM_INF) == 0.0);
  // Not trivially equal: the images have content.
  cv::Scalar mean, stddev;
  cv::meanStdDev(frame.value.left, mean, stddev);
  CHECK(stddev[0] > 5.0);
}

TEST_CASE("Depth is metric: the table plane at pixel centres matches ray casting within 1 mm", "[render][gl]") {
  auto world = tb::SimWorld::Load(ScenePath("cup.xml"));
  auto cam = ActiveCamera(*world);
  const tb::StereoCalibration& c = cam->calibration();
  const tb::Result<tb::StereoTruth> truth = cam->RenderTruth();
  REQUIRE(truth.ok());
  const int table = world->RequireId(mjOBJ_GEOM, "table_top");
  const double f = c.K1.at<double>(0, 0), cx = c.K1.at<double>(0, 2), cy = c.K1.at<double>(1, 2);
  const tb::Pose& X = c.X_WC1;
  int checked = 0;
  double worst = 0.0;
  // The principal point's neighbourhood (the left camera's axis meets the table at (-0.06, 0, 0),
  // clear of the cup) and a grid over the image.
  std::vector<cv::Point> pixels = {{319, 239}, {320, 240}, {319, 240}, {320, 239}};
  for (int v = 10; v < 480; v += 40)
    for (int u = 10; u < 640; u += 40) pixels.emplace_back(u, v);
  for (const cv::Point& px : pixels) {
    if (truth.value.geom_left.at<int>(px) != table) continue;
    // Ray through the pixel centre in the optical frame, scaled to unit z: its parameter at the plane
    // z_W = 0 is the depth along the optical axis.
    const tb::Vec3 ray_C((px.x - cx) / f, (px.y - cy) / f, 1.0);
    const tb::Vec3 ray_W = X.linear() * ray_C;
    const double t = -X.translation().z() / ray_W.z();
    const double rendered = truth.value.depth_left.at<float>(px);
    worst = std::max(worst, std::abs(rendered - t));
    INFO("pixel (" << px.x << ", " << px.y << "): rendered " << rendered << " m, ray cast " << t << " m");
    CHECK(rendered == Approx(t).margin(1e-3));
    ++checked;
  }
  CHECK(checked >= 100);
  // The image centre sees the table at 0.8485 m (0.6 m height, 45 deg pitch), give or take the half pixel.
  CHECK(truth.value.depth_left.at<float>(240, 320) == Approx(0.6 * std::sqrt(2.0)).margin(2e-3));
  WARN("table depth: worst |rendered - ray cast| = " << worst * 1e3 << " mm over " << checked << " pixels");
  // +inf exactly where no geom was drawn (background), finite wherever a geom was.
  int inconsistent = 0;
  for (int r = 0; r < 480; ++r)
    for (int u = 0; u < 640; ++u)
      inconsistent += (truth.value.geom_left.at<int>(r, u) < 0) != std::isinf(truth.value.depth_left.at<float>(r, u));
  CHECK(inconsistent == 0);
}

TEST_CASE("Segmentation labels the cup's pixels with the cup body", "[render][gl]") {
  auto world = tb::SimWorld::Load(ScenePath("cup.xml"));
  auto cam = ActiveCamera(*world);
  const tb::StereoCalibration& c = cam->calibration();
  const tb::Result<tb::StereoTruth> truth = cam->RenderTruth();
  REQUIRE(truth.ok());
  const int cup = world->RequireId(mjOBJ_BODY, "cup");
  const mjModel* m = world->model();
  // The cup's axis, halfway up (its body frame is at the footprint centre; the cup is 95 mm tall).
  const mjData* d = world->data();
  const tb::Vec3 base(d->xpos[3 * static_cast<std::ptrdiff_t>(cup)], d->xpos[3 * static_cast<std::ptrdiff_t>(cup) + 1],
                      d->xpos[3 * static_cast<std::ptrdiff_t>(cup) + 2]);
  const tb::Vec3 mid = base + tb::Vec3(0, 0, 0.0475);
  for (int side = 0; side < 2; ++side) {
    const cv::Mat& body = side == 0 ? truth.value.body_left : truth.value.body_right;
    const cv::Mat& geom = side == 0 ? truth.value.geom_left : truth.value.geom_right;
    tb::Pose X_WC = c.X_WC1;
    if (side == 1) {
      // X_WC2 = X_WC1 * X_C1C2, with x2 = R x1 + T  =>  X_C2C1 = [R | T].
      tb::Pose X_C2C1 = tb::Pose::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) X_C2C1.linear()(r, k) = c.R.at<double>(r, k);
        X_C2C1.translation()(r) = c.T.at<double>(r);
      }
      X_WC = c.X_WC1 * X_C2C1.inverse();
    }
    cv::Point2d uv;
    REQUIRE(tb::ProjectWorldPoint(side == 0 ? c.K1 : c.K2, X_WC, mid, &uv));
    const cv::Point px(static_cast<int>(std::lround(uv.x)), static_cast<int>(std::lround(uv.y)));
    INFO("side " << side << ": cup centre projects to (" << uv.x << ", " << uv.y << ")");
    CHECK(body.at<int>(px) == cup);
    int n = 0;
    const cv::Point2d centroid = tb::testing::LabelCentroid(body, cup, &n);
    // The cup is 80 mm wide at ~0.85 m: about 55 px across, so thousands of pixels.
    CHECK(n > 1500);
    CHECK(std::abs(centroid.x - uv.x) < 10.0);
    CHECK(std::abs(centroid.y - uv.y) < 15.0);
    // Body ids agree with the geom ids everywhere.
    int mismatches = 0;
    for (int r = 0; r < body.rows; ++r) {
      for (int k = 0; k < body.cols; ++k) {
        const int g = geom.at<int>(r, k);
        mismatches += (g < 0 ? body.at<int>(r, k) != -1 : body.at<int>(r, k) != m->geom_bodyid[g]) ? 1 : 0;
      }
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("Projection with K1/X_WC1 and K2/R/T matches rendered sphere centroids to < 0.5 px", "[render][gl]") {
  // A parallel rig, and a toed-in one whose R is not the identity.
  for (double yaw : {0.0, 0.05}) {
    TempMjcf mjcf(tb::testing::BallSceneXml(yaw));
    auto world = tb::SimWorld::Load(mjcf.path());
    auto cam = ActiveCamera(*world);
    const tb::StereoCalibration& c = cam->calibration();
    const tb::Result<tb::StereoTruth> truth = cam->RenderTruth();
    REQUIRE(truth.ok());
    tb::Pose X_C2C1 = tb::Pose::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) X_C2C1.linear()(r, k) = c.R.at<double>(r, k);
      X_C2C1.translation()(r) = c.T.at<double>(r);
    }
    double sum_du = 0.0, sum_dv = 0.0, worst = 0.0;
    int blobs = 0;
    for (const tb::testing::Ball& b : tb::testing::TestBalls()) {
      const int id = world->RequireId(mjOBJ_GEOM, b.name);
      for (int side = 0; side < 2; ++side) {
        const cv::Mat& K = side == 0 ? c.K1 : c.K2;
        const tb::Vec3 p1 = ToCamera(c.X_WC1, b.pos);
        const tb::Vec3 p_C = side == 0 ? p1 : tb::Vec3(X_C2C1 * p1);
        const cv::Point2d expected = tb::testing::SphereImageCentroid(p_C, b.radius, K.at<double>(0, 0),
                                                                      {K.at<double>(0, 2), K.at<double>(1, 2)});
        int n = 0;
        const cv::Point2d got =
            tb::testing::LabelCentroid(side == 0 ? truth.value.geom_left : truth.value.geom_right, id, &n);
        INFO("yaw " << yaw << ", " << b.name << (side == 0 ? " left" : " right") << ": expected (" << expected.x << ", "
                    << expected.y << "), rendered (" << got.x << ", " << got.y << ") from " << n << " px");
        REQUIRE(n > 150);  // fully in view, radius >= 7 px
        CHECK(std::abs(got.x - expected.x) < 0.5);
        CHECK(std::abs(got.y - expected.y) < 0.5);
        worst = std::max({worst, std::abs(got.x - expected.x), std::abs(got.y - expected.y)});
        sum_du += got.x - expected.x;
        sum_dv += got.y - expected.y;
        ++blobs;
      }
    }
    // A principal point off by half a pixel ((W/2, H/2) instead of ((W-1)/2, (H-1)/2)) would show as a
    // mean offset of 0.5 px; the blobs' quantisation noise averages out well below that.
    WARN("yaw " << yaw << ": mean rendered - projected = (" << sum_du / blobs << ", " << sum_dv / blobs
                << ") px, worst " << worst << " px over " << blobs << " blobs");
    CHECK(std::abs(sum_du / blobs) < 0.15);
    CHECK(std::abs(sum_dv / blobs) < 0.15);
  }
}

TEST_CASE("Capture() renders the current state without stepping, stamped with sim time", "[render][gl]") {
  auto world = tb::SimWorld::Load(ScenePath("cup.xml"));
  tb::SimStereoCamera cam(*world);
  CHECK(cam.Capture().status.code() == tb::StatusCode::kNotActive);
  CHECK(cam.RenderTruth().status.code() == tb::StatusCode::kNotActive);
  REQUIRE(cam.Configure().ok());
  CHECK(cam.RenderTruth().ok());  // truth works once configured
  REQUIRE(cam.Activate().ok());
  REQUIRE(world->Step(25).ok());
  const double t = world->time();
  const std::vector<double> qpos(world->data()->qpos, world->data()->qpos + world->model()->nq);
  const tb::Result<tb::StereoFrame> a = cam.Capture();
  REQUIRE(a.ok());
  CHECK(a.value.stamp_left == t);
  CHECK(a.value.stamp_right == t);
  CHECK(world->time() == t);
  CHECK(std::vector<double>(world->data()->qpos, world->data()->qpos + world->model()->nq) == qpos);
  CHECK(a.value.left.type() == CV_8UC3);
  CHECK(a.value.left.size() == cv::Size(640, 480));
  // The two views differ (0.12 m apart), and a second capture of the same state is identical.
  CHECK(cv::norm(a.value.left, a.value.right, cv::NORM_L1) > 0.0);
  const tb::Result<tb::StereoFrame> b = cam.Capture();
  REQUIRE(b.ok());
  CHECK(cv::norm(a.value.left, b.value.left, cv::NORM_INF) == 0.0);
  // BGR: the cup is blue (rgba 0.18 0.34 0.68), so at its centre channel 0 (B) dominates channel 2 (R).
  const int cup = world->RequireId(mjOBJ_BODY, "cup");
  const mjData* d = world->data();
  cv::Point2d uv;
  REQUIRE(tb::ProjectWorldPoint(
      cam.calibration().K1, cam.calibration().X_WC1,
      tb::Vec3(d->xpos[3 * static_cast<std::ptrdiff_t>(cup)], d->xpos[3 * static_cast<std::ptrdiff_t>(cup) + 1],
               d->xpos[3 * static_cast<std::ptrdiff_t>(cup) + 2] + 0.02),
      &uv));
  const cv::Vec3b px =
      a.value.left.at<cv::Vec3b>(static_cast<int>(std::lround(uv.y)), static_cast<int>(std::lround(uv.x)));
  INFO("cup pixel BGR = " << int(px[0]) << " " << int(px[1]) << " " << int(px[2]));
  CHECK(px[0] > px[2] + 20);
  // Other sizes work and keep the calibration consistent.
  tb::SimStereoCameraOptions small;
  small.render.width = 320;
  small.render.height = 240;
  auto cam_small = ActiveCamera(*world, small);
  const tb::Result<tb::StereoFrame> s = cam_small->Capture();
  REQUIRE(s.ok());
  CHECK(s.value.left.size() == cv::Size(320, 240));
  CHECK(cam_small->calibration().K1.at<double>(0, 2) == 159.5);
}

TEST_CASE("Ground truth stays single-sample with MSAA and shadows on", "[render][gl]") {
  auto world = tb::SimWorld::Load(ScenePath("cup_knife.xml"));
  auto plain = ActiveCamera(*world);
  tb::SimStereoCameraOptions fancy_options;
  fancy_options.render.shadows = true;
  fancy_options.render.msaa_samples = 4;
  auto fancy = ActiveCamera(*world, fancy_options);
  const tb::Result<tb::StereoTruth> a = plain->RenderTruth();
  const tb::Result<tb::StereoTruth> b = fancy->RenderTruth();
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  // Ids cannot blend at edges: the same labels as without MSAA, pixel for pixel; depth likewise.
  CHECK(cv::norm(a.value.geom_left, b.value.geom_left, cv::NORM_INF) == 0.0);
  CHECK(cv::norm(a.value.body_right, b.value.body_right, cv::NORM_INF) == 0.0);
  cv::Mat finite = a.value.depth_left < 1e30f;
  CHECK(cv::norm(a.value.depth_left, b.value.depth_left, cv::NORM_INF, finite) == 0.0);
  // The colour images do differ (shadows, smoothed edges).
  const tb::Result<tb::StereoFrame> fa = plain->Capture();
  const tb::Result<tb::StereoFrame> fb = fancy->Capture();
  REQUIRE(fa.ok());
  REQUIRE(fb.ok());
  CHECK(cv::norm(fa.value.left, fb.value.left, cv::NORM_L1) > 0.0);
  // Colour + depth with MSAA on: the depth keeps single-sample precision (MuJoCo's resolved MSAA depth
  // is quantised to millimetres, which this would catch). Compared away from depth edges (the 5x5
  // neighbourhood is one geom), to 0.1 mm.
  tb::MujocoRenderer* r = fancy->renderer();
  REQUIRE(r != nullptr);
  const tb::RenderedView v = r->Render(world->data(), fancy->left_camera_id(), tb::kRenderColor | tb::kRenderDepth);
  REQUIRE(v.depth.type() == CV_32FC1);
  const cv::Mat& ids = a.value.geom_left;
  int compared = 0, off = 0;
  for (int y = 2; y < ids.rows - 2; y += 3) {
    for (int x = 2; x < ids.cols - 2; x += 3) {
      const int id = ids.at<int>(y, x);
      if (id < 0) continue;
      bool interior = true;
      for (int dy = -2; dy <= 2 && interior; ++dy)
        for (int dx = -2; dx <= 2 && interior; ++dx) interior = ids.at<int>(y + dy, x + dx) == id;
      if (!interior) continue;
      ++compared;
      off += std::abs(v.depth.at<float>(y, x) - a.value.depth_left.at<float>(y, x)) > 1e-4f ? 1 : 0;
    }
  }
  CHECK(compared > 10000);
  CHECK(off == 0);
}
