#include "campaign/ega_source.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "algorithms/grasping/grasp_execution.h"
#include "campaign/campaign_spec.h"
#include "sim/split_mix64.h"

namespace tb {
namespace {

using WallClock = std::chrono::steady_clock;
double Ms(WallClock::time_point a, WallClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

[[noreturn]] void BadParam(const std::string& where, const std::string& key, const std::string& expected,
                           const std::string& got) {
  throw std::runtime_error(where + ": generator.params." + key + ": expected " + expected + ", got '" + got + "'");
}

long ParseInt(const std::string& where, const std::string& key, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || x < lo || x > hi) {
    BadParam(where, key, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", v);
  }
  return x;
}

double ParseDouble(const std::string& where, const std::string& key, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi) {
    std::ostringstream e;
    e << "a number in [" << lo << ", " << hi << "]";
    BadParam(where, key, e.str(), v);
  }
  return x;
}

bool ParseBool(const std::string& where, const std::string& key, const std::string& v) {
  if (v == "true" || v == "yes" || v == "on" || v == "1") return true;
  if (v == "false" || v == "no" || v == "off" || v == "0") return false;
  BadParam(where, key, "true or false", v);
}

nlohmann::json CountsJson(const GenerationCounts& c) {
  return {{"hypotheses", c.hypotheses},
          {"pairs_emitted", c.pairs_emitted},
          {"pairs_examined", c.pairs_examined},
          {"pairs_degenerate", c.pairs_degenerate},
          {"pairs_rejected", c.pairs_rejected},
          {"eligible", c.eligible},
          {"groups", c.groups},
          {"group_pairs", c.group_pairs}};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Parameters.

EgaSourceParams EgaSourceParams::FromParams(const std::map<std::string, std::string>& params,
                                            const std::string& where) {
  EgaSourceParams p;
  p.modes = {ParseFilterMode("gr"), ParseFilterMode("gr+pl"), ParseFilterMode("gr+col"), ParseFilterMode("gr+pl+col")};
  static const std::set<std::string> kKeys{"modes",
                                           "max_pairs",
                                           "all_eight_pairs",
                                           "seed",
                                           "choice",
                                           "normal_sign",
                                           "min_group_size",
                                           "group_max_turn_deg",
                                           "group_min_collinearity",
                                           "group_max_link_turn_deg",
                                           "scale",
                                           "scales",
                                           "min_conditioning",
                                           "workspace_only",
                                           "max_pinch_width",
                                           "grasp_depth",
                                           "max_pair_distance",
                                           "floor_z",
                                           "one_per_group_pair",
                                           "explain_layouts",
                                           "explain_all",
                                           "reliable_depth_only",
                                           "min_coplanarity",
                                           "min_cocolority"};
  for (const auto& [key, value] : params) {
    if (!kKeys.count(key)) {
      std::string allowed;
      for (const std::string& k : kKeys) {
        if (!allowed.empty()) allowed += ", ";
        allowed += k;
      }
      throw std::runtime_error(where + ": generator.params." + key +
                               ": unknown parameter of the ega generator; allowed: " + allowed);
    }
    if (key == "modes") {
      p.modes.clear();
      std::stringstream ss(value);
      std::string term;
      while (std::getline(ss, term, ',')) {
        term.erase(0, term.find_first_not_of(" \t"));
        term.erase(term.find_last_not_of(" \t") + 1);
        FilterMode m;
        try {
          m = ParseFilterMode(term);
        } catch (const std::invalid_argument& e) {
          BadParam(where, key, "comma-separated filter modes such as gr,gr+pl (" + std::string(e.what()) + ")", value);
        }
        if (std::find(p.modes.begin(), p.modes.end(), m) != p.modes.end())
          BadParam(where, key, "each filter mode once", value);
        p.modes.push_back(m);
      }
      if (p.modes.empty()) BadParam(where, key, "at least one filter mode", value);
    } else if (key == "max_pairs") {
      p.max_pairs = static_cast<int>(ParseInt(where, key, value, 1, 100000));
    } else if (key == "all_eight_pairs") {
      p.all_eight_pairs = static_cast<int>(ParseInt(where, key, value, 0, 10000));
    } else if (key == "seed") {
      char* end = nullptr;
      errno = 0;
      const unsigned long long s = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || value[0] == '-' || *end != '\0' || errno != 0)
        BadParam(where, key, "an unsigned 64-bit integer", value);
      p.seed = s;
    } else if (key == "choice") {
      if (!ParseEgaChoice(value, &p.reflex.choice)) BadParam(where, key, "fit or first", value);
    } else if (key == "normal_sign") {
      if (value == "camera")
        p.reflex.ega.normal_sign = NormalSign::kTowardsViewpoint;
      else if (value == "as_computed")
        p.reflex.ega.normal_sign = NormalSign::kAsComputed;
      else
        BadParam(where, key, "camera or as_computed", value);
    } else if (key == "min_group_size") {
      p.reflex.min_group_size = static_cast<int>(ParseInt(where, key, value, 1, 1000000));
    } else if (key == "group_max_turn_deg") {
      p.reflex.groups.max_turn_deg = ParseDouble(where, key, value, 0.0, 90.0);
    } else if (key == "group_max_link_turn_deg") {
      p.reflex.groups.max_link_turn_deg = ParseDouble(where, key, value, 0.0, 90.0);
    } else if (key == "group_min_collinearity") {
      p.reflex.groups.min_collinearity = ParseDouble(where, key, value, 0.0, 1.0);
    } else if (key == "scale") {
      p.scales = {static_cast<int>(ParseInt(where, key, value, 1, 3))};
    } else if (key == "scales") {
      p.scales.clear();
      std::stringstream ss(value);
      std::string term;
      while (std::getline(ss, term, ',')) {
        const int sc = static_cast<int>(ParseInt(where, key, term, 1, 3));
        if (std::find(p.scales.begin(), p.scales.end(), sc) != p.scales.end())
          BadParam(where, key, "each scale (1, 2, 3) once", value);
        p.scales.push_back(sc);
      }
      if (p.scales.empty()) BadParam(where, key, "comma-separated scales such as 1,2,3", value);
    } else if (key == "max_pinch_width") {
      p.reflex.ega.max_pinch_width = ParseDouble(where, key, value, 1e-4, 0.039);
    } else if (key == "one_per_group_pair") {
      p.reflex.filter.one_per_group_pair = ParseBool(where, key, value);
    } else if (key == "min_conditioning") {
      p.min_conditioning = ParseDouble(where, key, value, 0.0, 0.99);
    } else if (key == "grasp_depth") {
      p.reflex.ega.grasp_depth = ParseDouble(where, key, value, 0.0, 0.06);
    } else if (key == "max_pair_distance") {
      p.reflex.filter.max_pair_distance = ParseDouble(where, key, value, 0.0, 10.0);
    } else if (key == "floor_z") {
      p.reflex.floor_z = ParseDouble(where, key, value, -10.0, 10.0);
    } else if (key == "min_coplanarity") {
      p.reflex.filter.min_coplanarity = ParseDouble(where, key, value, 0.0, 1.0);
    } else if (key == "min_cocolority") {
      p.reflex.filter.min_cocolority = ParseDouble(where, key, value, 0.0, 1.0);
    } else if (key == "reliable_depth_only") {
      p.reliable_depth_only = ParseBool(where, key, value);
    } else if (key == "workspace_only") {
      p.workspace_only = ParseBool(where, key, value);
    } else if (key == "explain_all") {
      p.explain_all = ParseBool(where, key, value);
    } else if (key == "explain_layouts") {
      p.explain_layouts = static_cast<int>(ParseInt(where, key, value, 0, 1000000));
    }
  }
  return p;
}

GraspSourceFactory EgaGraspSourceFactory() {
  return [](const Scenario& s) { return std::make_unique<EgaGraspSource>(s); };
}

// ---------------------------------------------------------------------------------------------
// Source.

EgaGraspSource::EgaGraspSource(const Scenario& scenario) : where_(scenario.source_path) {
  if (where_.empty()) where_ = "scenario '" + scenario.name + "'";
  params_ = EgaSourceParams::FromParams(
      scenario.generator ? scenario.generator->params : std::map<std::string, std::string>{}, where_);
  pregrasp_distance_ = scenario.execution.pregrasp_distance;
  params_.reflex.pregrasp_distance = pregrasp_distance_;
  try {
    pipeline_ = std::make_unique<ReflexPipeline>(params_.reflex);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where_ + ": generator.params: " + e.what());
  }
}

EgaGraspSource::~EgaGraspSource() = default;

int EgaGraspSource::slots() const { return static_cast<int>(params_.modes.size()) * params_.block(); }

void EgaGraspSource::SetLayout(int layout_index, uint64_t layout_seed) {
  layout_index_ = layout_index;
  layout_seed_ = layout_seed;
}

StereoPerception EgaGraspSource::Perceive(Robot& robot) {
  if (robot.camera == nullptr) throw std::runtime_error("ega grasp source: the robot has no stereo camera");
  const auto t0 = WallClock::now();
  Result<StereoFrame> frame = robot.camera->Capture();
  if (!frame.ok()) throw std::runtime_error("ega grasp source: stereo capture failed: " + frame.status.ToString());
  const auto t1 = WallClock::now();
  const StereoCalibration& calib = robot.camera->calibration();
  if (front_end_ == nullptr) {
    StereoFrontEndParams fp;
    if (params_.scales.size() == 1) {
      fp.primitives = PrimitiveParams::ForScale(params_.scales[0]);
    } else {
      fp.scales = params_.scales;  // each scale processed on its own, results concatenated
    }
    fp.reconstruction.min_conditioning = params_.min_conditioning;
    front_end_ = std::make_unique<StereoFrontEnd>(calib, fp);
    rectifier_ = StereoRectifier(calib);
  }
  cv::Mat left, right;
  rectifier_.Apply(frame.value.left, frame.value.right, left, right);
  StereoPerception per = front_end_->Process(left, right);
  const auto t2 = WallClock::now();
  layout_ = EgaLayout{};
  layout_.left = left.clone();
  layout_.calibration = calib;
  layout_.primitives_2d = static_cast<int>(per.left.size());
  layout_.primitives_3d = CountBestHypotheses(per.primitives);
  layout_.capture_ms = Ms(t0, t1);
  layout_.perception_ms = Ms(t1, t2);
  return per;
}

std::vector<PlannedGrasp> EgaGraspSource::Plan(Robot& robot) {
  const auto t0 = WallClock::now();
  const StereoPerception per = Perceive(robot);
  const auto t1 = WallClock::now();
  std::optional<Eigen::AlignedBox3d> workspace;
  if (params_.workspace_only && robot.arm != nullptr) workspace = robot.arm->limits().workspace;
  ReflexInput input = ReflexInputFromStereo(per, layout_.calibration, workspace, params_.reliable_depth_only);
  if (hook_) hook_(per, layout_.calibration, &input);
  const int links = static_cast<int>(input.links.size());
  const ReflexPlan plan = pipeline_->Plan(std::move(input), params_.modes);
  layout_.primitives = plan.input.primitives;
  layout_.groups = plan.groups.num_groups;
  layout_.large_groups = plan.large_groups;
  layout_.counts = plan.counts;

  const int P = params_.max_pairs, K = params_.all_eight_pairs, B = params_.block();
  std::vector<PlannedGrasp> out(static_cast<size_t>(slots()));
  for (PlannedGrasp& g : out) g.none = true;
  layout_.slots.assign(out.size(), EgaSlot{});
  nlohmann::json population = nlohmann::json::object(), sampled = nlohmann::json::object(),
                 infeasible = nlohmann::json::object();
  for (size_t e = 0; e < plan.modes.size(); ++e) {
    const ModePlan& mp = plan.modes[e];
    const std::string mode_name = ToString(mp.mode);
    const int n = static_cast<int>(mp.set.pairs.size());
    population[mode_name] = n;
    sampled[mode_name] = n > P;
    int bad = 0;
    for (bool f : mp.feasible) bad += f ? 0 : 1;
    infeasible[mode_name] = bad;
    // A seeded permutation of the pairs (per source seed, layout seed and mode, so every worker draws
    // the same): its first K pairs are the all-8 sample; the chosen-EGA slots take every pair, or the
    // first P of the permutation (in pair order) when the population is larger.
    std::vector<int> order(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
    SplitMix64 rng(LayoutSeed(params_.seed ^ layout_seed_, static_cast<int>(Fnv1a64(mode_name) & 0x7fffffff)));
    for (int i = 0; i + 1 < n; ++i) {
      const int j = i + static_cast<int>(rng.next() % static_cast<uint64_t>(n - i));
      std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(j)]);
    }
    std::vector<int> chosen_pairs;
    if (n <= P) {
      for (int i = 0; i < n; ++i) chosen_pairs.push_back(i);
    } else {
      chosen_pairs.assign(order.begin(), order.begin() + P);
      std::sort(chosen_pairs.begin(), chosen_pairs.end());
    }
    std::vector<int> all8(order.begin(), order.begin() + std::min(n, K));
    std::sort(all8.begin(), all8.end());

    const std::vector<GraspPrimitive>& prims = plan.input.primitives;
    auto fill = [&](int slot, int pair_index, int hyp, bool all_eight, int rank) {
      const PairRecord& pr = mp.set.pairs[static_cast<size_t>(pair_index)];
      const GraspPrimitive& a = prims[static_cast<size_t>(pr.i)];
      const GraspPrimitive& b = prims[static_cast<size_t>(pr.j)];
      const GraspHypothesis& h = mp.set.hypotheses[static_cast<size_t>(hyp)];
      EgaSlot& s = layout_.slots[static_cast<size_t>(slot)];
      s.mode = mp.mode;
      s.all_eight = all_eight;
      s.pair_rank = rank;
      s.pair = pr;
      s.pair_index = pair_index;
      s.plane = mp.planes[static_cast<size_t>(pair_index)];
      s.hypothesis = h;
      const GraspPlan gp = ToGraspPlan(h);
      PlannedGrasp& g = out[static_cast<size_t>(slot)];
      g.none = false;
      g.type = ToString(h.type);
      g.name = mode_name + (all_eight ? ":a" : ":p") + std::to_string(pair_index) + ":" + g.type + ":v" +
               std::to_string(h.variant);
      g.target = "*";  // the robot does not know which object it is grasping
      g.X_WE = gp.X_WE;
      g.opening = gp.opening;
      g.close = gp.close;
      g.pinch = gp.pinch;
      g.side_contact = gp.side_contact;
      g.max_pinch_width = params_.reflex.ega.max_pinch_width;
      g.filter_mode = mode_name;
      g.variant = h.variant;
      g.pair_rank = rank;
      g.pair_index = pair_index;
      g.prim_i = a.id;
      g.prim_j = b.id;
      g.prim_i_pos = a.X;
      g.prim_j_pos = b.X;
    };
    const int base = static_cast<int>(e) * B;
    for (size_t r = 0; r < chosen_pairs.size(); ++r) {
      const int pi = chosen_pairs[r];
      const int hyp = mp.chosen[static_cast<size_t>(pi)];
      if (hyp >= 0) fill(base + static_cast<int>(r), pi, hyp, false, pi);
    }
    for (size_t k = 0; k < all8.size(); ++k) {
      const PairRecord& pr = mp.set.pairs[static_cast<size_t>(all8[k])];
      for (int h = 0; h < pr.count && h < kEgasPerPair; ++h)
        fill(base + P + kEgasPerPair * static_cast<int>(k) + h, all8[k], pr.first + h, true, static_cast<int>(k));
    }
  }
  const auto t2 = WallClock::now();
  layout_.generation_ms = Ms(t1, t2);

