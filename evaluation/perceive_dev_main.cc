// tb_perceive_dev: a small command line over evaluation/ for trying it out (the real CLI is apps/testbed).
//   tb_perceive_dev perceive (--scene S [--seed N] [--settle T] | --left L --right R --calib C [--rectified])
//                            [--out FILE.json] [--save-inputs] [--no-overlays] [--all-hypotheses] [--threads N]
//   tb_perceive_dev report [--out DIR] [--layouts N] [--seed N] [--scene S]... [--no-bench] [--msaa N]
// Exit status 0 on success, 1 on bad input (message on stderr).
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "evaluation/perceive.h"
#include "evaluation/perception_report.h"

namespace {

int Usage() {
  std::fprintf(stderr,
               "usage: tb_perceive_dev perceive (--scene S [--seed N] [--settle T] | --left L --right R --calib C "
               "[--rectified]) [--out FILE.json] [--save-inputs] [--no-overlays] [--all-hypotheses] [--threads N]\n"
               "       tb_perceive_dev report [--out DIR] [--layouts N] [--seed N] [--scene S]... [--no-bench] "
               "[--msaa N] [--bench-runs N]\n");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage();
  const std::string cmd = argv[1];
  try {
    auto need = [&](int& i, const std::string& a) -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + ": needs a value");
      return argv[++i];
    };
    if (cmd == "perceive") {
      tb::PerceiveOptions o;
      for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--scene") o.scene = need(i, a);
        else if (a == "--seed") o.layout_seed = std::stoull(need(i, a));
        else if (a == "--settle") o.settle_time = std::stod(need(i, a));
        else if (a == "--left") o.left_image = need(i, a);
        else if (a == "--right") o.right_image = need(i, a);
        else if (a == "--calib") o.calibration_file = need(i, a);
        else if (a == "--rectified") o.already_rectified = true;
        else if (a == "--out") o.output = need(i, a);
        else if (a == "--save-inputs") o.save_inputs = true;
        else if (a == "--no-overlays") o.overlays = false;
        else if (a == "--all-hypotheses") o.all_hypotheses = true;
        else if (a == "--threads") o.threads = std::stoi(need(i, a));
        else if (a == "--msaa") o.camera.render.msaa_samples = std::stoi(need(i, a));
        else throw std::runtime_error("unknown option " + a);
      }
      return tb::RunPerceive(o);
    }
    if (cmd == "report") {
      tb::PerceptionReportOptions o;
      bool scenes_given = false;
      for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out") o.out_dir = need(i, a);
        else if (a == "--layouts") o.layouts = std::stoi(need(i, a));
        else if (a == "--seed") o.seed = std::stoull(need(i, a));
        else if (a == "--scene") {
          if (!scenes_given) o.scenes.clear();
          scenes_given = true;
          o.scenes.push_back(need(i, a));
        } else if (a == "--no-bench") o.benchmark = false;
        else if (a == "--bench-runs") o.benchmark_runs = std::stoi(need(i, a));
        else if (a == "--msaa") o.camera.render.msaa_samples = std::stoi(need(i, a));
        else throw std::runtime_error("unknown option " + a);
      }
      return tb::RunPerceptionReport(o);
    }
    return Usage();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tb_perceive_dev: %s\n", e.what());
    return 1;
  }
}
