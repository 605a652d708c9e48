// Where tests write files: build/test_scratch/pid<N>/, one directory per test process, so cases
// that ctest runs in parallel processes never delete each other's files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace tb::testing {

// Created on first use (and on every call: cheap, and a case may have removed it).
inline std::filesystem::path ScratchRoot() {
  const std::filesystem::path root =
      std::filesystem::path(TB_BINARY_DIR) / "test_scratch" / ("pid" + std::to_string(::getpid()));
  std::filesystem::create_directories(root);
  return root;
}

}  // namespace tb::testing
