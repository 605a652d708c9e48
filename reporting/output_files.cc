#include "reporting/output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace tb::reporting {
namespace fs = std::filesystem;
namespace {

// Writes the bytes to `tmp`; throws naming `path` (the file the caller means).
void WriteTemporary(const std::string& path, const std::string& tmp, const std::string& bytes) {
  std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw std::runtime_error(path + ": write failed");
}

std::string TemporaryName(const std::string& path) { return path + ".tmp" + std::to_string(::getpid()); }

// A process killed while staging leaves ".<name>.tmp-<pid>-<n>" (or its ".old") behind: remove those
// whose process is gone, so they do not pile up. A live writer's are left alone.
void RemoveStaleTemporaries(const fs::path& parent, const std::string& name) {
  const std::string prefix = "." + name + ".tmp-";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(f.c_str() + prefix.size(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours)
    stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = TemporaryName(path);
  try {
    WriteTemporary(path, tmp, bytes);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
  } catch (...) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw;
  }
}

void OutputFiles::Add(const std::string& path, std::string bytes) { files_.emplace_back(path, std::move(bytes)); }

void OutputFiles::Commit() {
  std::vector<std::string> temps;
  try {
    for (const auto& [path, bytes] : files_) {
      const fs::path parent = fs::path(path).parent_path();
      if (!parent.empty()) {
        std::error_code ec;
        fs::create_directories(parent, ec);
        if (ec) throw std::runtime_error(path + ": cannot create directory " + parent.string() + ": " + ec.message());
      }
      temps.push_back(TemporaryName(path));
      WriteTemporary(path, temps.back(), bytes);
    }
    for (size_t i = 0; i < files_.size(); ++i) {
      std::error_code ec;
      fs::rename(temps[i], files_[i].first, ec);
      if (ec) throw std::runtime_error(files_[i].first + ": cannot rename into place: " + ec.message());
    }
  } catch (...) {
    std::error_code ec;
    for (const std::string& t : temps) fs::remove(t, ec);
    throw;
  }
}

StagedDirectory::StagedDirectory(const std::string& out_dir, std::string marker) : marker_(std::move(marker)) {
  if (out_dir.empty()) throw std::runtime_error("report: expected an output directory, got ''");
  out_ = fs::absolute(fs::path(out_dir)).lexically_normal();
  if (out_.filename().empty()) out_ = out_.parent_path();  // "dir/" -> "dir"
  const fs::path parent = out_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error(parent.string() + ": creating report parent directory: " + ec.message());

  RemoveStaleTemporaries(parent, out_.filename().string());
  static std::atomic<int> counter{0};
  tmp_ = parent /
         ("." + out_.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(tmp_, ec);
  if (!fs::create_directory(tmp_, ec) || ec)
    throw std::runtime_error(tmp_.string() + ": creating temporary report directory: " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (published_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void StagedDirectory::Publish() {
  std::error_code ec;
  if (!fs::exists(out_, ec)) {
    fs::rename(tmp_, out_, ec);
    if (ec) throw std::runtime_error(out_.string() + ": moving the finished report into place: " + ec.message());
    published_ = true;
    return;
  }
  if (!fs::is_directory(out_, ec)) throw std::runtime_error(out_.string() + ": exists and is not a directory");
  if (!fs::is_empty(out_, ec) && !fs::exists(out_ / marker_, ec))
    throw std::runtime_error(out_.string() + ": refusing to replace a non-empty directory that holds no " + marker_);
  if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(tmp_, ec);  // now the old report
    published_ = true;
    return;
  }
  // No atomic exchange on this file system: move the old one aside first.
  fs::path old = tmp_;
  old += ".old";
  fs::rename(out_, old, ec);
  if (ec) throw std::runtime_error(out_.string() + ": moving the previous report aside: " + ec.message());
  fs::rename(tmp_, out_, ec);
  if (ec) {
    std::error_code ignore;
    fs::rename(old, out_, ignore);
    throw std::runtime_error(out_.string() + ": moving the finished report into place: " + ec.message());
  }
  published_ = true;
  fs::remove_all(old, ec);
}

}  // namespace tb::reporting
