// `testbed birth SCENARIO`: the grasps of one layout of a scenario, each followed (if the robot's own
// verdict is success) by the "birth of an object" phase (algorithms/objectbirth/), scored against
// ground truth (docs/objectbirth.md, "Scoring"). Evaluation only: it links the simulator.
// Outputs under out_dir/<scene>_<grasp>/: model.ply (TCP frame; orientation, colour, confidence),
// birth.json (per-frame counts and scores), frames/frame_NN.png, accumulation.mp4 (or .avi), and
// out_dir/birth.md (the report section) and out_dir/birth.json; rows in the results database's
// birth_runs table. All-or-nothing: bad options throw before anything is written, and the files are
// committed only when every run finished (a failed grasp is a recorded outcome, not an error).
#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "algorithms/objectbirth/hand_eye.h"
#include "algorithms/objectbirth/object_birth.h"
#include "algorithms/perception/stereo_front_end.h"

namespace tb {

struct BirthOptions {
  std::string scenario;  // scenario YAML
  std::string out_dir = "results/birth";
  std::string db;                   // SQLite results database ("" = none)
  int layout = 0;                   // which randomised layout of the scenario
  std::vector<std::string> grasps;  // grasp names to run (empty = all of the layout's grasps)
  objectbirth::BirthParams params;
  StereoFrontEndParams front_end;
  bool images = true;                // per-frame PNGs and the video
  double surface_tolerance = 0.003;  // m: "on the object" for precision and coverage
  // "model": the camera pose of the scene model (a perfect calibration); "estimated": the robot
  // calibrates itself first (hand_eye.h) and the accumulation uses its estimate.
  std::string calibration = "model";
  objectbirth::HandEyeParams hand_eye;
};

// Runs everything; returns the process exit code (0: every run finished, whatever the grasps did).
// Throws std::runtime_error / std::invalid_argument naming the option or file on bad input.
int RunBirth(const BirthOptions& options);

// Distance [m] from world point p to the visible surface of body `body` (geoms of groups 0–2; box,
// sphere, capsule and cylinder exact, ellipsoid approximated by its radial scaling); +inf if the body
// has none of these.
double BodySurfaceDistance(const mjModel* m, const mjData* d, int body, const Eigen::Vector3d& p_W);

}  // namespace tb
