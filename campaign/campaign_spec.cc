#include "campaign/campaign_spec.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

namespace tb {
namespace {

namespace fs = std::filesystem;

// Tripwire for the structs read and written by hand below (not from a field table): a field added
// to one must also be read, written and documented here (and in scenarios/README.md, and compared in
// the round-trip test); then update the sizes. (Scenario::warnings is the one field never written:
// parser notes, not part of the scenario.) The sections with a field table (execution, verdict,
// success, camera, camera.realism) need none, but Scenario's size counts them: a member added to
// ExecutionParams trips it too, and belongs in kExecutionFields or kVerdictFields.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(Scenario) == 600 && sizeof(ScriptedGrasp) == 240 && sizeof(ObjectRandomisation) == 80 &&
                  sizeof(GeneratorSpec) == 80,
              "a scenario struct changed: read/write the new field in campaign_spec.cc");
#endif

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

// ---------------------------------------------------------------------------------------------
// Error reporting

std::string Describe(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing (missing required key)";
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(n.size()) + " item" + (n.size() == 1 ? "" : "s");
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Carries the file name and the YAML path of the node being read, for error messages.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& path, const std::string& what) const {
    std::string where = file_;
    if (at.IsDefined()) {
      const YAML::Mark mark = at.Mark();
      if (!mark.is_null()) where += ":" + std::to_string(mark.line + 1);
    }
    throw std::runtime_error(where + ": " + (path.empty() ? "(top level)" : path) + ": " + what);
  }
  [[noreturn]] void Expected(const YAML::Node& n, const YAML::Node& mark_at, const std::string& path,
                             const std::string& what) const {
    Fail(n.IsDefined() ? n : mark_at, path, "expected " + what + ", got " + Describe(n));
  }

  const std::string& file() const { return file_; }
  // "file:line" of a node (the file alone when the node has no position).
  std::string Where(const YAML::Node& at) const {
    if (!at.IsDefined() || at.Mark().is_null()) return file_;
    return file_ + ":" + std::to_string(at.Mark().line + 1);
  }

