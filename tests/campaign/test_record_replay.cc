// Record and replay (campaign/trial_recording.h, devices/drivers/recording.h, replay.h,
// docs/record_replay.md):
//   - an "ega" campaign recorded with every device stream replays bit for bit: the perception output
//     and the plan of every planned layout, and every executed trial's calls, data and verdict;
//   - the recording holds what the verdict came from: the stored final width is one of the recorded
//     gripper readings, the recorded camera frame is the camera's rectified image size, timestamps
//     never go back;
//   - the check can fail: an inverted camera image changes the replayed plan, and a tampered wrist
//     force makes the replayed execution diverge (a message naming the event, or the verdicts);
//   - a scripted campaign with FSR fingertips (raw ADC counts) replays its executions (the planning
//     used ground truth and is skipped), and its streams hold the quadrant counts;
//   - a NaN reading in a recording faults the replayed device and the trial is a hardware fault;
//   - a malformed recording names the file, the line and the field.
// About 40 s: two small campaigns and their replays.
#include <catch2/catch.hpp>

#include "tests/test_scratch.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "campaign/campaign_run.h"
#include "campaign/campaign_spec.h"
#include "campaign/results_store.h"
#include "campaign/trial_recording.h"
#include "devices/drivers/replay.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Json = nlohmann::json;

