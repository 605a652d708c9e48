// testbed: the command-line entry point. Thin: parses arguments and calls campaign/ and sim/.
//   testbed run SCENARIO...      run (or resume) campaigns, then write the report
//   testbed report               regenerate tables from the results database
//   testbed validate SCENARIO... check scenario files and their scenes, print them resolved
//   testbed campaigns            list the campaigns in a database
//   testbed merge SHARD.sqlite...  merge shard databases (run --shard I/N) into one campaign
//   testbed bench                campaign-runner benchmark (trials/s against raw mj_step)
//   testbed calibrate            stereo calibration file from chessboard image pairs
//   testbed perceive             stereo front end on a scene or an image pair: JSON + overlays
//   testbed perception-report    vision scored against rendered ground truth, ROC curves
//   testbed experiment FILE      one of the paper's tactile experiments (scenarios/tactile/)
//   testbed replay DIR           re-run perception, planning and execution on a recording (run --record)
//   testbed birth SCENARIO       grasp, then turn the object and accumulate its 3D model (docs/objectbirth.md)
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "evaluation/oracle_source.h"
#include "apps/bench.h"
#include "campaign/campaign_runner.h"
#include "campaign/display.h"
#include "campaign/merge.h"
#include "campaign/paper_tables.h"
#include "campaign/report.h"
#include "campaign/results_store.h"
#include "campaign/scenario_yaml.h"
#include "campaign/trial_recording.h"
#include "campaign/trial_runner.h"
#include "devices/drivers/file_stereo_camera.h"
#include "devices/drivers/stereo_calibrate.h"
#include "devices/drivers/stereo_calibration_io.h"
#include "evaluation/birth.h"
#include "evaluation/perceive.h"
#include "evaluation/perception_realism.h"
#include "evaluation/perception_report.h"
#include "evaluation/surface_verification_report.h"
#include "evaluation/real_pair_report.h"
#include "experiments/tactile_experiments.h"

