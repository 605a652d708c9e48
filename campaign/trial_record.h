// One executed trial, as stored (one row per trial) and reported, and VisitTrialFields: the one
// description of its fields that the results store (schema, INSERT, SELECT), the shard merge, the
// trial runner (a duplicate's result) and the tests' comparator all read.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "algorithms/grasping/outcome.h"

namespace tb {

struct TrialRecord {
  int64_t campaign_id = 0;
  int trial_index = 0;  // 0..total-1 = layout_index * grasp_count + grasp_index
  int layout_index = 0;
  int grasp_index = 0;
  uint64_t trial_seed = 0;  // seed of this trial's layout randomisation
  std::string scene;        // scene file name (stem) for per-scene tables
  std::string grasp_name;
  std::string grasp_type;
  std::string target;                       // object body meant to be lifted
  std::string layout_json;                  // initial object poses after settling: {"body":[x,y,z,qw,qx,qy,qz],...}
  Eigen::Vector3d grasp_position{0, 0, 0};  // world, m
  Eigen::Vector4d grasp_quat{1, 0, 0, 0};   // world, w x y z
  double opening = 0.0;                     // m

  // Generated hypothesis (campaign/ega_source.h): "" / -1 / 0 for scripted grasps. The EGA type
  // ("EGA1" … "EGA5") is grasp_type.
  std::string filter_mode;              // filter mode the pair was drawn from, e.g. "gr+pl"
  int ega_variant = -1;                 // 0: Π_i is the pair's first primitive, 1: its second
  int pair_rank = -1;                   // k-th pair drawn in this mode for this layout (0-based)
  int pair_index = -1;                  // the pair's index in the mode's generator output
  int prim_i = -1, prim_j = -1;         // the pair's primitives (index in the layout's 3D primitive list)
  Eigen::Vector3d prim_i_pos{0, 0, 0};  // their positions, world, m
  Eigen::Vector3d prim_j_pos{0, 0, 0};
  std::string plan_info;  // JSON describing the layout's plan (GraspSource::LayoutInfo), or ""

  // Robot's verdict and its evidence.
  Outcome outcome = Outcome::kSimError;
  std::string stop_reason;         // why the approach stopped (devices/motion.h MoveStop)
  double width_after_close = 0.0;  // m
  double width_final = 0.0;        // m, at the end of the hold
  double approach_travel = 0.0;    // m travelled in the guarded approach
  double peak_force = 0.0;         // N, largest wrist contact force in the approach

  // Ground truth (scoring only).
  bool gt_lifted = false;
  bool gt_held = false;
  bool gt_success = false;
  double gt_lift = 0.0;  // m, target rise at the end of the hold
  double gt_slip = 0.0;  // m, target motion relative to the TCP during the hold

