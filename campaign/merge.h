// Merging shard databases (testbed run --shard I/N) into one campaign, as if one machine had run it.
// Contract (MergeShards):
//   - every input is opened read-only and must hold exactly one campaign; all of them the same
//     scenario hash and code version (else an error naming both files and both values);
//   - their trials must cover 0..total_trials-1 exactly once: a trial in two inputs (overlapping
//     shards) or in none (a missing or unfinished shard) is an error listing examples;
//   - everything is checked before the output is opened for writing; the merged campaign (shard 0/1,
//     created_at the earliest of the shards', finished) and all its trials are then written in one
//     transaction: all or nothing;
//   - idempotent: if `out` already holds a campaign of this scenario and code with exactly these
//     trials, nothing is written; with different trials it is an error.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tb {

struct MergeSummary {
  int64_t campaign_id = 0;  // in `out`
  int64_t trials = 0;
  bool already_merged = false;
};

// Throws std::runtime_error naming the file and what is wrong.
MergeSummary MergeShards(const std::vector<std::string>& inputs, const std::string& out);

}  // namespace tb
