// Stage 2 of the perception-report stack (perception_spec.h → perception_run.h → perception_report.h): every
// layout of every scene captured, perceived and scored, pooled per scene and over all (PerceptionRun), and the
// ROC curves of the pools (RocCurves). perception_report.cc builds the tables and report.md from these.
// Contract: RunPerceptionPairs() takes options that passed ValidatePerceptionReport() and its scene files; for
// layout k of a scene the seed LayoutSeed(seed, k) (sim/split_mix64.h) randomises the free objects
// (DefaultRandomisation), the world settles, the pair and its truth are rendered, the front end runs and
// ScorePair (scoring.h) scores it. Each pair's rows of layouts.csv / primitives{2,3}d.csv are formatted as it is
// scored (so no PairScore is kept) and, with options.progress, one line goes to stderr. Writes no file.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/perception/stereo_front_end.h"
#include "evaluation/perception_spec.h"
#include "evaluation/roc.h"
#include "evaluation/scoring.h"
#include "evaluation/vision_benchmark.h"

namespace tb {
// The perception report's own types, shared by perception_run.cc and perception_report.cc.
namespace perception_report {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Stats {
  size_t n = 0;
  double median = kNaN, p90 = kNaN, mean = kNaN;
};

inline Stats Describe(std::vector<double> v) {
  Stats s;
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const double r = f * (v.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(r));
    const double w = r - i;
    return i + 1 < v.size() ? v[i] * (1 - w) + v[i + 1] * w : v[i];
  };
  s.median = q(0.5);
  s.p90 = q(0.9);
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  return s;
}

inline double Frac(double a, double b) { return b > 0 ? a / b : kNaN; }

inline double Over(const std::vector<double>& v, double t) {
  long n = 0, k = 0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    ++n;
    k += x > t;
  }
  return Frac(k, n);
}

// Winner-take-all counts over left primitives with truth and at least one candidate.
struct WtaCounts {
  long n = 0, oracle = 0, orientation = 0, phase = 0, colour = 0, combined = 0, matched = 0, correct = 0;
  // Multiple hypotheses: left primitives with truth and a kept 3D primitive; of those, rank 0 correct,
  // any kept one correct (recall@K); 3D primitives kept in all.
  long kept_n = 0, kept_rank0 = 0, kept_any = 0, kept_total = 0;
};

// The two populations every stereo figure is given for: all primitives, and those more than
// horizontal_deg away from the epipolar (horizontal) direction, where matching is well posed.
constexpr int kPopulations = 2;
inline const char* const kPopulationName[kPopulations] = {"all", "non-horizontal"};

// Everything pooled over some pairs.
struct Pool {
  int pairs = 0;
  long left = 0, right = 0, hyps = 0, p3d = 0;
  long n2d = 0, found = 0, within1 = 0, within2 = 0, within3 = 0;
  std::vector<double> dist2d, theta2d, theta2d_nonh;
  std::vector<double> pos3d_mm, pos3d_mm_nonh, pos3d_mm_correct, ori3d, ori3d_nonh;
  std::vector<double> cond_nonh, ori3d_good;  // conditioning of the non-horizontal; Θ error of correct non-horizontal
  long lefts_truth = 0, ambiguous = 0, lefts_nonh = 0;
  double refined_sum = 0;  // of the views' refined fractions
  WtaCounts wta[kPopulations];
  // Hypotheses for the ROC.
  std::vector<double> s_o, s_p, s_c, s_f, s_m, cext;
  std::vector<char> positive, has_flow, nonh;

  void Add(const PairScore& ps, const StereoPerception& s) {
    ++pairs;
    refined_sum += ps.refined_fraction[0] + ps.refined_fraction[1];
    left += static_cast<long>(s.left.size());
    right += static_cast<long>(s.right.size());
    hyps += static_cast<long>(s.matches.hypotheses.size());
    p3d += CountBestHypotheses(s.primitives);
    for (const Primitive2DScore& p : ps.primitives2d) {
      ++n2d;
      if (!p.edge_found) continue;
      ++found;
      dist2d.push_back(p.distance_px);
      within1 += p.distance_px <= 1.0;
      within2 += p.distance_px <= 2.0;
      within3 += p.distance_px <= 3.0;
      if (p.has_theta && p.distance_px <= 2.0) {
        theta2d.push_back(p.theta_error_deg);
        if (!p.near_horizontal) theta2d_nonh.push_back(p.theta_error_deg);
      }
    }
    for (const Primitive3DScore& p : ps.primitives3d) {
      const double mm = 1000.0 * p.position_error_m;
      pos3d_mm.push_back(mm);
      if (!p.near_horizontal) pos3d_mm_nonh.push_back(mm), cond_nonh.push_back(p.conditioning);
      if (p.has_direction && p.match_correct && !p.near_horizontal) ori3d_good.push_back(p.orientation_error_deg);
      if (p.match_correct) pos3d_mm_correct.push_back(mm);
      if (p.has_direction) {
        ori3d.push_back(p.orientation_error_deg);
        if (!p.near_horizontal) ori3d_nonh.push_back(p.orientation_error_deg);
      }
    }
    for (const LeftPrimitiveTruth& t : ps.left_truth) {
      if (!t.has_truth) continue;
      ++lefts_truth;
      lefts_nonh += !t.near_horizontal;
      ambiguous += t.ambiguous;
      if (t.candidates == 0) continue;
      for (int k = 0; k < kPopulations; ++k) {
        if (k == 1 && t.near_horizontal) continue;
        WtaCounts& w = wta[k];
        ++w.n;
        w.oracle += t.any_correct;
        w.orientation += t.wta_orientation;
        w.phase += t.wta_phase;
        w.colour += t.wta_colour;
        w.combined += t.wta_combined;
        w.matched += t.matched;
        w.correct += t.match_correct;
        if (t.kept3d > 0) {
          ++w.kept_n;
          w.kept_rank0 += t.rank0_correct;
          w.kept_any += t.kept_correct;
          w.kept_total += t.kept3d;
        }
      }
    }
    for (const HypothesisScore& h : ps.hypotheses) {
      s_o.push_back(1 - h.d_orientation);
      s_p.push_back(1 - h.d_phase);
      s_c.push_back(1 - h.d_colour);
      s_f.push_back(h.has_flow ? 1 - h.d_flow : 0.0);
      s_m.push_back(1 - h.distance);
      cext.push_back(h.external_confidence);
      positive.push_back(h.correct);
      has_flow.push_back(h.has_flow);
      nonh.push_back(!h.near_horizontal);
    }
  }