  // Explanation images: the first slot of each EGA type in the first explain_layouts layouts.
  explain_slots_.clear();
  if (layout_index_ < params_.explain_layouts) {
    std::set<int> seen;
    for (size_t s = 0; s < out.size(); ++s) {
      if (out[s].none) continue;
      if (params_.explain_all || seen.insert(static_cast<int>(layout_.slots[s].hypothesis.type)).second)
        explain_slots_.push_back(static_cast<int>(s));
    }
  }

  const auto& all = TableTwoModes();
  nlohmann::json j;
  j["primitives"] = layout_.primitives.size();
  j["primitives_2d"] = layout_.primitives_2d;
  j["primitives_3d"] = layout_.primitives_3d;
  j["links"] = links;
  j["groups"] = layout_.groups;
  j["large_groups"] = layout_.large_groups;
  nlohmann::json counts = nlohmann::json::object();
  for (size_t m = 0; m < all.size(); ++m) counts[ToString(all[m])] = CountsJson(layout_.counts[m]);
  j["counts"] = counts;
  nlohmann::json modes = nlohmann::json::array();
  for (const FilterMode& m : params_.modes) modes.push_back(ToString(m));
  j["slots"] = {{"max_pairs", P}, {"all_eight_pairs", K}, {"modes", modes}};
  j["population"] = population;
  j["sampled"] = sampled;
  j["infeasible"] = infeasible;
  if (hook_ && hook_variant_ == "oracle") j["oracle"] = true;
  // A variant of the reflex is reported in its own table rows (campaign/paper_tables.h).
  std::string variant;
  auto add_variant = [&variant](const std::string& v) { variant += (variant.empty() ? "" : ",") + v; };
  if (hook_) add_variant(hook_variant_);
  if (params_.reflex.ega.normal_sign != NormalSign::kTowardsViewpoint)
    add_variant(std::string("normal=") + ToString(params_.reflex.ega.normal_sign));
  if (params_.reflex.choice != EgaChoice::kFit) add_variant(std::string("choice=") + ToString(params_.reflex.choice));
  if (!variant.empty()) j["variant"] = variant;
  nlohmann::json ms = nlohmann::json::object();
  ms["capture"] = layout_.capture_ms;
  ms["perception"] = layout_.perception_ms;
  ms["generation"] = layout_.generation_ms;
  ms["total"] = Ms(t0, t2);
  j["ms"] = ms;
  layout_info_ = j.dump();
  return out;
}

