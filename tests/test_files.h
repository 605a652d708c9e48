// Reading and writing whole files from tests, byte for byte (no newline translation).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tb::testing {

// The file's bytes. Throws (failing the test case with the path) if it cannot be opened, so a missing
// output never reads as an empty one.
inline std::string ReadBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("test: cannot open " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the file's content. Throws if it cannot be written.
inline void WriteBytes(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.good()) throw std::runtime_error("test: cannot write " + p.string());
}

}  // namespace tb::testing
