// The "ega" grasp source: reflex grasps from the robot's own stereo camera (spec 1 §2.4–2.7).
//
// Per layout (Plan): capture a stereo pair from robot.camera (the robot's eyes; never ground truth),
// run the StereoFrontEnd, move the 3D primitives to the world with the calibration's X_WC1 (the
// hand-eye calibration), build GraspPrimitives (large groups from the front end's left-image
// grouping, MarkLargeGroups(min_group_size); small groups = each primitive's collinear neighbours),
// count the hypotheses of all eight filter modes (Table II), and for each executed mode draw
// `pairs_per_mode` of its emitted pairs uniformly without replacement (seeded by `seed` and the
// layout seed) and execute ALL 8 EGAs of each.
//
// Counting (documented in README.md and in the report): the paper's "tested" unit is a primitive
// pair (its Table II grouped counts are 8 × Table I's tested counts). One pair = one tested grasp of
// Table I; it succeeds if at least one of its EGAs succeeds. The per-EGA success rate (one EGA drawn
// at random per pair) is reported beside it. Sampling the pairs uniformly makes both estimates
// unbiased for the population of pairs the mode emits, which the paper tested in full.
//
// Slots: slots() = |modes| × pairs_per_mode × 8. Plan() packs the drawn pairs mode by mode, pair by
// pair, the 8 EGAs in ega.h order, so a mode that emits fewer pairs leaves the LAST slots of the
// layout without a grasp (the trial runner records those as unreachable with "the grasp source
// produced no grasp for this slot"; the paper tables leave them out of "tested").
//
// generator.params (all optional; values as YAML scalars):
//   modes: "gr,gr+pl,gr+col,gr+pl+col"   executed filter modes (ega_filters.h names), comma-separated
//   pairs_per_mode: 2                    pairs drawn per mode and layout (>= 1)
//   seed: 1                              sampling seed (combined with the layout seed)
//   min_group_size: 5                    MarkLargeGroups' minimum large-group size (>= 1)
//   scale: 1                             front-end filter scale (PrimitiveParams::ForScale, 1..3)
//   min_conditioning: 0.02               ReconstructionParams::min_conditioning: drop 3D primitives whose
//                                        back-projected planes meet at less than asin(0.02): at our
//                                        0.85 m range and 0.12 m baseline (at most ≈ 0.14) these are
//                                        contours within ≈ 8° of the image rows, whose depth stereo
//                                        cannot fix (e.g. the table's far edge)
//   workspace_only: true                 keep only 3D primitives inside the arm's workspace
//                                        (robot.arm->limits(): the robot's own embodiment)
//   max_pinch_width: 0.02                Δ_min [m] (EgaParams::max_pinch_width), copied into each
//                                        pinch's verdict (R_ft)
//   grasp_depth: 0.02                    EgaParams::grasp_depth [m]: how far the fingertips pass the
//                                        grasped primitive along the approach
//   one_per_group_pair: true             FilterParams::one_per_group_pair
//   explain_layouts: 1                   layouts (from index 0) whose first trial of each EGA type
//                                        gets an explanation image, when the runner has a directory
//   explain_all: false                   every slot of those layouts gets one (for debugging)
// Unknown keys and bad values throw std::runtime_error "<scenario>: generator.params.<key>: expected
// ..., got ...".
//
// Plan info (LayoutInfo(), JSON, one object per layout, stored with every trial of the layout):
//   {"primitives": N (after the workspace clip), "primitives_2d": n_left, "primitives_3d": before it,
//    "groups": g, "large_groups": G,
//    "counts": {"<mode>": {"hypotheses", "pairs_emitted", "pairs_examined", "pairs_degenerate",
//               "pairs_rejected", "eligible", "groups", "group_pairs"}, ... all 8 modes},
//    "ms": {"capture", "perception", "generation", "total"}}
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/grasping/ega.h"
#include "algorithms/grasping/ega_filters.h"
#include "algorithms/perception/stereo_front_end.h"
#include "campaign/grasp_source.h"

