#include "devices/drivers/stereo_calibration_io.h"

#include <yaml-cpp/yaml.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core/persistence.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace tb {
namespace {

constexpr const char* kRectKeys[] = {"R1", "R2", "P1", "P2", "Q"};

std::string ShapeOf(const cv::Mat& m) { return std::to_string(m.rows) + "x" + std::to_string(m.cols); }

[[noreturn]] void Fail(const std::string& path, const std::string& key, const std::string& what) {
  throw std::runtime_error(path + ": key '" + key + "': " + what);
}

bool Present(const cv::FileStorage& fs, const char* key) {
  const cv::FileNode n = fs[key];
  return !n.empty() && !n.isNone();
}

// Checks an opencv-matrix node's declared header before OpenCV allocates it: OpenCV sizes the matrix
// from `rows` x `cols` first and compares the data length after, so a damaged header (found by
// fuzzing: `cols: %`) made it allocate and zero gigabytes. Every matrix of a calibration is at most
// 4x4 or 1x14, so 16 per side is generous. A node that is not a map is left to the caller's checks.
void CheckDeclaredHeader(const cv::FileNode& node, const std::string& path, const char* key) {
  if (!node.isMap()) return;
  const cv::FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"], data = node["data"];
  if (!rows.isInt() || !cols.isInt()) Fail(path, key, "matrix 'rows' and 'cols' must be integers");
  const int r = static_cast<int>(rows), c = static_cast<int>(cols);
  constexpr int kMaxSide = 16;
  if (r < 1 || c < 1 || r > kMaxSide || c > kMaxSide) {
    Fail(path, key,
         "declares a " + std::to_string(r) + "x" + std::to_string(c) + " matrix (a calibration matrix has 1 to " +
             std::to_string(kMaxSide) + " rows and columns)");
  }
  if (!dt.isString()) Fail(path, key, "matrix 'dt' must be a type string such as d");
  const std::string type = static_cast<std::string>(dt);
  int channels = 0;
  size_t i = 0;
  while (i < type.size() && i < 2 && type[i] >= '0' && type[i] <= '9') channels = channels * 10 + (type[i++] - '0');
  if (i == 0) channels = 1;
  if (channels != 1) Fail(path, key, "matrix 'dt' must have one channel, got '" + type + "'");
  if (!data.isSeq() || static_cast<long>(data.size()) != static_cast<long>(r) * c) {
    Fail(path, key,
         "declares a " + std::to_string(r) + "x" + std::to_string(c) + " matrix but 'data' holds " +
             (data.isSeq() ? std::to_string(data.size()) : std::string("no list of")) + " values");
  }
}

cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& path, const char* key, int rows, int cols) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) {
    Fail(path, key, "missing (expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix)");
  }
  CheckDeclaredHeader(node, path, key);
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    Fail(path, key, std::string("not a matrix: ") + e.what());
  }
  if (m.empty()) Fail(path, key, "not an opencv-matrix (expected rows, cols, dt, data)");
  if (m.channels() != 1) Fail(path, key, "has " + std::to_string(m.channels()) + " channels (expected 1)");
  if (m.rows != rows || m.cols != cols) {
    Fail(path, key, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix, got " + ShapeOf(m));
  }
  cv::Mat out;
  m.convertTo(out, CV_64F);
  if (!cv::checkRange(out)) Fail(path, key, "has non-finite values");
  return out;
}

cv::Mat ReadDistortion(const cv::FileStorage& fs, const std::string& path, const char* key) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) Fail(path, key, "missing (expected a 1xN distortion vector)");
  CheckDeclaredHeader(node, path, key);
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    Fail(path, key, std::string("not a matrix: ") + e.what());
  }
  const int n = static_cast<int>(m.total());
  const bool vector_shape = m.channels() == 1 && (m.rows == 1 || m.cols == 1);
  if (m.empty() || !vector_shape || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)) {
    Fail(path, key, "expected a 1xN distortion vector with N in {4, 5, 8, 12, 14}, got " + ShapeOf(m));
  }
  cv::Mat out;
  m.reshape(1, 1).convertTo(out, CV_64F);
  if (!cv::checkRange(out)) Fail(path, key, "has non-finite values");
  return out;
}

cv::Mat ReadTranslation(const cv::FileStorage& fs, const std::string& path, const char* key) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) Fail(path, key, "missing (expected a 3x1 translation in metres)");
  CheckDeclaredHeader(node, path, key);
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    Fail(path, key, std::string("not a matrix: ") + e.what());
  }
  if (m.empty() || m.channels() != 1 || m.total() != 3 || (m.rows != 1 && m.cols != 1)) {
    Fail(path, key, "expected a 3x1 translation, got " + ShapeOf(m));
  }
  cv::Mat out;
  m.reshape(1, 3).convertTo(out, CV_64F);
  if (!cv::checkRange(out)) Fail(path, key, "has non-finite values");
  return out;
}

