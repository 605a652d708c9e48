// Test helper shared by tests/apps/test_cli.cc and tests/campaign/test_campaign_runner.cc: compares
// two stored trials field by field, bitwise for doubles, leaving out what legitimately differs
// between two runs of the same scenario (campaign_id, the timings wall_time and step_time, and the
// "ms" timings inside plan_info).
// Returns "" when equal, else a description of the first differing field, so a failing CHECK shows
// which trial and field broke.
#pragma once

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/results_store.h"
#include "campaign/trial_record.h"

namespace tb::testing {

// Tripwire (as in campaign/results_store.cc): a field added to TrialRecord must be compared below.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(tb::TrialRecord) == 560, "TrialRecord changed: compare the new field in trial_compare.h");
#endif

inline uint64_t Bits(double v) {
  uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// plan_info without its timings (the "ms" member), which differ between runs like wall_time.
inline std::string WithoutTimings(const std::string& plan_info) {
  if (plan_info.empty()) return plan_info;
  nlohmann::json j = nlohmann::json::parse(plan_info, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return plan_info;
  j.erase("ms");
  return j.dump();
}

inline std::string Hex(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v << " (0x" << std::hex << Bits(v) << ")";
  return o.str();
}

// "" if every non-timing field of a and b is identical.
inline std::string DiffTrials(const tb::TrialRecord& a, const tb::TrialRecord& b) {
  std::ostringstream d;
  const std::string where = "trial " + std::to_string(a.trial_index) + ": ";
  auto num = [&](const char* name, double x, double y) {
    if (Bits(x) != Bits(y) && d.tellp() == 0) d << where << name << ": " << Hex(x) << " vs " << Hex(y);
  };
  auto str = [&](const char* name, const std::string& x, const std::string& y) {
    if (x != y && d.tellp() == 0) d << where << name << ": '" << x << "' vs '" << y << "'";
  };
  auto integer = [&](const char* name, int64_t x, int64_t y) {
    if (x != y && d.tellp() == 0) d << where << name << ": " << x << " vs " << y;
  };
  integer("trial_index", a.trial_index, b.trial_index);
  integer("layout_index", a.layout_index, b.layout_index);
  integer("grasp_index", a.grasp_index, b.grasp_index);
  if (a.trial_seed != b.trial_seed && d.tellp() == 0)
    d << where << "trial_seed: " << a.trial_seed << " vs " << b.trial_seed;
  str("scene", a.scene, b.scene);
  str("grasp_name", a.grasp_name, b.grasp_name);
  str("grasp_type", a.grasp_type, b.grasp_type);
  str("target", a.target, b.target);
  str("layout_json", a.layout_json, b.layout_json);
  for (int i = 0; i < 3; ++i) num("grasp_position", a.grasp_position[i], b.grasp_position[i]);
  for (int i = 0; i < 4; ++i) num("grasp_quat", a.grasp_quat[i], b.grasp_quat[i]);
  num("opening", a.opening, b.opening);
  str("filter_mode", a.filter_mode, b.filter_mode);
  integer("ega_variant", a.ega_variant, b.ega_variant);
  integer("pair_rank", a.pair_rank, b.pair_rank);
  integer("pair_index", a.pair_index, b.pair_index);
  integer("prim_i", a.prim_i, b.prim_i);
  integer("prim_j", a.prim_j, b.prim_j);
  for (int i = 0; i < 3; ++i) num("prim_i_pos", a.prim_i_pos[i], b.prim_i_pos[i]);
  for (int i = 0; i < 3; ++i) num("prim_j_pos", a.prim_j_pos[i], b.prim_j_pos[i]);
  str("plan_info", WithoutTimings(a.plan_info), WithoutTimings(b.plan_info));
  integer("outcome", static_cast<int>(a.outcome), static_cast<int>(b.outcome));
  str("stop_reason", a.stop_reason, b.stop_reason);
  num("width_after_close", a.width_after_close, b.width_after_close);
  num("width_final", a.width_final, b.width_final);
  num("approach_travel", a.approach_travel, b.approach_travel);
  num("peak_force", a.peak_force, b.peak_force);
  integer("gt_lifted", a.gt_lifted, b.gt_lifted);
  integer("gt_held", a.gt_held, b.gt_held);
  integer("gt_success", a.gt_success, b.gt_success);
  num("gt_lift", a.gt_lift, b.gt_lift);
  num("gt_slip", a.gt_slip, b.gt_slip);
  num("sim_time", a.sim_time, b.sim_time);
  integer("steps", a.steps, b.steps);
  str("error", a.error, b.error);
  return d.str();
}

// "" if both lists hold the same trials (same count, same order, DiffTrials equal).
inline std::string DiffTrialLists(const std::vector<tb::TrialRecord>& a, const std::vector<tb::TrialRecord>& b) {
  if (a.size() != b.size()) {
    return "trial counts differ: " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string d = DiffTrials(a[i], b[i]);
    if (!d.empty()) return d;
  }
  return "";
}

// "" if the campaign rows agree on everything but id and created_at.
inline std::string DiffCampaigns(const tb::CampaignInfo& a, const tb::CampaignInfo& b) {
  if (a.name != b.name) return "name: " + a.name + " vs " + b.name;
  if (a.scenario_yaml != b.scenario_yaml) return "scenario_yaml differs";
  if (a.scenario_hash != b.scenario_hash) return "scenario_hash: " + a.scenario_hash + " vs " + b.scenario_hash;
  if (a.code_version != b.code_version) return "code_version: " + a.code_version + " vs " + b.code_version;
  if (a.seed != b.seed) return "seed differs";
  if (a.scene != b.scene) return "scene: " + a.scene + " vs " + b.scene;
  if (a.total_trials != b.total_trials) return "total_trials differs";
  if (a.finished != b.finished) return "finished differs";
  if (a.shard_index != b.shard_index || a.shard_count != b.shard_count) return "shard differs";
  return "";
}

}  // namespace tb::testing
