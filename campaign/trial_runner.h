// Runs the trials of one scenario on one bench (one worker): an in-process simulated rig, or a
// simulator behind the loopback robot protocol (campaign/trial_bench.h). Each trial: reset the world,
// randomise the layout (seeded by the layout index, so every worker count gives the same layout),
// settle, plan, execute through the device layer, and score with ground truth.
// A grasp source that needs_camera() gets the bench's stereo camera as robot.camera; its GL context
// is made on the first trial, on the thread that runs the trials (one runner, one thread).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/objectbirth/hand_eye.h"
#include "campaign/campaign_spec.h"
#include "campaign/grasp_source.h"
#include "campaign/trial_bench.h"
#include "campaign/trial_record.h"
#include "sim/split_mix64.h"

namespace tb {

class RecordingRobot;
class SimBench;
class SimRig;

class TrialRunner {
 public:
  // Loads the scene and checks every body the scenario names; throws std::runtime_error naming the
  // scenario file and field on any mismatch.
  // On an in-process simulated rig (campaign/sim_bench.h).
  explicit TrialRunner(const Scenario& scenario);
  // On the given bench (e.g. a remote robot, campaign/remote_bench.h), which must serve the
  // scenario's scene.
  TrialRunner(const Scenario& scenario, std::unique_ptr<TrialBench> bench);
  ~TrialRunner();

  int slots() const { return source_->slots(); }
  // 64-bit; the constructor checks it against kMaxCampaignTrials (campaign/trial_budget.h).
  int64_t total_trials() const { return static_cast<int64_t>(scenario_.layouts) * slots(); }

  // Runs trial `index` (0 <= index < total_trials()). Never throws for a simulation failure: that is
  // recorded as Outcome::kSimError.
  TrialRecord Run(int index);

  // A stop request: the world checks *flag before every step, so a running trial ends within one
  // step of it. Such a trial is abandoned: interrupted() is true and its record must not be stored.
  void set_interrupt(const std::atomic<bool>* flag);
  bool interrupted() const { return interrupted_; }  // of the last Run()

  // The in-process rig; throws std::logic_error on any other bench.
  SimRig& rig();
  TrialBench& bench() { return *bench_; }
  // The hand-eye estimate's error against the model's camera pose (camera_calibration: estimated,
  // after the first trial that needed the camera); negative before.
  double hand_eye_error_mm() const { return hand_eye_error_mm_; }
  double hand_eye_error_deg() const { return hand_eye_error_deg_; }
  int hand_eye_corners() const { return hand_eye_corners_; }
  double hand_eye_rms_mm() const { return hand_eye_rms_mm_; }  // the rigid fit's residual
  // Why the last hand-eye calibration failed ("" if none failed); the trial it was for is a sim_error.
  const std::string& hand_eye_failure() const { return hand_eye_failure_; }
  GraspSource& source() { return *source_; }
  // Explanation images (GraspSource::WantsExplanation) go to this directory ("" = none); it is
  // created when the first image is written. Images are named <scene>_t<trial>_<type>.png.
  void set_explain_dir(std::string dir) { explain_dir_ = std::move(dir); }
  // Record every trial's device streams under `dir` (campaign/trial_recording.h,
  // docs/record_replay.md): the algorithms then run on recording drivers wrapping the rig's. A
  // trial's folder appears complete (written aside and renamed) or not at all; "" = no recording.
  void set_record_dir(const std::string& dir);
  // A phase after the grasp (e.g. "birth of an object", evaluation/birth_run.h): called after every
  // executed grasp that did not end in a simulation error, while the robot still holds what it
  // grasped, with the trial's record and the experimenter's view (for scoring only). Setting one
  // gives the robot a stereo camera and turns off the reuse of duplicate grasps' trials. Throws
  // std::runtime_error if the bench has no camera to give, or is not in-process (the phase scores
  // against the simulator).
  using AfterGrasp = std::function<void(const TrialRecord& record, Robot& robot, const ExperimenterView& view)>;
  // The hand-eye calibration's cube and waits (camera_calibration: estimated); defaults otherwise.
  void set_hand_eye_params(const objectbirth::HandEyeParams& p) { hand_eye_params_ = p; }
  void set_after_grasp(AfterGrasp f);

