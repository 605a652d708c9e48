// Test helper shared by tests/apps/test_cli.cc and tests/campaign/test_campaign_run.cc: compares
// two stored trials field by field, bitwise for doubles, leaving out what legitimately differs
// between two runs of the same scenario (campaign_id, the timings wall_time and step_time, and the
// "ms" timings inside plan_info), as campaign/trial_record.h's VisitTrialFields marks them.
// Returns "" when equal, else a description of the first differing field, so a failing CHECK shows
// which trial and field broke.
#pragma once

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/results_store.h"
#include "campaign/trial_record.h"

namespace tb::testing {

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

// "" if every non-timing field of a and b is identical (every field VisitTrialFields lists, but the
// campaign id and those marked kTrialTiming; the timings inside plan_info left out).
inline std::string DiffTrials(const tb::TrialRecord& a, const tb::TrialRecord& b) {
  std::ostringstream d;
  const std::string where = "trial " + std::to_string(a.trial_index) + ": ";
  tb::VisitTrialFields(
      [&](const tb::TrialField& f, const auto& x, const auto& y) {
        if (d.tellp() != 0 || (f.flags & (tb::kTrialKey | tb::kTrialTiming))) return;
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) {
          if (Bits(x) != Bits(y)) d << where << f.name << ": " << Hex(x) << " vs " << Hex(y);
        } else if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Vector4d>) {
          for (int i = 0; i < x.size() && d.tellp() == 0; ++i) {
            if (Bits(x[i]) != Bits(y[i])) d << where << f.name << ": " << Hex(x[i]) << " vs " << Hex(y[i]);
          }
        } else if constexpr (std::is_same_v<T, std::string>) {
          const std::string u = (f.flags & tb::kTrialJsonWithTimings) ? WithoutTimings(x) : x;
          const std::string w = (f.flags & tb::kTrialJsonWithTimings) ? WithoutTimings(y) : y;
          if (u != w) d << where << f.name << ": '" << u << "' vs '" << w << "'";
        } else if constexpr (std::is_same_v<T, uint64_t>) {
          if (x != y) d << where << f.name << ": " << x << " vs " << y;
        } else {
          if (x != y) d << where << f.name << ": " << static_cast<int64_t>(x) << " vs " << static_cast<int64_t>(y);
        }
      },
      a, b);
  return d.str();
}

// "" if both lists hold the same trials (same count, same order, DiffTrials equal).
inline std::string DiffTrialLists(const std::vector<tb::TrialRecord>& a, const std::vector<tb::TrialRecord>& b) {
  if (a.size() != b.size()) {
    return "trial counts differ: " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  }
  for (size_t i = 0; i < a.size(); ++i) {
    std::string d = DiffTrials(a[i], b[i]);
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
