#include "experiments/experiment_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace tb::experiments {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Reads typed fields from one YAML map, remembering which keys were used so leftovers can be reported.
class Fields {
 public:
  Fields(std::string file, const YAML::Node& map, std::string prefix)
      : file_(std::move(file)), map_(map), prefix_(std::move(prefix)) {}

  [[noreturn]] void Fail(const std::string& key, const YAML::Node& at, const std::string& found,
                         const std::string& expected) const {
    std::ostringstream os;
    os << file_;
    if (at.IsDefined() && !at.Mark().is_null()) os << ":" << at.Mark().line + 1;
    os << ": " << prefix_ << key << ": " << found << ": expected " << expected;
    throw std::runtime_error(os.str());
  }

  YAML::Node Get(const std::string& key) {
    used_.insert(key);
    return map_[key];
  }
  bool Has(const std::string& key) const { return map_[key].IsDefined() && !map_[key].IsNull(); }

  double Number(const std::string& key, double fallback, double lo, double hi, const std::string& expected) {
    const YAML::Node n = Get(key);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    return ToNumber(key, n, lo, hi, expected);
  }
  int Integer(const std::string& key, int fallback, int lo, int hi) {
    const YAML::Node n = Get(key);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    const double v = ToNumber(key, n, lo, hi, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    if (v != std::floor(v)) Fail(key, n, "'" + n.Scalar() + "'", "an integer");
    return static_cast<int>(v);
  }
  std::string Text(const std::string& key, const std::string& fallback) {
    const YAML::Node n = Get(key);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    if (!n.IsScalar()) Fail(key, n, "a " + Kind(n), "a string");
    return n.Scalar();
  }
  bool Flag(const std::string& key, bool fallback) {
    const YAML::Node n = Get(key);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(key, n, Found(n), "true or false");
    }
  }
  // A list of numbers scaled by `scale`; an empty list is allowed only if allow_empty.
  std::vector<double> List(const std::string& key, const std::vector<double>& fallback, double scale, double lo,
                           double hi, const std::string& expected, bool allow_empty = false) {
    const YAML::Node n = Get(key);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    if (!n.IsSequence()) Fail(key, n, Found(n), "a list of " + expected);
    if (n.size() == 0 && !allow_empty) Fail(key, n, "an empty list", "at least one value");
    std::vector<double> out;
    for (size_t i = 0; i < n.size(); ++i) {
      out.push_back(scale * ToNumber(key + "[" + std::to_string(i) + "]", n[i], lo, hi, expected));
    }
    return out;
  }

  // Every key of the map must have been read; otherwise name it and the closest known key.
  void RejectUnknown(const std::vector<std::string>& known) const {
    for (const auto& kv : map_) {
      const std::string key = kv.first.as<std::string>();
      if (used_.count(key)) continue;
      std::string best;
      size_t best_d = 1000;
      for (const auto& k : known) {
        const size_t d = EditDistance(key, k);
        if (d < best_d) best_d = d, best = k;
      }
      std::string expected = "one of";
      for (const auto& k : known) expected += " " + k;
      if (best_d <= 3) expected = "'" + best + "' (" + expected + ")";
      Fail(key, kv.first, "unknown key", expected);
    }
  }

  static std::string Kind(const YAML::Node& n) {
    return n.IsSequence() ? "list" : n.IsMap() ? "map" : n.IsNull() ? "null" : "scalar";
  }
  static std::string Found(const YAML::Node& n) { return n.IsScalar() ? "'" + n.Scalar() + "'" : "a " + Kind(n); }

 private:
  double ToNumber(const std::string& key, const YAML::Node& n, double lo, double hi, const std::string& expected) {
    if (!n.IsScalar()) Fail(key, n, Found(n), expected);
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, n, Found(n), expected);
    }
    if (!std::isfinite(v) || v < lo || v > hi) Fail(key, n, Found(n), expected);
    return v;
  }

  static size_t EditDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diag = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
        diag = up;
      }
    }
    return row[b.size()];
  }

  std::string file_;
  YAML::Node map_;
  std::string prefix_;
  std::set<std::string> used_;
};

const std::map<std::string, ExperimentKind>& KindNames() {
  static const std::map<std::string, ExperimentKind> names = {
      {"linearisation", ExperimentKind::kLinearisation},
      {"tilt_sweep", ExperimentKind::kTiltSweep},
      {"force_invariance", ExperimentKind::kForceInvariance},
      {"tilt_roll", ExperimentKind::kTiltRoll},
      {"softness", ExperimentKind::kSoftness},
      {"weight", ExperimentKind::kWeight},
      {"sensitivity", ExperimentKind::kSensitivity},
  };
  return names;
}

