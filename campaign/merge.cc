#include "campaign/merge.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "campaign/results_store.h"

namespace tb {
namespace {

// Every field but the campaign id, a NaN (an SQL NULL) equal to a NaN: the same trials, as merged before.
bool SameTrial(const TrialRecord& a, const TrialRecord& b) {
  bool same = true;
  VisitTrialFields(
      [&](const TrialField& f, const auto& x, const auto& y) {
        if (f.flags & kTrialKey) return;
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) {
          same = same && (x == y || (x != x && y != y));
        } else if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Vector4d>) {
          for (int k = 0; k < x.size(); ++k) same = same && (x[k] == y[k] || (x[k] != x[k] && y[k] != y[k]));
        } else {
          same = same && x == y;
        }
      },
      a, b);
  return same;
}

std::string List(const std::vector<int64_t>& v) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < 8; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > 8) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}

}  // namespace

MergeSummary MergeShards(const std::vector<std::string>& inputs, const std::string& out) {
  namespace fs = std::filesystem;
  if (inputs.empty()) throw std::runtime_error("merge: expected at least one shard database");
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (fs::exists(out, ec) && fs::equivalent(in, out, ec))
      throw std::runtime_error(in + ": is also the output (--db); merge into a new file");
  }

  // Read and check everything first.
  CampaignInfo first;
  std::map<int, std::pair<size_t, TrialRecord>> by_index;  // trial index -> input, record
  for (size_t k = 0; k < inputs.size(); ++k) {
    const std::string& in = inputs[k];
    ResultsStore store = ResultsStore::OpenReadOnly(in);
    const std::vector<CampaignInfo> cs = store.Campaigns();
    if (cs.size() != 1)
      throw std::runtime_error(in + ": expected exactly one campaign (a shard database), found " +
                               std::to_string(cs.size()));
    const CampaignInfo& c = cs[0];
    if (k == 0) {
      first = c;
    } else if (c.scenario_hash != first.scenario_hash) {
      throw std::runtime_error(in + ": scenario hash " + c.scenario_hash + " ('" + c.name + "'), but " + inputs[0] +
                               " has " + first.scenario_hash + " ('" + first.name +
                               "'): shards of different scenarios cannot be merged");
    } else if (c.code_version != first.code_version) {
      throw std::runtime_error(in + ": code version " + c.code_version + ", but " + inputs[0] + " has " +
                               first.code_version + ": shards run by different code cannot be merged");
    }
    for (TrialRecord& r : store.Trials(c.id)) {
      if (r.trial_index < 0 || r.trial_index >= c.total_trials)
        throw std::runtime_error(in + ": trial index " + std::to_string(r.trial_index) + " outside 0.." +
                                 std::to_string(c.total_trials - 1));
      const auto it = by_index.find(r.trial_index);
      if (it != by_index.end())
        throw std::runtime_error(in + ": trial " + std::to_string(r.trial_index) + " (layout " +
                                 std::to_string(r.layout_index) + ") is also in " + inputs[it->second.first] +
                                 ": duplicate trials (overlapping shards, or one shard given twice)");
      const int index = r.trial_index;  // read before the move: argument order is unspecified
      by_index.emplace(index, std::make_pair(k, std::move(r)));
    }
  }
  std::vector<int64_t> missing;
  const int64_t total = first.total_trials;
  for (int i = 0; i < total; ++i) {
    if (!by_index.count(i)) missing.push_back(i);
  }
  if (by_index.empty()) throw std::runtime_error(inputs[0] + ": the shards hold no trials");
  if (!missing.empty())
    throw std::runtime_error("merge: gaps: " + std::to_string(missing.size()) + " of " + std::to_string(total) +
                             " trials are in none of the inputs (missing trial indices: " + List(missing) +
                             "); a shard is missing or unfinished");

  std::vector<TrialRecord> trials;
  trials.reserve(by_index.size());
  for (auto& [i, p] : by_index) trials.push_back(std::move(p.second));

  ResultsStore dst = ResultsStore::Open(out);
  for (const CampaignInfo& c : dst.Campaigns()) {
    if (c.scenario_hash != first.scenario_hash || c.code_version != first.code_version) continue;
    const std::vector<TrialRecord> have = dst.Trials(c.id);
    bool same = have.size() == trials.size();
    for (size_t i = 0; same && i < have.size(); ++i) same = SameTrial(have[i], trials[i]);
    if (!same)
      throw std::runtime_error(out + ": already holds campaign " + std::to_string(c.id) +
                               " of this scenario and code with other trials; merge into a new file");
    MergeSummary s;
    s.campaign_id = c.id;
    s.trials = static_cast<int64_t>(have.size());
    s.already_merged = true;
    return s;
  }
  CampaignInfo merged = first;
  merged.shard_index = 0;
  merged.shard_count = 1;
  merged.finished = true;
  for (size_t k = 1; k < inputs.size(); ++k) {
    ResultsStore store = ResultsStore::OpenReadOnly(inputs[k]);
    const std::string t = store.Campaigns().front().created_at;
    if (t < merged.created_at) merged.created_at = t;
  }
  MergeSummary s;
  s.campaign_id = dst.InsertCampaignWithTrials(merged, &trials);
  s.trials = static_cast<int64_t>(trials.size());
  return s;
}

}  // namespace tb
