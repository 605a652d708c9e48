#include "campaign/trial_runner.h"

#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "algorithms/grasping/grasp_execution.h"
#include "algorithms/haptics/touch_readout.h"
#include "algorithms/objectbirth/hand_eye.h"
#include "campaign/display.h"
#include "campaign/sim_bench.h"
#include "campaign/trial_budget.h"
#include "campaign/trial_recording.h"
#include "devices/drivers/recording.h"
#include "devices/recalibrated_stereo_camera.h"
#include "sim/mujoco_errors.h"
#include "sim/render/sim_stereo_camera.h"

namespace tb {
namespace {

class TruthView : public ExperimenterView {
 public:
  explicit TruthView(TrialBench& bench) : t_(bench.truth()), camera_(bench.truth_camera()), world_(bench.world()) {}
  bool HasObject(const std::string& body) const override { return t_.HasObject(body); }
  Pose ObjectPose(const std::string& body) const override { return t_.BodyPose(body); }
  std::vector<std::string> Objects() const override { return t_.Objects(); }
  SimStereoCamera* truth_camera() const override { return camera_; }
  const SimWorld* world() const override { return world_; }

 private:
  const WorldTruth& t_;
  SimStereoCamera* camera_;
  const SimWorld* world_;
};

// The referee: ground-truth snapshots at the executor's phase boundaries. Target "*": every object is
// watched, and the one that rose most by the end of the lift becomes the target.
class Referee : public ExecutionObserver {
 public:
  Referee(const WorldTruth& truth, std::string target) : truth_(truth), target_(std::move(target)) {}
  void OnPhase(Phase phase) override {
    if (target_.empty()) return;
    if (target_ == "*") {
      if (phase == Phase::kStart) {
        for (const std::string& b : truth_.Objects()) z0_all_.emplace_back(b, truth_.BodyPose(b).translation().z());
        return;
      }
      if (phase != Phase::kLifted) return;
      double best = -1e9;
      for (const auto& [b, z0] : z0_all_) {
        const double rise = truth_.BodyPose(b).translation().z() - z0;
        if (rise > best) best = rise, target_ = b, z0_ = z0;
      }
      if (target_ == "*") return;  // no objects
    }
    const Pose X_WO = truth_.BodyPose(target_);
    switch (phase) {
      case Phase::kStart:
        z0_ = X_WO.translation().z();
        break;
      case Phase::kLifted:
        lifted_ = true;
        rise_lift_ = X_WO.translation().z() - z0_;
        p_EO_hold_ = truth_.TcpPose().inverse() * X_WO.translation();
        break;
      case Phase::kDone:
        done_ = true;
        rise_end_ = X_WO.translation().z() - z0_;
        slip_ = (truth_.TcpPose().inverse() * X_WO.translation() - p_EO_hold_).norm();
        break;
      default:
        break;
    }
  }
  // The target: as given, or for "*" the object chosen at the lift ("*" if the trial ended before).
  const std::string& target() const { return target_; }
  bool lifted_ = false, done_ = false;
  double z0_ = 0, rise_lift_ = 0, rise_end_ = 0, slip_ = 0;
  Vec3 p_EO_hold_ = Vec3::Zero();

