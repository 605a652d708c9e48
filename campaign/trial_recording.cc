#include "campaign/trial_recording.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "algorithms/haptics/touch_readout.h"
#include "campaign/campaign_spec.h"
#include "campaign/ega_source.h"
#include "devices/drivers/replay.h"
#include "devices/drivers/stream_json.h"

namespace tb {
namespace fs = std::filesystem;
using Json = nlohmann::json;

Json PlannedGraspJson(const PlannedGrasp& g) {
  if (g.none) return {{"none", true}};
  return {{"none", false},
          {"name", g.name},
          {"type", g.type},
          {"target", g.target},
          {"X_WE", stream::PoseJson(g.X_WE)},
          {"opening", g.opening},
          {"close", g.close},
          {"pinch", g.pinch},
          {"side_contact", g.side_contact},
          {"max_pinch_width", g.max_pinch_width},
          {"filter_mode", g.filter_mode},
          {"variant", g.variant},
          {"pair_rank", g.pair_rank},
          {"pair_index", g.pair_index},
          {"prim_i", g.prim_i},
          {"prim_j", g.prim_j},
          {"prim_i_pos", stream::Vec3Json(g.prim_i_pos)},
          {"prim_j_pos", stream::Vec3Json(g.prim_j_pos)}};
}

PlannedGrasp PlannedGraspFrom(const Json& j) {
  PlannedGrasp g;
  g.none = stream::At(j, "none").get<bool>();
  if (g.none) return g;
  g.name = stream::At(j, "name").get<std::string>();
  g.type = stream::At(j, "type").get<std::string>();
  g.target = stream::At(j, "target").get<std::string>();
  g.X_WE = stream::PoseFrom(stream::At(j, "X_WE"), "X_WE");
  g.opening = stream::At(j, "opening").get<double>();
  g.close = stream::At(j, "close").get<bool>();
  g.pinch = stream::At(j, "pinch").get<bool>();
  g.side_contact = stream::At(j, "side_contact").get<bool>();
  g.max_pinch_width = stream::At(j, "max_pinch_width").get<double>();
  g.filter_mode = stream::At(j, "filter_mode").get<std::string>();
  g.variant = stream::At(j, "variant").get<int>();
  g.pair_rank = stream::At(j, "pair_rank").get<int>();
  g.pair_index = stream::At(j, "pair_index").get<int>();
  g.prim_i = stream::At(j, "prim_i").get<int>();
  g.prim_j = stream::At(j, "prim_j").get<int>();
  g.prim_i_pos = stream::Vec3From(stream::At(j, "prim_i_pos"), "prim_i_pos");
  g.prim_j_pos = stream::Vec3From(stream::At(j, "prim_j_pos"), "prim_j_pos");
  return g;
}

Json ExecutionLogJson(const ExecutionLog& log) {
  return {{"outcome", ToString(log.outcome)},
          {"stop_reason", log.stop_reason},
          {"detail", log.detail},
          {"width_after_close", stream::Num(log.width_after_close)},
          {"width_final", stream::Num(log.width_final)},
          {"approach_travel", stream::Num(log.approach_travel)},
          {"peak_force", stream::Num(log.peak_force)}};
}

Json PlanRecordJson(const GraspSource& source, const std::vector<PlannedGrasp>& plan) {
  Json grasps = Json::array();
  for (const PlannedGrasp& g : plan) grasps.push_back(PlannedGraspJson(g));
  Json out = {{"source", source.name()}, {"grasps", grasps}};
  if (const auto* ega = dynamic_cast<const EgaGraspSource*>(&source)) {
    const EgaLayout& L = ega->layout();
    Json prims = Json::array();
    for (const GraspPrimitive& p : L.primitives) {
      prims.push_back({{"id", p.id},
                       {"X", stream::Vec3Json(p.X)},
                       {"t", stream::Vec3Json(p.t)},
                       {"side", stream::Vec3Json(p.side)},
                       {"colour", Json::array({stream::Vec3Json(p.colour[0]), stream::Vec3Json(p.colour[1]),
                                               stream::Vec3Json(p.colour[2])})},
                       {"group", p.group},
                       {"large_group", p.large_group}});
    }
    out["perception"] = {{"primitives_2d", L.primitives_2d},
                         {"primitives_3d", L.primitives_3d},
                         {"groups", L.groups},
                         {"large_groups", L.large_groups},
                         {"primitives", prims}};
  }
  const std::string info = source.LayoutInfo();
  if (!info.empty()) {
    Json j = Json::parse(info, nullptr, false);
    if (!j.is_discarded()) {
      if (j.is_object()) j.erase("ms");  // wall-clock timings: not part of the result
      out["info"] = j;
    }
  }
  return out;
}

GraspPlan ExecutorPlan(const PlannedGrasp& g) {
  GraspPlan plan;
  plan.X_WE = g.X_WE;
  plan.opening = g.opening;
  plan.close = g.close;
  plan.pinch = g.pinch;
  plan.side_contact = g.side_contact;
  return plan;
}

ExecutionParams ExecutionParamsFor(const Scenario& s) { return s.execution; }

namespace {

void WriteAtomically(const fs::path& path, const std::string& text) {
  std::ostringstream tmp_name;
  tmp_name << path.filename().string() << ".tmp" << std::hash<std::thread::id>{}(std::this_thread::get_id());
  const fs::path tmp = path.parent_path() / tmp_name.str();
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
    if (!f) throw std::runtime_error(tmp.string() + ": write failed");
  }
  fs::rename(tmp, path);
}

std::string Slurp(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error(p.string() + ": cannot open");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

void WriteRecordingHeader(const std::string& dir, const Scenario& scenario) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the recording folder: " + ec.message());
  const Json header = {
      {"format", "graspbed-recording"}, {"version", 1}, {"scenario", "scenario.yaml"}, {"name", scenario.name}};
  WriteAtomically(fs::path(dir) / "recording.json", header.dump(2) + "\n");
  WriteAtomically(fs::path(dir) / "scenario.yaml", ResolvedScenarioYaml(scenario));
}

std::string TrialRecordingDir(const std::string& dir, int index) {
  std::ostringstream n;
  n << "trial_" << std::setw(6) << std::setfill('0') << index;
  return (fs::path(dir) / n.str()).string();
}

TrialReplay ReplayTrial(const std::string& trial_dir, const Scenario& scenario) {
  TrialReplay out;
  out.dir = trial_dir;
  const fs::path root(trial_dir);
  const fs::path trial_path = root / "trial.json";
  const Json trial = stream::ReadJsonFile(trial_path);
  Json recorded_plan;
  try {
    out.trial_index = stream::At(trial, "trial_index").get<int>();
    out.planned = stream::At(trial, "planned").get<bool>();
    out.executed = stream::At(trial, "executed").get<bool>();
    stream::At(trial, "layout_index").get<int>();
    stream::At(trial, "trial_seed").get<uint64_t>();
  } catch (const std::exception& e) {
    throw std::runtime_error(trial_path.string() + ": " + e.what());
  }
  if (out.planned) recorded_plan = stream::ReadJsonFile(root / "plan.json");

  ReplayRobot replay(trial_dir);
  if (Status s = replay.Start(); !s.ok()) {
    out.detail = "activation: " + s.ToString();
    return out;
  }
  std::unique_ptr<GraspSource> source = MakeGraspSource(scenario);
  auto* robot_source = dynamic_cast<RobotGraspSource*>(source.get());
  out.plan_replayable = out.planned && robot_source != nullptr;
  if (out.plan_replayable) {
    source->SetLayout(trial.at("layout_index").get<int>(), trial.at("trial_seed").get<uint64_t>());
    try {
      const std::vector<PlannedGrasp> plan = robot_source->Plan(replay.robot());
      out.replayed_plan = PlanRecordJson(*source, plan);
      for (const PlannedGrasp& g : plan) out.plan_grasps += g.none ? 0 : 1;
      if (out.replayed_plan.contains("perception"))
        out.primitives = static_cast<int>(out.replayed_plan["perception"]["primitives"].size());
      out.plan_identical = out.replayed_plan.dump() == recorded_plan.dump();
      if (!out.plan_identical && out.detail.empty()) out.detail = "the replayed plan differs from plan.json";
    } catch (const std::exception& e) {
      out.detail = std::string("planning failed on replay: ") + e.what();
    }
  }
  // Planning with ground truth cannot be replayed: go straight to the execution's events.
  const bool skip = out.planned && !out.plan_replayable;
  if (!replay.TakeMarker(kExecuteMarker, skip)) {
    if (out.detail.empty()) out.detail = replay.divergence();
    return out;
  }
  if (out.executed) {
    const PlannedGrasp g = PlannedGraspFrom(stream::At(trial, "grasp"));
    const GraspPlan plan = ExecutorPlan(g);
    ExecutionParams params = ExecutionParamsFor(scenario);
    std::unique_ptr<TouchReadout> readout;
    if (FingertipSensor* t = replay.robot().tactile) {
      const std::vector<TipInfo> tips = t->tips();
      if (!tips.empty() && tips[0].unit == "counts") readout = std::make_unique<haptics::FsrTouchReadout>();
    }
    params.readout = readout.get();
    if (g.max_pinch_width >= 0.0) params.max_pinch_width = g.max_pinch_width;
    const ExecutionLog log = ExecuteGrasp(replay.robot(), plan, params);
    const Json replayed = ExecutionLogJson(log);
    out.outcome = ToString(log.outcome);
    const Json& recorded = stream::At(trial, "log");
    out.execution_identical =
        !replay.diverged() && replayed.dump() == recorded.dump() && replay.consumed() == replay.total();
    if (!out.execution_identical && out.detail.empty()) {
      if (replay.diverged()) {
        out.detail = replay.divergence();
      } else if (replayed.dump() != recorded.dump()) {
        out.detail = "verdict differs: replayed " + replayed.dump() + ", recorded " + recorded.dump();
      } else {
        out.detail = std::to_string(replay.total() - replay.consumed()) + " recorded events left unused";
      }
    }
  }
  return out;
}

std::vector<TrialReplay> ReplayRecording(const std::string& dir) {
  const fs::path root(dir);
  const Json header = stream::ReadJsonFile(root / "recording.json");
  if (header.value("format", "") != "graspbed-recording" || header.value("version", 0) != 1) {
    throw std::runtime_error((root / "recording.json").string() +
                             ": field 'format'/'version': expected graspbed-recording version 1");
  }
  const fs::path scen = root / header.value("scenario", "scenario.yaml");
  const Scenario scenario = ParseScenario(Slurp(scen), scen.string(), root.string());
  std::vector<std::string> trials;
  for (const fs::directory_entry& e : fs::directory_iterator(root)) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && n.rfind("trial_", 0) == 0) trials.push_back(e.path().string());
  }
  std::sort(trials.begin(), trials.end());
  if (trials.empty()) throw std::runtime_error(dir + ": no trial_* folders: not a recording");
  std::vector<TrialReplay> out;
  out.reserve(trials.size());
  for (const std::string& t : trials) out.push_back(ReplayTrial(t, scenario));
  return out;
}

}  // namespace tb
