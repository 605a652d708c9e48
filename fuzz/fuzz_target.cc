#include "fuzz/fuzz_target.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace tb::fuzz {

std::string ScratchPath(const char* stem) {
  // /dev/shm when present: a file write per input would otherwise dominate the run time.
  std::error_code ec;
  const std::filesystem::path dir =
      std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
  return (dir / ("tb_fuzz_" + std::string(stem) + "_" + std::to_string(getpid()))).string();
}

void WriteScratch(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) FuzzViolation("cannot write the scratch file " + path);
}

}  // namespace tb::fuzz
