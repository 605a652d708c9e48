// The "ega" grasp source: reflex grasps from the robot's own stereo camera (docs/grasping.md).
//
// Per layout (Plan): capture a stereo pair from robot.camera (the robot's eyes; never ground truth),
// run the StereoFrontEnd, and hand its 3D primitives to the ReflexPipeline
// (algorithms/grasping/reflex.h: world frame through the calibration's X_WC1, workspace clip, 3D
// groups, the eight filter modes, one EGA chosen per emitted pair). This file only adapts that pure
// pipeline to trials: slots, sampling, plan info and explanation images.
//
// What is executed, per executed filter mode (the paper tested every pair its grouped modes emit):
//   - "chosen": every emitted pair (up to max_pairs; a larger population is sampled uniformly,
//     seeded, and the report says so) with the ONE EGA the pipeline's rule chose: Table I's headline;
//   - "all8": all_eight_pairs pairs drawn uniformly (seeded) with all 8 of their EGAs: the "any of 8"
//     and "random EGA" readings and the per-EGA-type table. The chosen EGA of such a pair is the same
//     grasp and is run once (the trial runner reuses identical grasps of a layout).
// Slots: each executed mode owns a block of max_pairs + 8·all_eight_pairs slots, modes in `modes`
// order; in a block, slot r < max_pairs is the chosen EGA of the r-th pair (emitted order), and slot
// max_pairs + 8k + e is EGA e (ega.h order) of the k-th drawn pair. Slots a mode leaves unused are
// PlannedGrasp::none: no trial, no physics (the report counts them as empty slots).
//
// generator.params (all optional; values as YAML scalars):
//   modes: "gr,gr+pl,gr+col,gr+pl+col"   executed filter modes (ega_filters.h names), comma-separated
//   max_pairs: 300                       pairs per mode and layout executed with their chosen EGA (>= 1)
//   all_eight_pairs: 2                   pairs per mode and layout executed with all 8 EGAs (>= 0)
//   seed: 1                              sampling seed (combined with the layout seed)
//   choice: fit                          ReflexParams::choice: fit | first
//   normal_sign: camera                  EgaParams::normal_sign: camera | as_computed (the paper's ∇(p))
//   min_group_size: 5                    MarkLargeGroups' minimum large-group size (>= 1)
//   group_max_turn_deg: 60               GraspGroupParams::max_turn_deg
//   group_min_collinearity: 0.8          GraspGroupParams::min_collinearity
//   scales: 1                            front-end filter scales of [P] (PrimitiveParams::ForScale): one
//                                        (1, 2 or 3) or several, e.g. 1,2,3, each processed on its own
//                                        and concatenated (StereoFrontEndParams::scales); `scale: S`
//                                        is the same as `scales: S`
//   min_conditioning: 0.02               ReconstructionParams::min_conditioning: drop 3D primitives whose
//                                        back-projected planes meet at less than asin(0.02) (contours
//                                        within ≈ 8° of the image rows: stereo cannot fix their depth)
//   workspace_only: true                 keep only 3D primitives inside the arm's workspace
//   reliable_depth_only: true            drop 3D primitives whose depth stereo cannot fix
//                                        (Primitive3D::depth_reliable: contours within 20° of the rows)
//   max_pinch_width: 0.02                Δ_min [m] (EgaParams::max_pinch_width), copied into each
//                                        pinch's verdict (R_ft)
//   grasp_depth: 0.02                    EgaParams::grasp_depth [m]
//   max_pair_distance: 0.084             FilterParams::max_pair_distance [m] (0: off)
//   min_coplanarity: 0.9                 FilterParams::min_coplanarity (pl holds iff cop >= this)
//   min_cocolority: 0.9                  FilterParams::min_cocolority (col holds iff coc >= this)
//   floor_z: 0                           ReflexParams::floor_z [m]: the table the robot works on
//   one_per_group_pair: true             FilterParams::one_per_group_pair
//   explain_layouts: 1                   layouts (from index 0) whose first trial of each EGA type
//                                        gets an explanation image, when the runner has a directory
//   explain_all: false                   every slot of those layouts gets one (for debugging)
// Unknown keys and bad values throw std::runtime_error "<scenario>: generator.params.<key>: expected
// ..., got ...".
//
// Plan info (LayoutInfo(), JSON, one object per layout, stored with every trial of the layout):
//   {"primitives": N (after the workspace clip), "primitives_2d": n_left, "primitives_3d": before it,
//    "links": candidate links, "groups": g, "large_groups": G,
//    "counts": {"<mode>": {"hypotheses", "pairs_emitted", "pairs_examined", "pairs_degenerate",
//               "pairs_rejected", "eligible", "groups", "group_pairs"}, ... all 8 modes},
//    "slots": {"max_pairs": P, "all_eight_pairs": K, "modes": ["gr", ...]},
//    "population": {"<mode>": pairs emitted}, "sampled": {"<mode>": true if population > max_pairs},
//    "infeasible": {"<mode>": pairs whose chosen EGA failed the embodiment check},
//    "oracle": true (only for the oracle ablation, evaluation/oracle_source.h),
//    "ms": {"capture", "perception", "generation", "total"}}
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/grasping/ega.h"
#include "algorithms/grasping/ega_filters.h"
#include "algorithms/grasping/reflex.h"
#include "algorithms/perception/stereo_front_end.h"
#include "campaign/grasp_source.h"
#include "devices/drivers/stereo_rectifier.h"

