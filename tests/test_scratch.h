// Where tests write files: build/test_scratch/pid<N>/, one directory per test process, so cases
// that ctest runs in parallel processes never delete each other's files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace tb::testing {

inline std::filesystem::path ScratchRoot() {
  return std::filesystem::path(TB_BINARY_DIR) / "test_scratch" / ("pid" + std::to_string(::getpid()));
}

}  // namespace tb::testing