 private:
  std::string file_;
};

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// A YAML map with its keys checked against an allow-list (typos are errors) and duplicates rejected.
class MapView {
 public:
  MapView(const Reader& r, const YAML::Node& node, std::string path, const YAML::Node& mark_at,
          const std::vector<std::string>& allowed)
      : r_(r), node_(node), path_(std::move(path)) {
    if (!node.IsDefined() || !node.IsMap()) r.Expected(node, mark_at, path_, "a map");
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) r.Expected(key, node, path_, "a plain key");
      const std::string& name = key.Scalar();
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string msg = "unknown key '" + name + "'";
        std::string best;
        size_t best_d = std::numeric_limits<size_t>::max();
        for (const auto& a : allowed) {
          const size_t d = EditDistance(name, a);
          if (d < best_d) best_d = d, best = a;
        }
        if (best_d <= std::max<size_t>(2, name.size() / 3)) msg += " (did you mean '" + best + "'?)";
        msg += "; allowed keys:";
        for (size_t i = 0; i < allowed.size(); ++i) msg += (i ? ", " : " ") + allowed[i];
        r.Fail(key, Join(path_, name), msg);
      }
      for (const auto& e : entries_) {
        if (e.first == name) r.Fail(key, Join(path_, name), "duplicate key");
      }
      entries_.emplace_back(name, it->second);
    }
  }

  // The value of `key`, or an undefined node if absent.
  YAML::Node Get(const std::string& key) const {
    for (const auto& e : entries_) {
      if (e.first == key) return e.second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }
  bool Has(const std::string& key) const { return Get(key).IsDefined(); }
  std::string PathOf(const std::string& key) const { return Join(path_, key); }
  const std::vector<std::pair<std::string, YAML::Node>>& entries() const { return entries_; }
  const YAML::Node& node() const { return node_; }

  // Typed readers. Opt* leave *out unchanged when the key is absent; Req* fail.
  void OptDouble(const std::string& key, double* out) const {
    const YAML::Node n = Get(key);
    if (n.IsDefined()) *out = ToDouble(n, PathOf(key));
  }
  void OptInt(const std::string& key, int* out) const {
    const YAML::Node n = Get(key);
    if (!n.IsDefined()) return;
    const int64_t v = ToInt64(n, PathOf(key));
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      r_.Expected(n, node_, PathOf(key), "an integer that fits in 32 bits");
    *out = static_cast<int>(v);
  }
  void OptUint64(const std::string& key, uint64_t* out) const {
    const YAML::Node n = Get(key);
    if (!n.IsDefined()) return;
    if (!n.IsScalar()) r_.Expected(n, node_, PathOf(key), "an unsigned integer");
    const std::string t = StripPlus(n.Scalar());
    uint64_t v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
      r_.Expected(n, node_, PathOf(key), "an unsigned 64-bit integer");
    *out = v;
  }
  void OptBool(const std::string& key, bool* out) const {
    const YAML::Node n = Get(key);
    if (!n.IsDefined()) return;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
      r_.Expected(n, node_, PathOf(key), "a boolean (true/false)");
    *out = v;
  }
  void OptString(const std::string& key, std::string* out) const {
    const YAML::Node n = Get(key);
    if (n.IsDefined()) *out = ToString(n, PathOf(key));
  }
  std::string ReqString(const std::string& key) const {
    const YAML::Node n = Get(key);
    if (!n.IsDefined()) r_.Expected(n, node_, PathOf(key), "a string");
    return ToString(n, PathOf(key));
  }
  template <int N>
  void OptVector(const std::string& key, Eigen::Matrix<double, N, 1>* out) const {
    const YAML::Node n = Get(key);
    if (n.IsDefined()) *out = ToVector<N>(n, PathOf(key));
  }
  template <int N>
  Eigen::Matrix<double, N, 1> ReqVector(const std::string& key) const {
    const YAML::Node n = Get(key);
    if (!n.IsDefined()) r_.Expected(n, node_, PathOf(key), "a list of " + std::to_string(N) + " numbers");
    return ToVector<N>(n, PathOf(key));
  }

  double ToDouble(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) r_.Expected(n, node_, path, "a number");
    const std::string t = StripPlus(n.Scalar());
    double v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size() || !std::isfinite(v))
      r_.Expected(n, node_, path, "a finite number");
    return v;
  }
  int64_t ToInt64(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) r_.Expected(n, node_, path, "an integer");
    const std::string t = StripPlus(n.Scalar());
    int64_t v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size()) r_.Expected(n, node_, path, "an integer");
    return v;
  }
  std::string ToString(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) r_.Expected(n, node_, path, "a string");
    return n.Scalar();
  }
  template <int N>
  Eigen::Matrix<double, N, 1> ToVector(const YAML::Node& n, const std::string& path) const {
    const std::string what = "a list of " + std::to_string(N) + " numbers";
    if (!n.IsSequence() || n.size() != static_cast<size_t>(N)) r_.Expected(n, node_, path, what);
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = ToDouble(n[static_cast<size_t>(i)], path + "[" + std::to_string(i) + "]");
    return v;
  }

  // Range checks on an already-read value; the message names the key and its node.
  void RequirePositive(const std::string& key, double v) const {
    if (!(v > 0)) r_.Fail(At(key), PathOf(key), "expected a number > 0, got " + Num(v));
  }
  void RequireNonNegative(const std::string& key, double v) const {
    if (!(v >= 0)) r_.Fail(At(key), PathOf(key), "expected a number >= 0, got " + Num(v));
  }
  YAML::Node At(const std::string& key) const {
    const YAML::Node n = Get(key);
    return n.IsDefined() ? n : node_;
  }

  static std::string Num(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof(buf), v);
    return std::string(buf, res.ptr);
  }

 private:
  static std::string StripPlus(const std::string& t) { return (t.size() > 1 && t[0] == '+') ? t.substr(1) : t; }

  const Reader& r_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