  // Cost.
  double sim_time = 0.0;   // s simulated
  double wall_time = 0.0;  // s
  int64_t steps = 0;       // mj_step calls
  double step_time = 0.0;  // s spent inside mj_step
  std::string error;       // sim_error / unreachable detail
};

// What VisitTrialFields tells about one field.
enum TrialFieldFlags : unsigned {
  kTrialKey = 1u << 0,              // the store's id of the row's campaign: not part of the trial itself
  kTrialResult = 1u << 1,           // given by the execution and the referee: a duplicate grasp copies it
  kTrialTiming = 1u << 2,           // a measured time: differs between two runs of the same trial
  kTrialJsonWithTimings = 1u << 3,  // a JSON object whose "ms" member holds timings
};

struct TrialField {
  const char* name;  // the TrialRecord member
  // Its column in the store's trials table: SQL type and constraints, and a comment for the schema
  // (nullptr: none). A vector field has one column per component, named in `columns`.
  const char* sql;
  unsigned flags = 0;
  const char* comment = nullptr;
  std::array<const char*, 4> columns{};
  int column_count() const {
    int n = 0;
    while (n < 4 && columns[static_cast<size_t>(n)] != nullptr) ++n;
    return n == 0 ? 1 : n;
  }
  const char* column(int i) const { return columns[0] == nullptr ? name : columns[static_cast<size_t>(i)]; }
};

// Calls v(field, r.member...) for every TrialRecord member, in the store's column order, with the
// same member of each record passed (one record to read or write it, two to compare or copy). A new
// TrialRecord field is added here and nowhere else; its column follows (a schema change: bump
// ResultsStore::kSchemaVersion and migrate).
template <class V, class... R>
void VisitTrialFields(V&& v, R&... r) {
  constexpr const char* kInt = "INTEGER NOT NULL";
  constexpr const char* kText = "TEXT NOT NULL";
  constexpr const char* kReal = "REAL";
  v(TrialField{"campaign_id", "INTEGER NOT NULL REFERENCES campaigns(id)", kTrialKey}, r.campaign_id...);
  v(TrialField{"trial_index", kInt}, r.trial_index...);
  v(TrialField{"layout_index", kInt}, r.layout_index...);
  v(TrialField{"grasp_index", kInt}, r.grasp_index...);
  v(TrialField{"trial_seed", kText, 0, "uint64 as decimal text"}, r.trial_seed...);
  v(TrialField{"scene", kText}, r.scene...);
  v(TrialField{"grasp_name", kText}, r.grasp_name...);
  v(TrialField{"grasp_type", kText}, r.grasp_type...);
  v(TrialField{"target", kText, kTrialResult}, r.target...);
  v(TrialField{"layout_json", kText}, r.layout_json...);
  v(TrialField{"grasp_position", kReal, 0, "grasp position, world, m", {"gx", "gy", "gz"}}, r.grasp_position...);
  v(TrialField{"grasp_quat", kReal, 0, "grasp orientation, world", {"qw", "qx", "qy", "qz"}}, r.grasp_quat...);
  v(TrialField{"opening", kReal}, r.opening...);
  v(TrialField{"filter_mode", kText, 0, "generated grasps: the filter mode of the pair (\"\" scripted)"},
    r.filter_mode...);
  v(TrialField{"ega_variant", kInt}, r.ega_variant...);
  v(TrialField{"pair_rank", kInt}, r.pair_rank...);
  v(TrialField{"pair_index", kInt}, r.pair_index...);
  v(TrialField{"prim_i", kInt}, r.prim_i...);
  v(TrialField{"prim_j", kInt}, r.prim_j...);
  v(TrialField{"prim_i_pos", kReal, 0, "primitive i position, world, m", {"pix", "piy", "piz"}}, r.prim_i_pos...);
  v(TrialField{"prim_j_pos", kReal, 0, "primitive j position, world, m", {"pjx", "pjy", "pjz"}}, r.prim_j_pos...);
  v(TrialField{"plan_info", kText, kTrialJsonWithTimings, "the grasp source's JSON for the layout (\"\" scripted)"},
    r.plan_info...);
  v(TrialField{"outcome", kText, kTrialResult, "ToString(Outcome)"}, r.outcome...);
  v(TrialField{"stop_reason", kText, kTrialResult}, r.stop_reason...);
  v(TrialField{"width_after_close", kReal, kTrialResult}, r.width_after_close...);
  v(TrialField{"width_final", kReal, kTrialResult}, r.width_final...);
  v(TrialField{"approach_travel", kReal, kTrialResult}, r.approach_travel...);
  v(TrialField{"peak_force", kReal, kTrialResult}, r.peak_force...);
  v(TrialField{"gt_lifted", kInt, kTrialResult}, r.gt_lifted...);
  v(TrialField{"gt_held", kInt, kTrialResult}, r.gt_held...);
  v(TrialField{"gt_success", kInt, kTrialResult}, r.gt_success...);
  v(TrialField{"gt_lift", kReal, kTrialResult}, r.gt_lift...);
  v(TrialField{"gt_slip", kReal, kTrialResult}, r.gt_slip...);
  v(TrialField{"sim_time", kReal}, r.sim_time...);
  v(TrialField{"wall_time", kReal, kTrialTiming}, r.wall_time...);
  v(TrialField{"steps", kInt}, r.steps...);
  v(TrialField{"step_time", kReal, kTrialTiming}, r.step_time...);
  v(TrialField{"error", kText, kTrialResult}, r.error...);
}

}  // namespace tb