int ReadPositiveInt(const cv::FileStorage& fs, const std::string& path, const char* key) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) Fail(path, key, "missing (expected a positive integer)");
  if (!node.isInt()) Fail(path, key, "expected a positive integer");
  const int v = static_cast<int>(node);
  if (v <= 0) Fail(path, key, "expected a positive integer, got " + std::to_string(v));
  return v;
}

void CheckCameraMatrix(const std::string& path, const char* key, const cv::Mat& K) {
  if (!(K.at<double>(0, 0) > 0.0 && K.at<double>(1, 1) > 0.0)) Fail(path, key, "focal lengths must be positive");
  if (K.at<double>(1, 0) != 0.0 || K.at<double>(2, 0) != 0.0 || K.at<double>(2, 1) != 0.0 ||
      std::abs(K.at<double>(2, 2) - 1.0) > 1e-12) {
    Fail(path, key, "not a camera matrix (expected [fx s cx; 0 fy cy; 0 0 1])");
  }
}

void CheckRotation(const std::string& path, const char* key, const cv::Mat& R) {
  const double err = cv::norm(R.t() * R - cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF);
  if (err > 1e-6 || cv::determinant(R) <= 0.0) {
    Fail(path, key, "not a rotation matrix (|R^T R - I| = " + std::to_string(err) + ", det must be +1)");
  }
}

}  // namespace

void WriteStereoCalibration(const std::string& path, const StereoCalibration& c) {
  const auto incomplete = [&](const char* what) {
    throw std::runtime_error(path + ": cannot write the stereo calibration: " + std::string(what));
  };
  if (c.image_size.width <= 0 || c.image_size.height <= 0) incomplete("image size is not positive");
  if (c.K1.empty() || c.K2.empty() || c.D1.empty() || c.D2.empty() || c.R.empty() || c.T.empty()) {
    incomplete("K1, D1, K2, D2, R and T are required");
  }
  const bool any_rect = !c.R1.empty() || !c.R2.empty() || !c.P1.empty() || !c.P2.empty() || !c.Q.empty();
  const bool all_rect = !c.R1.empty() && !c.R2.empty() && !c.P1.empty() && !c.P2.empty() && !c.Q.empty();
  if (any_rect && !all_rect) incomplete("R1, R2, P1, P2, Q must be all set or all empty");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot open for writing: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open for writing");
  const auto mat64 = [](const cv::Mat& m) {
    cv::Mat out;
    m.convertTo(out, CV_64F);
    return out;
  };
  fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
  fs << "K1" << mat64(c.K1) << "D1" << mat64(c.D1).reshape(1, 1) << "K2" << mat64(c.K2) << "D2"
     << mat64(c.D2).reshape(1, 1);
  fs << "R" << mat64(c.R) << "T" << mat64(c.T).reshape(1, 3);
  if (all_rect) {
    fs << "R1" << mat64(c.R1) << "R2" << mat64(c.R2) << "P1" << mat64(c.P1) << "P2" << mat64(c.P2) << "Q" << mat64(c.Q);
  }
  cv::Mat X(4, 4, CV_64F);
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col) X.at<double>(r, col) = c.X_WC1.matrix()(r, col);
  fs << "X_WC1" << X;
  fs.release();
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": writing the stereo calibration failed");
}

// The fields, once the file is known to be a non-empty regular file.
static StereoCalibration ReadStereoCalibrationChecked(const std::string& path);

StereoCalibration ReadStereoCalibration(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": stereo calibration file does not exist");
  // OpenCV answers these with a bare assertion that names no file.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path + ": expected a stereo calibration file (.yaml, .xml or .json), got a directory");
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(path + ": expected a stereo calibration file (.yaml, .xml or .json), got a special file");
  if (std::filesystem::file_size(path, ec) == 0 && !ec)
    throw std::runtime_error(path +
                             ": the stereo calibration file is empty (expected image_width, image_height, "
                             "K1, D1, K2, D2, R, T)");
  try {
    return ReadStereoCalibrationChecked(path);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot read the stereo calibration: " + e.what());
  } catch (const std::runtime_error&) {
    throw;  // ours, already naming the file and the key
  } catch (const std::exception& e) {
    // OpenCV's parser lets standard exceptions escape on some malformed bytes (found by fuzzing: a
    // std::length_error on a comment of non-UTF-8 bytes).
    throw std::runtime_error(path + ": cannot parse the stereo calibration: " + e.what());
  }
}