// ---------------------------------------------------------------------------------------------
// Field tables: the one description of a section's scalar fields, which its reader (allowed keys,
// reading, range checks, in this order) and the resolved-YAML writer both follow. A field added to
// one of these structs is added to its table (and documented in campaign_spec.h and
// scenarios/README.md); the round-trip test covers it from there.

enum class Range { kAny, kPositive, kNonNegative };

template <class S, class T>
struct Field {
  const char* key;
  T S::*member;
  Range range;
  // Written only when it differs from the default, so that the resolved text (and hash) of the
  // scenarios written before the key existed is unchanged.
  bool only_if_set;
};

template <class S, class T>
constexpr Field<S, T> F(const char* key, T S::*member, Range range = Range::kAny, bool only_if_set = false) {
  return Field<S, T>{key, member, range, only_if_set};
}

// `execution:`: every ExecutionParams member but the verdict thresholds (`verdict:`) and readout.
constexpr auto kExecutionFields = std::make_tuple(
    F("pregrasp_distance", &ExecutionParams::pregrasp_distance, Range::kNonNegative),
    F("transfer_speed", &ExecutionParams::transfer_speed, Range::kPositive),
    F("transfer_height", &ExecutionParams::transfer_height, Range::kNonNegative),
    F("approach_speed", &ExecutionParams::approach_speed, Range::kPositive),
    F("approach_max_force", &ExecutionParams::approach_max_force, Range::kPositive),
    F("approach_max_touch", &ExecutionParams::approach_max_touch, Range::kPositive),
    F("grip_force", &ExecutionParams::grip_force, Range::kPositive),
    F("close_speed", &ExecutionParams::close_speed, Range::kPositive),
    F("lift_height", &ExecutionParams::lift_height, Range::kNonNegative),
    F("lift_speed", &ExecutionParams::lift_speed, Range::kPositive),
    F("hold_time", &ExecutionParams::hold_time, Range::kNonNegative), F("shake", &ExecutionParams::shake),
    F("shake_amplitude", &ExecutionParams::shake_amplitude, Range::kNonNegative),
    F("shake_cycles", &ExecutionParams::shake_cycles, Range::kNonNegative),
    F("shake_speed", &ExecutionParams::shake_speed, Range::kPositive),
    F("hold_touch", &ExecutionParams::hold_touch, Range::kPositive, true),
    F("side_touch", &ExecutionParams::side_touch, Range::kPositive, true));

// `verdict:`: the thresholds of the robot's own verdict, also ExecutionParams members.
constexpr auto kVerdictFields =
    std::make_tuple(F("empty_width", &ExecutionParams::empty_width, Range::kNonNegative),
                    F("max_pinch_width", &ExecutionParams::max_pinch_width, Range::kNonNegative),
                    F("drop_width_delta", &ExecutionParams::drop_width_delta, Range::kPositive));

constexpr auto kSuccessFields = std::make_tuple(F("min_lift", &SuccessCriteria::min_lift, Range::kPositive),
                                                F("max_slip", &SuccessCriteria::max_slip, Range::kPositive));

// `camera:` besides `realism` (its bounds are checked by ReadCamera, after both are read).
constexpr auto kCameraFields =
    std::make_tuple(F("width", &CameraSettings::width), F("height", &CameraSettings::height));

// `camera.realism:` as a map (checked as a whole by ValidateImageRealism); `enabled` is not a key.
constexpr auto kRealismFields =
    std::make_tuple(F("shadows", &ImageRealism::shadows), F("msaa_samples", &ImageRealism::msaa_samples),
                    F("gain_jitter", &ImageRealism::gain_jitter), F("gamma_jitter", &ImageRealism::gamma_jitter),
                    F("psf_sigma_px", &ImageRealism::psf_sigma_px), F("full_well_e", &ImageRealism::full_well_e),
                    F("read_noise_dn", &ImageRealism::read_noise_dn), F("seed", &ImageRealism::seed));

template <class Table, class Fn>
void ForEachField(const Table& table, Fn&& fn) {
  std::apply([&](const auto&... f) { (fn(f), ...); }, table);
}

