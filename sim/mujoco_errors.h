// MuJoCo 2.2.2's default error handler prints "Press Enter to exit" and reads stdin, and both
// handlers write MUJOCO_LOG.TXT into the working directory. InstallMujocoHandlers() replaces them:
// errors throw tb::MujocoError (the engine stays usable), warnings are counted and kept per thread,
// so a test or a trial can fail on any warning. Idempotent and thread-safe.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace tb {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void InstallMujocoHandlers();

// Warnings raised through mju_warning on the calling thread since the last ClearMujocoWarnings().
const std::vector<std::string>& MujocoWarnings();
void ClearMujocoWarnings();

}  // namespace tb