namespace {

std::atomic<bool> g_interrupt{false};
std::atomic<int> g_signal{0};
// The campaign runner and the simulated world poll the flag, so a running trial ends within a step.
// A second signal of the same kind gets the default action (kill), as users expect of Ctrl-C twice.
// A scenario file, with the parser's notes (a deprecated key) printed to stderr.
tb::Scenario LoadScenarioWarning(const std::string& path) {
  tb::Scenario s = tb::LoadScenario(path);
  for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";
  return s;
}

void OnSignal(int sig) {
  g_signal.store(sig);
  g_interrupt.store(true);
  std::signal(sig, SIG_DFL);
}

// The campaigns a report covers by default: the latest finished campaign of each distinct scenario.
std::vector<tb::CampaignInfo> DefaultCampaigns(tb::ResultsStore& store) {
  std::map<std::string, tb::CampaignInfo> latest;
  for (const tb::CampaignInfo& c : store.Campaigns()) {
    if (!c.finished) continue;
    auto it = latest.find(c.scenario_hash);
    if (it == latest.end() || it->second.id < c.id) latest[c.scenario_hash] = c;
  }
  std::vector<tb::CampaignInfo> out;
  for (auto& [h, c] : latest) out.push_back(c);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

void Report(tb::ResultsStore& store, const std::vector<tb::CampaignInfo>& campaigns, const std::string& out) {
  std::vector<tb::TrialRecord> all;
  for (const tb::CampaignInfo& c : campaigns) {
    std::vector<tb::TrialRecord> t = store.Trials(c.id);
    all.insert(all.end(), t.begin(), t.end());
  }
  // Generated (ega) trials add the paper's Table I/II section; for scripted campaigns it is empty.
  tb::WriteReport(tb::BuildReport(all), campaigns, out, {tb::PaperTablesSection(all)});
  std::fprintf(stderr, "report: %zu campaign(s), %zu trials -> %s/report.md\n", campaigns.size(), all.size(),
               out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  tb::RegisterOracleGraspSource();  // generator "ega_oracle": the reflex on ground-truth primitives
  CLI::App app{"Headless grasp testbed: scripted grasp campaigns on MuJoCo scenes, success-rate tables."};
  app.require_subcommand(1);
  app.set_version_flag("--version", tb::CodeVersion());

  // run
  std::vector<std::string> run_scenarios;
  tb::CampaignOptions run_opts;
  std::string run_report = "results/report";
  bool no_report = false, quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run (or resume) one campaign per scenario file, then report");
  run->add_option("scenarios", run_scenarios, "Scenario YAML files")->required()->check(CLI::ExistingFile);
  run->add_option("--db", run_opts.db_path, "SQLite results database (created if missing)")
      ->capture_default_str();
  run->add_option("--workers,-j", run_opts.workers, "Parallel workers (threads)")->capture_default_str()
      ->check(CLI::Range(1, 256));
  run->add_flag("--fresh", run_opts.fresh, "Start new campaigns even if unfinished matching ones exist");
  run->add_option("--report", run_report, "Directory for the report of the campaigns just run")
      ->capture_default_str();
  run->add_flag("--no-report", no_report, "Do not write a report");
  run->add_flag("--quiet,-q", quiet, "No progress output");
  run->add_option("--stop-after", run_opts.stop_after, "Stop after this many new trials (testing resume)");
  std::string run_shard;
  run->add_option("--shard", run_shard,
                  "Run only part I of N of each campaign (0 <= I < N): layouts L with L % N == I; merge the "
                  "shard databases with `testbed merge`");
  run->add_option("--explain", run_opts.explain_dir,
                  "Directory for explanation images of generated (ega) grasps: camera view, pair, plane, "
                  "planned gripper and the end of the trial");
  std::string run_record;
  run->add_option("--record", run_record,
                  "Record every trial's device streams (images, calibration, gripper, fingertips, TCP pose "
                  "and wrench, timestamps) under this directory (docs/record_replay.md); several scenarios "
                  "go to DIR/<name>");

  // replay
  std::string replay_dir, replay_out;
  CLI::App* rpl = app.add_subcommand("replay", "Re-run perception, planning and execution on a recording and "
                                               "check them against it, bit for bit");
  rpl->add_option("dir", replay_dir, "Recording directory (testbed run --record DIR)")->required()
      ->check(CLI::ExistingDirectory);
  rpl->add_option("--out,-o", replay_out, "Write each replayed trial's plan (plan.json) under this directory");

  // report
  std::string rep_db = "results.sqlite", rep_out = "results/report";
  std::vector<int64_t> rep_ids;
  bool rep_all = false;
  CLI::App* rep = app.add_subcommand("report", "Regenerate tables (Markdown, CSV, PNG) from a results database");
  rep->add_option("--db", rep_db, "SQLite results database")->capture_default_str()->check(CLI::ExistingFile);
  rep->add_option("--campaign,-c", rep_ids, "Campaign id (repeatable); default: latest finished per scenario");
  rep->add_flag("--all", rep_all, "Every campaign in the database, finished or not");
  rep->add_option("--out,-o", rep_out, "Output directory")->capture_default_str();

  // validate
  std::vector<std::string> val_scenarios;
  CLI::App* val = app.add_subcommand("validate", "Check scenario files and their scenes; print them resolved");
  val->add_option("scenarios", val_scenarios, "Scenario YAML files")->required()->check(CLI::ExistingFile);

  // campaigns
  std::string list_db = "results.sqlite";
  CLI::App* list = app.add_subcommand("campaigns", "List the campaigns in a results database");
  list->add_option("--db", list_db, "SQLite results database")->capture_default_str()->check(CLI::ExistingFile);

  // merge
  std::vector<std::string> merge_inputs;
  std::string merge_db;
  CLI::App* merge = app.add_subcommand("merge", "Merge shard databases (run --shard I/N) into one campaign");
  merge->add_option("shards", merge_inputs, "Shard databases, one campaign each")
      ->required()
      ->check(CLI::ExistingFile);
  merge->add_option("--db", merge_db, "Output database (created if missing)")->required();

  // bench
  tb::BenchOptions bench_opts;
  CLI::App* bench = app.add_subcommand("bench", "Benchmark the campaign runner against raw mj_step");
  bench->add_option("--scenario", bench_opts.scenario, "Scenario to benchmark")->capture_default_str();
  bench->add_option("--trials", bench_opts.trials, "Trials to run")->capture_default_str();
  bench->add_option("--workers", bench_opts.workers, "Workers for the parallel run")->capture_default_str();

  // calibrate
  std::string cal_left, cal_right, cal_out = "stereo_calibration.yaml", cal_board = "9x6";
  double cal_square = 0.025;
  CLI::App* cal = app.add_subcommand("calibrate", "Stereo calibration (OpenCV format) from chessboard image pairs");
  cal->add_option("--left", cal_left, "Left images: a directory or a glob pattern")->required();
  cal->add_option("--right", cal_right, "Right images: a directory or a glob pattern")->required();
  cal->add_option("--board", cal_board, "Inner corners per row x per column")->capture_default_str();
  cal->add_option("--square", cal_square, "Square size in metres (sets the unit of T)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cal->add_option("--out,-o", cal_out, "Calibration file to write (.yaml, .xml or .json)")->capture_default_str();

  // perceive
  tb::PerceiveOptions per;
  uint64_t per_seed = 0;
  CLI::App* perc = app.add_subcommand("perceive", "Run the stereo front end on a scene or an image pair");
  perc->add_option("--scene", per.scene, "MJCF scene (path, or a name under models/scenes/)");
  perc->add_option("--seed", per_seed, "Randomise the layout with this seed (scenes only)");
  perc->add_option("--settle", per.settle_time, "Seconds of physics before the capture")->capture_default_str();
  perc->add_option("--left", per.left_image, "Left image (with --right and --calib)");
  perc->add_option("--right", per.right_image, "Right image");
  perc->add_option("--calib", per.calibration_file, "OpenCV stereo calibration file");
  perc->add_flag("--rectified", per.already_rectified, "The image pair is rectified already");
  perc->add_option("--out,-o", per.output, "JSON output; overlays are written beside it")->capture_default_str();
  perc->add_flag("--save-inputs", per.save_inputs, "Also write the input pair and calibration");
  perc->add_option("--hypotheses", per.params.hypotheses.max_hypotheses,
                   "Stereo hypotheses kept per primitive (K); K > 1 adds alternatives3d to the JSON")
      ->capture_default_str();

  // perception-report
  tb::PerceptionReportOptions prep;
  CLI::App* prc = app.add_subcommand("perception-report", "Score the vision against rendered ground truth");
  prc->add_option("--layouts", prep.layouts, "Randomised layouts per scene")->capture_default_str();
  prc->add_option("--seed", prep.seed, "Layout seed")->capture_default_str();
  prc->add_option("--scenes", prep.scenes, "Scenes (names or paths)")->capture_default_str();
  prc->add_option("--out,-o", prep.out_dir, "Output directory")->capture_default_str();
  std::string prep_realism = "clean";
  prc->add_option("--realism", prep_realism,
                  "Simulated camera images: clean, realistic (noise, blur, exposure, shadows; "
                  "docs/realistic_renders.md) or both (two reports and realism.md side by side)")
      ->check(CLI::IsMember({"clean", "realistic", "both"}))
      ->capture_default_str();
  std::vector<std::string> prep_realism_set;
  prc->add_option("--realism-set", prep_realism_set,
                  "KEY=VALUE over the realistic preset (repeatable): shadows, msaa_samples, gain_jitter, "
                  "gamma_jitter, psf_sigma_px, full_well_e, read_noise_dn, seed");
  // --real: score a real rectified pair against a Middlebury-format disparity image instead.
  tb::RealPairOptions real;
  std::vector<std::string> real_pair;
  prc->add_option("--real", real_pair, "Real rectified pair LEFT RIGHT (with --calib, --gt-disparity)")->expected(2);
  prc->add_option("--calib", real.calibration_file, "Calibration of the real pair (rectified)");
  prc->add_option("--gt-disparity", real.gt_disparity, "Ground-truth disparity image (Middlebury: px, 0 = unknown)");
  prc->add_option("--gt-scale", real.gt_scale, "Ground-truth image size / image size (its values are divided by it)")
      ->capture_default_str();
  prc->add_option("--downscale", real.downscale, "Shrink the real images by this factor first (INTER_AREA)")
      ->capture_default_str();
  prc->add_option("--runs", real.runs, "Timing runs on one thread (real pair)")->capture_default_str();
  std::vector<std::string> fe_params;
  prc->add_option("--param", fe_params, "Front-end parameter KEY=VALUE (repeatable; see real_pair_report.h)");

  // experiment
  std::string ex_file, ex_out = "results/tactile";
  CLI::App* ex = app.add_subcommand("experiment", "Run one of the paper's tactile experiments");
  ex->add_option("file", ex_file, "Experiment scenario (scenarios/tactile/*.yaml)")->required()
      ->check(CLI::ExistingFile);
  ex->add_option("--out,-o", ex_out, "Output directory")->capture_default_str();

  // verify
  tb::VerifyOptions ver;
  CLI::App* vrf = app.add_subcommand("verify", "Surfaces from vision verified by touch (white box, campaign)");
  vrf->add_option("--scenes", ver.scenes, "Scenes (names or paths)")->capture_default_str();
  vrf->add_option("--held-out", ver.held_out, "Scenes reported as held-out rows");
  vrf->add_option("--layouts", ver.layouts, "Randomised layouts per scene (0: as modelled)")->capture_default_str();
  vrf->add_option("--seed", ver.seed, "First layout seed")->capture_default_str();
  vrf->add_option("--fingertips", ver.fingertips, "Probe sensor: microjoystick or micronav")->capture_default_str();
  vrf->add_option("--out,-o", ver.out_dir, "Output directory")->capture_default_str();
  vrf->add_option("--agree-tolerance", ver.run.probe_params.agree_tolerance,
                  "m: a contact confirms the mono only this close to it (0: any contact, as the paper)")
      ->capture_default_str();

  // birth
  tb::BirthOptions birth_opts;
  std::vector<double> birth_axis;
  CLI::App* birth = app.add_subcommand("birth", "Grasp, then turn the object in front of the cameras and accumulate its 3D primitives");
  birth->add_option("scenario", birth_opts.scenario, "Scenario YAML (its grasps start the runs)")->required()
      ->check(CLI::ExistingFile);
  birth->add_option("--out,-o", birth_opts.out_dir, "Output directory")->capture_default_str();
  birth->add_option("--db", birth_opts.db, "SQLite results database for the birth_runs rows (created if missing)");
  birth->add_option("--layout", birth_opts.layout, "Randomised layout of the scenario")->capture_default_str();
  birth->add_option("--grasp", birth_opts.grasps, "Grasp name to run (repeatable; default: all)");
  birth->add_option("--frames", birth_opts.params.frames, "Frames (the first is unmoved)")->capture_default_str();
  birth->add_option("--step", birth_opts.params.step_deg, "Rotation per frame [deg]")->capture_default_str();
  birth->add_option("--axis", birth_axis, "Rotation axis X Y Z (world frame, through the TCP; default 0 0 1)")
      ->expected(3);
  birth->add_option("--r2d", birth_opts.params.accumulator.confirm.r2d_px, "Confirmation radius r_2D [px]")
      ->capture_default_str();
  birth->add_option("--t-theta", birth_opts.params.accumulator.confirm.t_theta_deg, "Confirmation angle t_theta [deg]")
      ->capture_default_str();
  birth->add_flag("!--no-images", birth_opts.images, "No per-frame PNGs and no video");
  birth->add_flag("--refine", birth_opts.params.accumulator.refine_positions,
                  "Average each confirmed primitive's position over the views that confirm it (beyond the paper)");
  birth->add_flag("!--keep-unreliable-depth", birth_opts.params.accumulator.skip_unreliable_depth,
                  "Also accumulate primitives along the epipolar lines (depth not fixed by stereo)");
  int birth_hypotheses = 1;
  birth->add_option("--hypotheses", birth_hypotheses,
                    "Stereo hypotheses kept per primitive (K); K > 1 lets all of them compete in the accumulator "
                    "(docs/primitives_stereo.md, Multiple hypotheses)")
      ->capture_default_str();
  birth->add_option("--calibration", birth_opts.calibration,
                    "Camera pose: 'model' (the scene's) or 'estimated' (hand-eye calibration by the robot first)")
      ->capture_default_str();

  CLI11_PARSE(app, argc, argv);

  try {
    if (*run) {
      std::signal(SIGINT, OnSignal);
      std::signal(SIGTERM, OnSignal);
      run_opts.interrupt = &g_interrupt;
      run_opts.progress = !quiet;
      if (!run_shard.empty()) {
        int i = -1, n = -1;
        char tail = 0;
        if (std::sscanf(run_shard.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n)
          throw std::runtime_error("--shard: expected I/N with 0 <= I < N (such as 0/4), got '" +
                                   tb::ShortForDisplay(run_shard) + "'");
        run_opts.shard_index = i;
        run_opts.shard_count = n;
      }
      // Parse and validate every file first, so a bad one stops the run before anything is written.
      std::vector<tb::Scenario> scenarios;
      for (const std::string& f : run_scenarios) scenarios.push_back(LoadScenarioWarning(f));
      for (const tb::Scenario& s : scenarios) tb::TrialRunner check(s);
      std::vector<int64_t> ids;
      bool all_finished = true;
      for (const tb::Scenario& s : scenarios) {
        if (!run_record.empty()) {
          run_opts.record_dir = scenarios.size() == 1 ? run_record : (std::filesystem::path(run_record) / s.name).string();
        }
        const tb::CampaignSummary r = tb::RunCampaign(s, run_opts);
        ids.push_back(r.campaign_id);
        all_finished &= r.finished;
        if (!quiet) {
          std::fprintf(stderr, "campaign %lld: %d/%d stored; success ground truth %d, robot %d, sim_error %d (%.1f s)\n",
                       static_cast<long long>(r.campaign_id), r.already_done + r.ran, r.total, r.gt_success,
                       r.robot_success, r.sim_errors, r.wall_seconds);
        }
        if (!r.finished) break;
      }
      if (!all_finished) {
        std::fprintf(stderr, "interrupted: every finished trial is stored in %s; run the same command again to resume\n",
                     run_opts.db_path.c_str());
        // 128 + signal, as a shell reports it: SIGINT 130, SIGTERM 143 (--stop-after: 130).
        const int sig = g_signal.load();
        return sig > 0 ? 128 + sig : 130;
      }
      if (!no_report) {
        tb::ResultsStore store = tb::ResultsStore::Open(run_opts.db_path);
        std::vector<tb::CampaignInfo> infos;
        for (int64_t id : ids) infos.push_back(*store.FindCampaign(id));
        Report(store, infos, run_report);
      }
      return 0;
    }
    if (*rep) {
      tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(rep_db);
      std::vector<tb::CampaignInfo> infos;
      if (rep_all) {
        infos = store.Campaigns();
      } else if (!rep_ids.empty()) {
        for (int64_t id : rep_ids) {
          std::optional<tb::CampaignInfo> c = store.FindCampaign(id);
          if (!c) throw std::runtime_error(rep_db + ": --campaign: no campaign with id " + std::to_string(id));
          infos.push_back(*c);
        }
      } else {
        infos = DefaultCampaigns(store);
      }
      if (infos.empty()) throw std::runtime_error(rep_db + ": no finished campaign to report (try --all)");
      Report(store, infos, rep_out);
      return 0;
    }
    if (*val) {
      for (const std::string& f : val_scenarios) {
        const tb::Scenario s = LoadScenarioWarning(f);
        tb::TrialRunner runner(s);
        std::cout << "# " << f << ": ok, " << runner.total_trials() << " trials, hash " << tb::ScenarioHash(s)
                  << "\n" << tb::ResolvedScenarioYaml(s) << "\n";
      }
      return 0;
    }
    if (*list) {
      tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(list_db);
      std::printf("%4s  %-24s %-8s %-20s %-22s %s\n", "id", "name", "trials", "created", "code", "finished");
      for (const tb::CampaignInfo& c : store.Campaigns()) {
        const size_t n = store.CompletedTrials(c.id).size();
        std::printf("%4lld  %-24s %3zu/%-4d %-20s %-22s %s\n", static_cast<long long>(c.id),
                    tb::ShortForDisplay(c.name, 24).c_str(), n, c.total_trials, c.created_at.c_str(),
                    c.code_version.c_str(), c.finished ? "yes" : "no");
      }
      return 0;
    }
    if (*merge) {
      const tb::MergeSummary m = tb::MergeShards(merge_inputs, merge_db);
      std::fprintf(stderr, "merge: %zu shard(s) -> campaign %lld in %s, %lld trials%s\n", merge_inputs.size(),
                   static_cast<long long>(m.campaign_id), merge_db.c_str(), static_cast<long long>(m.trials),
                   m.already_merged ? " (already merged: nothing written)" : "");
      return 0;
    }
    if (*bench) return tb::RunBenchmark(bench_opts);
    if (*perc) {
      if (per_seed != 0) per.layout_seed = per_seed;
      return tb::RunPerceive(per);
    }
    if (*prc) {
      for (const std::string& kv : fe_params) tb::SetFrontEndParam(kv, &prep.params);
      real.params = prep.params;
      if (!real_pair.empty()) {
        real.left_image = real_pair[0];
        real.right_image = real_pair[1];
        real.out_dir = prep.out_dir;
        return tb::RunRealPairReport(real);
      }
      if (!real.calibration_file.empty() || !real.gt_disparity.empty()) {
        throw std::runtime_error("perception-report: --calib / --gt-disparity need --real LEFT RIGHT");
      }
      tb::ImageRealism realistic = tb::ImageRealismPreset("realistic");
      if (!prep_realism_set.empty() && prep_realism == "clean")
        throw std::runtime_error("perception-report: --realism-set needs --realism realistic or both");
      for (const std::string& kv : prep_realism_set) {
        const size_t eq = kv.find('=');
        if (eq == std::string::npos)
          throw std::runtime_error("perception-report: --realism-set: expected KEY=VALUE, got '" + kv + "'");
        try {
          tb::SetImageRealismField(&realistic, kv.substr(0, eq), kv.substr(eq + 1));
          tb::ValidateImageRealism(realistic);
        } catch (const std::invalid_argument& e) {
          throw std::runtime_error(std::string("perception-report: --realism-set: ") + e.what());
        }
      }
      if (prep_realism == "both") return tb::RunRealismComparison(prep, realistic);
      prep.camera.realism = prep_realism == "realistic" ? realistic : tb::ImageRealism{};
      return tb::RunPerceptionReport(prep);
    }
    if (*ex) return tb::RunTactileExperiment(ex_file, ex_out);
    if (*rpl) {
      const std::vector<tb::TrialReplay> trials = tb::ReplayRecording(replay_dir);
      int bad = 0, plans = 0, executions = 0;
      for (const tb::TrialReplay& t : trials) {
        std::string plan = !t.planned ? "-" : !t.plan_replayable ? "not replayable (ground-truth source)"
                           : t.plan_identical ? "identical" : "DIFFERS";
        std::string exec = !t.executed ? "-" : t.execution_identical ? "identical (" + t.outcome + ")" : "DIFFERS";
        std::printf("trial %d: plan %s, execution %s%s%s\n", t.trial_index, plan.c_str(), exec.c_str(),
                    t.detail.empty() ? "" : ": ", t.detail.c_str());
        bad += t.ok() ? 0 : 1;
        plans += t.planned && t.plan_replayable ? 1 : 0;
        executions += t.executed ? 1 : 0;
        if (!replay_out.empty() && !t.replayed_plan.is_null()) {
          const std::filesystem::path d = std::filesystem::path(replay_out) / std::filesystem::path(t.dir).filename();
          std::filesystem::create_directories(d);
          std::ofstream f(d / "plan.json");
          f << t.replayed_plan.dump(1) << "\n";
          if (!f) throw std::runtime_error((d / "plan.json").string() + ": write failed");
        }
      }
      std::fprintf(stderr, "replay: %zu trials, %d plans and %d executions re-run, %d differ from the recording\n",
                   trials.size(), plans, executions, bad);
      return bad == 0 ? 0 : 2;
    }
    if (*vrf) return tb::RunVerify(ver);
    if (*birth) {
      birth_opts.front_end.hypotheses.max_hypotheses = birth_hypotheses;  // validated by RunBirth
      birth_opts.params.accumulator.all_hypotheses = birth_hypotheses > 1;
      if (!birth_axis.empty()) birth_opts.params.axis = Eigen::Vector3d(birth_axis[0], birth_axis[1], birth_axis[2]);
      return tb::RunBirth(birth_opts);
    }
    if (*cal) {
      tb::ChessboardSpec board;
      board.square = cal_square;
      if (std::sscanf(cal_board.c_str(), "%dx%d", &board.inner_corners.width, &board.inner_corners.height) != 2) {
        throw std::runtime_error("--board: expected COLSxROWS of inner corners such as 9x6, got '" + cal_board + "'");
      }
      const tb::StereoCalibrationResult r = tb::CalibrateStereo(tb::PairImageFiles(cal_left, cal_right), board);
      for (const std::string& why : r.rejected) std::fprintf(stderr, "skipped %s\n", why.c_str());
      // Write beside the target and rename, so a failure leaves no partial file.
      const std::string tmp = cal_out + ".tmp" + std::filesystem::path(cal_out).extension().string();
      tb::WriteStereoCalibration(tmp, r.calibration);
      std::filesystem::rename(tmp, cal_out);
      std::fprintf(stderr, "calibrated from %d pairs, RMS reprojection error %.3f px -> %s\n", r.pairs_used, r.rms,
                   cal_out.c_str());
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
