// Stage 2 of the campaign stack (campaign_spec.h → campaign_run.h → campaign_report.h): scenario → trials in the
// results store → CampaignSummary.
//
// Runs a campaign: validates the scenario against its scene, opens (or resumes) the campaign in the
// results store, runs the pending trials on N workers (threads, one SimRig each), stores each trial
// in its own transaction as soon as it finishes, and shows progress.
// Contract:
//  - nothing is written to the store until the scenario and scene have been validated;
//  - trial i's result does not depend on the worker count or order (seeded by layout index);
//  - workers claim whole layouts (all pending trials of one layout index), so each plans a layout once;
//  - an interrupted campaign (signal, kill) keeps every stored trial; running the same scenario
//    against the same store again resumes it, running only the missing trial indices; a stop request
//    (options.interrupt) ends the running trials within one simulation step and they are not stored;
//  - a finished campaign of the same scenario and code is resumed too (nothing to run), so a run
//    killed between its last trial and its report reports on the next identical command; --fresh
//    starts a new one;
//  - a trial whose simulation diverges is stored as sim_error and the campaign goes on.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "campaign/campaign_spec.h"

namespace tb {

struct CampaignOptions {
  std::string db_path = "results.sqlite";
  int workers = 1;
  bool fresh = false;                            // start a new campaign even if an unfinished one matches
  bool progress = true;                          // progress line on stderr
  int stop_after = -1;                           // stop (as if interrupted) after this many new trials; -1 = never
  const std::atomic<bool>* interrupt = nullptr;  // set by a signal handler to stop cleanly
  std::string explain_dir;                       // explanation images of generated grasps go here ("" = none)
  // Every trial's device streams are recorded here (testbed run --record; docs/record_replay.md).
  std::string record_dir;
  // Run only layouts L with L % shard_count == shard_index (testbed run --shard I/N): whole
  // layouts, by trial key, so the same scenario gives the same trials whatever N is; shards are
  // merged with campaign/merge.h. Resume matches the shard too.
  int shard_index = 0;
  int shard_count = 1;
  // The robot to run on: "" = an in-process simulated rig per worker; "tcp://HOST:PORT" = the one
  // robot `testbed serve-robot` serves there (campaign/remote_bench.h), on one worker. The trials are
  // the same either way.
  std::string robot;
};

struct CampaignSummary {
  int64_t campaign_id = 0;
  bool resumed = false;
  bool finished = false;  // every trial is stored
  int total = 0;          // trials of this shard (all of them unless sharded)
  int already_done = 0;   // stored before this run (resume)
  int ran = 0;            // run and stored now
  int robot_success = 0, gt_success = 0,
      sim_errors = 0;  // among `ran`; sim_errors: no verdict (sim error or hardware fault)
  double wall_seconds = 0.0;
  double step_seconds = 0.0;  // inside mj_step, all workers
  int64_t steps = 0;
  double trial_wall_seconds = 0.0;  // sum of per-trial wall time, all workers
  long peak_rss_kb = 0;
};

// The code version this binary was built from (git describe).
std::string CodeVersion();

// Throws std::runtime_error with a message naming the file and field on bad input.
CampaignSummary RunCampaign(const Scenario& scenario, const CampaignOptions& options);

}  // namespace tb
