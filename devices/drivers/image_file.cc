#include "devices/drivers/image_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace tb {

cv::Mat ReadImageFile(const std::string& path, int flags) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": image file does not exist");
  if (!fs::is_regular_file(path, ec))
    throw std::runtime_error(path + ": expected an image file, got a directory or special file");
  if (fs::file_size(path, ec) == 0) throw std::runtime_error(path + ": the image file is empty");
  // PNG: signature, then the IHDR chunk with big-endian width and height at bytes 16..23.
  unsigned char h[24] = {0};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(h), sizeof(h));
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() == static_cast<std::streamsize>(sizeof(h)) && std::equal(kPng, kPng + 8, h)) {
    auto be32 = [&](int at) {
      return (static_cast<double>(h[at]) * 16777216.0) + h[at + 1] * 65536.0 + h[at + 2] * 256.0 + h[at + 3];
    };
    const double w = be32(16), hgt = be32(20);
    if (w * hgt > kMaxImagePixels) {
      throw std::runtime_error(path + ": PNG header claims " + std::to_string(static_cast<long long>(w)) + "x" +
                               std::to_string(static_cast<long long>(hgt)) + " pixels, more than the " +
                               std::to_string(static_cast<long long>(kMaxImagePixels)) +
                               " an image may have (truncated or hostile file?)");
    }
  }
  cv::Mat img;
  try {
    img = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot decode the image: " + e.what());
  }
  if (img.empty())
    throw std::runtime_error(path + ": cannot decode the image (corrupt or not an image format OpenCV reads)");
  return img;
}

}  // namespace tb
