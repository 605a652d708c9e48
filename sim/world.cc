#include "sim/world.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "sim/mujoco_errors.h"

namespace tb {

std::unique_ptr<SimWorld> SimWorld::Load(const std::string& mjcf_path, double timestep) {
  InstallMujocoHandlers();
  if (!std::filesystem::exists(mjcf_path)) {
    throw MujocoError(mjcf_path + ": scene file does not exist");
  }
  char err[1024] = {0};
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(mjcf_path.c_str(), nullptr, err, sizeof(err));
  } catch (const MujocoError& e) {
    throw MujocoError(mjcf_path + ": " + e.what());
  }
  if (m == nullptr) throw MujocoError(mjcf_path + ": cannot load MJCF: " + err);
  if (timestep > 0.0) m->opt.timestep = timestep;
  return std::unique_ptr<SimWorld>(new SimWorld(m, mjcf_path));
}

SimWorld::SimWorld(mjModel* m, std::string path) : m_(m), path_(std::move(path)) {
  d_ = mj_makeData(m_);
  home_key_ = mj_name2id(m_, mjOBJ_KEY, "home");
  Reset();
}

SimWorld::~SimWorld() {
  if (d_ != nullptr) mj_deleteData(d_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

void SimWorld::Reset() {
  if (home_key_ >= 0) {
    mj_resetDataKeyframe(m_, d_, home_key_);
  } else {
    mj_resetData(m_, d_);
  }
  diverged_ = false;
  divergence_.clear();
  interrupted_ = over_budget_ = false;
  ClearMujocoWarnings();
  mj_forward(m_, d_);
}

void SimWorld::Forward() { mj_forward(m_, d_); }

int SimWorld::AddController(Controller c) {
  controllers_.emplace_back(next_controller_id_, std::move(c));
  return next_controller_id_++;
}

void SimWorld::RemoveController(int id) {
  controllers_.erase(
      std::remove_if(controllers_.begin(), controllers_.end(), [id](const auto& p) { return p.first == id; }),
      controllers_.end());
}

bool SimWorld::CheckDivergence(double t_before) {
  // Warnings that mean the state is no longer trustworthy (MuJoCo may already have reset it).
  // Full contact/constraint buffers silently drop contacts, so they count too; VGEOMFULL is render-only.
  static constexpr mjtWarning kFatal[] = {mjWARN_BADQACC, mjWARN_BADQVEL,     mjWARN_BADQPOS,  mjWARN_BADCTRL,
                                          mjWARN_INERTIA, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL};
  for (mjtWarning w : kFatal) {
    if (d_->warning[w].number > 0) {
      // MuJoCo may have reset the state (and its time) already: report the time of the step.
      divergence_ = "MuJoCo warning " + std::to_string(static_cast<int>(w)) + " at t=" + std::to_string(t_before) +
                    " s" + (MujocoWarnings().empty() ? std::string() : ": " + MujocoWarnings().front());
      return true;
    }
  }
  for (int i = 0; i < m_->nq; ++i) {
    if (!std::isfinite(d_->qpos[i])) {
      divergence_ = "non-finite qpos at t=" + std::to_string(t_before) + " s";
      return true;
    }
  }
  return false;
}

Status SimWorld::Step(int n) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < n; ++i) {
    if (diverged_) return {StatusCode::kFault, "simulation diverged: " + divergence_};
    if (interrupt_ != nullptr && interrupt_->load(std::memory_order_relaxed)) interrupted_ = true;
    if (interrupted_) return {StatusCode::kFault, "interrupted (stop requested)"};
    if (step_limit_ >= 0 && step_count_ >= step_limit_) over_budget_ = true;
    if (over_budget_) {
      return {StatusCode::kFault, "step budget exhausted after " + std::to_string(step_count_) + " steps"};
    }
    for (auto& [id, c] : controllers_) c(m_, d_);
    const double t_before = d_->time;
    const auto t0 = Clock::now();
    try {
      mj_step(m_, d_);
    } catch (const MujocoError& e) {
      diverged_ = true;
      divergence_ = e.what();
    }
    step_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
    ++step_count_;
    if (!diverged_ && CheckDivergence(t_before)) diverged_ = true;
  }
  if (diverged_) return {StatusCode::kFault, "simulation diverged: " + divergence_};
  return Status::Ok();
}

int SimWorld::RequireId(mjtObj type, const std::string& name) const {
  const int id = mj_name2id(m_, type, name.c_str());
  if (id < 0) {
    throw MujocoError(path_ + ": no " + std::string(mju_type2Str(type)) + " named '" + name + "'");
  }
  return id;
}

}  // namespace tb
