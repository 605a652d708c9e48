// The shared contract of the fuzz targets in fuzz/ (see docs/hardening.md).
//
// Each fuzz_<name>.cc defines LLVMFuzzerTestOneInput, the libFuzzer entry point, in plain C++:
//   - a rejected input is fine if it is rejected the documented way (std::runtime_error whose
//     message starts with the file name the reader was given); anything else -- another exception
//     type, an unnamed message, a broken contract on an accepted input -- calls FuzzViolation(),
//     which prints why and aborts, so libFuzzer records it as a crash;
//   - memory errors and undefined behaviour are the sanitizers' job (the fuzz build is ASan+UBSan).
// The same sources are linked two ways: with clang's -fsanitize=fuzzer (TB_FUZZ=ON, the fuzzers
// scripts/fuzz.sh runs) and with fuzz/replay_main.cc (every build: ctest replays the checked-in
// corpus and every past crash, under gcc and under TB_SANITIZE).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace tb::fuzz {

[[noreturn]] inline void FuzzViolation(const std::string& what) {
  std::fprintf(stderr, "fuzz contract violation: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// The documented error form: the message names the file first.
inline void ExpectNamedError(const std::string& message, const std::string& file) {
  if (std::string_view(message).substr(0, file.size()) != file) {
    FuzzViolation("error message does not start with the file name '" + file + "': " + message.substr(0, 500));
  }
}

// A scratch file name private to this process (libFuzzer -jobs/-fork run several at once).
std::string ScratchPath(const char* stem);

// Writes `size` bytes to `path` (truncating); aborts if it cannot.
void WriteScratch(const std::string& path, const uint8_t* data, size_t size);

}  // namespace tb::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
