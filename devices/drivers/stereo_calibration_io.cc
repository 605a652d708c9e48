#include "devices/drivers/stereo_calibration_io.h"

#include <yaml-cpp/yaml.h>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core/persistence.hpp>
#include <optional>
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

// A calibration file's top-level keys, as one of two parsers sees them. YAML goes to yaml-cpp and
// never to OpenCV, whose YAML parser (4.6) does not terminate on some malformed files (found by
// fuzzing; docs/hardening.md). XML and JSON go to cv::FileStorage.
class CalibrationFields {
 public:
  virtual ~CalibrationFields() = default;
  virtual bool Present(const char* key) const = 0;
  // The key's matrix: its header checked first (CheckDeclaredHeader's rules), then read. An empty
  // matrix if the node is not a map (a scalar where a matrix belongs): the caller names that.
  virtual cv::Mat Matrix(const std::string& path, const char* key) const = 0;
  // The key's value if it is an integer.
  virtual std::optional<int> Int(const char* key) const = 0;
};

constexpr int kMaxSide = 16;  // every matrix of a calibration is at most 4x4 or 1x14

void CheckDeclaredSize(const std::string& path, const char* key, int r, int c) {
  if (r < 1 || c < 1 || r > kMaxSide || c > kMaxSide) {
    Fail(path, key,
         "declares a " + std::to_string(r) + "x" + std::to_string(c) + " matrix (a calibration matrix has 1 to " +
             std::to_string(kMaxSide) + " rows and columns)");
  }
}

// The channel count and the element depth of an opencv-matrix 'dt' string such as "d" or "1d".
// Returns the cv depth; fails on more than one channel or an unknown element type.
int ParseElementType(const std::string& path, const char* key, const std::string& type) {
  int channels = 0;
  size_t i = 0;
  while (i < type.size() && i < 2 && type[i] >= '0' && type[i] <= '9') channels = channels * 10 + (type[i++] - '0');
  if (i == 0) channels = 1;
  if (channels != 1) Fail(path, key, "matrix 'dt' must have one channel, got '" + type + "'");
  if (i + 1 != type.size()) Fail(path, key, "matrix 'dt' must be one element type (u c w s i f d), got '" + type + "'");
  switch (type[i]) {
    case 'u':
      return CV_8U;
    case 'c':
      return CV_8S;
    case 'w':
      return CV_16U;
    case 's':
      return CV_16S;
    case 'i':
      return CV_32S;
    case 'f':
      return CV_32F;
    case 'd':
      return CV_64F;
    default:
      Fail(path, key, "matrix 'dt' must be one element type (u c w s i f d), got '" + type + "'");
  }
}

// Checks an opencv-matrix node's declared header before OpenCV allocates it: OpenCV sizes the matrix
// from `rows` x `cols` first and compares the data length after, so a damaged header (found by
// fuzzing: `cols: %`) made it allocate and zero gigabytes. A node that is not a map is left to the
// caller's checks.
void CheckDeclaredHeader(const cv::FileNode& node, const std::string& path, const char* key) {
  if (!node.isMap()) return;
  const cv::FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"], data = node["data"];
  if (!rows.isInt() || !cols.isInt()) Fail(path, key, "matrix 'rows' and 'cols' must be integers");
  const int r = static_cast<int>(rows), c = static_cast<int>(cols);
  CheckDeclaredSize(path, key, r, c);
  if (!dt.isString()) Fail(path, key, "matrix 'dt' must be a type string such as d");
  ParseElementType(path, key, static_cast<std::string>(dt));
  if (!data.isSeq() || static_cast<long>(data.size()) != static_cast<long>(r) * c) {
    Fail(path, key,
         "declares a " + std::to_string(r) + "x" + std::to_string(c) + " matrix but 'data' holds " +
             (data.isSeq() ? std::to_string(data.size()) : std::string("no list of")) + " values");
  }
}