bool EgaGraspSource::WantsExplanation(int slot) const {
  return std::find(explain_slots_.begin(), explain_slots_.end(), slot) != explain_slots_.end();
}

void EgaGraspSource::Explain(int slot, const TrialRecord& r, const cv::Mat& end_left, const std::string& path) {
  if (slot < 0 || slot >= static_cast<int>(layout_.slots.size())) return;
  std::ostringstream cap;
  cap.precision(3);
  cap << r.scene << "  layout " << r.layout_index << "  trial " << r.trial_index << "  " << r.grasp_name << "  pair ("
      << r.prim_i << ", " << r.prim_j << ")  ->  " << ToString(r.outcome)
      << (r.gt_success ? "  [GT: lifted and held]" : "  [GT: not held]");
  const cv::Mat img = DrawExplanation(layout_, layout_.slots[static_cast<size_t>(slot)], params_.reflex.ega,
                                      pregrasp_distance_, end_left, cap.str());
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write the explanation image");
}

// ---------------------------------------------------------------------------------------------
// Drawing.

bool ProjectToLeft(const StereoCalibration& c, const Eigen::Vector3d& X_W, cv::Point2d* px) {
  const Eigen::Vector3d X_C = c.X_WC1.inverse() * X_W;
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity();
  if (!c.R1.empty()) {
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R1(r, k) = c.R1.at<double>(r, k);
  }
  const Eigen::Vector3d X = R1 * X_C;
  if (X.z() <= 1e-6) return false;
  const cv::Mat& P = c.P1.empty() ? c.K1 : c.P1;
  const double u = P.at<double>(0, 0) * X.x() + P.at<double>(0, 1) * X.y() + P.at<double>(0, 2) * X.z();
  const double v = P.at<double>(1, 0) * X.x() + P.at<double>(1, 1) * X.y() + P.at<double>(1, 2) * X.z();
  *px = cv::Point2d(u / X.z(), v / X.z());
  return true;
}

