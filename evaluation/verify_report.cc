#include "evaluation/verify_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "campaign/campaign_run.h"
#include "campaign/results_store.h"
#include "evaluation/png_output.h"
#include "evaluation/scene_capture.h"
#include "reporting/format.h"

namespace tb {
namespace {

std::string F(double v, int digits = 2) { return reporting::Fixed(v, digits); }

// Aggregates over runs (sums of counts; pooled normal errors).
struct Pool {
  int runs = 0, predicted = 0, predicted_true = 0, after_predicted = 0, after_true = 0;
  int vision_true = 0, vision_true_kept = 0;  // true surfaces vision found, and those still accepted
  int probes = 0, contacts = 0, no_contacts = 0, unreachable = 0, faults = 0;
  int surfaces_probed = 0, planned_out = 0, tilted = 0;
  double probe_sim_s = 0;
  double probe_wall_ms = 0;
  std::vector<double> visual_deg, tactile_deg, depth_err;
  // Per probed surface with a contact: visual (mean over its monos), tactile (the surface's tactile normal),
  // and the contact-plane normal where there is one.
  std::vector<double> surf_visual_deg, surf_tactile_deg, surf_plane_deg;
  int surf_plane = 0, surf_pvector = 0;
  double front_end_ms = 0, surfaces_ms = 0;
  void Add(const SurfaceRun& r) {
    ++runs;
    predicted += r.before.predicted;
    predicted_true += r.before.predicted_true;
    after_predicted += r.after.predicted;
    after_true += r.after.predicted_true;
    for (const SurfaceScore& s : r.before.surfaces) {
      if (!s.is_true) continue;
      // Only surfaces that were probed can be kept or lost by touch; count every true one found.
      ++vision_true;
      if (r.accepted[static_cast<size_t>(s.id)]) ++vision_true_kept;
    }
    for (const auto& p : r.verification.probes) {
      ++probes;
      probe_sim_s += p.duration_s;
      switch (p.outcome) {
        case surfaces::ProbeOutcome::kContact:
          ++contacts;
          break;
        case surfaces::ProbeOutcome::kNoContact:
          ++no_contacts;
          break;
        case surfaces::ProbeOutcome::kUnreachable:
          ++unreachable;
          break;
        case surfaces::ProbeOutcome::kFault:
          ++faults;
          break;
      }
    }
    for (const auto& v : r.verification.surfaces) {
      surfaces_probed += v.probes.empty() ? 0 : 1;
      planned_out += v.planned_out;
    }
    for (const auto& p : r.verification.probes) tilted += p.approach.tilt_deg > 0;
    probe_wall_ms += r.probe_wall_ms;
    for (const auto& n : r.normals) {
      visual_deg.push_back(n.visual_deg);
      tactile_deg.push_back(n.tactile_deg);
    }
    for (const SurfaceNormalScore& sn : r.surface_normals) {
      surf_visual_deg.push_back(sn.visual_deg);
      surf_tactile_deg.push_back(sn.tactile_deg);
      if (sn.source == surfaces::TactileNormalSource::kContactPlane) {
        ++surf_plane;
        surf_plane_deg.push_back(sn.contact_plane_deg);
      } else {
        ++surf_pvector;
      }
    }
    for (const SurfaceScore& s : r.after.surfaces) depth_err.push_back(s.median_depth_error);
    front_end_ms += r.front_end_ms;
    surfaces_ms += r.surfaces_ms;
  }
};

double Ratio(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; }
nlohmann::json JsonXyz(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
// What a no-contact after a confirming contact does under `p` (docs/haptics_surfaces.md, "Verdict per surface").
std::string LaterNoContactRule(const surfaces::ProbeParams& p) {
  const std::string head = "after a confirming contact a no-contact ";
  if (p.first_no_contact_rejects) return head + "rejects (the paper's rule)";
  if (p.min_friction > 0)
    return head + "rejects where no earlier probe of the surface can have slid it (friction >= " + F(p.min_friction) +
           "), else is one vote against";
  return head + "is one vote against";
}

// VerifyRuleJson's object for the report: the same JSON, one key per line.
std::string RuleBlock(const std::string& rule) {
  const nlohmann::json j = nlohmann::json::parse(rule);
  std::string out = "{";
  for (const auto& [key, value] : j.items())
    out += std::string(out.size() > 1 ? "," : "") + "\n " + nlohmann::json(key).dump() + ": " + value.dump();
  return out + "\n}";
}

// A ratio for the tables: "–" when nothing was counted (0/0 is no result, not 0).
std::string R(int a, int b) { return b > 0 ? F(static_cast<double>(a) / b) : std::string("–"); }

std::string PoolRow(const std::string& label, const Pool& p) {
  std::ostringstream o;
  o << "| " << label << " | " << p.runs << " | " << p.predicted << " | " << R(p.predicted_true, p.predicted) << " ("
    << p.predicted_true << ") | " << R(p.after_true, p.after_predicted) << " (" << p.after_true << "/"
    << p.after_predicted << ") | " << p.vision_true << " | " << R(p.vision_true_kept, p.vision_true) << " | "
    << p.probes << " (" << p.contacts << "/" << p.no_contacts << "/" << p.unreachable << "; " << p.tilted
    << " tilted) | " << p.planned_out << " | " << F(Ratio(p.probes, p.surfaces_probed), 1) << " | "
    << F(Quantile(p.visual_deg, 0.5), 1) << " | " << F(Quantile(p.tactile_deg, 0.5), 1) << " | "
    << (p.surf_tactile_deg.empty()
            ? "–"
            : F(Quantile(p.surf_visual_deg, 0.5), 1) + " / " + F(Quantile(p.surf_tactile_deg, 0.5), 1) + " (" +
                  std::to_string(p.surf_plane) + " plane, " + std::to_string(p.surf_pvector) + " P)")
    << " | "
    << (p.surf_plane_deg.empty()
            ? "–"
            : F(Quantile(p.surf_plane_deg, 0.5), 1) + " (" + std::to_string(p.surf_plane_deg.size()) + ")")
    << " | " << F(p.probes ? p.probe_sim_s / p.probes : 0, 1) << " | "
    << F(p.probes ? p.probe_wall_ms / p.probes : 0, 0) << " |\n";
  return o.str();
}

const char* kPoolHeader =
    "| set | runs | predicted surfaces | precision before touch | precision after touch | true surfaces found by "
    "vision | kept after touch | probes (contact/none/unreachable; tilted) | monos planned out | probes per probed "
    "surface | visual normal "
    "error at the probed monos, median ° | P-vector normal error there, median ° | surface normal error, visual / "
    "tactile, median ° (surfaces: tactile from the contact plane, from the P vector) | contact-plane normal error, "
    "median ° (surfaces) | device time per probe, s | wall time per probe, ms "
    "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

nlohmann::json RunJson(const VerifyRow& row) {
  const SurfaceRun& r = row.run;
  nlohmann::json j;
  j["scene"] = row.scene;
  j["seed"] = row.seed ? nlohmann::json(*row.seed) : nlohmann::json(nullptr);
  j["held_out"] = row.held_out;
  j["monos"] = r.prediction.monos.size();
  int predicted = 0;
  for (const auto& m : r.prediction.monos) predicted += m.predicted ? 1 : 0;
  j["monos_predicted"] = predicted;
  j["front_end_ms"] = r.front_end_ms;
  j["p0"] = {r.p0.x(), r.p0.y()};
  j["p0_calibrated"] = r.p0_calibrated;
  j["surfaces_ms"] = r.surfaces_ms;
  nlohmann::json ss = nlohmann::json::array();
  for (const SurfaceScore& s : r.before.surfaces) {
    std::string verdict = "not probed", source;
    std::vector<double> tn;
    int planned_out = 0;
    for (const auto& v : r.verification.surfaces)
      if (v.surface == s.id) {
        planned_out = v.planned_out;
        verdict = surfaces::ToString(v.verdict);
        source = surfaces::ToString(v.tactile_normal_source);
        if (v.tactile_normal_source != surfaces::TactileNormalSource::kNone)
          tn = {v.tactile_normal.x(), v.tactile_normal.y(), v.tactile_normal.z()};
      }
    ss.push_back({{"id", s.id},
                  {"tactile_normal_source", source},
                  {"planned_out", planned_out},
                  {"tactile_normal", tn},
                  {"monos", s.monos},
                  {"precision", s.precision},
                  {"true", s.is_true},
                  {"matches", r.SurfaceName(s.id)},
                  {"median_depth_error_m", s.median_depth_error},
                  {"median_normal_error_deg", s.median_normal_error_deg},
                  {"verdict", verdict},
                  {"planar", r.prediction.surfaces[static_cast<size_t>(s.id)].quadric.planar}});
  }
  j["surfaces"] = ss;
  nlohmann::json ps = nlohmann::json::array();
  for (const auto& p : r.verification.probes) {
    nlohmann::json e = {{"surface", p.surface},
                        {"mono", p.mono},
                        {"outcome", surfaces::ToString(p.outcome)},
                        {"reason", p.reason},
                        {"travelled_m", p.travelled},
                        {"approach_peak_wrist_n", p.approach_peak_wrist_n},
                        {"approach",
                         {{"direction", JsonXyz(p.approach.direction)},
                          {"roll_rad", p.approach.roll},
                          {"tilt_deg", p.approach.tilt_deg}}},
                        {"stop_force_n", p.stop_force_n},
                        {"duration_s", p.duration_s},
                        {"offset_m", p.offset},
                        {"agrees", p.agrees},
                        {"p_raw", {p.p_raw.x(), p.p_raw.y()}},
                        {"mono_M", JsonXyz(p.visual.M)},
                        {"mono_n", JsonXyz(p.visual.n)},
                        {"start", JsonXyz(p.start)},
                        {"end", JsonXyz(p.end)}};
    if (p.mono >= 0 && static_cast<size_t>(p.mono) < r.truths.size() && r.truths[static_cast<size_t>(p.mono)].valid) {
      // The ray-cast truth under the mono's pixel: what the probe should have met.
      const MonoTruth& t = r.truths[static_cast<size_t>(p.mono)];
      const Eigen::Vector3d X = r.calibration.X_WC1 * t.X;
      auto it = r.class_names.find(t.surface_class);
      e["truth"] = {{"class", it == r.class_names.end() ? std::to_string(t.surface_class) : it->second},
                    {"X", JsonXyz(X)}};
    }
    if (p.ms.tactile) {
      e["contact"] = JsonXyz(p.ms.tactile->X);
      e["tactile_normal"] = JsonXyz(p.ms.tactile->n);
      e["dead_zone"] = p.ms.tactile->normal_from_dead_zone;
    }
    ps.push_back(e);
  }
  j["probes"] = ps;
  auto score = [](const SurfaceScoring& s) {
    return nlohmann::json{{"predicted", s.predicted},
                          {"predicted_true", s.predicted_true},
                          {"precision", s.precision},
                          {"true_classes", s.true_classes},
                          {"recalled", s.recalled},
                          {"recall", s.recall},
                          {"depth_median_m", s.depth_median},
                          {"depth_p90_m", s.depth_p90},
                          {"normal_median_deg", s.normal_median_deg},
                          {"normal_p90_deg", s.normal_p90_deg}};
  };
  j["before_touch"] = score(r.before);
  j["after_touch"] = score(r.after);
  return j;
}

// The results-store rows of one run (campaign/verify_rows.h); `rule`: VerifyRuleJson of the run's options.
void StoreRun(ResultsStore& store, const VerifyRow& row, const VerifyOptions& options, const std::string& batch,
              const std::string& rule) {
  const SurfaceRun& r = row.run;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  VerifyRunRow run;
  run.batch = batch;
  run.code_version = CodeVersion();
  run.scene = row.scene;
  run.scene_path = r.scene_path;
  run.seed = row.seed;
  run.held_out = row.held_out;
  run.fingertips = options.fingertips;
  run.agree_tolerance = options.run.probe_params.agree_tolerance;
  run.probe_params = rule;
  run.predicted = r.before.predicted;
  run.predicted_true = r.before.predicted_true;
  run.accepted = r.after.predicted;
  run.accepted_true = r.after.predicted_true;
  run.precision_before = r.before.predicted > 0 ? r.before.precision : nan;
  run.precision_after = r.after.predicted > 0 ? r.after.precision : nan;
  run.front_end_ms = r.front_end_ms;
  run.surfaces_ms = r.surfaces_ms;
  run.probe_wall_ms = r.probe_wall_ms;
  run.p0_calibrated = r.p0_calibrated;
  run.p0x = r.p0.x();
  run.p0y = r.p0.y();
  std::vector<VerifyProbeRow> probes;
  for (size_t i = 0; i < r.verification.probes.size(); ++i) {
    const surfaces::ProbeRecord& p = r.verification.probes[i];
    ++run.probes;
    run.contacts += p.outcome == surfaces::ProbeOutcome::kContact;
    run.no_contacts += p.outcome == surfaces::ProbeOutcome::kNoContact;
    run.unreachable += p.outcome == surfaces::ProbeOutcome::kUnreachable;
    run.faults += p.outcome == surfaces::ProbeOutcome::kFault;
    run.probe_device_s += p.duration_s;
    VerifyProbeRow q;
    q.probe_index = static_cast<int>(i);
    q.surface = p.surface;
    q.mono = p.mono;
    q.outcome = surfaces::ToString(p.outcome);
    q.reason = p.reason;
    q.mx = p.visual.M.x();
    q.my = p.visual.M.y();
    q.mz = p.visual.M.z();
    q.nx = p.visual.n.x();
    q.ny = p.visual.n.y();
    q.nz = p.visual.n.z();
    const Eigen::Vector3d a = p.approach.direction;
    q.tilt_deg = p.approach.tilt_deg;
    q.roll_rad = p.approach.roll;
    q.ax = a.x();
    q.ay = a.y();
    q.az = a.z();
    q.travelled = p.travelled;
    q.offset = p.offset;
    q.agrees = p.agrees;
    q.stop_force_n = p.stop_force_n;
    q.cx = q.cy = q.cz = q.tnx = q.tny = q.tnz = nan;
    q.visual_normal_deg = q.tactile_normal_deg = nan;
    if (p.outcome == surfaces::ProbeOutcome::kContact && p.ms.tactile) {
      q.cx = p.ms.tactile->X.x();
      q.cy = p.ms.tactile->X.y();
      q.cz = p.ms.tactile->X.z();
      q.tnx = p.ms.tactile->n.x();
      q.tny = p.ms.tactile->n.y();
      q.tnz = p.ms.tactile->n.z();
      q.dead_zone = p.ms.tactile->normal_from_dead_zone;
    }
    for (const ProbeNormalScore& ns : r.normals)
      if (ns.probe == static_cast<int>(i)) {
        q.visual_normal_deg = ns.visual_deg;
        q.tactile_normal_deg = ns.tactile_deg;
      }
    q.duration_s = p.duration_s;
    probes.push_back(q);
  }
  std::vector<VerifySurfaceRow> surfs;
  for (const SurfaceScore& sc : r.before.surfaces) {
    VerifySurfaceRow s;
    s.surface = sc.id;
    s.monos = sc.monos;
    s.is_true = sc.is_true;
    s.matches = r.SurfaceName(sc.id);
    s.precision = sc.precision;
    s.verdict = "not probed";
    s.accepted = r.accepted[static_cast<size_t>(sc.id)] != 0;
    s.visual_normal_deg = std::isfinite(sc.median_normal_error_deg) ? sc.median_normal_error_deg : nan;
    s.tnx = s.tny = s.tnz = s.tactile_normal_deg = s.contact_plane_normal_deg = s.p_vector_normal_deg = nan;
    for (const auto& v : r.verification.surfaces) {
      if (v.surface != sc.id) continue;
      s.verdict = surfaces::ToString(v.verdict);
      for (int i : v.probes) {
        const surfaces::ProbeOutcome o = r.verification.probes[static_cast<size_t>(i)].outcome;
        ++s.probes;
        s.contacts += o == surfaces::ProbeOutcome::kContact;
        s.no_contacts += o == surfaces::ProbeOutcome::kNoContact;
        s.unreachable += o == surfaces::ProbeOutcome::kUnreachable;
      }
      s.planned_out = v.planned_out;
      s.tactile_normal_source = surfaces::ToString(v.tactile_normal_source);
      if (v.tactile_normal_source != surfaces::TactileNormalSource::kNone) {
        s.tnx = v.tactile_normal.x();
        s.tny = v.tactile_normal.y();
        s.tnz = v.tactile_normal.z();
      }
    }
    for (const SurfaceNormalScore& sn : r.surface_normals)
      if (sn.surface == sc.id) {
        s.visual_normal_deg = sn.visual_deg;
        s.tactile_normal_deg = sn.tactile_deg;
        s.contact_plane_normal_deg = sn.contact_plane_deg;
        s.p_vector_normal_deg = sn.p_vector_deg;
      }
    surfs.push_back(s);
  }
  store.InsertVerifyRun(run, surfs, probes);
}

// A predicted surface's probes, contacts and verdict ("not probed" when it was never verified).
struct ProbeTally {
  int probes = 0, contacts = 0;
  std::string verdict = "not probed";
};

ProbeTally TallyProbes(const SurfaceRun& r, int surface) {
  ProbeTally t;
  for (const auto& v : r.verification.surfaces) {
    if (v.surface != surface) continue;
    t.verdict = surfaces::ToString(v.verdict);
    for (int i : v.probes) {
      ++t.probes;
      t.contacts += r.verification.probes[static_cast<size_t>(i)].outcome == surfaces::ProbeOutcome::kContact;
    }
  }
  return t;
}

std::string WhiteBoxSection(const SurfaceRun& r) {
  std::ostringstream o;
  o << "## The white-box experiment beside the paper\n\n"
    << "Scene `white_box_mat`: a closed white box on a black mat, MicroJoystick probe, as modelled (no "
       "randomisation). Each predicted surface with what it matches on the ray-cast truth (\"false\": fewer "
       "than half its monos within "
    << F(1000 * 0.01, 0) << " mm of a real surface).\n\n"
    << "| surface | monos | matches | precision | probes | contacts | verdict |\n|---|---|---|---|---|---|---|\n";
  for (const SurfaceScore& s : r.before.surfaces) {
    const ProbeTally t = TallyProbes(r, s.id);
    const int probes = t.probes, contacts = t.contacts;
    const std::string& verdict = t.verdict;
    o << "| S" << s.id << " | " << s.monos << " | " << r.SurfaceName(s.id) << " | " << F(s.precision) << " | " << probes
      << " | " << contacts << " | " << verdict << " |\n";
  }
  o << "\n| | paper | ours |\n|---|---|---|\n"
    << "| surfaces predicted | 3 (top, side, one false between the box edge and the edge of the black surface) | "
    << r.before.predicted << " (" << r.before.predicted_true << " true) |\n";
  // Top and false surfaces in our run.
  std::string top = "none", fals = "none";
  for (const SurfaceScore& s : r.before.surfaces) {
    const ProbeTally t = TallyProbes(r, s.id);
    const int probes = t.probes, contacts = t.contacts;
    const std::string& verdict = t.verdict;
    const std::string text = "S" + std::to_string(s.id) + ": " + std::to_string(probes) + " probes, " +
                             std::to_string(contacts) + " contacts, " + verdict;
    const std::string name = r.SurfaceName(s.id);
    if (name == "white_box_shell/+z" && top == "none") top = text;
    if (name == "false") fals = (fals == "none" ? "" : fals + "; ") + text;
  }
  o << "| box top | probed 3 times, 3 contacts, validated | " << top << " |\n"
    << "| false surface | passed through without contact, rejected | " << fals << " |\n\n";
  return o.str();
}

}  // namespace

std::string VerifyRuleJson(const SurfaceRunOptions& options) {
  const surfaces::ProbeParams p = EffectiveProbeParams(options);
  nlohmann::json rotation = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rotation.push_back(JsonXyz(p.X_ET.linear().row(i).transpose()));
  nlohmann::json tool = nlohmann::json::array();
  for (const surfaces::ToolBox& b : p.tool)
    tool.push_back({{"name", b.name}, {"centre", JsonXyz(b.centre)}, {"half", JsonXyz(b.half)}, {"sensor", b.sensor}});
  // nlohmann::json keeps object keys sorted: the text is the same for the same rule.
  const nlohmann::json j = {// surfaces::ProbeParams, every field.
                            {"start_offset", p.start_offset},
                            {"overshoot", p.overshoot},
                            {"approach_speed", p.approach_speed},
                            {"transfer_speed", p.transfer_speed},
                            {"clearance", p.clearance},
                            {"touch_threshold_n", p.touch_threshold_n},
                            {"max_wrist_force_n", p.max_wrist_force_n},
                            {"max_transfer_force_n", p.max_transfer_force_n},
                            {"safe_height", p.safe_height},
                            {"hold_s", p.hold_s},
                            {"tip", p.tip},
                            {"X_ET", {{"translation", JsonXyz(p.X_ET.translation())}, {"rotation", rotation}}},
                            {"probes_per_surface", p.probes_per_surface},
                            {"max_candidates", p.max_candidates},
                            {"min_probe_spacing", p.min_probe_spacing},
                            {"agree_tolerance", p.agree_tolerance},
                            {"first_no_contact_rejects", p.first_no_contact_rejects},
                            {"min_friction", p.min_friction},
                            {"tool", tool},
                            {"plan_margin", p.plan_margin},
                            {"plan_min_points", p.plan_min_points},
                            {"max_tilt_deg", p.max_tilt_deg},
                            // The run options that change the outcome (SurfaceRunOptions).
                            {"probe", options.probe},
                            {"max_surfaces", options.max_surfaces},
                            {"plan_probes", options.plan_probes},
                            {"plan_with_monos", options.plan_with_monos},
                            {"zero_calibration", options.zero_calibration},
                            {"calibration_point", JsonXyz(options.calibration_point)},
                            {"settle_time", options.settle_time}};
  return j.dump();
}

int RunVerify(const VerifyOptions& options) {
  const std::vector<std::string> all = ValidateVerifyOptions(options);

  const std::string batch = NowIso8601Utc();
  const std::string rule = VerifyRuleJson(options.run);  // the same for every run (RunVerifyRows)
  const std::vector<VerifyRow> rows = RunVerifyRows(options, all);

  reporting::OutputFiles out;
  std::ostringstream md;
  md << "# Surfaces from vision, verified by touch\n\n"
     << "Generated by `testbed verify` (docs/haptics_surfaces.md explains every column). Fingertip: "
     << options.fingertips << "; layouts per scene: " << options.layouts << " (0 = as modelled), first seed "
     << options.seed << "; a contact confirms its mono within " << F(1000 * options.run.probe_params.agree_tolerance, 0)
     << " mm (0 = any contact, the paper's rule); " << LaterNoContactRule(options.run.probe_params)
     << "; probe planning " << (options.run.plan_probes ? "on" : "off (--no-plan)")
     << ".\n\nEvery rule parameter (ProbeParams and the run options; verify.json and the results store's "
        "verify_runs.probe_params hold the same):\n\n```json\n"
     << RuleBlock(rule) << "\n```\n\n";
  for (const VerifyRow& r : rows)
    if (r.scene == "white_box_mat" && !r.seed) md << WhiteBoxSection(r.run);
  md << "## Summary\n\n" << kPoolHeader;
  Pool tuned, held;
  std::map<std::string, Pool> per_scene;
  for (const VerifyRow& r : rows) {
    (r.held_out ? held : tuned).Add(r.run);
    per_scene[r.scene + (r.held_out ? " (held out)" : "")].Add(r.run);
  }
  for (const auto& [name, p] : per_scene) md << PoolRow(name, p);
  md << PoolRow("**all tuned scenes**", tuned);
  if (held.runs > 0) md << PoolRow("**held out**", held);
  md << "\nPrecision: true predicted surfaces / predicted surfaces (after touch: / validated ones). Kept: true "
        "surfaces found by vision that touch validated. Normal errors against the ray-cast truth at the probed "
        "mono (per probe with a contact), then per probed surface with a contact: the visual normal error (mean "
        "over its monos) beside the error of the surface's tactile normal, which is the normal of the plane "
        "through its contact points where it has >= 3 non-collinear ones, else the mean P-vector normal of its "
        "contacts.\n\n";
  md << "## Runs\n\n| scene | seed | monos | predicted | true | accepted | accepted true | depth error median / "
        "p90, mm | normal error median, ° | monos+voting, ms | front end, ms "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  nlohmann::json doc = {{"schema", "tb.verify/1"},
                        {"fingertips", options.fingertips},
                        {"probe_params", nlohmann::json::parse(rule)},
                        {"runs", nlohmann::json::array()}};
  for (const VerifyRow& r : rows) {
    md << "| " << r.scene << (r.held_out ? " (held out)" : "") << " | " << (r.seed ? std::to_string(*r.seed) : "–")
       << " | " << r.run.prediction.monos.size() << " | " << r.run.before.predicted << " | "
       << r.run.before.predicted_true << " | " << r.run.after.predicted << " | " << r.run.after.predicted_true << " | "
       << F(1000 * r.run.before.depth_median, 1) << " / " << F(1000 * r.run.before.depth_p90, 1) << " | "
       << F(r.run.before.normal_median_deg, 1) << " | " << F(r.run.surfaces_ms, 1) << " | " << F(r.run.front_end_ms, 1)
       << " |\n";
    doc["runs"].push_back(RunJson(r));
    if (options.overlays)
      AddPng(&out,
             (std::filesystem::path(options.out_dir) /
              (r.scene + "_" + (r.seed ? std::to_string(*r.seed) : std::string("model")) + "_surfaces.png"))
                 .string(),
             DrawSurfaceOverlay(r.run));
  }
  out.Add((std::filesystem::path(options.out_dir) / "verify.md").string(), md.str());
  out.Add((std::filesystem::path(options.out_dir) / "verify.json").string(), doc.dump(1) + "\n");
  out.Commit();
  std::fprintf(stderr, "verify: wrote %s/verify.md\n", options.out_dir.c_str());
  if (!options.db.empty()) {
    ResultsStore store = ResultsStore::Open(options.db);
    for (const VerifyRow& r : rows) StoreRun(store, r, options, batch, rule);
    std::fprintf(stderr, "verify: stored %zu runs (batch %s) in %s\n", rows.size(), batch.c_str(), options.db.c_str());
  }
  return 0;
}

}  // namespace tb
