// The loopback robot (campaign/robot_server.h, campaign/remote_bench.h), with the server on a thread
// of this process and the campaign talking to it over 127.0.0.1:
//   - a campaign over the loopback stores the same trials, bit for bit, as in-process (timings
//     aside), including trials whose simulation diverges;
//   - a robot that goes away mid-campaign stops it with a clear error; the stored trials are kept and
//     the same command against a new robot resumes to the same trials;
//   - the robot refuses a scenario of another scene, and a client that sends garbage is dropped
//     without taking the server down.
#include "campaign/robot_server.h"

#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <future>
#include <thread>

#include "campaign/campaign_run.h"
#include "campaign/campaign_spec.h"
#include "campaign/remote_bench.h"
#include "campaign/results_store.h"
#include "campaign/trial_runner.h"
#include "devices/drivers/robot_link.h"
#include "tests/apps/trial_compare.h"
#include "tests/test_scratch.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const fs::path kData = fs::path(TB_SOURCE_DIR) / "tests" / "data";

// serve-robot on a thread; stopped (and joined) by the destructor or by Stop().
class ServerThread {
 public:
  explicit ServerThread(const std::string& scene) {
    tb::RobotServerOptions o;
    o.scene = scene;
    o.stop = &stop_;
    o.log = false;
    std::promise<int> port;
    std::future<int> got = port.get_future();
    o.on_listening = [&port](int p) { port.set_value(p); };
    thread_ = std::thread([o] { tb::ServeRobot(o); });
    port_ = got.get();
  }
  ~ServerThread() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::string url() const { return "tcp://127.0.0.1:" + std::to_string(port_); }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
  int port_ = 0;
};

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "robot_server" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<tb::TrialRecord> Campaign(const tb::Scenario& s, const fs::path& db, const std::string& robot) {
  tb::CampaignOptions o;
  o.db_path = db.string();
  o.progress = false;
  o.robot = robot;
  const tb::CampaignSummary sum = tb::RunCampaign(s, o);
  REQUIRE(sum.finished);
  tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(db.string());
  return store.Trials(sum.campaign_id);
}

void RequireSameTrials(const std::vector<tb::TrialRecord>& a, const std::vector<tb::TrialRecord>& b) {
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    INFO(tb::testing::DiffTrials(a[i], b[i]));
    CHECK(tb::testing::DiffTrials(a[i], b[i]).empty());
  }
}

}  // namespace

TEST_CASE("robot server: a campaign over the loopback gives the in-process trials", "[robot_server]") {
  for (const char* file : {"cup_small.yaml", "cup_trap.yaml"}) {
    INFO(file);
    const tb::Scenario s = tb::LoadScenario((kData / file).string());
    const fs::path dir = FreshDir(std::string("same_") + file);
    const std::vector<tb::TrialRecord> local = Campaign(s, dir / "local.sqlite", "");
    ServerThread server(s.scene);
    const std::vector<tb::TrialRecord> remote = Campaign(s, dir / "remote.sqlite", server.url());
    RequireSameTrials(local, remote);
    // The comparison is not vacuous: mixed outcomes, and in cup_trap simulation errors.
    int ok = 0, sim_error = 0;
    for (const tb::TrialRecord& r : remote)
      ok += r.outcome == tb::Outcome::kSuccess, sim_error += r.outcome == tb::Outcome::kSimError;
    CHECK(ok > 0);
    CHECK(ok < static_cast<int>(remote.size()));
    if (std::string(file) == "cup_trap.yaml") CHECK(sim_error > 0);
  }
}

TEST_CASE("robot server: a robot lost mid-campaign stops it, and a new robot resumes it to the same trials",
          "[robot_server]") {
  const tb::Scenario s = tb::LoadScenario((kData / "cup_small.yaml").string());
  const fs::path dir = FreshDir("lost");
  const std::vector<tb::TrialRecord> local = Campaign(s, dir / "local.sqlite", "");

  tb::CampaignOptions o;
  o.db_path = (dir / "remote.sqlite").string();
  o.progress = false;
  {
    ServerThread server(s.scene);
    o.robot = server.url();
    // The robot goes away while the campaign runs (its first trial takes longer than this).
    std::thread killer([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      server.Stop();
    });
    CHECK_THROWS_WITH(tb::RunCampaign(s, o), Contains(server.url()) && Contains("kept"));
    killer.join();
  }
  size_t stored = 0;
  {
    tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(o.db_path);
    const std::vector<tb::CampaignInfo> c = store.Campaigns();
    REQUIRE(c.size() == 1);
    stored = store.Trials(c[0].id).size();
    CHECK(stored < local.size());
    // No trial the lost link touched is stored as a result.
    for (const tb::TrialRecord& r : store.Trials(c[0].id)) CHECK(tb::HasVerdict(r.outcome));
  }
  ServerThread again(s.scene);
  o.robot = again.url();
  const tb::CampaignSummary sum = tb::RunCampaign(s, o);
  CHECK(sum.resumed);
  CHECK(sum.already_done == static_cast<int>(stored));
  CHECK(sum.finished);
  tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(o.db_path);
  RequireSameTrials(local, store.Trials(sum.campaign_id));
}

TEST_CASE("robot server: the robot refuses another scene and survives a client that sends garbage", "[robot_server]") {
  const tb::Scenario cup = tb::LoadScenario((kData / "cup_small.yaml").string());
  ServerThread server(cup.scene);
  tb::Scenario other = cup;
  other.scene = (fs::path(TB_SOURCE_DIR) / "models" / "scenes" / "plate.xml").string();
  CHECK_THROWS_WITH(tb::RemoteBench(other, server.url()), Contains("this robot serves") && Contains("cup.xml"));

  {  // hello, then a request type the protocol does not have: the server drops this client
    tb::RobotLink garbage(server.url(), tb::ResolvedScenarioYaml(cup), cup.source_path, 5.0);
    const tb::Status s = garbage.Call(static_cast<tb::wire::Msg>(999), {}, nullptr);
    CHECK(s.code() == tb::StatusCode::kFault);
    CHECK_THAT(garbage.broken(), Contains("connection"));
  }
  // ... and serves the next one.
  tb::RemoteBench bench(cup, server.url());
  REQUIRE(bench.Reset().ok());
  CHECK(bench.truth().HasObject("cup"));
  CHECK(bench.counters().timestep > 0);
}