SensorSpec ReadSensor(const std::string& file, const YAML::Node& node) {
  SensorSpec s;
  if (!node.IsDefined() || node.IsNull()) return s;
  Fields f(file, node, "sensor.");
  if (!node.IsMap()) f.Fail("", node, Fields::Found(node), "a map (preset, part, seed, ...)");
  s.preset = f.Text("preset", s.preset);
  if (s.preset != "microjoystick" && s.preset != "micronav") {
    f.Fail("preset", node["preset"], "'" + s.preset + "'", "microjoystick or micronav");
  }
  const std::string part = f.Text("part", "drawn");
  if (part != "drawn" && part != "nominal") f.Fail("part", node["part"], "'" + part + "'", "drawn or nominal");
  s.nominal_part = part == "nominal";
  s.seed = static_cast<std::uint64_t>(f.Integer("seed", 1, 0, 1000000000));
  s.share_noise_std = f.Number("share_noise_std", -1, 0, 0.2, "a std in [0, 0.2]");
  if (f.Has("dead_zone_deg")) s.dead_zone_rad = kDeg * f.Number("dead_zone_deg", 0, 0, 89.9, "an angle in [0, 90) deg");
  s.position_gain = f.Number("position_gain", -1, 0, 1, "a weight in [0, 1]");
  s.creep_frac = f.Number("creep_frac", 0, 0, 10, "a fraction in [0, 10]");
  s.hysteresis_frac = f.Number("hysteresis_frac", 0, 0, 10, "a fraction in [0, 10]");
  s.sample_rate_hz = f.Number("sample_rate_hz", -1, 0.1, 1e6, "a rate in [0.1, 1e6] Hz");
  f.RejectUnknown({"preset", "part", "seed", "share_noise_std", "dead_zone_deg", "position_gain", "creep_frac",
                   "hysteresis_frac", "sample_rate_hz"});
  return s;
}

}  // namespace

const char* ToString(ExperimentKind kind) {
  for (const auto& [name, k] : KindNames()) {
    if (k == kind) return name.c_str();
  }
  return "unknown";
}

