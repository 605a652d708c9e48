#include "evaluation/birth_report.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign_run.h"
#include "evaluation/birth_run.h"
#include "reporting/output_files.h"

namespace tb {
namespace {

using json = nlohmann::json;

void StoreRows(const std::string& db, const std::string& scenario, const std::vector<BirthRun>& runs) {
  sqlite3* h = nullptr;
  if (sqlite3_open(db.c_str(), &h) != SQLITE_OK) {
    const std::string why = h ? sqlite3_errmsg(h) : "out of memory";
    sqlite3_close(h);
    throw std::runtime_error(db + ": cannot open the results database: " + why);
  }
  auto exec = [&](const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : "?";
      sqlite3_free(err);
      sqlite3_close(h);
      throw std::runtime_error(db + ": birth_runs: " + why);
    }
  };
  exec(
      "CREATE TABLE IF NOT EXISTS birth_runs (id INTEGER PRIMARY KEY, created_at TEXT DEFAULT CURRENT_TIMESTAMP, "
      "code_version TEXT, scenario TEXT, grasp TEXT, target TEXT, outcome TEXT, error TEXT, frames INTEGER, "
      "turned_deg REAL, model INTEGER, precision REAL, background_rejection REAL, coverage REAL, "
      "gripper_residue INTEGER, precision_no_pruning REAL, background_rejection_no_pruning REAL, "
      "coverage_no_pruning REAL, front_end_ms REAL, accumulate_ms REAL)");
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(
      h,
      "INSERT INTO birth_runs (code_version, scenario, grasp, target, outcome, error, frames, turned_deg, "
      "model, precision, background_rejection, coverage, gripper_residue, precision_no_pruning, "
      "background_rejection_no_pruning, coverage_no_pruning, front_end_ms, accumulate_ms) VALUES "
      "(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
      -1, &st, nullptr);
  exec("BEGIN");
  for (const BirthRun& r : runs) {
    sqlite3_reset(st);
    int i = 1;
    auto text = [&](const std::string& s) { sqlite3_bind_text(st, i++, s.c_str(), -1, SQLITE_TRANSIENT); };
    auto real = [&](double v) { sqlite3_bind_double(st, i++, v); };
    text(CodeVersion());
    text(scenario);
    text(r.grasp);
    text(r.target);
    text(r.outcome);
    text(r.error);
    sqlite3_bind_int(st, i++, r.frames);
    real(r.turned_deg);
    sqlite3_bind_int(st, i++, r.model);
    real(r.last.precision);
    real(r.last.background_rejection);
    real(r.last.coverage);
    sqlite3_bind_int(st, i++, r.last.gripper_in_model);
    real(r.last_base.precision);
    real(r.last_base.background_rejection);
    real(r.last_base.coverage);
    real(r.front_end_ms);
    real(r.accumulate_ms);
    if (sqlite3_step(st) != SQLITE_DONE) {
      const std::string why = sqlite3_errmsg(h);
      sqlite3_finalize(st);
      sqlite3_close(h);
      throw std::runtime_error(db + ": birth_runs: " + why);
    }
  }
  exec("COMMIT");
  sqlite3_finalize(st);
  sqlite3_close(h);
}

std::string Pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100 * v);
  return b;
}

// The merge refined by the two models' own primitives: its scores, or why the robot's estimate was kept.
std::string IcpCell(const json& m) {
  if (!m.contains("icp")) return "–";
  const json& icp = m["icp"];
  char al[64];
  std::snprintf(al, sizeof al, "%.1f mm, %.2f°", icp["alignment_error_mm"].get<double>(),
                icp["alignment_error_deg"].get<double>());
  if (!icp["refined"].get<bool>()) return "kept the estimate: " + icp["reason"].get<std::string>();
  return Pct(icp["precision"]) + " / " + Pct(icp["coverage"]) + " / " + Pct(icp["hole_coverage"]) + " / " + al;
}

