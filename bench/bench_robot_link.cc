// The loopback robot against in-process (docs/robot_server.md):
//  1. campaign throughput: every trial of a scenario, on one in-process rig and then over
//     serve-robot (on a thread of this process, 127.0.0.1), in trials/s, and the overhead per control
//     period (extra wall time / physics steps);
//  2. control-loop latency: one control period as a motion routine does it (arm read, setpoint,
//     gripper read, fingertips read, clock.sleep_for one step), median and p99 over N periods, and
//     the rate it sustains.
// Usage: bench_robot_link [SCENARIO.yaml] [PERIODS]   (default: tests/data/cup_small.yaml, 5000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include "campaign/campaign_spec.h"
#include "campaign/remote_bench.h"
#include "campaign/robot_server.h"
#include "campaign/trial_runner.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

struct Throughput {
  double seconds = 0;
  int64_t steps = 0;
  int trials = 0;
};

Throughput RunAll(tb::TrialRunner& runner) {
  Throughput t;
  const auto t0 = Clock::now();
  for (int i = 0; i < runner.total_trials(); ++i) t.steps += runner.Run(i).steps;
  t.seconds = Seconds(t0);
  t.trials = static_cast<int>(runner.total_trials());
  return t;
}

// Wall time of each of n control periods on `bench`, after a reset.
std::vector<double> ControlPeriods(tb::TrialBench& bench, int n) {
  std::vector<double> dt;
  if (!bench.Reset().ok()) return dt;
  tb::Robot& r = bench.robot();
  const double period = r.clock->period();
  dt.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const auto t0 = Clock::now();
    const tb::Result<tb::EndEffectorState> s = r.arm->Read();
    if (!s.ok() || !r.arm->WriteSetpoint(s.value.setpoint).ok()) break;
    if (!r.gripper->Read().ok()) break;
    if (r.tactile != nullptr && !r.tactile->Read().ok()) break;
    if (!r.clock->SleepFor(period).ok()) break;
    dt.push_back(Seconds(t0));
  }
  return dt;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(TB_SOURCE_DIR_BENCH) + "/tests/data/cup_small.yaml";
  const int periods = argc > 2 ? std::max(100, std::atoi(argv[2])) : 5000;
  const tb::Scenario s = tb::LoadScenario(file);

  std::atomic<bool> stop{false};
  tb::RobotServerOptions o;
  o.scene = s.scene;
  o.stop = &stop;
  o.log = false;
  std::promise<int> port;
  std::future<int> got = port.get_future();
  o.on_listening = [&port](int p) { port.set_value(p); };
  std::thread server([o] { tb::ServeRobot(o); });
  const std::string url = "tcp://127.0.0.1:" + std::to_string(got.get());

  Throughput local, remote;
  std::vector<double> local_dt, remote_dt;
  int64_t calls = 0;
  {
    tb::TrialRunner in_process(s);
    local = RunAll(in_process);
    local_dt = ControlPeriods(in_process.bench(), periods);
  }
  {
    auto bench = std::make_unique<tb::RemoteBench>(s, url);
    tb::RemoteBench* rb = bench.get();
    tb::TrialRunner over_loopback(s, std::move(bench));
    remote = RunAll(over_loopback);
    calls = rb->link().stats().calls;
    remote_dt = ControlPeriods(over_loopback.bench(), periods);
  }
  stop = true;
  server.join();

  std::printf("# bench_robot_link: %s (%d trials), %d control periods; one machine, server on a thread\n\n",
              s.name.c_str(), local.trials, periods);
  std::printf("| | in-process | loopback robot | ratio (loopback / in-process) |\n|---|--:|--:|--:|\n");
  std::printf("| campaign, trials/s | %.2f | %.2f | %.2f |\n", local.trials / local.seconds,
              remote.trials / remote.seconds, local.seconds / remote.seconds);
  std::printf("| physics steps | %lld | %lld | |\n", static_cast<long long>(local.steps),
              static_cast<long long>(remote.steps));
  std::printf("| requests per physics step | | %.2f | |\n",
              static_cast<double>(calls) / std::max<int64_t>(1, remote.steps));
  std::printf("| wall time per physics step, us | %.1f | %.1f | %.2f |\n", 1e6 * local.seconds / local.steps,
              1e6 * remote.seconds / std::max<int64_t>(1, remote.steps),
              (remote.seconds / remote.steps) / (local.seconds / local.steps));
  const double lm = Quantile(local_dt, 0.5), rm = Quantile(remote_dt, 0.5);
  const double lp = Quantile(local_dt, 0.99), rp = Quantile(remote_dt, 0.99);
  std::printf("| control period (read, setpoint, gripper, tips, sleep_for), median us | %.1f | %.1f | %.2f |\n",
              1e6 * lm, 1e6 * rm, rm / lm);
  std::printf("| control period, p99 us | %.1f | %.1f | %.2f |\n", 1e6 * lp, 1e6 * rp, rp / lp);
  std::printf("| sustained control rate at the median, Hz | %.0f | %.0f | |\n", 1.0 / lm, 1.0 / rm);
  std::printf(
      "\nloopback overhead per control period: %.1f us (median), %.1f us (p99); per physics step of the "
      "campaign: %.1f us\n",
      1e6 * (rm - lm), 1e6 * (rp - lp),
      1e6 * (remote.seconds / std::max<int64_t>(1, remote.steps) - local.seconds / local.steps));
  return 0;
}
