// Stage 1 of the birth stack (birth_spec.h → birth_run.h → birth_report.h): the options of `testbed birth`.
// Contract: ValidateBirthOptions() throws std::invalid_argument / std::runtime_error naming the option or file,
// before anything runs, and returns the scenario (LoadScenario), whose layout count it has checked.
#pragma once

#include <string>
#include <vector>

#include "algorithms/objectbirth/hand_eye.h"
#include "algorithms/objectbirth/object_birth.h"
#include "algorithms/perception/stereo_front_end.h"
#include "campaign/campaign_spec.h"

namespace tb {

// A parameter study on the same frames (`testbed birth --variant`): another accumulator fed every frame
// of the run beside the default one, scored by the referee like it.
struct BirthVariant {
  std::string name, spec;
  objectbirth::AccumulatorParams params;
};

// "NAME:key=value,key=value": `base` with the keys changed: r2d [px], t_theta [deg], keep (the
// confidence cut), margin [m] (the gripper boxes'), keep_unreliable (0/1), explain_nearest (0/1), disparity
// [px] (ConfirmationParams::disparity_px), compete (0/1), all_hypotheses (0/1), depth_agree [px], rescue,
// prune (0/1), siblings (0/1), generator (generator_min), generator_ray_tol [m], sweep (0/1).
// Throws std::invalid_argument naming the variant and the key on a bad spec.
BirthVariant ParseBirthVariant(const std::string& spec, const objectbirth::AccumulatorParams& base);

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
  // Merge the models of two grasps of the same object (docs/objectbirth.md "Two grasps"): each later
  // grasp's model is brought into the first grasp's TCP frame by the robot's own TCP poses at the two
  // closures (the object stood still on the table in between) and united with it; scored on the union
  // of both runs' true edges.
  bool merge = false;
  std::vector<std::string> variants;  // ParseBirthVariant specs, on the options' accumulator parameters
  // The referee's true edges as pixel-centre points at their pixel's depth, every boundary of the object
  // kept: the reading before 2026-12-25 (docs/objectbirth.md "Scoring"). Default: refined onto the exact
  // geometry, the gripper's contact outline left out.
  bool pixel_truth_edges = false;
};

// The checks of the options and the scenario file that need no simulator.
Scenario ValidateBirthOptions(const BirthOptions& o);

}  // namespace tb
