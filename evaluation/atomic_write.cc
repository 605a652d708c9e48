#include "evaluation/atomic_write.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace tb {
namespace fs = std::filesystem;

void OutputFiles::Add(const std::string& path, std::string bytes) { files_.emplace_back(path, std::move(bytes)); }

void OutputFiles::AddPng(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> buf;
  if (image.empty() || !cv::imencode(".png", image, buf)) {
    throw std::runtime_error(path + ": cannot encode the image as PNG");
  }
  Add(path, std::string(buf.begin(), buf.end()));
}

void OutputFiles::Commit() {
  std::vector<std::string> temps;
  auto cleanup = [&] {
    std::error_code ec;
    for (const std::string& t : temps) fs::remove(t, ec);
  };
  try {
    for (const auto& [path, bytes] : files_) {
      const fs::path parent = fs::path(path).parent_path();
      if (!parent.empty()) {
        std::error_code ec;
        fs::create_directories(parent, ec);
        if (ec) throw std::runtime_error(path + ": cannot create directory " + parent.string() + ": " + ec.message());
      }
      const std::string tmp = path + ".tmp" + std::to_string(::getpid());
      temps.push_back(tmp);
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      if (!f) throw std::runtime_error(path + ": cannot open for writing");
      f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      f.close();
      if (!f) throw std::runtime_error(path + ": write failed");
    }
    for (size_t i = 0; i < files_.size(); ++i) {
      std::error_code ec;
      fs::rename(temps[i], files_[i].first, ec);
      if (ec) throw std::runtime_error(files_[i].first + ": cannot rename into place: " + ec.message());
    }
  } catch (...) {
    Cleanup();
    throw;
  }
}

}  // namespace tb
