#include "evaluation/perceive.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/core/utility.hpp>

#include "campaign/campaign_run.h"
#include "devices/drivers/file_stereo_camera.h"
#include "devices/drivers/stereo_calibration_io.h"
#include "evaluation/perception_json.h"
#include "evaluation/png_output.h"
#include "evaluation/scene_capture.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::string Prefix(const PerceiveOptions& o) {
  if (!o.overlay_prefix.empty()) return o.overlay_prefix;
  const std::string& p = o.output;
  return p.size() > 5 && p.substr(p.size() - 5) == ".json" ? p.substr(0, p.size() - 5) : p;
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The calibration as the bytes of a YAML file (WriteStereoCalibration writes to a path).
std::string CalibrationYaml(const StereoCalibration& c) {
  const fs::path tmp = fs::temp_directory_path() / ("tb_calib_" + std::to_string(::getpid()) + "_" +
                                                    std::to_string(Clock::now().time_since_epoch().count()) + ".yaml");
  WriteStereoCalibration(tmp.string(), c);
  std::ifstream f(tmp, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  std::error_code ec;
  fs::remove(tmp, ec);
  return ss.str();
}

class ThreadsGuard {
 public:
  explicit ThreadsGuard(int n) : saved_(cv::getNumThreads()), set_(n > 0) {
    if (set_) cv::setNumThreads(n);
  }
  ~ThreadsGuard() {
    if (set_) cv::setNumThreads(saved_);
  }

 private:
  int saved_;
  bool set_;
};

PerceiveResult PerceiveImpl(const PerceiveOptions& o) {
  const bool sim = !o.scene.empty();
  const bool files = !o.left_image.empty() || !o.right_image.empty() || !o.calibration_file.empty();
  if (sim == files) {
    throw std::runtime_error(sim ? "perceive: give either a scene or an image pair with a calibration, not both"
                                 : "perceive: no input: give a scene, or left and right images and a calibration file");
  }
  if (files) {
    if (o.left_image.empty()) throw std::runtime_error("perceive: left image: missing (a right image was given)");
    if (o.right_image.empty()) throw std::runtime_error("perceive: right image: missing (a left image was given)");
    if (o.calibration_file.empty()) throw std::runtime_error("perceive: calibration file: missing");
  }
  if (o.output.empty()) throw std::runtime_error("perceive: output: no JSON path given");
  if (o.threads < 0) throw std::runtime_error("perceive: threads: expected >= 0, got " + std::to_string(o.threads));
  o.params.ValidateOrThrow();

  PerceiveResult r;
  json input, timing = json::object();
  const auto t0 = Clock::now();
  if (sim) {
    const std::string path = ResolveScenePath(o.scene);
    SceneCapturer capturer(path, o.camera);
    const auto t1 = Clock::now();
    SceneCapture cap = capturer.Capture(o.layout_seed, o.settle_time, false);
    const auto t2 = Clock::now();
    timing["camera_setup"] = Ms(t0, t1);
    timing["capture"] = Ms(t1, t2);
    r.calibration = capturer.calibration();
    r.left = cap.frame.left;
    r.right = cap.frame.right;
    input = {{"kind", "sim"},
             {"scene", path},
             {"settle_time", o.settle_time},
             {"layout_seed", o.layout_seed ? json(*o.layout_seed) : json(nullptr)},
             {"sim_time", cap.sim_time},
             {"layout", o.layout_seed ? cap.layout : json::array()},
             {"render",
              {{"width", o.camera.render.width},
               {"height", o.camera.render.height},
               {"shadows", o.camera.render.shadows},
               {"msaa_samples", o.camera.render.msaa_samples},
               {"gl_backend", LoadedGlBackend()}}}};
  } else {
    FileStereoCameraConfig cfg;
    cfg.calibration_file = o.calibration_file;
    cfg.pairs = {{o.left_image, o.right_image}};
    cfg.already_rectified = o.already_rectified;
    FileStereoCamera cam(cfg);
    if (Status s = cam.Configure(); !s.ok()) throw std::runtime_error(s.message());
    if (Status s = cam.Activate(); !s.ok()) throw std::runtime_error(s.message());
    const auto t1 = Clock::now();
    Result<StereoFrame> f = cam.Capture();
    if (!f.ok()) throw std::runtime_error(f.status.message());
    const auto t2 = Clock::now();
    timing["camera_setup"] = Ms(t0, t1);
    timing["capture"] = Ms(t1, t2);
    r.calibration = cam.calibration();
    r.left = f.value.left;
    r.right = f.value.right;
    input = {{"kind", "files"},
             {"left", o.left_image},
             {"right", o.right_image},
             {"calibration", o.calibration_file},
             {"already_rectified", o.already_rectified}};
  }
  {
    ThreadsGuard threads(o.threads);
    StereoFrontEnd front_end(r.calibration, o.params);
    r.perception = front_end.Process(r.left, r.right);
  }
  input["image_width"] = r.left.cols;
  input["image_height"] = r.left.rows;
  timing["threads"] = o.threads > 0 ? o.threads : cv::getNumThreads();

  PerceptionJsonOptions jo;
  jo.all_hypotheses = o.all_hypotheses;
  r.document = PerceptionToJson(r.perception, r.calibration, o.params, input, timing, jo);
  r.document["code_version"] = CodeVersion();
  r.document["created_utc"] = UtcNow();

  reporting::OutputFiles out;
  out.Add(o.output, r.document.dump(1) + "\n");
  const std::string prefix = Prefix(o);
  if (o.overlays) {
    std::vector<Primitive3D> world;
    // Overlays show one hypothesis per primitive (rank 0).
    const StereoPerception best = BestHypotheses(r.perception);
    for (const Primitive3D& p : best.primitives) world.push_back(ToWorld(p, r.calibration));
    AddPng(&out, prefix + "_orientation.png", DrawOrientationOverlay(r.left, r.perception.left, o.style));
    AddPng(&out, prefix + "_colour.png", DrawColourOverlay(r.left, r.perception.left, o.style));
    AddPng(&out, prefix + "_groups.png",
           DrawGroupOverlay(r.left, r.perception.left, r.perception.left_groups, o.style));
    AddPng(&out, prefix + "_reprojection.png",
           DrawReprojectionOverlay(r.right, best.primitives, r.calibration, o.style));
    AddPng(&out, prefix + "_topdown.png", DrawTopDown(world));
  }
  if (o.save_inputs) {
    AddPng(&out, prefix + "_left.png", r.left);
    AddPng(&out, prefix + "_right.png", r.right);
    out.Add(prefix + "_calib.yaml", CalibrationYaml(r.calibration));
  }
  out.Commit();
  for (const auto& f : out.files()) r.written.push_back(f.first);
  return r;
}

}  // namespace

PerceiveResult Perceive(const PerceiveOptions& options) {
  try {
    return PerceiveImpl(options);
  } catch (const std::invalid_argument& e) {  // parameter and image checks of the front end
    throw std::runtime_error(e.what());
  } catch (const cv::Exception& e) {
    throw std::runtime_error(std::string("perceive: OpenCV: ") + e.what());
  }
}

int RunPerceive(const PerceiveOptions& options) {
  const PerceiveResult r = Perceive(options);
  const StereoPerception& p = r.perception;
  std::printf("perceive: %zu left / %zu right primitives, %zu hypotheses, %zu 3D primitives, front end %.1f ms -> %s",
              p.left.size(), p.right.size(), p.matches.hypotheses.size(),
              static_cast<size_t>(CountBestHypotheses(p.primitives)), p.timing.total, options.output.c_str());
  if (r.written.size() > 1) std::printf(" (+%zu files)", r.written.size() - 1);
  std::printf("\n");
  return 0;
}

}  // namespace tb