 private:
  void EnsureCamera();
  Robot& robot();  // the rig's robot, or the recording one
  void BeginRecording(int index);
  void EndRecording(const TrialRecord& record);
  // camera_calibration "estimated": from a freshly reset world the robot calibrates its camera pose
  // itself (algorithms/objectbirth/hand_eye.h), once per runner; every later trial starts from a reset
  // again, so the trials do not depend on it (only the perception's X_WC1 does). Throws naming the
  // scenario field if the calibration fails.
  void CalibrateCamera();
  void Explain(const TrialRecord& record);
  void FindDuplicates();  // duplicate_of_ for plan_

  // Run(), step by step.
  struct TrialClock;                       // the world's counters at the trial's start (trial_runner.cc)
  TrialRecord NewRecord(int index) const;  // the slot's indices, seed and scene
  // The trial's steps and times since `start`, ended as abandoned if interrupted; ends its recording.
  // Throws (nothing to store) if the bench broke during the trial.
  TrialRecord& Finish(TrialRecord& r, const TrialClock& start);
  // A slot the cached plan of its layout leaves without a grasp, and its record (no physics).
  bool SlotIsEmpty(const TrialRecord& rec) const;
  TrialRecord RecordEmptySlot(TrialRecord& rec, const TrialClock& start);
  // Reset, the layout applied and settled; false (a simulation error in *rec) if settling failed.
  bool SettleLayout(TrialRecord* rec);
  void PlanLayout(const TrialRecord& rec);  // plan_, plan_info_, duplicate_of_ for rec's layout
  // The result of an earlier identical slot of this layout, if there is one to reuse.
  bool ReuseDuplicate(TrialRecord* rec, bool explain, const TrialClock& start);
  // Executes g, scores it with ground truth and runs the phases after it; kept for its duplicates.
  void ExecuteAndScore(const PlannedGrasp& g, bool explain, const TrialClock& start, TrialRecord* rec);
  // Divergence, an exhausted step budget or an interrupt: a simulation error whatever the referee saw.
  bool RecordPhysicsFailure(TrialRecord* rec);
  void RunAfterGrasp(const TrialRecord& rec);  // after_grasp_, with the camera and no step limit

  void Validate();  // the constructor's checks of the scenario against the bench's scene and limits
  void MakeCamera(const std::string& who);  // camera_, from the bench; throws naming `who`

  Scenario scenario_;
  std::unique_ptr<TrialBench> bench_;
  SimBench* sim_ = nullptr;  // bench_, when it is the in-process one
  std::unique_ptr<GraspSource> source_;
  std::string scene_stem_;

  StereoCamera* camera_ = nullptr;                  // the bench's; only if the source needs_camera()
  std::unique_ptr<StereoCamera> estimated_camera_;  // camera_ seen through the robot's own calibration
  std::unique_ptr<TouchReadout> readout_;           // raw-count (FSR) tips: their calibrated inverse
  std::string explain_dir_;
  std::string record_dir_;
  std::unique_ptr<RecordingRobot> recording_;
  std::string record_tmp_;       // the folder of the trial being recorded ("" = none)
  bool record_planned_ = false;  // this trial planned its layout (plan.json written)
  bool record_executed_ = false;
  std::string record_grasp_, record_log_;  // JSON of the executed grasp and its verdict
  AfterGrasp after_grasp_;
  objectbirth::HandEyeParams hand_eye_params_;
  std::string hand_eye_failure_;
  double hand_eye_error_mm_ = -1, hand_eye_error_deg_ = -1, hand_eye_rms_mm_ = -1;
  int hand_eye_corners_ = 0;
  int64_t step_limit_ = -1;  // per trial (TrialStepLimit)
  bool interrupted_ = false;
  // Cache: the plan for the current layout, shared by its slots when run in order.
  int planned_layout_ = -1;
  std::vector<PlannedGrasp> plan_;
  std::string plan_info_;
  // duplicate_of_[k]: the first earlier slot of the current plan with an identical grasp, or -1.
  // executed_: the records of this layout's trials run here, by slot, for reuse by duplicates.
  std::vector<int> duplicate_of_;
  std::map<int, TrialRecord> executed_;
};

}  // namespace tb