// The table's keys, in order, then `extra`.
template <class Table>
std::vector<std::string> Keys(const Table& table, std::vector<std::string> extra = {}) {
  std::vector<std::string> keys;
  ForEachField(table, [&](const auto& f) { keys.push_back(f.key); });
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

// ---------------------------------------------------------------------------------------------
// Section readers

// Reads every field of `table` present in `m` into *out, checking each as it is read.
template <class Table, class S>
void ReadFields(const MapView& m, const Table& table, S* out) {
  ForEachField(table, [&](const auto& f) {
    auto& v = out->*f.member;
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, double>) {
      m.OptDouble(f.key, &v);
    } else if constexpr (std::is_same_v<T, bool>) {
      m.OptBool(f.key, &v);
    } else if constexpr (std::is_same_v<T, int>) {
      m.OptInt(f.key, &v);
    } else {
      static_assert(std::is_same_v<T, uint64_t>, "a field type ReadFields cannot read");
      m.OptUint64(f.key, &v);
    }
    if constexpr (!std::is_same_v<T, bool>) {
      if (f.range == Range::kPositive) m.RequirePositive(f.key, static_cast<double>(v));
      if (f.range == Range::kNonNegative) m.RequireNonNegative(f.key, static_cast<double>(v));
    }
  });
}

std::string ResolveScene(const Reader& r, const YAML::Node& at, const std::string& scene, const std::string& base_dir) {
  if (scene.empty()) r.Fail(at, "scene", "expected a path to an MJCF file, got ''");
  const fs::path p(scene);
  std::vector<fs::path> tried;
  if (p.is_absolute()) {
    tried.push_back(p);
  } else {
    const fs::path base = base_dir.empty() ? fs::current_path() : fs::absolute(fs::path(base_dir));
    tried.push_back(base / p);
    if (const char* root = std::getenv("TB_MODELS_ROOT"); root != nullptr && *root != '\0')
      tried.push_back(fs::absolute(fs::path(root)) / p);
  }
  for (const auto& t : tried) {
    std::error_code ec;
    if (fs::is_regular_file(t, ec)) return t.lexically_normal().string();
  }
  std::string msg = "expected an existing MJCF file, got '" + scene + "'; tried:";
  for (size_t i = 0; i < tried.size(); ++i) msg += (i ? ", " : " ") + tried[i].lexically_normal().string();
  if (!p.is_absolute() && std::getenv("TB_MODELS_ROOT") == nullptr)
    msg += " (relative paths are taken from the scenario file's directory, then $TB_MODELS_ROOT)";
  r.Fail(at, "scene", msg);
}

ObjectRandomisation ReadRandomisation(const Reader& r, const std::string& body, const YAML::Node& node,
                                      const std::string& path, const YAML::Node& parent) {
  const MapView m(r, node, path, parent, {"xy", "yaw_deg", "colour", "colour_range"});
  ObjectRandomisation o;
  o.body = body;
  m.OptVector<2>("xy", &o.xy);
  if (!(o.xy.x() >= 0 && o.xy.y() >= 0))
    r.Fail(m.At("xy"), m.PathOf("xy"),
           "expected half-ranges >= 0, got [" + MapView::Num(o.xy.x()) + ", " + MapView::Num(o.xy.y()) + "]");
  double yaw_deg = 0.0;
  m.OptDouble("yaw_deg", &yaw_deg);
  if (!(yaw_deg >= 0 && yaw_deg <= 180))
    r.Fail(m.At("yaw_deg"), m.PathOf("yaw_deg"),
           "expected a half-range in [0, 180] degrees, got " + MapView::Num(yaw_deg));
  o.yaw = yaw_deg * kDegToRad;
  m.OptBool("colour", &o.colour);
  Eigen::Vector2d range(o.colour_lo, o.colour_hi);
  m.OptVector<2>("colour_range", &range);
  if (!(range[0] >= 0 && range[0] <= range[1] && range[1] <= 1))
    r.Fail(m.At("colour_range"), m.PathOf("colour_range"),
           "expected [lo, hi] with 0 <= lo <= hi <= 1, got [" + MapView::Num(range[0]) + ", " + MapView::Num(range[1]) +
               "]");
  o.colour_lo = range[0];
  o.colour_hi = range[1];
  return o;
}

