// `testbed verify`: surfaces from vision verified by touch, on one scene as modelled (the paper's white-box
// experiment) or over randomised layouts of several scenes (the campaign), with the report tables
// (docs/haptics_surfaces.md):
//   <out>/verify.md     per-run rows, per-scene and held-out summaries, the paper's white-box result
//                       beside ours when the scene is white_box_mat
//   <out>/verify.json   every run: surfaces, verdicts, probes (outcome, reason, times), scores
//   <out>/<scene>_<seed>_surfaces.png   overlay (DrawSurfaceOverlay)
//   --db                one verify_runs row per run, with its verify_surfaces and verify_probes rows, in the
//                       results store (campaign/results_store.h), each run in its own transaction, after the
//                       files are written
// Written all-or-nothing (reporting/output_files.h). Bad input (an unknown scene, bad options): a
// std::runtime_error naming it, before anything runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "evaluation/surface_verification_run.h"

namespace tb {

struct VerifyOptions {
  std::vector<std::string> scenes{"white_box_mat"};
  std::vector<std::string> held_out;  // scenes reported as separate held-out rows (never tuned on)
  int layouts = 0;                    // 0: each scene as modelled; N: N randomised layouts per scene
  uint64_t seed = 1;                  // first layout seed (seed, seed + 1, ...)
  std::string fingertips = "microjoystick";
  std::string out_dir = "results/verify";
  bool overlays = true;
  std::string db;         // SQLite results store for the rows ("" = none; `testbed verify` defaults to results.sqlite)
  SurfaceRunOptions run;  // scene / layout_seed / fingertips are set per run
};

int RunVerify(const VerifyOptions& options);

}  // namespace tb
