#include "campaign/campaign_run.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "campaign/campaign_spec.h"
#include "campaign/display.h"
#include "campaign/remote_bench.h"
#include "campaign/results_store.h"
#include "campaign/trial_runner.h"
#include "tb_version.h"

namespace tb {

std::string CodeVersion() { return TB_CODE_VERSION; }

namespace {

long PeakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

class Progress {
 public:
  Progress(bool enabled, int total, int done) : enabled_(enabled), tty_(isatty(2) != 0), total_(total), done_(done) {
    start_ = std::chrono::steady_clock::now();
  }
  void Update(int ran, int gt_ok, int robot_ok, int errors, bool final_line = false) {
    if (!enabled_) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    // On a terminal redraw in place; in a log print at most every 5 s.
    if (!tty_ && !final_line && el - last_print_ < 5.0) return;
    last_print_ = el;
    const int done = done_ + ran;
    const double rate = el > 0 ? ran / el : 0.0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    std::fprintf(stderr, "%s[%5d/%5d] %5.1f%%  %6.1f trials/s  ETA %5.0f s  success gt %d robot %d  sim_error %d%s",
                 tty_ ? "\r" : "", done, total_, 100.0 * done / std::max(1, total_), rate, eta, gt_ok, robot_ok, errors,
                 tty_ && !final_line ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_, tty_;
  int total_, done_;
  double last_print_ = -1e9;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

CampaignSummary RunCampaign(const Scenario& scenario, const CampaignOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.workers < 1) throw std::runtime_error("--workers: expected at least 1");
  // One robot, one worker; every in-process worker has a rig of its own.
  const int workers = options.robot.empty() ? options.workers : 1;
  auto make_runner = [&] {
    if (options.robot.empty()) return std::make_unique<TrialRunner>(scenario);
    return std::make_unique<TrialRunner>(scenario, std::make_unique<RemoteBench>(scenario, options.robot));
  };
  if (options.shard_count < 1 || options.shard_index < 0 || options.shard_index >= options.shard_count)
    throw std::runtime_error("--shard: expected I/N with 0 <= I < N, got " + std::to_string(options.shard_index) + "/" +
                             std::to_string(options.shard_count));

  // Validate everything before touching the store: the scene loads, the names resolve.
  auto first = make_runner();
  const int total = static_cast<int>(first->total_trials());  // bounded by kMaxCampaignTrials
  const int slots = std::max(1, first->slots());
  auto in_shard = [&](int trial) { return (trial / slots) % options.shard_count == options.shard_index; };
  int shard_total = 0;
  for (int i = 0; i < total; ++i) shard_total += in_shard(i);

  ResultsStore store = ResultsStore::Open(options.db_path);
  const std::string yaml = ResolvedScenarioYaml(scenario);
  const std::string hash = ScenarioHash(scenario);
  CampaignSummary sum;
  sum.total = shard_total;
  std::optional<CampaignInfo> info;
  if (!options.fresh) info = store.FindResumable(hash, options.shard_index, options.shard_count);
  if (!options.fresh && !info) {
    // A finished campaign of the same scenario and code (e.g. killed before its report was
    // published): the same command resumes it, with nothing left to run.
    std::optional<CampaignInfo> done = store.FindFinished(hash, options.shard_index, options.shard_count);
    if (done && done->code_version == CodeVersion()) info = done;
  }
  if (info) {
    if (info->code_version != CodeVersion()) {
      throw std::runtime_error(options.db_path + ": campaign " + std::to_string(info->id) +
                               " for this scenario was run by code " + info->code_version + ", this is " +
                               CodeVersion() + "; use --fresh to start a new campaign");
    }
    sum.resumed = true;
  } else {
    CampaignInfo c;
    c.name = scenario.name;
    c.scenario_yaml = yaml;
    c.scenario_hash = hash;
    c.code_version = CodeVersion();
    c.seed = scenario.seed;
    c.scene = scenario.scene;
    c.total_trials = total;
    c.created_at = NowIso8601Utc();
    c.shard_index = options.shard_index;
    c.shard_count = options.shard_count;
    c.id = store.CreateCampaign(c);
    info = c;
  }
  sum.campaign_id = info->id;
  const std::set<int> done = store.CompletedTrials(info->id);
  sum.already_done = static_cast<int>(done.size());
  std::vector<int> pending;
  for (int i = 0; i < total; ++i) {
    if (!done.count(i) && in_shard(i)) pending.push_back(i);
  }
  if (options.progress) {
    const std::string shard = options.shard_count == 1 ? std::string()
                                                       : " shard " + std::to_string(options.shard_index) + "/" +
                                                             std::to_string(options.shard_count);
    std::fprintf(stderr, "%s campaign %lld '%s'%s: %d trials (%d stored, %d to run) on %d worker%s\n",
                 sum.resumed ? "resuming" : "starting", static_cast<long long>(info->id),
                 ShortForDisplay(scenario.name).c_str(), shard.c_str(), shard_total, sum.already_done,
                 static_cast<int>(pending.size()), workers, workers > 1 ? "s" : "");
    if (!options.robot.empty()) std::fprintf(stderr, "on the robot at %s\n", options.robot.c_str());
  }

  // Work queue: whole layouts. A worker claims the next layout's pending trials and runs them in
  // order, so it plans (perceives) each layout once and reuses the trials of repeated grasps
  // (TrialRunner); results do not depend on who runs what.
  std::vector<std::vector<int>> chunks;
  for (int i : pending) {
    if (chunks.empty() || chunks.back().front() / slots != i / slots) chunks.emplace_back();
    chunks.back().push_back(i);
  }
  std::atomic<size_t> next{0};
  std::atomic<int> launched{0};
  std::mutex mu;  // guards the store, the summary and the progress line
  std::string fatal;
  Progress progress(options.progress, shard_total, sum.already_done);
  const int nworkers = std::min<int>(workers, std::max<size_t>(1, chunks.size()));
  std::string fatal_run;  // a trial that could not run at all (a lost robot link): the campaign stops

  auto stop_requested = [&] {
    return (options.interrupt != nullptr && options.interrupt->load()) ||
           (options.stop_after >= 0 && launched.load() >= options.stop_after);
  };
  auto work = [&](TrialRunner* runner) {
    while (!stop_requested()) {
      const size_t c = next.fetch_add(1);
      if (c >= chunks.size()) return;
      for (int index : chunks[c]) {
        if (stop_requested()) return;
        if (options.stop_after >= 0 && launched.fetch_add(1) >= options.stop_after) return;
        TrialRecord rec;
        try {
          rec = runner->Run(index);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mu);
          if (fatal_run.empty()) fatal_run = e.what();
          return;
        }
        if (runner->interrupted()) return;  // abandoned mid-trial: not stored, rerun on resume
        rec.campaign_id = info->id;
        std::lock_guard<std::mutex> lock(mu);
        try {
          store.InsertTrial(rec);
        } catch (const std::exception& e) {
          if (fatal.empty()) fatal = e.what();
          return;
        }
        ++sum.ran;
        sum.robot_success += rec.outcome == Outcome::kSuccess;
        sum.gt_success += rec.gt_success;
        sum.sim_errors += !HasVerdict(rec.outcome);  // sim errors and hardware faults
        sum.steps += rec.steps;
        sum.step_seconds += rec.step_time;
        sum.trial_wall_seconds += rec.wall_time;
        progress.Update(sum.ran, sum.gt_success, sum.robot_success, sum.sim_errors);
        if (!fatal.empty()) return;
      }
    }
  };

  std::vector<std::unique_ptr<TrialRunner>> runners;
  runners.push_back(std::move(first));
  for (int w = 1; w < nworkers; ++w) runners.push_back(make_runner());
  for (auto& r : runners) {
    r->set_explain_dir(options.explain_dir);
    if (!options.record_dir.empty()) r->set_record_dir(options.record_dir);
    r->set_interrupt(options.interrupt);
  }
  std::vector<std::thread> threads;
  for (int w = 1; w < nworkers; ++w) threads.emplace_back(work, runners[w].get());
  work(runners[0].get());
  for (std::thread& t : threads) t.join();
  progress.Update(sum.ran, sum.gt_success, sum.robot_success, sum.sim_errors, true);
  if (!fatal.empty()) throw std::runtime_error(options.db_path + ": " + fatal);
  if (!fatal_run.empty()) {
    throw std::runtime_error(fatal_run + "; the " + std::to_string(sum.already_done + sum.ran) + " trials stored in " +
                             options.db_path + " are kept: the same command resumes");
  }

  sum.finished = sum.already_done + sum.ran == shard_total;
  if (sum.finished && !info->finished) store.MarkFinished(info->id);
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.peak_rss_kb = PeakRssKb();
  return sum;
}

}  // namespace tb