std::string Markdown(const std::string& scenario, const BirthOptions& o, const std::vector<BirthRun>& runs) {
  std::ostringstream md;
  std::ostringstream depth_test;
  if (o.params.accumulator.confirm.disparity_px > 0)
    depth_test << o.params.accumulator.confirm.disparity_px << " px";
  else
    depth_test << "off";
  md << "## Birth of an object\n\n"
     << "Scenario `" << scenario << "`, layout " << o.layout << "; " << o.params.frames << " frames of "
     << o.params.step_deg << "° about (" << o.params.axis.transpose()
     << ") (world, through the TCP); confirmation r_2D " << o.params.accumulator.confirm.r2d_px << " px, t_Θ "
     << o.params.accumulator.confirm.t_theta_deg << "°, depth agreement " << depth_test.str() << "; eq. 12 with α "
     << o.params.accumulator.bayes.alpha << ", β " << o.params.accumulator.bayes.beta << ", γ "
     << o.params.accumulator.bayes.gamma << " over " << o.params.accumulator.bayes.window << " frames, cut "
     << o.params.accumulator.bayes.keep << ". Scores against ground truth within " << 1000 * o.surface_tolerance
     << " mm (docs/objectbirth.md). Camera calibration: " << o.calibration << ".\n\n"
     << "| grasp | object | outcome | turned | model | precision | background rejection | coverage | gripper residue "
        "| precision / rejection / coverage without pruning | accumulation / front end |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BirthRun& r : runs) {
    md << "| " << r.grasp << " | " << r.target << " | " << r.outcome;
    if (!r.ran) {
      md << " (" << (r.error.empty() ? "no birth phase" : r.error) << ") | | | | | | | | |\n";
      continue;
    }
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2f×", r.front_end_ms > 0 ? r.accumulate_ms / r.front_end_ms : 0.0);
    char turned[32];
    std::snprintf(turned, sizeof turned, "%.0f°", r.turned_deg);
    md << " | " << turned << " | " << r.model << " | " << Pct(r.last.precision) << " | "
       << Pct(r.last.background_rejection) << " | " << Pct(r.last.coverage) << " | " << r.last.gripper_in_model << " | "
       << Pct(r.last_base.precision) << " / " << Pct(r.last_base.background_rejection) << " / "
       << Pct(r.last_base.coverage) << " | " << ratio << " |\n";
  }
  if (o.calibration == "estimated" ||
      std::any_of(runs.begin(), runs.end(), [](const BirthRun& r) { return r.calibrated; })) {
    md << "\nHand-eye calibration by the robot (8 cube corners, fiducial on the flange), error against the truth:\n\n"
       << "| grasp | corners seen | position error [mm] | rotation error [°] | fit rms [mm] |\n|---|---|---|---|---|\n";
    for (const BirthRun& r : runs) {
      if (!r.calibrated) continue;
      char b[160];
      std::snprintf(b, sizeof b, "| %s | %d | %.2f | %.3f | %.2f |\n", r.grasp.c_str(), r.corners_seen, r.calib_mm,
                    r.calib_deg, r.calib_rms_mm);
      md << b;
    }
  }
  md << "\nThe round-contour limitation: the true visible edges split into occluding contours of round "
        "surfaces (they do not move rigidly with the object) and all others, coverage of each (with pruning; "
        "without in brackets):\n\n| grasp | round contours / all true edges | coverage, round | coverage, others |\n"
        "|---|---|---|---|\n";
  for (const BirthRun& r : runs) {
    if (!r.ran) continue;
    char b[256];
    std::snprintf(b, sizeof b, "| %s | %d / %d | %s (%s) | %s (%s) |\n", r.grasp.c_str(), r.last.round_edges,
                  r.last.truth_edges, Pct(r.last.coverage_round).c_str(), Pct(r.last_base.coverage_round).c_str(),
                  Pct(r.last.coverage_rigid).c_str(), Pct(r.last_base.coverage_rigid).c_str());
    md << b;
  }
  md << "\nCoverage in the segment reading (a true edge point within the tolerance of a model primitive's segment, "
        "its centre ± ρ/2 px along its 3D orientation) beside the point reading, and why the uncovered true edge "
        "points are not covered (docs/objectbirth.md \"Why coverage is low\"; fractions of all true edge points; "
        "oracle: every left 2D primitive on the object's edges backprojected at the true depth):\n\n"
        "| grasp | coverage, points | coverage, segments | oracle 2D (segments) | gripper hole | no 2D primitive "
        "| no stereo match | unreliable depth | wrong depth | not accumulated | born too late | forgotten |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BirthRun& r : runs) {
    if (!r.ran || !r.detail.contains("coverage_diagnosis")) continue;
    const json& d = r.detail["coverage_diagnosis"];
    const json& c = d["causes"];
    md << "| " << r.grasp << " | " << Pct(r.last.coverage) << " | " << Pct(r.last.coverage_segment) << " | "
       << Pct(d["oracle_2d"]) << " (" << Pct(d["oracle_2d_segment"]) << ") | " << Pct(c["gripper_hole"]) << " | "
       << Pct(c["no_2d_primitive"]) << " | " << Pct(c["no_stereo_match"]) << " | " << Pct(c["unreliable_depth"])
       << " | " << Pct(c["wrong_depth"]) << " | " << Pct(c["not_accumulated"]) << " | " << Pct(c["born_too_late"])
       << " | " << Pct(c["forgotten"]) << " |\n";
  }
  if (std::any_of(runs.begin(), runs.end(), [](const BirthRun& r) { return !r.merge.is_null(); })) {
    md << "\nTwo grasps of one object merged (--merge): the later grasp's model brought into the first grasp's TCP "
          "frame by the robot's TCP poses at the two closures; coverage on the union of both runs' true edges "
          "(docs/objectbirth.md \"Two grasps\"):\n\n"
          "| grasp | merged with | model (first + this) | precision | coverage first / this / merged | merged, "
          "truth-aligned | segments first / merged | first grasp's gripper hole: points, coverage first / merged "
          "| alignment error | refined by the models (ICP): precision / coverage / hole / alignment error |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const BirthRun& r : runs) {
      if (r.merge.is_null()) continue;
      const json& m = r.merge;
      char al[64];
      std::snprintf(al, sizeof al, "%.1f mm, %.2f°", m["alignment_error_mm"].get<double>(),
                    m["alignment_error_deg"].get<double>());
      md << "| " << r.grasp << " | " << m["with"].get<std::string>() << " | " << m["model"].get<int>() << " ("
         << m["model_first"].get<int>() << " + " << m["model_this"].get<int>() << ") | " << Pct(m["precision"]) << " | "
         << Pct(m["coverage_first"]) << " / " << Pct(m["coverage_this"]) << " / " << Pct(m["coverage"]) << " | "
         << Pct(m["coverage_truth_aligned"]) << " | " << Pct(m["coverage_segment_first"]) << " / "
         << Pct(m["coverage_segment"]) << " | " << m["hole_points"].get<int>() << ", " << Pct(m["hole_coverage_first"])
         << " / " << Pct(m["hole_coverage"]) << " | " << al << " | " << IcpCell(m) << " |\n";
    }
  }
  if (std::any_of(runs.begin(), runs.end(), [](const BirthRun& r) { return r.detail.contains("variants"); })) {
    md << "\nParameter study on the same frames (--variant; each an accumulator fed every frame beside the "
          "default one):\n\n| grasp | variant | model | precision | background rejection | coverage, points | "
          "coverage, segments | gripper residue |\n|---|---|---|---|---|---|---|---|\n";
    for (const BirthRun& r : runs) {
      if (!r.detail.contains("variants")) continue;
      md << "| " << r.grasp << " | (default) | " << r.model << " | " << Pct(r.last.precision) << " | "
         << Pct(r.last.background_rejection) << " | " << Pct(r.last.coverage) << " | " << Pct(r.last.coverage_segment)
         << " | " << r.last.gripper_in_model << " |\n";
      for (const json& v : r.detail["variants"]) {
        const json& s = v["score"];
        md << "| " << r.grasp << " | `" << v["spec"].get<std::string>() << "` | " << s["model"].get<int>() << " | "
           << Pct(s["precision"]) << " | " << Pct(s["background_rejection"]) << " | " << Pct(s["coverage"]) << " | "
           << Pct(s["coverage_segment"]) << " | " << s["gripper_residue"].get<int>() << " |\n";
      }
    }
  }
  md << "\nPer frame count (with pruning; without in brackets):\n\n"
     << "| grasp | frame | model | precision | background rejection | coverage |\n|---|---|---|---|---|---|\n";
  for (const BirthRun& r : runs) {
    if (!r.ran) continue;
    const json& f = r.detail["scores"];
    const json& b = r.detail["scores_no_pruning"];
    for (size_t k = 0; k < f.size(); ++k) {
      const int fr = f[k]["frame"].get<int>();
      if (!(fr == 0 || fr % 8 == 7 || k + 1 == f.size())) continue;
      md << "| " << r.grasp << " | " << fr << " | " << f[k]["model"].get<int>() << " (" << b[k]["model"].get<int>()
         << ") | " << Pct(f[k]["precision"]) << " (" << Pct(b[k]["precision"]) << ") | "
         << Pct(f[k]["background_rejection"]) << " (" << Pct(b[k]["background_rejection"]) << ") | "
         << Pct(f[k]["coverage"]) << " (" << Pct(b[k]["coverage"]) << ") |\n";
    }
  }
  return md.str();
}

}  // namespace

int RunBirth(const BirthOptions& o) {
  const Scenario scenario = ValidateBirthOptions(o);
  reporting::OutputFiles out;
  const std::vector<BirthRun> runs = RunBirthGrasps(o, scenario, &out);
  json all = json::array();
  for (const BirthRun& r : runs)
    all.push_back(r.ran ? r.detail
                        : json{{"grasp", r.grasp}, {"target", r.target}, {"outcome", r.outcome}, {"error", r.error}});
  out.Add((std::filesystem::path(o.out_dir) / "birth.json").string(), all.dump(1) + "\n");
  out.Add((std::filesystem::path(o.out_dir) / "birth.md").string(), Markdown(scenario.name, o, runs));
  out.Commit();
  if (!o.db.empty()) StoreRows(o.db, scenario.name, runs);
  std::fprintf(stderr, "birth: %zu run(s) -> %s/birth.md\n", runs.size(), o.out_dir.c_str());
  return 0;
}

}  // namespace tb