namespace {

// The zoomed plan view: world points -> pixels of the rectified left image -> the crop, scaled.
struct View {
  const StereoCalibration* calib = nullptr;
  cv::Point2d origin{0, 0};
  double scale = 1.0;
  bool Project(const Eigen::Vector3d& X, cv::Point2d* px) const {
    cv::Point2d p;
    if (!ProjectToLeft(*calib, X, &p)) return false;
    *px = (p - origin) * scale;
    return true;
  }
  void Line(cv::Mat* img, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const cv::Scalar& colour,
            int thickness) const {
    cv::Point2d pa, pb;
    if (Project(a, &pa) && Project(b, &pb)) cv::line(*img, pa, pb, colour, thickness, cv::LINE_AA);
  }
  void Arrow(cv::Mat* img, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const cv::Scalar& colour,
             int thickness) const {
    cv::Point2d pa, pb;
    if (Project(a, &pa) && Project(b, &pb)) cv::arrowedLine(*img, pa, pb, colour, thickness, cv::LINE_AA, 0, 0.2);
  }
  void Dot(cv::Mat* img, const Eigen::Vector3d& a, int radius, const cv::Scalar& colour, int thickness) const {
    cv::Point2d pa;
    if (Project(a, &pa)) cv::circle(*img, pa, radius, colour, thickness, cv::LINE_AA);
  }
};

void Label(cv::Mat* img, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat DrawExplanation(const EgaLayout& layout, const EgaSlot& slot, const EgaParams& ega, double pregrasp_distance,
                        const cv::Mat& end_left, const std::string& caption) {
  const StereoCalibration& c = layout.calibration;
  const cv::Mat photo = layout.left.empty() ? cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 40, 40)) : layout.left;
  const cv::Size out_size = photo.size();
  const GraspPrimitive& a = layout.primitives[static_cast<size_t>(slot.pair.i)];
  const GraspPrimitive& b = layout.primitives[static_cast<size_t>(slot.pair.j)];
  const PairPlane& pl = slot.plane;