ScriptedGrasp ReadGrasp(const Reader& r, const YAML::Node& node, const std::string& path, const YAML::Node& parent) {
  const MapView m(r, node, path, parent,
                  {"name", "type", "frame", "position", "approach", "closing", "opening", "mode", "target"});
  ScriptedGrasp g;
  g.name = m.ReqString("name");
  if (g.name.empty()) r.Fail(m.At("name"), m.PathOf("name"), "expected a non-empty name, got ''");
  m.OptString("type", &g.type);
  if (g.type.empty()) r.Fail(m.At("type"), m.PathOf("type"), "expected a non-empty type label, got ''");
  m.OptString("frame", &g.frame);
  if (g.frame.empty()) r.Fail(m.At("frame"), m.PathOf("frame"), "expected 'world' or an object body name, got ''");
  g.position = m.ReqVector<3>("position");
  m.OptVector<3>("approach", &g.approach);
  m.OptVector<3>("closing", &g.closing);
  const double na = g.approach.norm(), nc = g.closing.norm();
  if (!(na > 1e-9)) r.Fail(m.At("approach"), m.PathOf("approach"), "expected a non-zero direction, got [0, 0, 0]");
  if (!(nc > 1e-9)) r.Fail(m.At("closing"), m.PathOf("closing"), "expected a non-zero direction, got [0, 0, 0]");
  const double sin_angle = g.approach.cross(g.closing).norm() / (na * nc);
  if (sin_angle < 0.1)
    r.Fail(m.At("closing"), m.PathOf("closing"),
           "expected a direction not parallel to approach (angle >= ~5.7 deg), got one at " +
               MapView::Num(std::asin(std::min(1.0, sin_angle)) * kRadToDeg) + " deg from the approach line");
  m.OptDouble("opening", &g.opening);
  m.RequirePositive("opening", g.opening);
  m.OptString("mode", &g.mode);
  if (g.mode != "close" && g.mode != "open")
    r.Fail(m.At("mode"), m.PathOf("mode"), "expected 'close' or 'open', got '" + g.mode + "'");
  m.OptString("target", &g.target);
  if (g.target.empty() && g.frame != "world") g.target = g.frame;
  return g;
}

GeneratorSpec ReadGenerator(const Reader& r, const YAML::Node& node, const YAML::Node& parent) {
  const MapView m(r, node, "generator", parent, {"name", "params"});
  GeneratorSpec gen;
  gen.name = m.ReqString("name");
  if (gen.name.empty()) r.Fail(m.At("name"), m.PathOf("name"), "expected a non-empty generator name, got ''");
  if (m.Has("params")) {
    const MapView p(r, m.Get("params"), m.PathOf("params"), m.node(), {});
    for (const auto& [key, value] : p.entries()) {
      // A key the resolved file could not hold: YAML limits an implicit (quoted) key to 1024
      // characters, so a longer one would not read back (the fuzz target checks the round trip).
      if (key.size() > 256) {
        r.Fail(p.node(), m.PathOf("params"),
               "expected parameter names of at most 256 characters, got one of " + std::to_string(key.size()));
      }
      if (!value.IsScalar()) r.Expected(value, p.node(), p.PathOf(key), "a scalar value");
      gen.params[key] = value.Scalar();
    }
  }
  return gen;
}

ExecutionParams ReadExecution(const Reader& r, const YAML::Node& node, const YAML::Node& parent, ExecutionParams e) {
  const MapView m(r, node, "execution", parent, Keys(kExecutionFields));
  ReadFields(m, kExecutionFields, &e);
  return e;
}

SuccessCriteria ReadSuccess(const Reader& r, const YAML::Node& node, const YAML::Node& parent) {
  const MapView m(r, node, "success", parent, Keys(kSuccessFields));
  SuccessCriteria s;
  ReadFields(m, kSuccessFields, &s);
  return s;
}

