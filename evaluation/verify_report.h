// Stage 3 of the verify stack (verify_spec.h → verify_run.h → verify_report.h), and the command itself:
// RunVerify() = ValidateVerifyOptions → RunVerifyRows → report files → results-store rows; returns the exit code.
// `testbed verify`: surfaces from vision verified by touch, on one scene as modelled (the paper's white-box
// experiment) or over randomised layouts of several scenes (the campaign), with the report tables
// (docs/haptics_surfaces.md):
//   <out>/verify.md     per-run rows, per-scene and held-out summaries, the paper's white-box result
//                       beside ours when the scene is white_box_mat
//   <out>/verify.json   every run: surfaces, verdicts, probes (outcome, reason, times), scores
//   <out>/<scene>_<seed>_surfaces.png   overlay (DrawSurfaceOverlay)
//   --db                one verify_runs row per run, with its verify_surfaces and verify_probes rows, in the
//                       results store (campaign/results_store.h), each run in its own transaction, after the
//                       files are written; verify_runs.probe_params holds VerifyRuleJson(options.run)
// Written all-or-nothing (reporting/output_files.h). Bad input (an unknown scene, bad options): a
// std::runtime_error naming it, before anything runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "evaluation/verify_run.h"
#include "evaluation/verify_spec.h"

namespace tb {

int RunVerify(const VerifyOptions& options);

// The rule a run with these options is verified by, as `testbed verify` stores it (verify_runs.probe_params)
// and prints it (verify.md header, verify.json "probe_params"): a compact JSON object, keys sorted, of every
// field of EffectiveProbeParams(options) under its own name (X_ET as {"translation": [x, y, z], "rotation":
// [3 rows]}, tool as a list of {"name", "centre", "half", "sensor"}) and the run options that change the
// outcome and have no column of their own: probe, max_surfaces, plan_probes, plan_with_monos,
// zero_calibration, calibration_point, settle_time. (scene, seed and fingertips have their own columns; the
// perception parameters are fixed by the build, code_version.)
std::string VerifyRuleJson(const SurfaceRunOptions& options);

}  // namespace tb