ExperimentSpec LoadExperimentSpec(const std::string& yaml_path) {
  if (!fs::exists(yaml_path)) throw std::runtime_error(yaml_path + ": experiment file does not exist");
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ": not valid YAML: " + e.what());
  }
  Fields f(yaml_path, root, "");
  if (!root.IsMap()) f.Fail("(top level)", root, Fields::Found(root), "a map of experiment settings");

  ExperimentSpec s;
  s.file = yaml_path;
  s.name = f.Text("name", fs::path(yaml_path).stem().string());
  s.title = f.Text("title", "");
  if (!f.Has("experiment")) f.Fail("experiment", root["experiment"], "missing", "one of the experiment kinds");
  const std::string kind = f.Text("experiment", "");
  const auto it = KindNames().find(kind);
  if (it == KindNames().end()) {
    std::string all;
    for (const auto& kv : KindNames()) all += (all.empty() ? "" : ", ") + kv.first;
    f.Fail("experiment", root["experiment"], "'" + kind + "'", "one of " + all);
  }
  s.kind = it->second;

  if (!f.Has("scene")) f.Fail("scene", root["scene"], "missing", "the path of an MJCF scene");
  const fs::path scene = fs::path(yaml_path).parent_path() / f.Text("scene", "");
  if (!fs::exists(scene)) f.Fail("scene", root["scene"], "'" + scene.string() + "' does not exist", "an MJCF file");
  s.scene = fs::weakly_canonical(scene).string();
  s.sensor = ReadSensor(yaml_path, f.Get("sensor"));

  s.surface_friction = f.Number("surface_friction", s.surface_friction, 0, 5, "a friction coefficient in [0, 5]");
  s.tilts_rad = f.List("tilts_deg", {}, kDeg, -60, 60, "signed tilts in [-60, 60] deg");
  s.rolls_rad = f.List("rolls_deg", {0.0}, kDeg, 0, 179.999, "rolls in [0, 180) deg");
  s.touches = f.Integer("touches", s.touches, 1, 1000);
  s.stop_forces_n = f.List("stop_forces_n", {}, 1.0, 0.01, 30, "forces in [0.01, 30] N");
  s.stop_force_n = f.Number("stop_force_n", s.stop_force_n, 0.01, 30, "a force in [0.01, 30] N");
  s.approach_speed =
      1e-3 * f.Number("approach_speed_mm_s", 1e3 * s.approach_speed, 0.1, 50, "a speed in [0.1, 50] mm/s");
  s.standoff = 1e-3 * f.Number("standoff_mm", 1e3 * s.standoff, 0.2, 20, "a gap in [0.2, 20] mm");
  s.hold_s = f.Number("hold_s", s.hold_s, 0.0, 60, "a time in [0, 60] s");
  s.stop_latency_s = f.Number("stop_latency_s", s.stop_latency_s, 0.0, 2.0, "a time in [0, 2] s");
  const YAML::Node variants = f.Get("variants");
  if (variants.IsDefined() && !variants.IsNull()) {
    if (!variants.IsSequence())
      f.Fail("variants", variants, Fields::Found(variants), "a list of {dead_zone_deg, surface_friction}");
    for (size_t i = 0; i < variants.size(); ++i) {
      Fields v(yaml_path, variants[i], "variants[" + std::to_string(i) + "].");
      if (!variants[i].IsMap())
        v.Fail("", variants[i], Fields::Found(variants[i]), "a map {dead_zone_deg, surface_friction}");
      s.variant_dead_zones_rad.push_back(kDeg * v.Number("dead_zone_deg", 0, 0, 89.9, "an angle in [0, 90) deg"));
      s.variant_frictions.push_back(v.Number("surface_friction", 0, 0, 5, "a friction coefficient in [0, 5]"));
      v.RejectUnknown({"dead_zone_deg", "surface_friction"});
    }
  }

  s.max_load_n = f.Number("max_load_n", s.max_load_n, 1, 40, "a load in [1, 40] N");
  s.steps_per_branch = f.Integer("steps_per_branch", s.steps_per_branch, 2, 1000);
  s.settle_s = f.Number("settle_s", s.settle_s, 0.1, 10, "a time in [0.1, 10] s");

  s.heights = f.List("heights_mm", {}, 1e-3, 0, 200, "heights in [0, 200] mm");
  s.start_opening = 1e-3 * f.Number("start_opening_mm", 1e3 * s.start_opening, 10, 100, "an opening in [10, 100] mm");
  s.close_speed = 1e-3 * f.Number("close_speed_mm_s", 1e3 * s.close_speed, 0.1, 150, "a width rate in [0.1, 150] mm/s");
  s.grip_force_n = f.Number("grip_force_n", s.grip_force_n, 0.1, 60, "a force in [0.1, 60] N per jaw");
  s.masses_kg = f.List("masses_g", {}, 1e-3, 0, 3000, "masses in [0, 3000] g");
  s.grasp_height = 1e-3 * f.Number("grasp_height_mm", 1e3 * s.grasp_height, 0, 200, "a height in [0, 200] mm");
  s.lift = 1e-3 * f.Number("lift_mm", 1e3 * s.lift, 0, 300, "a lift in [0, 300] mm");
  s.loads_kg = f.List("loads_g", {}, 1e-3, 0.1, 3000, "masses in [0.1, 3000] g");

  f.RejectUnknown({"experiment",
                   "name",
                   "title",
                   "scene",
                   "sensor",
                   "surface_friction",
                   "tilts_deg",
                   "rolls_deg",
                   "touches",
                   "stop_forces_n",
                   "stop_force_n",
                   "approach_speed_mm_s",
                   "standoff_mm",
                   "hold_s",
                   "stop_latency_s",
                   "variants",
                   "max_load_n",
                   "steps_per_branch",
                   "settle_s",
                   "heights_mm",
                   "start_opening_mm",
                   "close_speed_mm_s",
                   "grip_force_n",
                   "masses_g",
                   "grasp_height_mm",
                   "lift_mm",
                   "loads_g"});

  // What each kind cannot run without.
  auto need = [&](bool ok, const std::string& key, const std::string& what) {
    if (!ok) f.Fail(key, root[key], "missing or empty", what + " for experiment " + kind);
  };
  switch (s.kind) {
    case ExperimentKind::kTiltSweep:
    case ExperimentKind::kTiltRoll:
      need(!s.tilts_rad.empty(), "tilts_deg", "a list of tilts");
      break;
    case ExperimentKind::kForceInvariance:
      need(!s.tilts_rad.empty(), "tilts_deg", "a list of tilts");
      need(!s.stop_forces_n.empty(), "stop_forces_n", "a list of stop forces");
      break;
    case ExperimentKind::kSoftness:
      need(!s.heights.empty(), "heights_mm", "a list of grasp heights");
      break;
    case ExperimentKind::kWeight:
      need(!s.masses_kg.empty(), "masses_g", "a list of payload masses");
      break;
    case ExperimentKind::kSensitivity:
      need(!s.loads_kg.empty(), "loads_g", "a list of loads");
      break;
    case ExperimentKind::kLinearisation:
      break;
  }
  return s;
}

}  // namespace tb::experiments