  // Geometry to draw, in the world.
  const Eigen::Vector3d dh = pl.d.normalized();
  const Eigen::Vector3d ad = dh.cross(pl.n_p);
  const double hd = 0.5 * pl.d.norm() + 0.02, ha = 0.03;
  const std::array<Eigen::Vector3d, 4> plane{pl.P_p + hd * dh + ha * ad, pl.P_p - hd * dh + ha * ad,
                                             pl.P_p - hd * dh - ha * ad, pl.P_p + hd * dh - ha * ad};
  const Pose& X = slot.hypothesis.X_WE;
  const Eigen::Vector3d o = X.translation(), x = X.linear().col(0), y = X.linear().col(1), z = X.linear().col(2);
  const double half = 0.5 * slot.hypothesis.opening, jaw = 0.018, palm = 0.045, tip = ega.tip_offset;
  std::vector<std::array<Eigen::Vector3d, 4>> fingers;
  for (double sgn : {1.0, -1.0}) {
    fingers.push_back({o + sgn * half * y - palm * z, o + sgn * half * y + tip * z,
                       o + sgn * (half + jaw) * y + tip * z, o + sgn * (half + jaw) * y - palm * z});
  }
  const Eigen::Vector3d pre = o - pregrasp_distance * z;

  // Zoom: the bounding box of the pair, the plane, the fingers and the pre-grasp (60 px margin, at
  // least 240 × 180, 4:3, inside the image), scaled to the image size.
  View full{&c};
  double x_lo = 1e18, x_hi = -1e18, y_lo = 1e18, y_hi = -1e18;
  bool first = true;
  auto add = [&](const Eigen::Vector3d& P) {
    cv::Point2d p;
    if (!full.Project(P, &p)) return;
    x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x), y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
    first = false;
  };
  add(a.X), add(b.X), add(pre), add(o), add(pl.P_p + 0.05 * pl.n_p);
  for (const auto& q : plane) add(q);
  for (const auto& f : fingers)
    for (const auto& q : f) add(q);
  View view{&c};
  if (!first) {
    const cv::Rect2d box(x_lo, y_lo, x_hi - x_lo, y_hi - y_lo);
    const double W = out_size.width, H = out_size.height, aspect = W / H;
    double w = std::max(box.width + 120.0, 240.0), h = std::max(box.height + 120.0, 180.0);
    if (w / h > aspect)
      h = w / aspect;
    else
      w = h * aspect;
    w = std::min(w, W), h = std::min(h, H);
    const double cx = box.x + 0.5 * box.width, cy = box.y + 0.5 * box.height;
    const double x0 = std::clamp(cx - 0.5 * w, 0.0, W - w), y0 = std::clamp(cy - 0.5 * h, 0.0, H - h);
    view.origin = cv::Point2d(x0, y0);
    view.scale = W / w;
  }
  cv::Mat plan;
  {
    const cv::Rect roi(static_cast<int>(std::floor(view.origin.x)), static_cast<int>(std::floor(view.origin.y)),
                       std::min(photo.cols, static_cast<int>(std::ceil(out_size.width / view.scale))),
                       std::min(photo.rows, static_cast<int>(std::ceil(out_size.height / view.scale))));
    const cv::Rect clipped = roi & cv::Rect(0, 0, photo.cols, photo.rows);
    cv::resize(photo(clipped), plan, out_size, 0, 0, cv::INTER_LINEAR);
    view.origin = cv::Point2d(clipped.x, clipped.y);
    view.scale = static_cast<double>(out_size.width) / clipped.width;
  }
  plan = 0.6 * plan;  // dim the photograph so the overlay reads

  // All primitives: short segments along Θ, grey unless in a large group; each large group has its
  // own hue (golden-angle steps), so a user sees where contours were cut.
  for (const GraspPrimitive& g : layout.primitives) {
    const Eigen::Vector3d t = g.t.normalized() * 0.003;
    cv::Scalar colour(150, 150, 150);
    if (g.large_group && g.group >= 0) {
      cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(g.group * 137.508) % 180, 220, 255)), bgr;
      cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
      const cv::Vec3b hue = bgr.at<cv::Vec3b>(0, 0);
      colour = cv::Scalar(hue[0], hue[1], hue[2]);
    }
    view.Line(&plan, g.X - t, g.X + t, colour, 2);
  }
  // The plane: a rectangle in it around the pair (along d and d × n_p) and the normal n_p (5 cm).
  for (int k = 0; k < 4; ++k) view.Line(&plan, plane[k], plane[(k + 1) % 4], cv::Scalar(0, 200, 255), 1);
  view.Arrow(&plan, pl.P_p, pl.P_p + 0.05 * pl.n_p, cv::Scalar(0, 200, 255), 2);
  // The pair: Π1 magenta, Π2 orange, each along its direction, joined by d.
  view.Line(&plan, a.X, b.X, cv::Scalar(255, 255, 255), 1);
  for (int k = 0; k < 2; ++k) {
    const GraspPrimitive& g = k == 0 ? a : b;
    const Eigen::Vector3d t = g.t.normalized() * 0.012;
    const cv::Scalar col = k == 0 ? cv::Scalar(255, 0, 255) : cv::Scalar(0, 128, 255);
    view.Line(&plan, g.X - t, g.X + t, col, 3);
    view.Dot(&plan, g.X, 4, col, -1);
  }
  // The planned gripper: approach line from the pre-grasp, finger outlines in the y-z plane (pad face
  // at ±δ/2, 18 mm jaws, palm 45 mm behind the TCP, tips tip_offset beyond it), TCP axes
  // (x = a red, y = closing line green, z = approach blue, 3 cm).
  view.Line(&plan, pre, o, cv::Scalar(255, 160, 60), 1);
  view.Dot(&plan, pre, 5, cv::Scalar(255, 160, 60), 1);
  for (const auto& f : fingers)
    for (int k = 0; k < 4; ++k) view.Line(&plan, f[k], f[(k + 1) % 4], cv::Scalar(255, 255, 255), 2);
  view.Line(&plan, o - palm * z - (half + jaw) * y, o - palm * z + (half + jaw) * y, cv::Scalar(255, 255, 255), 2);
  view.Line(&plan, o, o + 0.03 * x, cv::Scalar(0, 0, 255), 2);
  view.Line(&plan, o, o + 0.03 * y, cv::Scalar(0, 255, 0), 2);
  view.Line(&plan, o, o + 0.03 * z, cv::Scalar(255, 80, 0), 2);

  std::ostringstream zoom;
  zoom.precision(2);
  zoom << view.scale;
  Label(&plan,
        "plan: " + ToString(slot.mode) + " pair " + std::to_string(slot.pair_rank) + ", " +
            ToString(slot.hypothesis.type) + " v" + std::to_string(slot.hypothesis.variant) +
            (slot.hypothesis.close ? ", closes" : ", opens") + " from " +
            std::to_string(static_cast<int>(std::lround(1000 * slot.hypothesis.opening))) + " mm  (zoom x" +
            zoom.str() + ")",
        cv::Point(8, 20));
  Label(&plan, "pair: magenta (1), orange (2)   plane + normal: yellow   fingers: white", cv::Point(8, 40), 0.4);
  Label(&plan, "TCP x/y/z: red/green/blue   pre-grasp + approach: light blue", cv::Point(8, 58), 0.4);
  Label(&plan,
        std::to_string(layout.primitives.size()) + " primitives, " + std::to_string(layout.large_groups) +
            " large groups (one colour each)",
        cv::Point(8, 76), 0.4);

  cv::Mat end = end_left.empty() ? cv::Mat(out_size, CV_8UC3, cv::Scalar(40, 40, 40)) : end_left.clone();
  if (end.size() != out_size) cv::resize(end, end, out_size);
  Label(&end, "end of the trial (left camera, full view)", cv::Point(8, 20));
  cv::Mat both;
  cv::hconcat(plan, end, both);
  cv::Mat out(both.rows + 28, both.cols, CV_8UC3, cv::Scalar(30, 30, 30));
  both.copyTo(out(cv::Rect(0, 28, both.cols, both.rows)));
  cv::putText(out, caption, cv::Point(8, 19), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return out;
}

}  // namespace tb