 private:
  const WorldTruth& truth_;
  std::string target_;
  std::vector<std::pair<std::string, double>> z0_all_;
};

std::string LayoutJson(const WorldTruth& truth) {
  std::ostringstream o;
  o.precision(6);
  o << std::fixed << "{";
  bool first = true;
  for (const std::string& b : truth.Objects()) {
    const Pose X = truth.BodyPose(b);
    const Quat q(X.linear());
    o << (first ? "" : ",") << "\"" << b << "\":[" << X.translation().x() << "," << X.translation().y() << ","
      << X.translation().z() << "," << q.w() << "," << q.x() << "," << q.y() << "," << q.z() << "]";
    first = false;
  }
  o << "}";
  return o.str();
}

// Nearest object to a point: the target of a world-frame grasp that names none.
std::string NearestObject(const WorldTruth& truth, const Vec3& p) {
  std::string best;
  double best_d = 1e9;
  for (const std::string& b : truth.Objects()) {
    const double d = (truth.BodyPose(b).translation() - p).head<2>().norm();
    if (d < best_d) best_d = d, best = b;
  }
  return best;
}

// The planned grasp, into the record (the target: as planned, or the object nearest the grasp).
void DescribeGrasp(const PlannedGrasp& g, const WorldTruth& truth, TrialRecord* rec) {
  rec->grasp_name = g.name;
  rec->grasp_type = g.type;
  rec->filter_mode = g.filter_mode;
  rec->ega_variant = g.variant;
  rec->pair_rank = g.pair_rank;
  rec->pair_index = g.pair_index;
  rec->prim_i = g.prim_i;
  rec->prim_j = g.prim_j;
  rec->prim_i_pos = g.prim_i_pos;
  rec->prim_j_pos = g.prim_j_pos;
  rec->target = g.target.empty() ? NearestObject(truth, g.X_WE.translation()) : g.target;
  rec->grasp_position = g.X_WE.translation();
  const Quat q(g.X_WE.linear());
  rec->grasp_quat = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  rec->opening = g.opening;
}

// A duplicate's result: everything the execution and the referee gave the trial it repeats (the
// fields VisitTrialFields marks kTrialResult).
void CopyResult(const TrialRecord& o, TrialRecord* rec) {
  VisitTrialFields(
      [](const TrialField& f, auto& to, const auto& from) {
        if (f.flags & kTrialResult) to = from;
      },
      *rec, o);
}

// The executor's log and the referee's ground truth, into the record.
void Score(const ExecutionLog& log, const Referee& referee, const SuccessCriteria& success, const WorldTruth& truth,
           const PlannedGrasp& g, TrialRecord* rec) {
  // "*": the object that rose most, or the nearest one if the trial ended before the lift.
  rec->target = referee.target() == "*" ? NearestObject(truth, g.X_WE.translation()) : referee.target();
  rec->outcome = log.outcome;
  rec->stop_reason = log.stop_reason;
  rec->width_after_close = log.width_after_close;
  rec->width_final = log.width_final;
  rec->approach_travel = log.approach_travel;
  rec->peak_force = log.peak_force;
  rec->error = log.detail;
  rec->gt_lifted = referee.lifted_ && referee.rise_lift_ >= success.min_lift;
  rec->gt_lift = referee.done_ ? referee.rise_end_ : (referee.lifted_ ? referee.rise_lift_ : 0.0);
  rec->gt_slip = referee.slip_;
  rec->gt_held = referee.done_ && referee.rise_end_ >= success.min_lift && referee.slip_ <= success.max_slip;
  rec->gt_success = rec->gt_lifted && rec->gt_held;
}

}  // namespace

TrialRunner::TrialRunner(const Scenario& scenario) : scenario_(scenario) {
  auto sim = std::make_unique<SimBench>(scenario);
  sim_ = sim.get();
  bench_ = std::move(sim);
  Validate();
}

TrialRunner::TrialRunner(const Scenario& scenario, std::unique_ptr<TrialBench> bench)
    : scenario_(scenario), bench_(std::move(bench)) {
  if (bench_ == nullptr) throw std::invalid_argument("TrialRunner: no bench");
  sim_ = dynamic_cast<SimBench*>(bench_.get());
  Validate();
}

void TrialRunner::Validate() {
  const Scenario& scenario = scenario_;
  Robot& robot = bench_->robot();
  const WorldTruth& truth = bench_->truth();
  std::string objects;
  for (const std::string& o : truth.Objects()) objects += (objects.empty() ? "" : ", ") + o;
  auto require_object = [&](const std::string& field, const std::string& body) {
    if (!truth.HasObject(body)) {
      throw std::runtime_error(scenario.source_path + ": " + field + ": no free-floating object '" +
                               ShortForDisplay(body) + "' in " + scenario.scene + " (objects: " + objects + ")");
    }
  };
  for (const ObjectRandomisation& r : scenario.randomise)
    require_object("randomise." + ShortForDisplay(r.body), r.body);
  for (const ScriptedGrasp& g : scenario.grasps) {
    if (g.frame != "world") require_object("grasps." + ShortForDisplay(g.name) + ".frame", g.frame);
    if (!g.target.empty()) require_object("grasps." + ShortForDisplay(g.name) + ".target", g.target);
  }
  // Execution settings must respect the device layer's safety limits, or every trial would be refused.
  const SafetyLimits& lim = robot.arm->limits();
  const GripperInfo jaw = robot.gripper->info();
  auto require_at_most = [&](const char* field, double value, double limit, const char* unit) {
    if (value > limit) {
      throw std::runtime_error(scenario.source_path + ": " + field + ": expected at most " + std::to_string(limit) +
                               " " + unit + " (the device's safety limit), got " + std::to_string(value));
    }
  };
  const ExecutionParams& e = scenario.execution;
  require_at_most("execution.transfer_speed", e.transfer_speed, lim.max_linear_speed, "m/s");
  require_at_most("execution.approach_speed", e.approach_speed, lim.max_linear_speed, "m/s");
  require_at_most("execution.lift_speed", e.lift_speed, lim.max_linear_speed, "m/s");
  require_at_most("execution.shake_speed", e.shake_speed, lim.max_linear_speed, "m/s");
  require_at_most("execution.close_speed", e.close_speed, std::min(lim.max_finger_speed, jaw.max_speed), "m/s");
  require_at_most("execution.grip_force", e.grip_force, std::min(lim.max_grip_force, jaw.max_force), "N");
  require_at_most("execution.approach_max_force", e.approach_max_force, lim.max_wrist_force, "N");
  for (const ScriptedGrasp& g : scenario.grasps) {
    if (g.opening > jaw.max_width || g.opening < jaw.min_width) {
      throw std::runtime_error(scenario.source_path + ": grasps." + ShortForDisplay(g.name) +
                               ".opening: expected a width in [" + std::to_string(jaw.min_width) + ", " +
                               std::to_string(jaw.max_width) + "] m (the gripper's stroke), got " +
                               std::to_string(g.opening));
    }
  }
  // FSR tips report raw counts: the robot compares newtons through the host's inverse (the nominal
  // electronics and the paper's sum calibration), as a real rig's software would.
  if (FingertipSensor* t = robot.tactile) {
    const std::vector<TipInfo> tips = t->tips();
    if (!tips.empty() && tips[0].unit == "counts") readout_ = std::make_unique<haptics::FsrTouchReadout>();
  }
  source_ = MakeGraspSource(scenario);
  const double timestep = bench_->counters().timestep;
  ValidateTrialBudget(scenario, source_->slots(), timestep, lim);
  step_limit_ = TrialStepLimit(EstimateTrialBudget(scenario, timestep, lim));
  scene_stem_ = std::filesystem::path(scenario.scene).stem().string();
  if (auto* x = dynamic_cast<ExperimenterGraspSource*>(source_.get());
      x != nullptr && x->needs_simulator() && bench_->world() == nullptr) {
    throw std::runtime_error(scenario.source_path + ": generator." + source_->name() +
                             ": this source plans from the simulator's own state, which only an in-process rig "
                             "has; it cannot run on the robot at " +
                             bench_->where());
  }
  // Validates the camera names and the image size now; the GL context comes with the first trial.
  if (source_->needs_camera()) MakeCamera("generator." + source_->name() + ": the grasp source");
}

void TrialRunner::MakeCamera(const std::string& who) {
  try {
    camera_ = bench_->camera();
  } catch (const std::exception& err) {
    throw std::runtime_error(scenario_.source_path + ": " + who + " needs the stereo camera: " + err.what());
  }
}

SimRig& TrialRunner::rig() {
  if (sim_ == nullptr) throw std::logic_error("TrialRunner::rig(): the bench is " + bench_->where());
  return sim_->rig();
}

TrialRunner::~TrialRunner() = default;

Robot& TrialRunner::robot() { return recording_ != nullptr ? recording_->robot() : bench_->robot(); }

void TrialRunner::set_record_dir(const std::string& dir) {
  record_dir_ = dir;
  recording_.reset();
  if (dir.empty()) return;
  WriteRecordingHeader(dir, scenario_);
  recording_ = std::make_unique<RecordingRobot>(bench_->robot());
}

void TrialRunner::BeginRecording(int index) {
  if (recording_ == nullptr) return;
  EnsureCamera();  // the camera's calibration goes into the folder (set by EnsureCamera)
  const std::filesystem::path final_dir(TrialRecordingDir(record_dir_, index));
  record_tmp_ = (final_dir.parent_path() / ("." + final_dir.filename().string() + ".tmp")).string();
  std::filesystem::remove_all(record_tmp_);
  record_planned_ = record_executed_ = false;
  record_grasp_.clear();
  record_log_.clear();
  if (Status s = recording_->Begin(record_tmp_); !s.ok()) throw std::runtime_error("recording: " + s.ToString());
}

void TrialRunner::EndRecording(const TrialRecord& r) {
  if (recording_ == nullptr || record_tmp_.empty()) return;
  recording_->End();
  const std::string tmp = record_tmp_;
  record_tmp_.clear();
  if (interrupted_) {  // abandoned trials are not results, nor recordings
    std::filesystem::remove_all(tmp);
    return;
  }
  nlohmann::json t = {{"trial_index", r.trial_index},
                      {"layout_index", r.layout_index},
                      {"grasp_index", r.grasp_index},
                      {"trial_seed", r.trial_seed},
                      {"scene", r.scene},
                      {"source", source_->name()},
                      {"planned", record_planned_},
                      {"executed", record_executed_},
                      {"outcome", ToString(r.outcome)},
                      {"error", r.error}};
  t["grasp"] = record_grasp_.empty() ? nlohmann::json(nullptr) : nlohmann::json::parse(record_grasp_);
  t["log"] = record_log_.empty() ? nlohmann::json(nullptr) : nlohmann::json::parse(record_log_);
  {
    std::ofstream f(std::filesystem::path(tmp) / "trial.json");
    f << t.dump(2) << '\n';
    if (!f) throw std::runtime_error(tmp + "/trial.json: write failed");
  }
  const std::string final_dir = TrialRecordingDir(record_dir_, r.trial_index);
  std::filesystem::remove_all(final_dir);
  std::filesystem::rename(tmp, final_dir);
}

void TrialRunner::set_after_grasp(AfterGrasp f) {
  if (f && bench_->world() == nullptr) {
    throw std::runtime_error(scenario_.source_path +
                             ": the phase after the grasp scores against the simulator, which only an in-process "
                             "rig has; it cannot run on the robot at " +
                             bench_->where());
  }
  after_grasp_ = std::move(f);
  if (after_grasp_ && camera_ == nullptr) MakeCamera("the phase after the grasp");
}

void TrialRunner::set_interrupt(const std::atomic<bool>* flag) { bench_->set_interrupt(flag); }

void TrialRunner::EnsureCamera() {
  if (camera_ == nullptr) return;
  if (!camera_->active()) {
    if (camera_->state() == LifecycleState::kUnconfigured) {
      if (Status s = camera_->Configure(); !s.ok()) throw std::runtime_error("stereo camera: " + s.ToString());
    }
    if (Status s = camera_->Activate(); !s.ok()) throw std::runtime_error("stereo camera: " + s.ToString());
  }
  StereoCamera* cam = estimated_camera_ != nullptr ? estimated_camera_.get() : camera_;
  bench_->robot().camera = cam;
  if (recording_ != nullptr) recording_->set_camera(cam);
}

void TrialRunner::CalibrateCamera() {
  if (Status s = bench_->Reset(); !s.ok()) throw std::runtime_error(s.ToString());
  bench_->SetStepBudget(-1);
  EnsureCamera();
  const objectbirth::HandEyeResult he = objectbirth::CalibrateHandEye(bench_->robot(), hand_eye_params_);
  if (!he.ok) {
    hand_eye_failure_ = he.error;
    throw std::runtime_error(scenario_.source_path + ": camera_calibration: estimated: " + he.error);
  }
  auto cam = std::make_unique<RecalibratedStereoCamera>(camera_, he.X_WC1);
  if (Status s = cam->Configure(); !s.ok()) throw std::runtime_error("stereo camera: " + s.ToString());
  if (Status s = cam->Activate(); !s.ok()) throw std::runtime_error("stereo camera: " + s.ToString());
  estimated_camera_ = std::move(cam);
  hand_eye_corners_ = he.corners_seen;
  hand_eye_rms_mm_ = 1000 * he.rms;
  const Pose truth = camera_->calibration().X_WC1;  // the model's pose: for the report only
  hand_eye_error_mm_ = 1000 * (he.X_WC1.translation() - truth.translation()).norm();
  hand_eye_error_deg_ = Eigen::AngleAxisd(he.X_WC1.linear() * truth.linear().transpose()).angle() * 180 / M_PI;
  EnsureCamera();
}

void TrialRunner::FindDuplicates() {
  executed_.clear();
  duplicate_of_.assign(plan_.size() + static_cast<size_t>(std::max(0, slots())), -1);
  auto same = [](const PlannedGrasp& a, const PlannedGrasp& b) {
    return !a.none && !b.none && a.X_WE.matrix() == b.X_WE.matrix() && a.opening == b.opening && a.close == b.close &&
           a.pinch == b.pinch && a.side_contact == b.side_contact && a.max_pinch_width == b.max_pinch_width &&
           a.target == b.target;
  };
  for (size_t k = 0; k < plan_.size(); ++k) {
    for (size_t j = 0; j < k; ++j) {
      if (duplicate_of_[j] < 0 && same(plan_[j], plan_[k])) {
        duplicate_of_[k] = static_cast<int>(j);
        break;
      }
    }
  }
}

void TrialRunner::Explain(const TrialRecord& rec) {
  cv::Mat end_left;
  if (camera_ != nullptr && camera_->active()) {
    Result<StereoFrame> f = camera_->Capture();
    if (f.ok()) end_left = f.value.left;
  }
  std::error_code ec;
  std::filesystem::create_directories(explain_dir_, ec);
  std::string type = rec.grasp_type;
  for (char& c : type) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  const std::string path = (std::filesystem::path(explain_dir_) /
                            (scene_stem_ + "_t" + std::to_string(rec.trial_index) + "_" + type + ".png"))
                               .string();
  source_->Explain(rec.grasp_index, rec, end_left, path);
}

// Where the world's counters stood when the trial began: the record's steps, physics time and wall
// time are counted from here.
struct TrialRunner::TrialClock {
  using WallClock = std::chrono::steady_clock;
  explicit TrialClock(const PhysicsCounters& world)
      : wall0(WallClock::now()), steps0(world.steps), step_s0(world.step_seconds) {}
  WallClock::time_point wall0;
  int64_t steps0;
  double step_s0;
};

TrialRecord TrialRunner::NewRecord(int index) const {
  TrialRecord rec;
  rec.trial_index = index;
  rec.layout_index = index / slots();
  rec.grasp_index = index % slots();
  rec.trial_seed = LayoutSeed(scenario_.seed, rec.layout_index);
  rec.scene = scene_stem_;
  return rec;
}

TrialRecord& TrialRunner::Finish(TrialRecord& r, const TrialClock& start) {
  // A bench that broke (the robot's link lost) gave this trial no fair chance: it is not a result,
  // whichever step it failed at. Every path of Run() ends here, so none can store it.
  if (const std::string why = bench_->broken(); !why.empty()) {
    if (recording_ != nullptr && !record_tmp_.empty()) {
      recording_->End();
      std::filesystem::remove_all(record_tmp_);
      record_tmp_.clear();
    }
    throw std::runtime_error("robot " + bench_->where() + ": " + why + " (trial " + std::to_string(r.trial_index) +
                             " not stored)");
  }
  const PhysicsCounters world = bench_->counters();
  if (world.interrupted) {  // abandoned, not a result
    interrupted_ = true;
    r.outcome = Outcome::kSimError;
    r.error = "interrupted";
  }
  r.steps = world.steps - start.steps0;
  // MuJoCo resets the state (time included) when it detects instability, so after a divergence
  // the simulated time is only known from the step count.
  r.sim_time = world.diverged ? static_cast<double>(r.steps) * world.timestep : world.time;
  r.step_time = world.step_seconds - start.step_s0;
  r.wall_time = std::chrono::duration<double>(TrialClock::WallClock::now() - start.wall0).count();
  EndRecording(r);
  return r;
}

bool TrialRunner::SlotIsEmpty(const TrialRecord& rec) const {
  return planned_layout_ == rec.layout_index &&
         (rec.grasp_index >= static_cast<int>(plan_.size()) || plan_[static_cast<size_t>(rec.grasp_index)].none);
}

TrialRecord TrialRunner::RecordEmptySlot(TrialRecord& rec, const TrialClock& start) {
  rec.outcome = Outcome::kUnreachable;
  rec.error = "the grasp source produced no grasp for this slot";
  rec.layout_json.clear();
  rec.plan_info.clear();
  TrialRecord& r = Finish(rec, start);
  r.steps = 0, r.sim_time = 0, r.step_time = 0;  // the same record whichever worker planned the layout
  return r;
}

bool TrialRunner::SettleLayout(TrialRecord* rec) {
  if (Status s = bench_->Reset(); !s.ok()) throw std::runtime_error(s.ToString());
  bench_->SetStepBudget(step_limit_);
  if (Status s = bench_->ApplyLayout(rec->trial_seed); !s.ok()) throw std::runtime_error(s.ToString());
  const double timestep = bench_->counters().timestep;
  if (Status s = bench_->Settle(std::max(1, static_cast<int>(std::lround(scenario_.settle_time / timestep))));
      !s.ok()) {
    rec->outcome = Outcome::kSimError;
    rec->error = "settling: " + s.message();
    return false;
  }
  return true;
}

void TrialRunner::PlanLayout(const TrialRecord& rec) {
  EnsureCamera();
  // Realism (off by default): the plan's images follow from the layout alone, whichever worker plans.
  if (camera_ != nullptr) bench_->ReseedCamera(rec.trial_seed, 0);
  planned_layout_ = -1;
  source_->SetLayout(rec.layout_index, rec.trial_seed);
  // Only an experimenter's source gets the view of ground truth (campaign/grasp_source.h).
  if (auto* x = dynamic_cast<ExperimenterGraspSource*>(source_.get())) {
    TruthView view(*bench_);
    plan_ = x->Plan(robot(), view);
  } else if (auto* r = dynamic_cast<RobotGraspSource*>(source_.get())) {
    plan_ = r->Plan(robot());
  } else {
    throw std::logic_error("grasp source '" + source_->name() + "' is neither a robot nor an experimenter source");
  }
  plan_info_ = source_->LayoutInfo();
  FindDuplicates();
  planned_layout_ = rec.layout_index;
  if (recording_ != nullptr && !record_tmp_.empty()) {
    std::ofstream f(std::filesystem::path(record_tmp_) / "plan.json");
    f << PlanRecordJson(*source_, plan_).dump(1) << '\n';
    if (!f) throw std::runtime_error(record_tmp_ + "/plan.json: write failed");
    record_planned_ = true;
  }
}

bool TrialRunner::ReuseDuplicate(TrialRecord* rec, bool explain, const TrialClock& start) {
  const int original = duplicate_of_[static_cast<size_t>(rec->grasp_index)];
  if (original < 0 || explain || after_grasp_) return false;
  const auto it = executed_.find(original);
  if (it == executed_.end()) return false;
  const TrialRecord& o = it->second;
  CopyResult(o, rec);
  Finish(*rec, start);
  rec->steps = o.steps;  // the trial it stands for
  rec->sim_time = o.sim_time;
  return true;
}

void TrialRunner::ExecuteAndScore(const PlannedGrasp& g, bool explain, const TrialClock& start, TrialRecord* rec) {
  const GraspPlan plan = ExecutorPlan(g);
  ExecutionParams params = ExecutionParamsFor(scenario_);
  params.readout = readout_.get();
  if (g.max_pinch_width >= 0.0) params.max_pinch_width = g.max_pinch_width;
  Referee referee(bench_->truth(), rec->target);
  if (recording_ != nullptr) record_grasp_ = PlannedGraspJson(g).dump();
  const ExecutionLog log = ExecuteGrasp(robot(), plan, params, &referee);
  if (recording_ != nullptr) {
    record_executed_ = true;
    record_log_ = ExecutionLogJson(log).dump();
  }
  Score(log, referee, scenario_.success, bench_->truth(), g, rec);
  if (!RecordPhysicsFailure(rec)) {
    if (explain) Explain(*rec);
    if (after_grasp_) RunAfterGrasp(*rec);
  }
  // Only a trial whose physics held (checked again: the phase after the grasp steps the world too)
  // may stand for its duplicates.
  const PhysicsCounters world = bench_->counters();
  if (!world.diverged && !world.over_budget && !world.interrupted) {
    TrialRecord& kept = executed_[rec->grasp_index];
    kept = *rec;
    Finish(kept, start);
  }
}

bool TrialRunner::RecordPhysicsFailure(TrialRecord* rec) {
  const PhysicsCounters world = bench_->counters();
  if (world.diverged) {
    rec->outcome = Outcome::kSimError;
    rec->error = world.divergence;
    rec->gt_lifted = rec->gt_held = rec->gt_success = false;
    return true;
  }
  if (world.over_budget || world.interrupted) {
    rec->outcome = Outcome::kSimError;
    rec->error =
        world.interrupted ? "interrupted" : "step budget of " + std::to_string(step_limit_) + " steps exhausted";
    rec->gt_lifted = rec->gt_held = rec->gt_success = false;
    return true;
  }
  return false;
}

void TrialRunner::RunAfterGrasp(const TrialRecord& rec) {
  EnsureCamera();
  // Same light as the layout's plan (the exposure follows the layout's seed), but frames of its own per
  // grasp slot, so the noise never repeats the plan's.
  if (camera_ != nullptr) bench_->ReseedCamera(rec.trial_seed, (static_cast<uint64_t>(rec.grasp_index) + 1) << 32);
  bench_->SetStepBudget(-1);  // the grasp's budget does not cover the extra phase
  TruthView view(*bench_);
  after_grasp_(rec, bench_->robot(), view);
}

TrialRecord TrialRunner::Run(int index) {
  TrialClock start(bench_->counters());
  interrupted_ = false;
  TrialRecord rec = NewRecord(index);
  // A slot the cached plan of this layout leaves empty is no trial: no reset, no physics.
  if (SlotIsEmpty(rec)) return RecordEmptySlot(rec, start);

  try {
    if (scenario_.camera_calibration == "estimated" && camera_ != nullptr && estimated_camera_ == nullptr) {
      CalibrateCamera();
      const PhysicsCounters now = bench_->counters();
      start.steps0 = now.steps;  // the calibration is not part of the trial
      start.step_s0 = now.step_seconds;
    }
    if (!SettleLayout(&rec)) return Finish(rec, start);
    rec.layout_json = LayoutJson(bench_->truth());
    BeginRecording(index);

    // The plan depends only on the layout; a source may be expensive (perception), so plan once.
    // Reusing the plan across slots is valid because every slot starts from the same settled state.
    if (planned_layout_ != rec.layout_index) PlanLayout(rec);
    if (recording_ != nullptr) recording_->recorder().Mark(kExecuteMarker);
    if (SlotIsEmpty(rec)) return RecordEmptySlot(rec, start);
    rec.plan_info = plan_info_;
    const PlannedGrasp& g = plan_[rec.grasp_index];
    DescribeGrasp(g, bench_->truth(), &rec);

    // A grasp identical to an earlier slot of this layout (e.g. the same pair drawn in two filter
    // modes) starts from the same settled state, so its trial would repeat that one exactly: reuse it.
    const bool explain = !explain_dir_.empty() && source_->WantsExplanation(rec.grasp_index);
    if (ReuseDuplicate(&rec, explain, start)) return rec;
    ExecuteAndScore(g, explain, start, &rec);
  } catch (const std::exception& e) {
    rec.outcome = Outcome::kSimError;
    rec.error = e.what();
    rec.gt_lifted = rec.gt_held = rec.gt_success = false;
  }
  return Finish(rec, start);
}

}  // namespace tb