namespace tb {

struct EgaSourceParams {
  std::vector<FilterMode> modes;  // executed; default gr, gr+pl, gr+col, gr+pl+col
  int max_pairs = 300;
  int all_eight_pairs = 2;
  uint64_t seed = 1;
  std::vector<int> scales{1};
  double min_conditioning = 0.02;
  bool workspace_only = true;
  bool reliable_depth_only = true;
  int explain_layouts = 1;
  bool explain_all = false;
  ReflexParams reflex;  // choice, normal_sign, groups, min_group_size, grasp_depth, ...
  // Parses generator.params; `where` names the scenario file in messages.
  static EgaSourceParams FromParams(const std::map<std::string, std::string>& params, const std::string& where);
  int block() const { return max_pairs + kEgasPerPair * all_eight_pairs; }  // slots per mode
};

// One executed hypothesis of a layout, with the geometry the explanation image shows.
struct EgaSlot {
  FilterMode mode;
  bool all_eight = false;  // one of the all-8 sample (else the pair's chosen EGA)
  int pair_rank = 0;       // rank of the pair: its index in the mode's output (chosen) or in the all-8 draw
  PairRecord pair;         // indices into EgaLayout::primitives, and the pair's index in the mode's output
  int pair_index = 0;
  PairPlane plane;
  GraspHypothesis hypothesis;
};

// Everything Plan() saw and decided for one layout.
struct EgaLayout {
  cv::Mat left;  // rectified left image (BGR) the primitives came from
  StereoCalibration calibration;
  std::vector<GraspPrimitive> primitives;  // world frame
  std::vector<EgaSlot> slots;              // by slot (slots[k].hypothesis.pair < 0: empty slot)
  std::array<GenerationCounts, 8> counts;  // TableTwoModes() order
  int primitives_2d = 0, primitives_3d = 0, groups = 0, large_groups = 0;  // 3d: before the workspace clip
  double capture_ms = 0, perception_ms = 0, generation_ms = 0;
};

// Adjusts the reflex input between perception and grouping (the oracle ablation replaces the
// perceived geometry by ground truth; evaluation/oracle_source.h). perception: the front end's output.
using ReflexInputHook =
    std::function<void(const StereoPerception& perception, const StereoCalibration& calibration, ReflexInput* input)>;

class EgaGraspSource : public RobotGraspSource {
 public:
  // Throws std::runtime_error naming the scenario file and generator.params field on bad params.
  explicit EgaGraspSource(const Scenario& scenario);
  ~EgaGraspSource() override;

  std::string name() const override { return "ega"; }
  int slots() const override;
  bool needs_camera() const override { return true; }
  void SetLayout(int layout_index, uint64_t layout_seed) override;
  // Uses robot.camera only. Throws std::runtime_error if the robot has no camera or the capture fails.
  std::vector<PlannedGrasp> Plan(Robot& robot) override;
  std::string LayoutInfo() const override { return layout_info_; }
  bool WantsExplanation(int slot) const override;
  void Explain(int slot, const TrialRecord& record, const cv::Mat& end_left, const std::string& path) override;

  // Called on every layout's input before grouping (empty: none). `variant` names the hook in the plan
  // info's "variant", so its trials get their own Table I rows ("plate [variant]"); the default
  // "oracle" also sets the plan info's "oracle" flag (the oracle ablation).
  void set_input_hook(ReflexInputHook hook, std::string variant = "oracle") {
    hook_ = std::move(hook);
    hook_variant_ = std::move(variant);
  }

  const EgaSourceParams& params() const { return params_; }
  const EgaLayout& layout() const { return layout_; }

 private:
  StereoPerception Perceive(Robot& robot);

  EgaSourceParams params_;
  std::string where_;
  std::unique_ptr<ReflexPipeline> pipeline_;
  std::unique_ptr<StereoFrontEnd> front_end_;  // made at the first Plan(), from the camera's calibration
  double pregrasp_distance_ = 0.1;
  StereoRectifier rectifier_;  // the identity when the camera's images are rectified already
  int layout_index_ = 0;
  uint64_t layout_seed_ = 0;
  EgaLayout layout_;
  std::string layout_info_;
  std::vector<int> explain_slots_;  // slots of the current layout that get an image
  ReflexInputHook hook_;
  std::string hook_variant_ = "oracle";
};

// Draws the explanation image of one slot: the left view with all primitives (thin), the pair (thick),
// its plane (outline and normal arrow), the planned TCP (axes, finger outlines, pre-grasp and
// approach line), beside `end_left` (a frame after the trial), with a caption. BGR, CV_8UC3.
cv::Mat DrawExplanation(const EgaLayout& layout, const EgaSlot& slot, const EgaParams& ega, double pregrasp_distance,
                        const cv::Mat& end_left, const std::string& caption);

// Projects a world point into the rectified left image of `calibration`; false if behind the camera.
bool ProjectToLeft(const StereoCalibration& calibration, const Eigen::Vector3d& X_W, cv::Point2d* px);

}  // namespace tb