// OpenCV 4.6's YAML parser loops forever on some malformed files (found by fuzzing: a top-level key
// indented, then one that is not; fuzz/regressions/calibration/opencv_yaml_parser_loop*.yaml). So a
// YAML file must be valid YAML to yaml-cpp (OpenCV's non-standard "%YAML:1.0" line aside) and a map
// with at least one calibration key at its top level before OpenCV sees it; the keys themselves are
// then checked after OpenCV's parse, as before. yaml-cpp accepts the known looping inputs as YAML,
// but not as a map with any calibration key. This narrows the hang; it
// cannot prove that no other input loops inside OpenCV (docs/hardening.md).
static void CheckYamlStructure(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  const size_t start = text.find_first_not_of(" \t\r\n");
  if (start == std::string::npos || text[start] == '<' || text[start] == '{') return;  // XML or JSON
  if (text.compare(start, 5, "%YAML") == 0) {
    const size_t eol = text.find('\n', start);
    text = eol == std::string::npos ? std::string() : "\n" + text.substr(eol + 1);  // keep line numbers
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);  // the first document; yaml-cpp 0.7's LoadAll loops on some inputs
  } catch (const YAML::Exception& e) {
    // Not YAML at all: refused here, since OpenCV may loop on it (a fuzzer found such a variant of
    // the known inputs within 60 runs once those were seeds).
    std::string where = path;
    if (!e.mark.is_null()) where += ":" + std::to_string(e.mark.line + 1);
    throw std::runtime_error(where + ": cannot parse the stereo calibration: not valid YAML: " + e.msg);
  }
  bool any_key = false;
  if (doc.IsMap()) {
    for (const auto& kv : doc) {
      for (const char* key : {"image_width", "image_height", "K1", "D1", "K2", "D2", "R", "T"}) {
        if (kv.first.IsScalar() && kv.first.Scalar() == key) any_key = true;
      }
    }
  }
  if (!any_key)
    throw std::runtime_error(path +
                             ": cannot parse the stereo calibration: expected one YAML map of the keys "
                             "image_width, image_height, K1, D1, K2, D2, R, T at its top level");
}

static StereoCalibration ReadStereoCalibrationChecked(const std::string& path) {
  CheckYamlStructure(path);
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot parse the stereo calibration: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open the stereo calibration");
  StereoCalibration c;
  c.image_size.width = ReadPositiveInt(fs, path, "image_width");
  c.image_size.height = ReadPositiveInt(fs, path, "image_height");
  c.K1 = ReadMatrix(fs, path, "K1", 3, 3);
  CheckCameraMatrix(path, "K1", c.K1);
  c.D1 = ReadDistortion(fs, path, "D1");
  c.K2 = ReadMatrix(fs, path, "K2", 3, 3);
  CheckCameraMatrix(path, "K2", c.K2);
  c.D2 = ReadDistortion(fs, path, "D2");
  c.R = ReadMatrix(fs, path, "R", 3, 3);
  CheckRotation(path, "R", c.R);
  // T: 3x1 as stereoCalibrate writes it; 1x3 is accepted too.
  c.T = ReadTranslation(fs, path, "T");
  int rect_present = 0;
  for (const char* k : kRectKeys) rect_present += Present(fs, k) ? 1 : 0;
  if (rect_present != 0 && rect_present != 5) {
    std::string missing;
    for (const char* k : kRectKeys) {
      if (!Present(fs, k)) missing += std::string(missing.empty() ? "" : ", ") + k;
    }
    Fail(path, missing, "missing: the rectification keys R1, R2, P1, P2, Q must be all present or all absent");
  }
  if (rect_present == 5) {
    c.R1 = ReadMatrix(fs, path, "R1", 3, 3);
    CheckRotation(path, "R1", c.R1);
    c.R2 = ReadMatrix(fs, path, "R2", 3, 3);
    CheckRotation(path, "R2", c.R2);
    c.P1 = ReadMatrix(fs, path, "P1", 3, 4);
    c.P2 = ReadMatrix(fs, path, "P2", 3, 4);
    c.Q = ReadMatrix(fs, path, "Q", 4, 4);
  }
  if (Present(fs, "X_WC1")) {
    const cv::Mat X = ReadMatrix(fs, path, "X_WC1", 4, 4);
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col) M(r, col) = X.at<double>(r, col);
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12) {
      Fail(path, "X_WC1", "not a rigid transform (last row must be 0 0 0 1)");
    }
    const cv::Mat R = X(cv::Rect(0, 0, 3, 3)).clone();
    CheckRotation(path, "X_WC1", R);
    c.X_WC1.matrix() = M;
  }
  return c;
}

}  // namespace tb
