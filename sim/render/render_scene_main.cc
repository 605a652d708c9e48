// tb_render_scene: renders a scene's stereo pair, depth and segmentation to PNG files for people to look at
// (and for the cross-back-end test, which compares the lossless outputs of two processes).
//
//   tb_render_scene SCENE [--out PREFIX] [--width W] [--height H] [--backend osmesa|egl]
//                         [--shadows] [--msaa N] [--settle SECONDS] [--realism clean|realistic]
//                         [--realism-seed N]
//
// --realism realistic passes the images through the camera's realism stage (docs/realistic_renders.md)
// with trial seed --realism-seed (default 0); depth, segmentation and calibration stay clean.
// SCENE is an MJCF path, or a name under models/scenes/ ("cup" or "cup.xml"). Writes
//   PREFIX_left.png, PREFIX_right.png       the camera images (8-bit BGR, as Capture() returns them)
//   PREFIX_depth_left.png                   false-colour depth of the left view: red = nearest, blue =
//                                           0.8 m further or more, black = nothing
//   PREFIX_depth_left_mm.png                16-bit depth in millimetres (0 = nothing within the far plane)
//   PREFIX_seg_left.png                     one colour per body (background black)
//   PREFIX_geom_left.png                    16-bit geom id + 1 (0 = background), lossless
//   PREFIX_calib.yaml                       the stereo calibration
// Exit status 0 on success, 1 on a bad argument, 2 on a failure (message on stderr).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "devices/drivers/stereo_calibration_io.h"
#include "sim/render/sim_stereo_camera.h"

