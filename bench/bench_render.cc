// bench_render: milliseconds per stereo pair (left + right) for each render configuration, next to bare
// MuJoCo calls (mjv_updateScene + mjr_render + mjr_readPixels, RGB and depth read in one go) on the same
// model, back-end and size, run alternately with ours, so the overhead of the conversions (flip, BGR,
// metric depth, id decoding) and of the extra single-sample depth pass with MSAA shows.
// The bare "RGB only" row reads depth too (the same bare call as the others).
// Measures; asserts nothing.
//
//   bench_render [--scene PATH] [--width W] [--height H] [--iters N] [--backend osmesa|egl]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/render/renderer.h"
#include "sim/world.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  double median = 0.0, p90 = 0.0;
};

Stats Summarise(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  Stats s;
  s.median = ms[ms.size() / 2];
  s.p90 = ms[std::min(ms.size() - 1, static_cast<size_t>(0.9 * static_cast<double>(ms.size())))];
  return s;
}

// Runs a and b alternately (so that load changes on the machine hit both alike) and times each.
template <class A, class B>
std::pair<Stats, Stats> TimePair(int iters, A&& a, B&& b) {
  for (int i = 0; i < 3; ++i) {  // warm-up: first frames upload meshes and compile state
    a();
    b();
  }
  std::vector<double> ms_a, ms_b;
  for (int i = 0; i < iters; ++i) {
    auto t0 = Clock::now();
    a();
    ms_a.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t0 = Clock::now();
    b();
    ms_b.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return {Summarise(ms_a), Summarise(ms_b)};
}

// The baseline: MuJoCo's own calls, nothing converted.
class BareRenderer {
 public:
  BareRenderer(const mjModel* m, int w, int h, int samples, const std::string& backend) : m_(m) {
    gl_ = tb::GlContext::Create(backend);
    mjv_defaultScene(&scn_);
    mjv_defaultOption(&opt_);
    mjv_defaultCamera(&cam_);
    mjv_defaultPerturb(&pert_);
    mjr_defaultContext(&con_);
    for (int g = 0; g < mjNGROUP; ++g) opt_.sitegroup[g] = 0;
    mjv_makeScene(m, &scn_, 4000);
    mjModel copy = *m;
    copy.vis.quality.offsamples = samples;
    mjr_makeContext(&copy, &con_, mjFONTSCALE_100);
    cam_.type = mjCAMERA_FIXED;
    vp_ = {0, 0, w, h};
    rgb_.resize(static_cast<size_t>(3) * w * h);
    depth_.resize(static_cast<size_t>(w) * h);
  }
  ~BareRenderer() {
    gl_->MakeCurrent();
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
  }
  void Render(mjData* d, int cam, bool shadows, bool segment) {
    gl_->MakeCurrent();
    cam_.fixedcamid = cam;
    mjv_updateScene(m_, d, &opt_, &pert_, &cam_, mjCAT_ALL, &scn_);
    scn_.flags[mjRND_SHADOW] = shadows;
    scn_.flags[mjRND_SEGMENT] = segment;
    scn_.flags[mjRND_IDCOLOR] = segment;
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    mjr_render(vp_, &scn_, &con_);
    mjr_readPixels(rgb_.data(), depth_.data(), vp_, &con_);
  }

 private:
  const mjModel* m_;
  std::unique_ptr<tb::GlContext> gl_;
  mjvScene scn_;
  mjvOption opt_;
  mjvCamera cam_;
  mjvPerturb pert_;
  mjrContext con_;
  mjrRect vp_;
  std::vector<unsigned char> rgb_;
  std::vector<float> depth_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string scene = std::string(TB_SOURCE_DIR) + "/models/scenes/box_cup_bottle.xml";
  std::string backend;
  int width = 640, height = 480, iters = 20;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--scene") {
      scene = v;
    } else if (a == "--width") {
      width = std::stoi(v);
    } else if (a == "--height") {
      height = std::stoi(v);
    } else if (a == "--iters") {
      iters = std::max(1, std::stoi(v));
    } else if (a == "--backend") {
      backend = v;
    } else {
      std::cerr << "bench_render: unknown option " << a << "\n";
      return 1;
    }
  }
  try {
    auto world = tb::SimWorld::Load(scene);
    const mjModel* m = world->model();
    mjData* d = world->mutable_data();
    const int left = world->RequireId(mjOBJ_CAMERA, "stereo_left");
    const int right = world->RequireId(mjOBJ_CAMERA, "stereo_right");

    struct Config {
      const char* label;
      bool shadows;
      int msaa;
    };
    const Config configs[] = {{"RGB+depth, no shadows, no MSAA", false, 0},
                              {"RGB+depth, shadows, no MSAA", true, 0},
                              {"RGB+depth, no shadows, 4x MSAA", false, 4},
                              {"RGB+depth, shadows, 4x MSAA", true, 4}};
    std::string gl_renderer;
    std::printf("%s, %dx%d, %d iterations, ms per stereo pair (median / p90)\n", scene.c_str(), width, height, iters);
    std::printf("%-38s %17s %17s %9s\n", "configuration", "bare MuJoCo", "tb renderer", "overhead");
    for (const Config& c : configs) {
      BareRenderer b(m, width, height, c.msaa, backend);
      tb::RenderOptions o;
      o.width = width;
      o.height = height;
      o.shadows = c.shadows;
      o.msaa_samples = c.msaa;
      o.gl_backend = backend;
      tb::MujocoRenderer r(m, scene, o);
      gl_renderer = r.gl().renderer();
      const auto [bare, ours] = TimePair(
          iters,
          [&] {
            b.Render(d, left, c.shadows, false);
            b.Render(d, right, c.shadows, false);
          },
          [&] {
            r.Render(d, left, tb::kRenderColor | tb::kRenderDepth);
            r.Render(d, right, tb::kRenderColor | tb::kRenderDepth);
          });
      std::printf("%-38s %7.1f / %7.1f %7.1f / %7.1f %+8.1f\n", c.label, bare.median, bare.p90, ours.median, ours.p90,
                  ours.median - bare.median);
    }
    {
      BareRenderer b(m, width, height, 0, backend);
      tb::RenderOptions o;
      o.width = width;
      o.height = height;
      o.gl_backend = backend;
      tb::MujocoRenderer r(m, scene, o);
      const auto [bare, ours] = TimePair(
          iters,
          [&] {
            b.Render(d, left, false, true);
            b.Render(d, right, false, true);
          },
          [&] {
            r.Render(d, left, tb::kRenderDepth | tb::kRenderSegmentation);
            r.Render(d, right, tb::kRenderDepth | tb::kRenderSegmentation);
          });
      std::printf("%-38s %7.1f / %7.1f %7.1f / %7.1f %+8.1f\n", "segmentation+depth (truth)", bare.median, bare.p90,
                  ours.median, ours.p90, ours.median - bare.median);
      const auto [bare_rgb, rgb_only] = TimePair(
          iters,
          [&] {
            b.Render(d, left, false, false);
            b.Render(d, right, false, false);
          },
          [&] {
            r.Render(d, left, tb::kRenderColor);
            r.Render(d, right, tb::kRenderColor);
          });
      std::printf("%-38s %7.1f / %7.1f %7.1f / %7.1f %+8.1f\n", "RGB only (Capture()), no shadows/MSAA",
                  bare_rgb.median, bare_rgb.p90, rgb_only.median, rgb_only.p90, rgb_only.median - bare_rgb.median);
    }
    std::printf("GL back-end %s: %s\n", tb::LoadedGlBackend().c_str(), gl_renderer.c_str());
  } catch (const std::exception& e) {
    std::cerr << "bench_render: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
