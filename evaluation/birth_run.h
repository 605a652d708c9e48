// Stage 2 of the birth stack (birth_spec.h → birth_run.h → birth_report.h): the grasps of one layout, each
// followed (if the robot's own verdict is success) by the "birth of an object" phase, scored against ground truth
// (docs/objectbirth.md, "Scoring") → one BirthRun per grasp. Evaluation only: it links the simulator.
// Contract: RunBirthGrasps() takes options that passed ValidateBirthOptions() and its scenario; it throws naming
// the scenario on an unknown --grasp or a scenario without grasps, before any trial runs. Each grasp's own files
// (<out_dir>/<scene>_<grasp>/: model.ply, birth.json, frames/frame_NN.png, the video) are added to *files as the
// grasp finishes (so its frames are not kept twice); nothing is written to disk here (birth_report.h commits).
#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include "evaluation/birth_spec.h"
#include "reporting/output_files.h"

namespace tb {

// The referee's scores of the accumulated model after one frame.
struct BirthFrameScore {
  int frame = 0, model = 0, on_object = 0, background_in_model = 0, background_decided = 0, gripper_in_model = 0;
  double precision = 0, background_rejection = 0, coverage = 0;
  int truth_edges = 0;
  int round_edges = 0;                            // of truth_edges: occluding contours of round surfaces
  double coverage_round = 0, coverage_rigid = 0;  // coverage of those, and of all other true edges
  // Coverage in the segment reading (birth_coverage.h): a true edge point is covered iff it lies within
  // the tolerance of a model primitive's segment, its centre ± ρ/2 px (at its depth) along its 3D
  // orientation; `coverage` is the point reading (the primitive's centre).
  double coverage_segment = 0;
};

// One grasp of the layout and its birth phase (ran = false: no birth phase; outcome and error say why).
// NOLINTNEXTLINE(bugprone-exception-escape): implicit move; the throw is inside nlohmann::json's noexcept move
struct BirthRun {
  std::string grasp, target, outcome, error;
  bool calibrated = false;  // hand-eye estimated
  int corners_seen = 0;
  double calib_mm = 0, calib_deg = 0, calib_rms_mm = 0;
  bool ran = false;
  int frames = 0, model = 0;
  double turned_deg = 0, front_end_ms = 0, accumulate_ms = 0;
  BirthFrameScore last, last_base;
  nlohmann::json detail;  // birth.json of the grasp (ran only)
  // BirthOptions::merge, a later grasp of an object already born: the merge with the first one's model
  // (empty otherwise; its fields in docs/objectbirth.md "Two grasps").
  nlohmann::json merge;
};

std::vector<BirthRun> RunBirthGrasps(const BirthOptions& o, const Scenario& scenario, reporting::OutputFiles* files);

// Distance [m] from world point p to the visible surface of body `body` (geoms of groups 0–2; box,
// sphere, capsule and cylinder exact, ellipsoid approximated by its radial scaling); +inf if the body
// has none of these.
double BodySurfaceDistance(const mjModel* m, const mjData* d, int body, const Eigen::Vector3d& p_W);

}  // namespace tb
