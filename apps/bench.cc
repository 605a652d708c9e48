#include "apps/bench.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "campaign/campaign_run.h"
#include "campaign/campaign_spec.h"
#include "campaign/trial_runner.h"

namespace tb {
namespace {

// Resident set size now, in KiB (from /proc/self/statm).
long CurrentRssKb() {
  std::ifstream f("/proc/self/statm");
  long size = 0, resident = 0;
  f >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

}  // namespace

int RunBenchmark(const BenchOptions& o) {
  Scenario s = LoadScenario(o.scenario);
  const int slots = s.grasp_count() > 0 ? s.grasp_count() : 1;
  s.layouts = std::max(1, (o.trials + slots - 1) / slots);
  const int total = s.layouts * slots;

  // Memory of one worker: a runner built and used for a few trials.
  const long rss0 = CurrentRssKb();
  long worker_kb = 0;
  {
    TrialRunner probe(s);
    for (int i = 0; i < std::min(3, total); ++i) probe.Run(i);
    worker_kb = CurrentRssKb() - rss0;
  }

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("tb_bench_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  CampaignOptions opt;
  opt.progress = false;
  opt.fresh = true;
  opt.workers = 1;
  opt.db_path = (dir / "one.sqlite").string();
  const CampaignSummary one = RunCampaign(s, opt);
  opt.workers = o.workers;
  opt.db_path = (dir / "many.sqlite").string();
  const CampaignSummary many = RunCampaign(s, opt);
  std::filesystem::remove_all(dir);

  const double tps1 = one.ran / one.wall_seconds;
  const double tpsn = many.ran / many.wall_seconds;
  const double step_share = one.step_seconds / one.wall_seconds;
  const double overhead = one.wall_seconds / one.step_seconds - 1.0;
  std::printf("# Campaign-runner benchmark (%s, %d trials, code %s)\n\n", o.scenario.c_str(), total,
              CodeVersion().c_str());
  std::printf("| figure | value |\n|---|---|\n");
  std::printf("| trials/s, 1 worker | %.2f |\n", tps1);
  std::printf("| wall time, 1 worker | %.2f s |\n", one.wall_seconds);
  std::printf("| time inside mj_step (same trials) | %.2f s (%lld steps, %.1f us/step) |\n", one.step_seconds,
              static_cast<long long>(one.steps), 1e6 * one.step_seconds / std::max<int64_t>(1, one.steps));
  std::printf("| raw mj_step share of wall | %.1f %% |\n", 100.0 * step_share);
  std::printf("| runner overhead over raw physics | %.1f %% (target <= 10 %%) |\n", 100.0 * overhead);
  std::printf("| trials/s, %d workers | %.2f |\n", o.workers, tpsn);
  std::printf("| speed-up, %d workers | %.2fx (target >= 1.8x) |\n", o.workers, tpsn / tps1);
  std::printf("| memory per worker (RSS growth of one runner) | %.1f MiB |\n", worker_kb / 1024.0);
  std::printf("| peak RSS of the process | %.1f MiB |\n", many.peak_rss_kb / 1024.0);
  return 0;
}

}  // namespace tb