// `realism: clean | realistic`, or a map: the realistic preset with some of its numbers replaced.
ImageRealism ReadRealism(const Reader& r, const YAML::Node& node, const std::string& path, const YAML::Node& parent) {
  if (node.IsScalar()) {
    try {
      return ImageRealismPreset(node.Scalar());
    } catch (const std::invalid_argument&) {
      r.Expected(node, parent, path, "clean, realistic or a map of realism settings");
    }
  }
  const MapView m(r, node, path, parent, Keys(kRealismFields));
  ImageRealism q = ImageRealismPreset("realistic");
  ReadFields(m, kRealismFields, &q);
  try {
    ValidateImageRealism(q);
  } catch (const std::invalid_argument& e) {
    // "realism.<field>: expected ..., got ...": point at that field's node.
    const std::string what = e.what();
    const std::string field = what.substr(8, what.find(':') - 8);
    r.Fail(m.At(field), m.PathOf(field), what.substr(what.find(':') + 2));
  }
  return q;
}

CameraSettings ReadCamera(const Reader& r, const YAML::Node& node, const YAML::Node& parent) {
  const MapView m(r, node, "camera", parent, Keys(kCameraFields, {"realism"}));
  CameraSettings c;
  if (m.Has("realism")) c.realism = ReadRealism(r, m.Get("realism"), m.PathOf("realism"), node);
  ReadFields(m, kCameraFields, &c);
  // Bounds of any sensible camera; the scene's off-screen buffer is checked when the camera is made.
  if (c.width < 32 || c.width > 4096)
    r.Fail(m.At("width"), m.PathOf("width"),
           "expected an image width in pixels in [32, 4096], got " + std::to_string(c.width));
  if (c.height < 32 || c.height > 4096)
    r.Fail(m.At("height"), m.PathOf("height"),
           "expected an image height in pixels in [32, 4096], got " + std::to_string(c.height));
  return c;
}

// The `verdict:` thresholds into `e` (the rest of it as `execution:` set it).
ExecutionParams ReadVerdict(const Reader& r, const YAML::Node& node, const YAML::Node& parent, ExecutionParams e) {
  const MapView m(r, node, "verdict", parent, Keys(kVerdictFields));
  ReadFields(m, kVerdictFields, &e);
  return e;
}

// ---------------------------------------------------------------------------------------------
// Writing

std::string Num(double v) { return MapView::Num(v); }  // shortest text that parses back exactly

std::string Deg(double rad) {
  // 12 significant digits: parse(write(x)) then write again gives the same text (see header).
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), rad * kRadToDeg, std::chars_format::general, 12);
  std::string s(buf, res.ptr);
  return s == "-0" ? "0" : s;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"') {
      out += "\\\"";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

template <int N>
std::string Vec(const Eigen::Matrix<double, N, 1>& v) {
  std::string s = "[";
  for (int i = 0; i < N; ++i) s += (i ? ", " : "") + Num(v[i]);
  return s + "]";
}

std::string Text(double v) { return Num(v); }
std::string Text(bool v) { return v ? "true" : "false"; }
std::string Text(int v) { return std::to_string(v); }
std::string Text(uint64_t v) { return std::to_string(v); }

// "<indent><key>: <value>" for every field of `table`, in order.
template <class Table, class S>
void WriteFields(std::ostream& o, const char* indent, const Table& table, const S& s) {
  const S defaults{};
  ForEachField(table, [&](const auto& f) {
    if (f.only_if_set && s.*f.member == defaults.*f.member) return;
    o << indent << f.key << ": " << Text(s.*f.member) << "\n";
  });
}

}  // namespace

uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir) {
  const Reader r(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own message for this is just "bad file".
    std::string where = source_name;
    if (!e.mark.is_null()) where += ":" + std::to_string(e.mark.line + 1);
    throw std::runtime_error(where + ": YAML nesting too deep: more than " + std::to_string(e.depth()) +
                             " nested lists/maps (the parser's limit; a scenario needs at most 4)");
  } catch (const YAML::ParserException& e) {
    std::string where = source_name;
    if (!e.mark.is_null()) where += ":" + std::to_string(e.mark.line + 1);
    throw std::runtime_error(where + ": YAML syntax error: " + e.msg);
  }
  const MapView top(
      r, root, "", root,
      {"name", "scene", "seed", "layouts", "trials", "settle_time", "timestep", "fingertips", "camera_calibration",
       "randomise", "grasps", "generator", "execution", "success", "verdict", "camera"});
  Scenario s;
  s.source_path = source_name;
  s.name = fs::path(source_name).stem().string();
  top.OptString("name", &s.name);
  if (s.name.empty()) r.Fail(top.At("name"), "name", "expected a non-empty name, got ''");
  s.scene = ResolveScene(r, top.At("scene"), top.ReqString("scene"), base_dir);
  top.OptUint64("seed", &s.seed);
  // `trials` was this key's first name, though it always counted layouts (a trial is one grasp on one
  // layout): still read, with a warning, so existing scenarios keep working.
  const char* layouts_key = "layouts";
  if (top.Has("trials")) {
    if (top.Has("layouts"))
      r.Fail(top.At("trials"), "trials", "give 'layouts' or its deprecated name 'trials', not both");
    layouts_key = "trials";
    s.warnings.push_back(r.Where(top.Get("trials")) + ": trials: deprecated: the key counts layouts; write 'layouts: " +
                         (top.Get("trials").IsScalar() ? top.Get("trials").Scalar() : std::string("N")) +
                         "' instead (read as layouts)");
  }
  top.OptInt(layouts_key, &s.layouts);
  if (s.layouts < 1)
    r.Fail(top.At(layouts_key), layouts_key, "expected an integer >= 1, got " + std::to_string(s.layouts));
  top.OptDouble("settle_time", &s.settle_time);
  top.RequireNonNegative("settle_time", s.settle_time);
  top.OptDouble("timestep", &s.timestep);
  top.RequireNonNegative("timestep", s.timestep);
  top.OptString("fingertips", &s.fingertips);
  if (s.fingertips != "load_cell" && s.fingertips != "microjoystick" && s.fingertips != "micronav")
    r.Fail(top.At("fingertips"), "fingertips",
           "expected load_cell, microjoystick or micronav, got '" + s.fingertips + "'");
  top.OptString("camera_calibration", &s.camera_calibration);
  if (s.camera_calibration != "model" && s.camera_calibration != "estimated")
    r.Fail(top.At("camera_calibration"), "camera_calibration",
           "expected model or estimated, got '" + s.camera_calibration + "'");

  if (top.Has("randomise")) {
    const MapView bodies(r, top.Get("randomise"), "randomise", root, {});
    for (const auto& [body, settings] : bodies.entries()) {
      if (body.empty()) r.Fail(settings, "randomise", "expected a body name, got ''");
      if (body.size() > 256) {  // as for generator.params: the resolved file must read back
        r.Fail(settings, "randomise",
               "expected body names of at most 256 characters, got one of " + std::to_string(body.size()));
      }
      s.randomise.push_back(ReadRandomisation(r, body, settings, bodies.PathOf(body), bodies.node()));
    }
  }
  if (top.Has("grasps")) {
    const YAML::Node list = top.Get("grasps");
    if (!list.IsSequence()) r.Expected(list, root, "grasps", "a list of grasps");
    std::set<std::string> names;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string path = "grasps[" + std::to_string(i) + "]";
      ScriptedGrasp g = ReadGrasp(r, list[i], path, list);
      if (!names.insert(g.name).second)
        r.Fail(list[i], path + ".name", "expected a unique grasp name, got '" + g.name + "' a second time");
      s.grasps.push_back(std::move(g));
    }
  }
  if (top.Has("generator")) s.generator = ReadGenerator(r, top.Get("generator"), root);
  if (top.Has("execution")) s.execution = ReadExecution(r, top.Get("execution"), root, s.execution);
  if (top.Has("success")) s.success = ReadSuccess(r, top.Get("success"), root);
  if (top.Has("verdict")) s.execution = ReadVerdict(r, top.Get("verdict"), root, s.execution);
  if (top.Has("camera")) s.camera = ReadCamera(r, top.Get("camera"), root);
  // Last, so that a typo in a section is reported before this consequence of it.
  if (s.grasps.empty() && !s.generator)
    r.Fail(root, "grasps", "expected at least one grasp (or a `generator`), got none");
  return s;
}

