#include "sim/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <mutex>

namespace tb {
namespace {

thread_local std::vector<std::string> t_warnings;

void ThrowingError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }

void RecordingWarning(const char* msg) {
  // Bounded, so a diverging loop cannot grow it without limit.
  if (t_warnings.size() < 64) t_warnings.emplace_back(msg);
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowingError;
    mju_user_warning = RecordingWarning;
  });
}

const std::vector<std::string>& MujocoWarnings() { return t_warnings; }
void ClearMujocoWarnings() { t_warnings.clear(); }

}  // namespace tb
