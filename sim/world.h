// The MuJoCo world: one model, one data, and the "firmware" controllers that run before every step.
// Contract: Load() throws tb::MujocoError naming the file if the MJCF is missing or broken. Step() runs
// every registered controller, then mj_step, then checks for divergence (a MuJoCo warning such as
// bad qacc, or a non-finite state); once diverged the world refuses to step (kFault) until Reset().
// Stepping is deterministic: the same model, reset and command sequence give bit-identical states.
// One SimWorld per thread; nothing here is shared between worlds.
#pragma once

#include <mujoco/mujoco.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "devices/status.h"

namespace tb {

class SimWorld {
 public:
  // Runs before each mj_step; may write d->ctrl, d->mocap_*, d->xfrc_applied.
  using Controller = std::function<void(const mjModel* m, mjData* d)>;

  // timestep > 0 overrides the model's own.
  static std::unique_ptr<SimWorld> Load(const std::string& mjcf_path, double timestep = 0.0);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  const mjModel* model() const { return m_; }
  mjModel* mutable_model() { return m_; }  // for reset-time randomisation of colours only
  const mjData* data() const { return d_; }
  mjData* mutable_data() { return d_; }
  const std::string& path() const { return path_; }

  // Resets to the keyframe "home" if the model has one, else to qpos0; clears the divergence flag.
  void Reset();
  // Recomputes derived quantities after the state was edited (mj_forward).
  void Forward();
  // Advances n steps. kFault (with the MuJoCo warning text) if the simulation diverged.
  Status Step(int n = 1);
  double time() const { return d_->time; }
  double timestep() const { return m_->opt.timestep; }
  bool diverged() const { return diverged_; }
  const std::string& divergence() const { return divergence_; }

  // Stop requests and step budgets, checked before every step so that a long trial (hours of hold,
  // a tiny timestep) ends promptly. Once tripped, Step() returns kFault at once without stepping
  // until Reset() or the setting is changed; the trip is not a divergence.
  // interrupt: stop when *flag is true (nullptr = never). step_limit: refuse to step once
  // step_count() reaches it (-1 = no limit).
  void set_interrupt(const std::atomic<bool>* flag) { interrupt_ = flag; }
  void set_step_limit(int64_t step_limit) { step_limit_ = step_limit; }
  bool interrupted() const { return interrupted_; }
  bool over_budget() const { return over_budget_; }

  // Returns an id to remove it with; controllers run in registration order.
  int AddController(Controller c);
  void RemoveController(int id);

  // Cost accounting: mj_step calls and the wall time spent inside them since construction.
  int64_t step_count() const { return step_count_; }
  double step_seconds() const { return step_seconds_; }

  // Name lookup that throws MujocoError naming the model file, the kind and the name.
  int RequireId(mjtObj type, const std::string& name) const;

 private:
  SimWorld(mjModel* m, std::string path);
  bool CheckDivergence(double t_before);

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::string path_;
  int home_key_ = -1;
  std::vector<std::pair<int, Controller>> controllers_;
  int next_controller_id_ = 0;
  bool diverged_ = false;
  std::string divergence_;
  int64_t step_count_ = 0;
  double step_seconds_ = 0.0;
  const std::atomic<bool>* interrupt_ = nullptr;
  int64_t step_limit_ = -1;
  bool interrupted_ = false, over_budget_ = false;
};

}  // namespace tb