Scenario LoadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": error reading scenario file");
  const fs::path abs = fs::absolute(fs::path(path)).lexically_normal();
  Scenario s = ParseScenario(text.str(), abs.string(), abs.parent_path().string());
  for (const std::string& w : s.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return s;
}

std::string ResolvedScenarioYaml(const Scenario& s) {
  std::ostringstream o;
  o << "# Resolved scenario: every setting with defaults filled in (angles in degrees).\n";
  o << "name: " << Quote(s.name) << "\n";
  o << "scene: " << Quote(s.scene) << "\n";
  o << "seed: " << s.seed << "\n";
  o << "layouts: " << s.layouts << "\n";
  o << "settle_time: " << Num(s.settle_time) << "\n";
  o << "timestep: " << Num(s.timestep) << "\n";
  o << "fingertips: " << Quote(s.fingertips) << "\n";
  // Only when not the default, so the resolved text (and hash) of older scenarios is unchanged.
  if (s.camera_calibration != "model") o << "camera_calibration: " << Quote(s.camera_calibration) << "\n";
  if (s.randomise.empty()) {
    o << "randomise: {}\n";
  } else {
    o << "randomise:\n";
    for (const auto& b : s.randomise) {
      o << "  " << Quote(b.body) << ":\n";
      o << "    xy: " << Vec<2>(b.xy) << "\n";
      o << "    yaw_deg: " << Deg(b.yaw) << "\n";
      o << "    colour: " << (b.colour ? "true" : "false") << "\n";
      o << "    colour_range: [" << Num(b.colour_lo) << ", " << Num(b.colour_hi) << "]\n";
    }
  }
  if (s.grasps.empty()) {
    o << "grasps: []\n";
  } else {
    o << "grasps:\n";
    for (const auto& g : s.grasps) {
      o << "  - name: " << Quote(g.name) << "\n";
      o << "    type: " << Quote(g.type) << "\n";
      o << "    frame: " << Quote(g.frame) << "\n";
      o << "    position: " << Vec<3>(g.position) << "\n";
      o << "    approach: " << Vec<3>(g.approach) << "\n";
      o << "    closing: " << Vec<3>(g.closing) << "\n";
      o << "    opening: " << Num(g.opening) << "\n";
      o << "    mode: " << Quote(g.mode) << "\n";
      o << "    target: " << Quote(g.target) << "\n";
    }
  }
  if (s.generator) {
    o << "generator:\n";
    o << "  name: " << Quote(s.generator->name) << "\n";
    if (s.generator->params.empty()) {
      o << "  params: {}\n";
    } else {
      o << "  params:\n";
      for (const auto& [k, v] : s.generator->params) o << "    " << Quote(k) << ": " << Quote(v) << "\n";
    }
  }
  o << "execution:\n";
  WriteFields(o, "  ", kExecutionFields, s.execution);
  o << "success:\n";
  WriteFields(o, "  ", kSuccessFields, s.success);
  o << "verdict:\n";
  WriteFields(o, "  ", kVerdictFields, s.execution);
  o << "camera:\n";
  WriteFields(o, "  ", kCameraFields, s.camera);
  // Only when on, so the resolved text (and hash) of scenarios without realism is unchanged.
  if (s.camera.realism.enabled) {
    o << "  realism:\n";
    WriteFields(o, "    ", kRealismFields, s.camera.realism);
  }
  return o.str();
}

std::string ScenarioHash(const Scenario& s) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(Fnv1a64(ResolvedScenarioYaml(s))));
  return buf;
}

}  // namespace tb
