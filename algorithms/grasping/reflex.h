// The grasping reflex as one pure pipeline (docs/grasping.md): 3D edge primitives → grasp
// primitives → small and large groups → filter modes → one EGA chosen per emitted pair → plans.
// No GL, no MuJoCo, no device calls: campaign/ega_source.cc captures and perceives, then calls this;
// tests feed it hand-made primitives.
//
// Stages
//  1. Input (ReflexInputFromStereo): the front end's 3D primitives in the world frame (X_WC1 of the
//     calibration: the robot's hand-eye calibration), those inside the workspace if one is given
//     (embodiment: the arm cannot reach the rest, which are mostly mismatched background contours),
//     and the candidate links: two 3D primitives whose left 2D primitives are linked in the left
//     image's grouping and whose right 2D primitives are linked (or the same) in the right image's.
//  2. Groups (grasp_groups.h): small groups = 3D-collinear neighbourhoods, large groups = their union
//     cut at curvature breaks; MarkLargeGroups(min_group_size).
//  3. Hypotheses (ega_filters.h) for each of the eight filter modes: all counted (Table II), the
//     executed ones kept.
//  4. One EGA per emitted pair (ChooseEga, rule "fit"), so every pair of the population is tested once.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "algorithms/grasping/ega.h"
#include "algorithms/grasping/ega_filters.h"
#include "algorithms/grasping/grasp_groups.h"
#include "algorithms/perception/stereo_front_end.h"

namespace tb {

// What the reflex perceived, world frame.
struct ReflexInput {
  std::vector<GraspPrimitive> primitives;  // group / large_group / id are set by the pipeline
  std::vector<std::pair<int, int>> links;  // candidate links (indices into primitives)
  std::vector<int> source;                 // primitives[k] came from perception.primitives[source[k]]
  // Per primitive, its left-image orientation as (cos θ, sin θ, 0): contour turning is measured on it
  // (GraspGroupParams::max_turn_deg); empty: on the 3D directions.
  std::vector<Eigen::Vector3d> image_direction;
};

// Stage 1. workspace: keep only primitives inside it (nullopt: keep all). reliable_depth_only: drop
// 3D primitives whose depth stereo cannot fix (Primitive3D::depth_reliable false: contours near the
// epipolar direction), so no grasp is planned on a guessed depth.
ReflexInput ReflexInputFromStereo(const StereoPerception& perception, const StereoCalibration& calibration,
                                  const std::optional<Eigen::AlignedBox3d>& workspace, bool reliable_depth_only = true);

// The gripper's volume for the embodiment check of ChooseEga, TCP frame [m] (models/gripper: fingers
// 20 mm wide from the palm face 45 mm behind the TCP to 15 mm beyond it, 12 mm thick outside the
// pad faces at ±δ/2 (pads 6 mm); palm 60 × 150 × 40 mm behind the palm face).
struct GripperEnvelope {
  double finger_half_x = 0.010, finger_thickness = 0.018, palm_face = 0.045, tip = 0.015;
  double palm_half_x = 0.030, palm_half_y = 0.075, palm_depth = 0.040;
};

// How one EGA is chosen per pair (docs/grasping.md "The rule that picks one EGA per pair").
enum class EgaChoice : std::uint8_t {
  kFit,    // "fit": the pair's EGAs that approach from above first (EGA5 if the two edges face each
           // other across a separation the open jaws span, EGA1 on the higher edge, EGA1 on the
           // other, EGA3 likewise, EGA2, EGA4), then side approaches (EGA5 if it fits, EGA3, EGA1);
           // a choice whose gripper would go below the support plane gives way to the next feasible
           // one (reflex.cc ChooseEga)
  kFirst,  // the pair's first hypothesis (EGA1 on Π_1): a rule that ignores the geometry, for comparison
};
const char* ToString(EgaChoice c);  // "fit", "first"
bool ParseEgaChoice(const std::string& text, EgaChoice* out);

struct ReflexParams {
  EgaParams ega;
  FilterParams filter;
  GraspGroupParams groups;
  int min_group_size = 5;  // MarkLargeGroups: a large group has at least this many primitives
  EgaChoice choice = EgaChoice::kFit;
  // The separations EGA5 is chosen for: the pair must fit between the open jaws with clearance
  // (wide_opening − 2·8 mm, as FilterParams::max_pair_distance) and be wider than a pinch's opening
  // (a narrower pair is one structure a pinch takes: EGA1).
  double wide_min = 0.040, wide_max = 0.084;
  double wide_min_sine = 0.7071067811865476;  // both edges at least 45° off the joining line
  double upright_cos = 0.7071067811865476;    // "from above": the approach within 45° of straight down
  // The support plane the objects stand on (world z [m]): the work cell's table, which the robot
  // knows as part of its embodiment (its workspace). A hypothesis whose gripper envelope would reach
  // below floor_z + floor_clearance at the grasp or pre-grasp pose is infeasible for ChooseEga.
  double floor_z = 0.0, floor_clearance = 0.003;
  double pregrasp_distance = 0.10;  // m, as the executor's (ExecutionParams::pregrasp_distance)
  GripperEnvelope gripper;
  void ValidateOrThrow() const;  // throws std::invalid_argument naming ReflexParams.<field>
};

// The eight filter modes of Table II in the paper's column order:
// none, pl, col, pl+col, gr, gr+pl, gr+col, gr+pl+col.
const std::array<FilterMode, 8>& TableTwoModes();

struct ModePlan {
  FilterMode mode;
  HypothesisSet set;              // pairs and their (up to 8) hypotheses
  std::vector<PairPlane> planes;  // per pair: its plane (PlaneFromPair)
  std::vector<int> chosen;        // per pair: index into set.hypotheses of the EGA that is executed
  std::vector<bool> feasible;     // per pair: the chosen EGA passed the embodiment check
};

struct ReflexPlan {
  ReflexInput input;  // with groups set
  GraspGroups groups;
  int large_groups = 0;
  std::array<GenerationCounts, 8> counts;  // TableTwoModes() order
  std::vector<ModePlan> modes;             // the executed modes, in the order asked
};

class ReflexPipeline {
 public:
  explicit ReflexPipeline(const ReflexParams& params);  // validates (throws std::invalid_argument)
  // Stages 2–4 on `input` (consumed). executed: the modes whose pairs are kept and chosen from.
  ReflexPlan Plan(ReflexInput input, const std::vector<FilterMode>& executed) const;
  // Stage 4 for one pair: index (into h[0, count)) of the EGA rule `choice` picks; *feasible says
  // whether it passed the embodiment check. a, b: the pair's primitives (Π_1, Π_2).
  int ChooseEga(const GraspPrimitive& a, const GraspPrimitive& b, const PairPlane& plane, const GraspHypothesis* h,
                int count, bool* feasible) const;
  // The embodiment check: the gripper envelope at the TCP pose and at the pre-grasp stays above the
  // support plane.
  bool AboveFloor(const GraspHypothesis& h) const;
  const ReflexParams& params() const { return params_; }

 private:
  ReflexParams params_;
  HypothesisGenerator generator_;
};

}  // namespace tb
