// bench_surfaces: per 640x480 stereo pair, the time of monos + voting (ExtractMonos + PredictSurfaces)
// beside the stereo front end's (StereoFrontEnd::Process) on the same rendered pair, one thread
// (cv::setNumThreads(1)), per-thread CPU time, median over the runs. Not a test: it prints numbers.
// Usage: bench_surfaces [runs=7] [scene ...]   (default scenes: white_box_mat verify_box_cup_bottle)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "algorithms/perception/stereo_front_end.h"
#include "algorithms/surfaces/front_end_adapter.h"
#include "algorithms/surfaces/monos.h"
#include "algorithms/surfaces/voting.h"
#include "evaluation/scene_capture.h"
#include "reporting/benchmark_stats.h"

namespace {}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  std::vector<std::string> scenes;
  for (int i = 2; i < argc; ++i) scenes.push_back(argv[i]);
  if (scenes.empty()) scenes = {"white_box_mat", "verify_box_cup_bottle"};
  cv::setNumThreads(1);
  std::printf(
      "| scene | edges (left) | monos | predicted | surfaces | front end, ms | monos, ms | voting+areas+fit, ms | "
      "monos+voting, ms | ratio to front end |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& scene : scenes) {
    tb::SceneCapturer cap(tb::ResolveScenePath(scene));
    const tb::SceneCapture c = cap.Capture(std::nullopt, 0.3, false);
    tb::StereoFrontEnd fe(cap.calibration(), tb::StereoFrontEndParams{});
    const Eigen::Matrix<double, 3, 4> P = tb::surfaces::LeftCameraProjection(cap.calibration());
    std::vector<double> t_fe, t_monos, t_vote;
    size_t n_edges = 0, n_monos = 0, n_pred = 0, n_surf = 0;
    for (int r = 0; r < runs; ++r) {
      double t0 = tb::reporting::ThreadCpuMs();
      const tb::StereoPerception per = fe.Process(c.frame.left, c.frame.right);
      double t1 = tb::reporting::ThreadCpuMs();
      const tb::surfaces::MonoGrid grid = tb::surfaces::ExtractMonos(c.frame.left, tb::surfaces::EdgePositions(per));
      double t2 = tb::reporting::ThreadCpuMs();
      const tb::surfaces::SurfacePrediction sp =
          tb::surfaces::PredictSurfaces(grid, tb::surfaces::EdgesFromPerception(per), P);
      double t3 = tb::reporting::ThreadCpuMs();
      t_fe.push_back(t1 - t0);
      t_monos.push_back(t2 - t1);
      t_vote.push_back(t3 - t2);
      if (r == 0 && std::getenv("BENCH_STAGES"))
        std::fprintf(stderr, "stages: votes %.1f areas %.1f fit %.1f ms\n", sp.timing.votes_ms, sp.timing.areas_ms,
                     sp.timing.fit_ms);
      n_edges = per.left.size();
      n_monos = grid.monos.size();
      n_pred = 0;
      for (const auto& m : sp.monos) n_pred += m.predicted ? 1 : 0;
      n_surf = sp.surfaces.size();
    }
    const double fe_ms = tb::reporting::Median(t_fe), mo = tb::reporting::Median(t_monos),
                 vo = tb::reporting::Median(t_vote);
    std::printf("| %s | %zu | %zu | %zu | %zu | %.1f | %.1f | %.1f | %.1f | %.2f |\n", scene.c_str(), n_edges, n_monos,
                n_pred, n_surf, fe_ms, mo, vo, mo + vo, (mo + vo) / fe_ms);
  }
  return 0;
}