  bool AnyFlow() const {
    return std::any_of(has_flow.begin(), has_flow.end(), [](char c) { return c != 0; });
  }

  // The curves of one population: each cue, the combined distance, and the combined distance after
  // each c_ext filter.
  std::vector<RocCurve> Curves(const std::vector<double>& thresholds, int population) const {
    std::vector<size_t> idx;
    for (size_t i = 0; i < s_m.size(); ++i)
      if (population == 0 || nonh[i]) idx.push_back(i);
    auto pick = [&](const std::vector<double>& v) {
      std::vector<double> o;
      o.reserve(idx.size());
      for (size_t i : idx) o.push_back(v[i]);
      return o;
    };
    auto pickc = [&](const std::vector<char>& v) {
      std::vector<char> o;
      o.reserve(idx.size());
      for (size_t i : idx) o.push_back(v[i]);
      return o;
    };
    const std::vector<char> pos = pickc(positive);
    const std::vector<double> m = pick(s_m), ce = pick(cext);
    std::vector<RocCurve> c;
    c.push_back(ComputeRoc("orientation", pick(s_o), pos));
    c.push_back(ComputeRoc("phase", pick(s_p), pos));
    c.push_back(ComputeRoc("colour", pick(s_c), pos));
    if (AnyFlow()) c.push_back(ComputeRoc("flow", pick(s_f), pos, pickc(has_flow)));
    c.push_back(ComputeRoc("combined", m, pos));
    for (double t : thresholds) {
      std::vector<char> kept(ce.size());
      for (size_t i = 0; i < ce.size(); ++i) kept[i] = ce[i] >= t;
      char name[64];
      std::snprintf(name, sizeof name, "combined (c_ext >= %+.1f)", t);  // no commas: gnuplot splits CSV on them
      c.push_back(ComputeRoc(name, m, pos, kept));
    }
    return c;
  }
};

// What the pairs gave: pooled per scene (scene_order is the order of the scenes) and over all, the
// rows of the per-pair CSV files, and the benchmark.
struct PerceptionRun {
  std::map<std::string, Pool> per_scene;
  std::vector<std::string> scene_order;
  Pool all;
  std::ostringstream layouts_csv, p2_csv, p3_csv;
  std::unique_ptr<VisionBenchmarkResult> bench;
  double wall_s = 0;  // of capturing, perceiving and scoring every pair

  PerceptionRun() {
    layouts_csv << "scene,layout,seed,left,right,hypotheses,primitives3d,dist2d_median_px,within_1px_frac,"
                   "theta2d_median_deg,pos3d_median_mm,pos3d_p90_mm,pos3d_over_10mm_frac,pos3d_nonh_median_mm,"
                   "matched_correct_frac,matched_correct_nonh_frac,auc_combined,auc_combined_nonh,front_end_ms\n";
    p2_csv << "scene,layout,view,index,x,y,theta,near_horizontal,edge_found,distance_px,has_theta,theta_error_deg,"
              "edge_kinds\n";
    p3_csv << "scene,layout,index,left,near_horizontal,conditioning,depth_m,match_correct,position_error_mm,"
              "has_direction,orientation_error_deg,depth_reliable,orientation_source\n";
  }
};

// The ROC curves of both populations: over all pairs with the c_ext filters, per scene without.
struct RocCurves {
  std::vector<RocCurve> all[kPopulations];
  std::map<std::string, std::vector<RocCurve>[kPopulations]> per_scene;
};

// Every layout of every scene (`paths`: ValidatePerceptionReport), timed, into *run.
void RunPerceptionPairs(const PerceptionReportOptions& o, const std::vector<std::string>& paths, PerceptionRun* run);

// The curves of `run`.
RocCurves ComputeCurves(const PerceptionReportOptions& o, const PerceptionRun& run);

}  // namespace perception_report
}  // namespace tb
