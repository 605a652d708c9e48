// Runs the trials of one scenario on one simulated rig (one worker). Each trial: reset the world,
// randomise the layout (seeded by the layout index, so every worker count gives the same layout),
// settle, plan, execute through the device layer, and score with ground truth.
#pragma once

#include <memory>

#include "campaign/grasp_source.h"
#include "campaign/layout.h"
#include "campaign/scenario.h"
#include "campaign/trial_record.h"
#include "sim/sim_rig.h"

namespace tb {

class TrialRunner {
 public:
  // Loads the scene and checks every body the scenario names; throws std::runtime_error naming the
  // scenario file and field on any mismatch.
  explicit TrialRunner(const Scenario& scenario);
  ~TrialRunner();

  int slots() const { return source_->slots(); }
  int total_trials() const { return scenario_.trials * slots(); }

  // Runs trial `index` (0 <= index < total_trials()). Never throws for a simulation failure: that is
  // recorded as Outcome::kSimError.
  TrialRecord Run(int index);

  SimRig& rig() { return *rig_; }

 private:
  Scenario scenario_;
  std::unique_ptr<SimRig> rig_;
  std::unique_ptr<LayoutRandomiser> layout_;
  std::unique_ptr<GraspSource> source_;
  std::string scene_stem_;
  // Cache: the plan for the current layout, shared by its slots when run in order.
  int planned_layout_ = -1;
  std::vector<PlannedGrasp> plan_;
};

}  // namespace tb