namespace tb {

struct EgaSourceParams {
  std::vector<FilterMode> modes;  // executed; default gr, gr+pl, gr+col, gr+pl+col
  int pairs_per_mode = 2;
  uint64_t seed = 1;
  int min_group_size = 5;
  int scale = 1;
  double min_conditioning = 0.02;
  double max_pinch_width = 0.020;
  double grasp_depth = 0.020;
  bool one_per_group_pair = true;
  bool workspace_only = true;
  int explain_layouts = 1;
  bool explain_all = false;
  // Parses generator.params; `where` names the scenario file in messages.
  static EgaSourceParams FromParams(const std::map<std::string, std::string>& params, const std::string& where);
};

// The eight filter modes of Table II in the paper's column order:
// none, pl, col, pl+col, gr, gr+pl, gr+col, gr+pl+col.
const std::array<FilterMode, 8>& TableTwoModes();

// One executed hypothesis of a layout, with the geometry the explanation image shows.
struct EgaSlot {
  FilterMode mode;
  int pair_rank = 0;  // k-th drawn pair of the mode in this layout
  PairRecord pair;    // indices into EgaLayout::primitives, and the pair's index in the mode's output
  int pair_index = 0;
  PairPlane plane;
  GraspHypothesis hypothesis;
};

// Everything Plan() saw and decided for one layout.
struct EgaLayout {
  cv::Mat left;  // rectified left image (BGR) the primitives came from
  StereoCalibration calibration;
  std::vector<GraspPrimitive> primitives;  // world frame
  std::vector<EgaSlot> slots;              // executed, in slot order
  std::array<GenerationCounts, 8> counts;  // TableTwoModes() order
  int primitives_2d = 0, primitives_3d = 0, groups = 0, large_groups = 0;  // 3d: before the workspace clip
  double capture_ms = 0, perception_ms = 0, generation_ms = 0;
};

class EgaGraspSource : public GraspSource {
 public:
  // Throws std::runtime_error naming the scenario file and generator.params field on bad params.
  explicit EgaGraspSource(const Scenario& scenario);
  ~EgaGraspSource() override;

  std::string name() const override { return "ega"; }
  int slots() const override;
  bool needs_camera() const override { return true; }
  void SetLayout(int layout_index, uint64_t layout_seed) override;
  // Uses robot.camera only (the view is ignored: no ground truth). Throws std::runtime_error if the
  // robot has no camera or the capture fails.
  std::vector<PlannedGrasp> Plan(Robot& robot, const ExperimenterView& view) override;
  std::string LayoutInfo() const override { return layout_info_; }
  bool WantsExplanation(int slot) const override;
  void Explain(int slot, const TrialRecord& record, const cv::Mat& end_left, const std::string& path) override;

  const EgaSourceParams& params() const { return params_; }
  const EgaLayout& layout() const { return layout_; }

 private:
  void Perceive(Robot& robot);

  EgaSourceParams params_;
  std::string where_;
  EgaParams ega_;
  FilterParams filter_;
  std::unique_ptr<HypothesisGenerator> generator_;
  std::unique_ptr<StereoFrontEnd> front_end_;  // made at the first Plan(), from the camera's calibration
  SmallGroups small_;
  HypothesisSet set_;  // reused between modes and layouts
  double pregrasp_distance_ = 0.1;
  cv::Mat map_lx_, map_ly_, map_rx_, map_ry_;  // rectification maps (empty: images are rectified)
  bool maps_ready_ = false;
  int layout_index_ = 0;
  uint64_t layout_seed_ = 0;
  EgaLayout layout_;
  std::string layout_info_;
  std::vector<int> explain_slots_;  // slots of the current layout that get an image
};

// Draws the explanation image of one slot: the left view with all primitives (thin), the pair (thick),
// its plane (outline and normal arrow), the planned TCP (axes, finger outlines, pre-grasp and
// approach line), beside `end_left` (a frame after the trial), with a caption. BGR, CV_8UC3.
cv::Mat DrawExplanation(const EgaLayout& layout, const EgaSlot& slot, const EgaParams& ega,
                        double pregrasp_distance, const cv::Mat& end_left, const std::string& caption);

// Projects a world point into the rectified left image of `calibration`; false if behind the camera.
bool ProjectToLeft(const StereoCalibration& calibration, const Eigen::Vector3d& X_W, cv::Point2d* px);

}  // namespace tb
