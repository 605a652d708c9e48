// Writing a set of output files all-or-nothing: every file is first written under a temporary name
// beside its target, and only when all of them are written are they renamed into place. A failure
// (unwritable directory, full disk) removes the temporaries and throws std::runtime_error naming the
// file, so a failed command leaves no partial output behind.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace tb {

class OutputFiles {
 public:
  void Add(const std::string& path, std::string bytes);
  // Encodes the image as PNG (lossless); throws naming the path if OpenCV cannot encode it.
  void AddPng(const std::string& path, const cv::Mat& image);
  // Creates missing parent directories, writes the temporaries, renames them into place.
  void Commit();
  const std::vector<std::pair<std::string, std::string>>& files() const { return files_; }

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace tb
