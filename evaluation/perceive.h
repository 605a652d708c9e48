// `perceive`: runs the stereo front end on ONE stereo pair and writes what it found.
//
// Input, exactly one of:
//   A  a simulated scene: the MJCF is loaded into a SimWorld, optionally randomised (layout seed,
//      DefaultRandomisation: object poses and colours) and settled, then rendered by SimStereoCamera;
//   B  an image pair + OpenCV stereo calibration file, read by FileStereoCamera (rectified on the fly
//      unless already_rectified).
// Output (all-or-nothing, reporting/output_files.h):
//   <output>                       JSON, schema tb.perception/1 (evaluation/README.md)
//   <prefix>_orientation.png       primitives on the left image, hue = orientation
//   <prefix>_colour.png            their sampled side colours
//   <prefix>_groups.png            their large groups
//   <prefix>_reprojection.png      the 3D primitives reprojected into the right image, colour = depth
//   <prefix>_topdown.png           the 3D primitives from above in the world frame
//   <prefix>_left.png, _right.png, _calib.yaml   (save_inputs) the rectified pair and calibration, so
//                                  the same pair can be re-run as input B with already_rectified
// <prefix> defaults to <output> without its ".json".
// Bad input (no or two inputs, missing/unreadable/mismatched images, calibration with missing or
// malformed fields, missing scene, bad parameters): std::runtime_error naming the file and what is
// wrong, before anything is written.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "algorithms/perception/stereo_front_end.h"
#include "evaluation/overlays.h"
#include "sim/render/sim_stereo_camera.h"

namespace tb {

struct PerceiveOptions {
  // Input A: a simulated scene (MJCF path, or a name under models/scenes/ such as "cup").
  std::string scene;
  double settle_time = 0.0;             // s of physics before the capture
  std::optional<uint64_t> layout_seed;  // randomise object poses and colours with this seed
  SimStereoCameraOptions camera;        // image size, shadows, MSAA, GL back-end
  // Input B: an image pair and its calibration (cv::FileStorage YAML/XML/JSON).
  std::string left_image, right_image, calibration_file;
  bool already_rectified = false;  // the images are rectified already (e.g. written by save_inputs)
  // Output.
  std::string output = "perception.json";
  std::string overlay_prefix;  // "" = output without ".json"
  bool overlays = true;
  bool save_inputs = false;
  bool all_hypotheses = false;  // list every candidate hypothesis in the JSON, not only the chosen
  int threads = 0;              // > 0: cv::setNumThreads(threads) while processing
  StereoFrontEndParams params;
  OverlayStyle style;
};

struct PerceiveResult {
  StereoPerception perception;
  StereoCalibration calibration;
  cv::Mat left, right;               // the rectified pair that was processed
  nlohmann::json document;           // what was written to `output`
  std::vector<std::string> written;  // every file written, in order
};

// Does the work; throws std::runtime_error on bad input (nothing written then).
PerceiveResult Perceive(const PerceiveOptions& options);
// Perceive() plus a one-line summary on stdout. Returns 0; throws std::runtime_error on bad input.
int RunPerceive(const PerceiveOptions& options);

}  // namespace tb
