// Helpers for simulator tests: temporary MJCF files and paths to the shipped scenes.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/test_scratch.h"

namespace tb::testing {

inline std::string ScenePath(const std::string& name) { return std::string(TB_SOURCE_DIR) + "/models/scenes/" + name; }

// Writes `xml` to a fresh file under /tmp and removes it on destruction.
class TempMjcf {
 public:
  explicit TempMjcf(const std::string& xml, const std::string& dir = "") {
    static int counter = 0;
    const std::filesystem::path base = dir.empty() ? tb::testing::ScratchRoot() : std::filesystem::path(dir);
    path_ = (base / ("tb_test_" + std::to_string(counter++) + ".xml")).string();
    std::ofstream(path_) << xml;
  }
  ~TempMjcf() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace tb::testing
