#include "evaluation/perception_run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "evaluation/scene_capture.h"
#include "reporting/format.h"
#include "sim/split_mix64.h"

namespace tb {
namespace perception_report {
namespace {

namespace fs = std::filesystem;

std::string F(double v, int prec = 3) { return reporting::FixedOr(v, prec, "n/a"); }

// The rows of one pair's primitives in primitives2d.csv and primitives3d.csv.
void AppendPrimitiveRows(const std::string& stem, int k, const PairScore& ps, std::ostream& p2_csv,
                         std::ostream& p3_csv) {
  for (const Primitive2DScore& p : ps.primitives2d) {
    p2_csv << stem << "," << k << "," << p.view << "," << p.index << "," << F(p.pos.x, 3) << "," << F(p.pos.y, 3) << ","
           << F(p.theta, 5) << "," << p.near_horizontal << "," << p.edge_found << ","
           << (p.edge_found ? F(p.distance_px, 4) : std::string()) << "," << p.has_theta << ","
           << (p.has_theta ? F(p.theta_error_deg, 3) : std::string()) << "," << p.kinds << "\n";
  }
  for (const Primitive3DScore& p : ps.primitives3d) {
    p3_csv << stem << "," << k << "," << p.index << "," << p.left << "," << p.near_horizontal << ","
           << F(p.conditioning, 4) << "," << F(p.depth, 5) << "," << p.match_correct << ","
           << F(1000 * p.position_error_m, 3) << "," << p.has_direction << ","
           << (p.has_direction ? F(p.orientation_error_deg, 3) : std::string()) << "," << p.depth_reliable << ","
           << p.orientation_source << "\n";
  }
}

// One pair's row of layouts.csv (scored on its own), its primitives and its progress line.
void RecordPair(const PerceptionReportOptions& o, const std::string& stem, int k, uint64_t seed,
                const StereoPerception& s, const PairScore& ps, PerceptionRun* run) {
  std::ostringstream& layouts_csv = run->layouts_csv;
  Pool one;
  one.Add(ps, s);
  const RocCurve comb = one.Curves({}, 0)[3], comb_n = one.Curves({}, 1)[3];
  const Stats d2 = Describe(one.dist2d), t2 = Describe(one.theta2d), x3 = Describe(one.pos3d_mm),
              x3n = Describe(one.pos3d_mm_nonh);
  layouts_csv << stem << "," << k << "," << seed << "," << s.left.size() << "," << s.right.size() << ","
              << s.matches.hypotheses.size() << "," << CountBestHypotheses(s.primitives) << "," << F(d2.median) << ","
              << F(Frac(one.within1, one.n2d), 4) << "," << F(t2.median, 2) << "," << F(x3.median, 2) << ","
              << F(x3.p90, 2) << "," << F(Over(one.pos3d_mm, 10.0), 4) << "," << F(x3n.median, 2) << ","
              << F(Frac(one.wta[0].correct, one.wta[0].matched), 4) << ","
              << F(Frac(one.wta[1].correct, one.wta[1].matched), 4) << "," << F(comb.auc, 4) << "," << F(comb_n.auc, 4)
              << "," << F(s.timing.total, 1) << "\n";
  if (o.per_primitive_csv) AppendPrimitiveRows(stem, k, ps, run->p2_csv, run->p3_csv);
  if (o.progress) {
    std::fprintf(stderr,
                 "perception report: %s layout %d/%d: %zu/%zu primitives, 3D median %.2f mm (non-horizontal "
                 "%.2f), AUC combined %.3f (non-horizontal %.3f)\n",
                 stem.c_str(), k + 1, o.layouts, s.left.size(), s.right.size(), x3.median, x3n.median, comb.auc,
                 comb_n.auc);
  }
}

// The layouts of one scene: capture, perceive, score, pool and record each pair; the benchmark on
// layout 0 if with_benchmark.
void CollectScene(const PerceptionReportOptions& o, const std::string& path, bool with_benchmark, PerceptionRun* run) {
  const std::string stem = fs::path(path).stem().string();
  SceneCapturer capturer(path, o.camera);
  // The randomisation of this report, applied to the scene's free objects.
  capturer.SetRandomisation(
      DefaultRandomisation(capturer.world(), o.randomise_xy, o.randomise_yaw, o.randomise_colour));
  StereoFrontEnd fe(capturer.calibration(), o.params);
  run->scene_order.push_back(stem);
  Pool& pool = run->per_scene[stem];
  for (int k = 0; k < o.layouts; ++k) {
    const uint64_t seed = LayoutSeed(o.seed, k);
    SceneCapture pair = capturer.Capture(seed, o.settle_time, true);
    StereoPerception s = fe.Process(pair.frame.left, pair.frame.right);
    const PairScore ps =
        ScorePair(s, pair.truth, capturer.calibration(), capturer.world().model(), capturer.world().data(), o.scoring);
    pool.Add(ps, s);
    run->all.Add(ps, s);
    RecordPair(o, stem, k, seed, s, ps, run);
    if (with_benchmark && k == 0) {
      VisionBenchmarkOptions bo;
      bo.runs = o.benchmark_runs;
      bo.params = o.params;
      bo.scoring = o.scoring;
      run->bench = std::make_unique<VisionBenchmarkResult>(RunVisionBenchmark(pair, capturer.calibration(), bo));
    }
  }
}

}  // namespace

void RunPerceptionPairs(const PerceptionReportOptions& o, const std::vector<std::string>& paths, PerceptionRun* run) {
  const auto wall0 = std::chrono::steady_clock::now();
  for (size_t si = 0; si < paths.size(); ++si) {
    CollectScene(o, paths[si], o.benchmark && si + 1 == paths.size(), run);
  }
  run->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

RocCurves ComputeCurves(const PerceptionReportOptions& o, const PerceptionRun& run) {
  RocCurves c;
  for (int k = 0; k < kPopulations; ++k) c.all[k] = run.all.Curves(o.external_thresholds, k);
  for (const std::string& s : run.scene_order) {
    for (int k = 0; k < kPopulations; ++k) c.per_scene[s][k] = run.per_scene.at(s).Curves({}, k);
  }
  return c;
}

}  // namespace perception_report
}  // namespace tb