class OpenCvFields final : public CalibrationFields {
 public:
  explicit OpenCvFields(const cv::FileStorage& fs) : fs_(fs) {}
  bool Present(const char* key) const override {
    const cv::FileNode n = fs_[key];
    return !n.empty() && !n.isNone();
  }
  cv::Mat Matrix(const std::string& path, const char* key) const override {
    const cv::FileNode node = fs_[key];
    CheckDeclaredHeader(node, path, key);
    cv::Mat m;
    try {
      node >> m;
    } catch (const cv::Exception& e) {
      Fail(path, key, std::string("not a matrix: ") + e.what());
    }
    return m;
  }
  std::optional<int> Int(const char* key) const override {
    const cv::FileNode node = fs_[key];
    if (!node.isInt()) return std::nullopt;
    return static_cast<int>(node);
  }

 private:
  const cv::FileStorage& fs_;
};

// A number as OpenCV's YAML writer spells it: decimal or exponent notation, and the non-finite
// values as ".Nan", ".Inf", "-.Inf" (yaml-cpp knows only the YAML spellings .nan/.NaN/.NAN).
bool DecodeNumber(const std::string& text, double* v) {
  std::string lower = text;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == ".nan") {
    *v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (lower == ".inf" || lower == "+.inf" || lower == "-.inf") {
    *v = lower[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  return YAML::convert<double>::decode(YAML::Node(text), *v);
}

// The YAML layout cv::FileStorage writes: a map of keys; a matrix is a map (tagged !!opencv-matrix)
// of rows, cols, dt and data. Values are read as OpenCV reads them: into the declared element type
// (saturating), then to double.
class YamlFields final : public CalibrationFields {
 public:
  explicit YamlFields(const YAML::Node& root) : root_(root) {}  // a handle: copying shares the tree
  bool Present(const char* key) const override {
    const YAML::Node n = Get(key);
    return n.IsDefined() && !n.IsNull();
  }
  cv::Mat Matrix(const std::string& path, const char* key) const override {
    const YAML::Node node = Get(key);
    if (!node.IsDefined() || !node.IsMap()) return cv::Mat();
    const std::optional<int> r = ScalarInt(node["rows"]), c = ScalarInt(node["cols"]);
    if (!r || !c) Fail(path, key, "matrix 'rows' and 'cols' must be integers");
    CheckDeclaredSize(path, key, *r, *c);
    const YAML::Node dt = node["dt"];
    if (!dt.IsDefined() || !dt.IsScalar()) Fail(path, key, "matrix 'dt' must be a type string such as d");
    const int depth = ParseElementType(path, key, dt.Scalar());
    const YAML::Node data = node["data"];
    if (!data.IsDefined() || !data.IsSequence() || data.size() != static_cast<size_t>(*r) * static_cast<size_t>(*c)) {
      Fail(path, key,
           "declares a " + std::to_string(*r) + "x" + std::to_string(*c) + " matrix but 'data' holds " +
               (data.IsDefined() && data.IsSequence() ? std::to_string(data.size()) : std::string("no list of")) +
               " values");
    }
    cv::Mat m(*r, *c, CV_64F);
    for (size_t i = 0; i < data.size(); ++i) {
      double v = 0.0;
      if (!data[i].IsScalar() || !DecodeNumber(data[i].Scalar(), &v)) {
        Fail(path, key, "not a matrix: 'data' value " + std::to_string(i + 1) + " is not a number");
      }
      m.at<double>(static_cast<int>(i / static_cast<size_t>(*c)), static_cast<int>(i % static_cast<size_t>(*c))) = v;
    }
    if (depth != CV_64F) {  // as OpenCV stores it
      cv::Mat typed;
      m.convertTo(typed, depth);
      typed.convertTo(m, CV_64F);
    }
    return m;
  }
  std::optional<int> Int(const char* key) const override { return ScalarInt(Get(key)); }

 private:
  YAML::Node Get(const char* key) const {
    const YAML::Node& root = root_;  // const: operator[] must not insert
    return root[key];
  }
  static std::optional<int> ScalarInt(const YAML::Node& n) {
    int v = 0;
    if (!n.IsDefined() || !n.IsScalar() || !YAML::convert<int>::decode(n, v)) return std::nullopt;
    return v;
  }
  YAML::Node root_;
};

cv::Mat ReadMatrix(const CalibrationFields& fs, const std::string& path, const char* key, int rows, int cols) {
  if (!fs.Present(key)) {
    Fail(path, key, "missing (expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix)");
  }
  const cv::Mat m = fs.Matrix(path, key);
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

cv::Mat ReadDistortion(const CalibrationFields& fs, const std::string& path, const char* key) {
  if (!fs.Present(key)) Fail(path, key, "missing (expected a 1xN distortion vector)");
  const cv::Mat m = fs.Matrix(path, key);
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

cv::Mat ReadTranslation(const CalibrationFields& fs, const std::string& path, const char* key) {
  if (!fs.Present(key)) Fail(path, key, "missing (expected a 3x1 translation in metres)");
  const cv::Mat m = fs.Matrix(path, key);
  if (m.empty() || m.channels() != 1 || m.total() != 3 || (m.rows != 1 && m.cols != 1)) {
    Fail(path, key, "expected a 3x1 translation, got " + ShapeOf(m));
  }
  cv::Mat out;
  m.reshape(1, 3).convertTo(out, CV_64F);
  if (!cv::checkRange(out)) Fail(path, key, "has non-finite values");
  return out;
}

int ReadPositiveInt(const CalibrationFields& fs, const std::string& path, const char* key) {
  if (!fs.Present(key)) Fail(path, key, "missing (expected a positive integer)");
  const std::optional<int> value = fs.Int(key);
  if (!value) Fail(path, key, "expected a positive integer");
  const int v = *value;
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
// indented, then one that is not; fuzz/regressions/calibration/opencv_yaml_parser_loop*.yaml, and the
// fuzz smoke run found more variants later). So OpenCV never reads a YAML calibration: yaml-cpp
// parses it (OpenCV's non-standard "%YAML:1.0" line aside), and the fields are read from its tree
// with OpenCV's rules. Returns nothing for XML or JSON, which cv::FileStorage reads.
static std::optional<YAML::Node> LoadYamlCalibration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  const size_t start = text.find_first_not_of(" \t\r\n");
  if (start == std::string::npos || text[start] == '<' || text[start] == '{') return std::nullopt;  // XML, JSON
  if (text.compare(start, 5, "%YAML") == 0) {
    const size_t eol = text.find('\n', start);
    text = eol == std::string::npos ? std::string() : "\n" + text.substr(eol + 1);  // keep line numbers
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);  // the first document; yaml-cpp 0.7's LoadAll loops on some inputs
  } catch (const YAML::Exception& e) {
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
  return doc;
}

static StereoCalibration ReadFields(const CalibrationFields& fs, const std::string& path);

static StereoCalibration ReadStereoCalibrationChecked(const std::string& path) {
  if (std::optional<YAML::Node> doc = LoadYamlCalibration(path)) {
    try {
      return ReadFields(YamlFields(*doc), path);
    } catch (const YAML::Exception& e) {  // a node of an unexpected kind that the checks above missed
      throw std::runtime_error(path + ": cannot read the stereo calibration: " + e.msg);
    }
  }
  cv::FileStorage storage;
  try {
    storage.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot parse the stereo calibration: " + e.what());
  }
  if (!storage.isOpened()) throw std::runtime_error(path + ": cannot open the stereo calibration");
  return ReadFields(OpenCvFields(storage), path);
}

static StereoCalibration ReadFields(const CalibrationFields& fs, const std::string& path) {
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
  for (const char* k : kRectKeys) rect_present += fs.Present(k) ? 1 : 0;
  if (rect_present != 0 && rect_present != 5) {
    std::string missing;
    for (const char* k : kRectKeys) {
      if (!fs.Present(k)) missing += std::string(missing.empty() ? "" : ", ") + k;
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
  if (fs.Present("X_WC1")) {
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