namespace {

fs::path FreshDir(const std::string& name) {
  fs::path dir = tb::testing::ScratchRoot() / "record_replay" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<tb::TrialRecord> RunRecorded(const tb::Scenario& s, const fs::path& dir) {
  tb::CampaignOptions o;
  o.db_path = (dir / "results.sqlite").string();
  o.record_dir = (dir / "rec").string();
  o.progress = false;
  const tb::CampaignSummary sum = tb::RunCampaign(s, o);
  REQUIRE(sum.finished);
  tb::ResultsStore store = tb::ResultsStore::Open(o.db_path);
  return store.Trials(sum.campaign_id);
}

std::vector<Json> Events(const fs::path& trial_dir) {
  std::ifstream f(trial_dir / "streams.jsonl");
  std::vector<Json> out;
  std::string line;
  while (std::getline(f, line)) out.push_back(Json::parse(line));
  return out;
}

void WriteEvents(const fs::path& trial_dir, const std::vector<Json>& events) {
  std::ofstream f(trial_dir / "streams.jsonl", std::ios::trunc);
  for (const Json& e : events) f << e.dump() << '\n';
}

const char* kPlate =
    "name: plate_record\n"
    "scene: " TB_SOURCE_DIR
    "/models/scenes/plate.xml\n"
    "seed: 8\n"
    "layouts: 2\n"
    "randomise:\n"
    "  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}\n"
    "generator:\n"
    "  name: ega\n"
    "  params: {modes: gr, max_pairs: 2, all_eight_pairs: 0, grasp_depth: 0.005}\n"
    "execution: {transfer_speed: 0.25, lift_speed: 0.15, hold_time: 0.3, lift_height: 0.2}\n"
    "verdict: {empty_width: 0.0015}\n";

// A copy of trial 0's folder to tamper with (Catch runs the case once per section; the campaign
// runs only the first time).
fs::path TamperCopy(const fs::path& rec, const std::string& name) {
  fs::path to = rec.parent_path() / ("tampered_" + name);
  fs::remove_all(to);
  fs::copy(tb::TrialRecordingDir(rec.string(), 0), to, fs::copy_options::recursive);
  return to;
}

}  // namespace

TEST_CASE("a recorded ega campaign replays bit for bit, and tampering is caught", "[campaign][replay]") {
  static const fs::path dir = FreshDir("ega");
  const tb::Scenario s = tb::ParseScenario(kPlate, "plate_record.yaml", "");
  static const std::vector<tb::TrialRecord> trials = RunRecorded(s, dir);
  REQUIRE(trials.size() == 4);  // 2 layouts x 2 slots
  const fs::path rec = dir / "rec";
  REQUIRE(fs::exists(rec / "recording.json"));
  REQUIRE(fs::exists(rec / "scenario.yaml"));

  // Every trial that ran physics has a complete folder; no temporary folder is left behind.
  int executed = 0;
  for (const tb::TrialRecord& r : trials) {
    const fs::path t = tb::TrialRecordingDir(rec.string(), r.trial_index);
    if (r.outcome == tb::Outcome::kUnreachable && r.steps == 0) continue;  // empty slot: no trial
    INFO("trial " << r.trial_index << " " << tb::ToString(r.outcome));
    REQUIRE(fs::exists(t / "trial.json"));
    const Json tj = Json::parse(std::ifstream(t / "trial.json"));
    CHECK(tj["outcome"] == tb::ToString(r.outcome));
    if (!tj["executed"].get<bool>()) continue;
    ++executed;
    // The stored verdict's final width is one of the recorded gripper readings, exactly.
    bool width_seen = false;
    double last_stamp = -1.0;
    int arm = 0, gripper = 0, tactile = 0;
    for (const Json& e : Events(t)) {
      if (e["dev"] == "gripper" && e["op"] == "read") {
        ++gripper;
        width_seen |= e["state"]["width"].get<double>() == r.width_final;
        CHECK(e["state"]["stamp"].get<double>() >= last_stamp);
        last_stamp = e["state"]["stamp"].get<double>();
      }
      arm += e["dev"] == "arm";
      tactile += e["dev"] == "tactile";
    }
    CHECK(width_seen);
    CHECK(arm > 100);
    CHECK(gripper > 10);
    CHECK(tactile > 10);
  }
  for (const fs::directory_entry& e : fs::directory_iterator(rec)) CHECK(e.path().filename().string()[0] != '.');
  REQUIRE(executed >= 2);

  // The replay: identical plans with real content, identical executions with the stored verdicts.
  const std::vector<tb::TrialReplay> replays = tb::ReplayRecording(rec.string());
  int plans = 0, executions = 0;
  for (const tb::TrialReplay& t : replays) {
    INFO(t.dir << ": " << t.detail);
    CHECK(t.ok());
    if (t.planned) {
      CHECK(t.plan_replayable);
      CHECK(t.plan_identical);
      CHECK(t.plan_grasps >= 1);
      CHECK(t.primitives >= 10);
      ++plans;
    }
    if (t.executed) {
      CHECK(t.execution_identical);
      CHECK(t.outcome == tb::ToString(trials[static_cast<size_t>(t.trial_index)].outcome));
      ++executions;
    }
  }
  CHECK(plans == 2);  // one per layout
  CHECK(executions == executed);

  // The recorded frame is the calibration's image size.
  const fs::path t0 = tb::TrialRecordingDir(rec.string(), 0);
  const cv::Mat left = cv::imread((t0 / "camera" / "000000_left.png").string(), cv::IMREAD_COLOR);
  const cv::FileStorage calib((t0 / "calibration.yaml").string(), cv::FileStorage::READ);
  REQUIRE(!left.empty());
  CHECK(left.cols == static_cast<int>(calib["image_width"]));
  CHECK(left.rows == static_cast<int>(calib["image_height"]));

  SECTION("an altered camera image changes the replayed plan") {
    const fs::path t1 = TamperCopy(rec, "image");
    cv::Mat inverted;
    cv::bitwise_not(left, inverted);
    REQUIRE(cv::imwrite((t1 / "camera" / "000000_left.png").string(), inverted));
    const tb::TrialReplay t = tb::ReplayTrial(t1.string(), s);
    CHECK(t.planned);
    CHECK_FALSE(t.plan_identical);
    CHECK_FALSE(t.ok());
    CHECK_THAT(t.detail, Contains("plan"));
  }
  SECTION("a tampered wrist force makes the replayed execution diverge") {
    const fs::path t = TamperCopy(rec, "force");
    std::vector<Json> ev = Events(t);
    // Past the middle of the trial, every arm reading reports a 50 N push: the robot's safety stop
    // would have acted on it, so the replay cannot make the recorded calls.
    for (size_t k = ev.size() / 2; k < ev.size(); ++k) {
      if (ev[k]["dev"] == "arm" && ev[k]["op"] == "read") ev[k]["state"]["force"] = {0.0, 0.0, 50.0};
    }
    WriteEvents(t, ev);
    const tb::TrialReplay r = tb::ReplayTrial(t.string(), s);
    REQUIRE(r.executed);
    CHECK_FALSE(r.execution_identical);
    // Either a call the recording does not have, or (the push refused by the safety limit before
    // any call) a different verdict.
    CHECK_THAT(r.detail, Contains("event") || Contains("verdict differs"));
  }
  SECTION("a NaN fingertip reading in the stream faults the replayed device: a hardware fault") {
    const fs::path t = TamperCopy(rec, "nan");
    std::vector<Json> ev = Events(t);
    size_t k = 0;
    while (k < ev.size() && ev[k]["dev"] != "marker") ++k;  // the execution starts here
    while (k < ev.size() && ev[k]["dev"] != "tactile") ++k;
    REQUIRE(k < ev.size());
    ev[k]["frame"]["tips"][0]["q"][1] = nullptr;  // null = NaN
    WriteEvents(t, ev);
    const tb::TrialReplay r = tb::ReplayTrial(t.string(), s);
    REQUIRE(r.executed);
    CHECK(r.outcome == "hardware_fault");
    CHECK_FALSE(r.execution_identical);
  }
  SECTION("a malformed stream line names the file, the line and the field") {
    const fs::path t = TamperCopy(rec, "malformed");
    std::vector<Json> ev = Events(t);
    ev[3].erase("status");
    WriteEvents(t, ev);
    CHECK_THROWS_WITH(tb::ReplayTrial(t.string(), s), Contains("streams.jsonl:4") && Contains("status"));
  }
}

TEST_CASE("a scripted campaign with FSR fingertips replays its executions", "[campaign][replay]") {
  const fs::path dir = FreshDir("scripted");
  std::ifstream f(std::string(TB_SOURCE_DIR) + "/tests/data/cup_small.yaml");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  text += "fingertips: microjoystick\n";
  const tb::Scenario s = tb::ParseScenario(text, "cup_small_fsr.yaml", std::string(TB_SOURCE_DIR) + "/tests/data");
  const std::vector<tb::TrialRecord> trials = RunRecorded(s, dir);
  REQUIRE(trials.size() == 6);
  const std::vector<tb::TrialReplay> replays = tb::ReplayRecording((dir / "rec").string());
  REQUIRE(replays.size() == 6);
  for (const tb::TrialReplay& t : replays) {
    INFO(t.dir << ": " << t.detail);
    CHECK(t.planned == (t.trial_index % 3 == 0));  // the first slot of each layout planned it
    CHECK_FALSE(t.plan_replayable);                // with ground truth
    CHECK(t.executed);
    CHECK(t.execution_identical);
    CHECK(t.outcome == tb::ToString(trials[static_cast<size_t>(t.trial_index)].outcome));
  }
  // The tips report raw counts: integers in the ADC range, and some touch.
  const Json dev =
      Json::parse(std::ifstream(fs::path(tb::TrialRecordingDir((dir / "rec").string(), 0)) / "devices.json"));
  CHECK(dev["tactile"]["tips"][0]["unit"] == "counts");
  double peak = 0.0;
  for (const Json& e : Events(tb::TrialRecordingDir((dir / "rec").string(), 0))) {
    if (e["dev"] != "tactile") continue;
    for (const Json& tip : e["frame"]["tips"]) {
      for (const Json& q : tip["q"]) {
        const double v = q.get<double>();
        CHECK(v == std::floor(v));
        CHECK(v >= 0.0);
        peak = std::max(peak, v);
      }
    }
  }
  CHECK(peak > 0.0);
}