namespace {

int Usage(const std::string& why) {
  std::cerr << "tb_render_scene: " << why << "\n"
            << "usage: tb_render_scene SCENE [--out PREFIX] [--width W] [--height H] [--backend osmesa|egl]\n"
            << "                       [--shadows] [--msaa N] [--settle SECONDS] [--realism clean|realistic]\n"
            << "                       [--realism-seed N]\n";
  return 1;
}

std::string ResolveScene(const std::string& arg) {
  if (std::filesystem::exists(arg)) return arg;
  std::string name = arg;
  if (name.size() < 4 || name.substr(name.size() - 4) != ".xml") name += ".xml";
  const std::string in_tree = std::string(TB_SOURCE_DIR) + "/models/scenes/" + name;
  return std::filesystem::exists(in_tree) ? in_tree : arg;
}

cv::Vec3b BodyColour(int body) {
  if (body < 0) return {0, 0, 0};
  // Golden-ratio hue steps: neighbouring ids get distinct colours.
  const double h = std::fmod(0.61803398875 * (body + 1), 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, 200, 230)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

void Write(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the image");
  std::cout << "wrote " << path << "\n";
}

int Main(int argc, char** argv) {
  std::string scene, prefix = "render";
  tb::SimStereoCameraOptions options;
  double settle_s = 0.0;
  uint64_t realism_seed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&](const char* what) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs " + what);
      return argv[++i];
    };
    try {
      if (a == "--out") {
        prefix = next("a path prefix");
      } else if (a == "--width") {
        options.render.width = std::stoi(next("a width in pixels"));
      } else if (a == "--height") {
        options.render.height = std::stoi(next("a height in pixels"));
      } else if (a == "--backend") {
        options.render.gl_backend = next("osmesa or egl");
      } else if (a == "--shadows") {
        options.render.shadows = true;
      } else if (a == "--msaa") {
        options.render.msaa_samples = std::stoi(next("a sample count"));
      } else if (a == "--realism") {
        options.realism = tb::ImageRealismPreset(next("clean or realistic"));
      } else if (a == "--realism-seed") {
        realism_seed = std::stoull(next("a trial seed"));
      } else if (a == "--settle") {
        settle_s = std::stod(next("seconds"));
      } else if (a == "-h" || a == "--help") {
        Usage("help");
        return 0;
      } else if (!a.empty() && a[0] == '-') {
        return Usage("unknown option " + a);
      } else if (scene.empty()) {
        scene = a;
      } else {
        return Usage("more than one scene given");
      }
    } catch (const std::exception& e) {
      return Usage(std::string("bad argument: ") + e.what());
    }
  }
  if (scene.empty()) return Usage("no scene given");

  try {
    auto world = tb::SimWorld::Load(ResolveScene(scene));
    const int steps = static_cast<int>(std::lround(settle_s / world->timestep()));
    if (steps > 0) {
      if (tb::Status s = world->Step(steps); !s.ok()) throw std::runtime_error(s.ToString());
    }
    tb::SimStereoCamera camera(*world, options);
    const auto t0 = std::chrono::steady_clock::now();
    if (tb::Status s = camera.Configure(); !s.ok()) throw std::runtime_error(s.ToString());
    if (tb::Status s = camera.Activate(); !s.ok()) throw std::runtime_error(s.ToString());
    camera.ReseedRealism(realism_seed);
    const auto t1 = std::chrono::steady_clock::now();
    tb::Result<tb::StereoFrame> frame = camera.Capture();
    if (!frame.ok()) throw std::runtime_error(frame.status.ToString());
    const auto t2 = std::chrono::steady_clock::now();
    tb::Result<tb::StereoTruth> truth = camera.RenderTruth();
    if (!truth.ok()) throw std::runtime_error(truth.status.ToString());
    const auto t3 = std::chrono::steady_clock::now();
    const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    std::cout << world->path() << " at t = " << world->time() << " s, " << options.render.width << "x"
              << options.render.height << ", GL back-end " << tb::LoadedGlBackend() << " ("
              << camera.renderer()->gl().renderer() << ", " << camera.renderer()->gl().version() << ")\n"
              << "context " << ms(t0, t1) << " ms, stereo capture " << ms(t1, t2) << " ms, truth " << ms(t2, t3)
              << " ms\n";

    Write(prefix + "_left.png", frame.value.left);
    Write(prefix + "_right.png", frame.value.right);

    const cv::Mat& depth = truth.value.depth_left;
    cv::Mat finite = (depth == depth) & (depth < 1e30f);  // not NaN and not +inf
    double dmin = 0.0, dmax = 1.0;
    cv::minMaxLoc(depth, &dmin, &dmax, nullptr, nullptr, finite);
    dmax = std::min(dmax, dmin + 0.8);  // the far floor would wash out the table
    cv::Mat scaled, colour;
    depth.convertTo(scaled, CV_8U, -255.0 / (dmax - dmin), 255.0 * dmax / (dmax - dmin));
    cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
    colour.setTo(cv::Scalar(0, 0, 0), ~finite);
    Write(prefix + "_depth_left.png", colour);
    cv::Mat mm;
    depth.convertTo(mm, CV_16U, 1000.0);
    mm.setTo(0, ~finite);
    Write(prefix + "_depth_left_mm.png", mm);

    std::vector<cv::Vec3b> palette(static_cast<size_t>(world->model()->nbody));
    for (int b = 0; b < world->model()->nbody; ++b) palette[b] = BodyColour(b);
    cv::Mat seg(depth.size(), CV_8UC3), ids(depth.size(), CV_16U);
    for (int r = 0; r < seg.rows; ++r) {
      for (int c = 0; c < seg.cols; ++c) {
        const int body = truth.value.body_left.at<int>(r, c);
        seg.at<cv::Vec3b>(r, c) = body >= 0 ? palette[body] : cv::Vec3b(0, 0, 0);
        ids.at<uint16_t>(r, c) = static_cast<uint16_t>(truth.value.geom_left.at<int>(r, c) + 1);
      }
    }
    Write(prefix + "_seg_left.png", seg);
    Write(prefix + "_geom_left.png", ids);
    tb::WriteStereoCalibration(prefix + "_calib.yaml", camera.calibration());
    std::cout << "wrote " << prefix << "_calib.yaml\n";
  } catch (const std::exception& e) {
    std::cerr << "tb_render_scene: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

// Anything Main does not catch itself is reported too (exit status 2).
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tb_render_scene: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "tb_render_scene: unknown exception\n");
  }
  return 2;
}
