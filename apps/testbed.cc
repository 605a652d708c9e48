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
//   testbed verify               surfaces from vision verified by touch (docs/haptics_surfaces.md)
//   testbed birth SCENARIO       grasp, then turn the object and accumulate its 3D model (docs/objectbirth.md)
//   testbed serve-robot          a scene's simulated robot over the loopback robot protocol (docs/robot_server.md)
// Each subcommand is a Command below: its options, registered on the app, and what it does once parsed.
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "apps/bench.h"
#include "campaign/campaign_report.h"
#include "campaign/campaign_run.h"
#include "campaign/campaign_spec.h"
#include "campaign/display.h"
#include "campaign/merge.h"
#include "campaign/paper_tables.h"
#include "campaign/results_store.h"
#include "campaign/robot_server.h"
#include "campaign/trial_recording.h"
#include "campaign/trial_runner.h"
#include "devices/drivers/file_stereo_camera.h"
#include "devices/drivers/stereo_calibrate.h"
#include "devices/drivers/stereo_calibration_io.h"
#include "evaluation/birth_report.h"
#include "evaluation/oracle_source.h"
#include "evaluation/perceive.h"
#include "evaluation/perception_realism.h"
#include "evaluation/perception_report.h"
#include "evaluation/real_pair_report.h"
#include "evaluation/verify_report.h"
#include "experiments/experiment_run.h"

namespace {

std::atomic<bool> g_interrupt{false};
std::atomic<int> g_signal{0};
// The campaign runner and the simulated world poll the flag, so a running trial ends within a step.
// A second signal of the same kind gets the default action (kill), as users expect of Ctrl-C twice.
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
  out.reserve(latest.size());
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

// One subcommand: the constructor registers its options on the app (into the members); Run() acts on
// them once the command line is parsed, and throws std::exception with a message naming what was wrong.
class Command {
 public:
  virtual ~Command() = default;
  virtual int Run() = 0;
  bool parsed() const { return sub != nullptr && sub->parsed(); }

 protected:
  CLI::App* sub = nullptr;
};

class RunCommand final : public Command {
 public:
  explicit RunCommand(CLI::App& app) {
    sub = app.add_subcommand("run", "Run (or resume) one campaign per scenario file, then report");
    sub->add_option("scenarios", run_scenarios, "Scenario YAML files")->required()->check(CLI::ExistingFile);
    sub->add_option("--db", run_opts.db_path, "SQLite results database (created if missing)")->capture_default_str();
    sub->add_option("--workers,-j", run_opts.workers, "Parallel workers (threads)")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    sub->add_flag("--fresh", run_opts.fresh, "Start new campaigns even if unfinished matching ones exist");
    sub->add_option("--report", run_report, "Directory for the report of the campaigns just run")
        ->capture_default_str();
    sub->add_flag("--no-report", no_report, "Do not write a report");
    sub->add_flag("--quiet,-q", quiet, "No progress output");
    sub->add_option("--stop-after", run_opts.stop_after, "Stop after this many new trials (testing resume)");
    sub->add_option("--shard", run_shard,
                    "Run only part I of N of each campaign (0 <= I < N): layouts L with L % N == I; merge the "
                    "shard databases with `testbed merge`");
    sub->add_option("--explain", run_opts.explain_dir,
                    "Directory for explanation images of generated (ega) grasps: camera view, pair, plane, "
                    "planned gripper and the end of the trial");
    sub->add_option("--record", run_record,
                    "Record every trial's device streams (images, calibration, gripper, fingertips, TCP pose "
                    "and wrench, timestamps) under this directory (docs/record_replay.md); several scenarios "
                    "go to DIR/<name>");
    sub->add_option("--robot", run_opts.robot,
                    "Run on the robot served at tcp://HOST:PORT (`testbed serve-robot`, docs/robot_server.md) "
                    "instead of in-process rigs; one worker");
  }
  int Run() override {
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
    for (const std::string& f : run_scenarios) scenarios.push_back(tb::LoadScenario(f));
    // On a remote robot the campaign itself checks each scenario against the robot, before the store.
    if (run_opts.robot.empty()) {
      for (const tb::Scenario& s : scenarios) tb::TrialRunner check(s);
    }
    std::vector<int64_t> ids;
    bool all_finished = true;
    for (const tb::Scenario& s : scenarios) {
      if (!run_record.empty()) {
        run_opts.record_dir =
            scenarios.size() == 1 ? run_record : (std::filesystem::path(run_record) / s.name).string();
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
      infos.reserve(ids.size());
      for (int64_t id : ids) infos.push_back(*store.FindCampaign(id));
      Report(store, infos, run_report);
    }
    return 0;
  }

 private:
  std::vector<std::string> run_scenarios;
  tb::CampaignOptions run_opts;
  std::string run_report = "results/report";
  bool no_report = false, quiet = false;
  std::string run_shard;
  std::string run_record;
};

class ReplayCommand final : public Command {
 public:
  explicit ReplayCommand(CLI::App& app) {
    sub = app.add_subcommand("replay",
                             "Re-run perception, planning and execution on a recording and "
                             "check them against it, bit for bit");
    sub->add_option("dir", replay_dir, "Recording directory (testbed run --record DIR)")
        ->required()
        ->check(CLI::ExistingDirectory);
    sub->add_option("--out,-o", replay_out, "Write each replayed trial's plan (plan.json) under this directory");
  }
  int Run() override {
    const std::vector<tb::TrialReplay> trials = tb::ReplayRecording(replay_dir);
    int bad = 0, plans = 0, executions = 0;
    for (const tb::TrialReplay& t : trials) {
      std::string plan = !t.planned           ? "-"
                         : !t.plan_replayable ? "not replayable (ground-truth source)"
                         : t.plan_identical   ? "identical"
                                              : "DIFFERS";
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

 private:
  std::string replay_dir, replay_out;
};

class ReportCommand final : public Command {
 public:
  explicit ReportCommand(CLI::App& app) {
    sub = app.add_subcommand("report", "Regenerate tables (Markdown, CSV, PNG) from a results database");
    sub->add_option("--db", rep_db, "SQLite results database")->capture_default_str()->check(CLI::ExistingFile);
    sub->add_option("--campaign,-c", rep_ids, "Campaign id (repeatable); default: latest finished per scenario");
    sub->add_flag("--all", rep_all, "Every campaign in the database, finished or not");
    sub->add_option("--out,-o", rep_out, "Output directory")->capture_default_str();
  }
  int Run() override {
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

 private:
  std::string rep_db = "results.sqlite", rep_out = "results/report";
  std::vector<int64_t> rep_ids;
  bool rep_all = false;
};

class ValidateCommand final : public Command {
 public:
  explicit ValidateCommand(CLI::App& app) {
    sub = app.add_subcommand("validate", "Check scenario files and their scenes; print them resolved");
    sub->add_option("scenarios", val_scenarios, "Scenario YAML files")->required()->check(CLI::ExistingFile);
  }
  int Run() override {
    for (const std::string& f : val_scenarios) {
      const tb::Scenario s = tb::LoadScenario(f);
      tb::TrialRunner runner(s);
      std::cout << "# " << f << ": ok, " << runner.total_trials() << " trials, hash " << tb::ScenarioHash(s) << "\n"
                << tb::ResolvedScenarioYaml(s) << "\n";
    }
    return 0;
  }

 private:
  std::vector<std::string> val_scenarios;
};

class CampaignsCommand final : public Command {
 public:
  explicit CampaignsCommand(CLI::App& app) {
    sub = app.add_subcommand("campaigns", "List the campaigns in a results database");
    sub->add_option("--db", list_db, "SQLite results database")->capture_default_str()->check(CLI::ExistingFile);
  }
  int Run() override {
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

 private:
  std::string list_db = "results.sqlite";
};

class MergeCommand final : public Command {
 public:
  explicit MergeCommand(CLI::App& app) {
    sub = app.add_subcommand("merge", "Merge shard databases (run --shard I/N) into one campaign");
    sub->add_option("shards", merge_inputs, "Shard databases, one campaign each")->required()->check(CLI::ExistingFile);
    sub->add_option("--db", merge_db, "Output database (created if missing)")->required();
  }
  int Run() override {
    const tb::MergeSummary m = tb::MergeShards(merge_inputs, merge_db);
    std::fprintf(stderr, "merge: %zu shard(s) -> campaign %lld in %s, %lld trials%s\n", merge_inputs.size(),
                 static_cast<long long>(m.campaign_id), merge_db.c_str(), static_cast<long long>(m.trials),
                 m.already_merged ? " (already merged: nothing written)" : "");
    return 0;
  }

 private:
  std::vector<std::string> merge_inputs;
  std::string merge_db;
};

class BenchCommand final : public Command {
 public:
  explicit BenchCommand(CLI::App& app) {
    sub = app.add_subcommand("bench", "Benchmark the campaign runner against raw mj_step");
    sub->add_option("--scenario", bench_opts.scenario, "Scenario to benchmark")->capture_default_str();
    sub->add_option("--trials", bench_opts.trials, "Trials to run")->capture_default_str();
    sub->add_option("--workers", bench_opts.workers, "Workers for the parallel run")->capture_default_str();
  }
  int Run() override { return tb::RunBenchmark(bench_opts); }

 private:
  tb::BenchOptions bench_opts;
};

class CalibrateCommand final : public Command {
 public:
  explicit CalibrateCommand(CLI::App& app) {
    sub = app.add_subcommand("calibrate", "Stereo calibration (OpenCV format) from chessboard image pairs");
    sub->add_option("--left", cal_left, "Left images: a directory or a glob pattern")->required();
    sub->add_option("--right", cal_right, "Right images: a directory or a glob pattern")->required();
    sub->add_option("--board", cal_board, "Inner corners per row x per column")->capture_default_str();
    sub->add_option("--square", cal_square, "Square size in metres (sets the unit of T)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    sub->add_option("--out,-o", cal_out, "Calibration file to write (.yaml, .xml or .json)")->capture_default_str();
  }
  int Run() override {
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

 private:
  std::string cal_left, cal_right, cal_out = "stereo_calibration.yaml", cal_board = "9x6";
  double cal_square = 0.025;
};

class PerceiveCommand final : public Command {
 public:
  explicit PerceiveCommand(CLI::App& app) {
    sub = app.add_subcommand("perceive", "Run the stereo front end on a scene or an image pair");
    sub->add_option("--scene", per.scene, "MJCF scene (path, or a name under models/scenes/)");
    sub->add_option("--seed", per_seed, "Randomise the layout with this seed (scenes only)");
    sub->add_option("--settle", per.settle_time, "Seconds of physics before the capture")->capture_default_str();
    sub->add_option("--left", per.left_image, "Left image (with --right and --calib)");
    sub->add_option("--right", per.right_image, "Right image");
    sub->add_option("--calib", per.calibration_file, "OpenCV stereo calibration file");
    sub->add_flag("--rectified", per.already_rectified, "The image pair is rectified already");
    sub->add_option("--out,-o", per.output, "JSON output; overlays are written beside it")->capture_default_str();
    sub->add_flag("--save-inputs", per.save_inputs, "Also write the input pair and calibration");
    sub->add_option("--hypotheses", per.params.hypotheses.max_hypotheses,
                    "Stereo hypotheses kept per primitive (K); K > 1 adds alternatives3d to the JSON")
        ->capture_default_str();
  }
  int Run() override {
    if (per_seed != 0) per.layout_seed = per_seed;
    return tb::RunPerceive(per);
  }

 private:
  tb::PerceiveOptions per;
  uint64_t per_seed = 0;
};

class PerceptionReportCommand final : public Command {
 public:
  explicit PerceptionReportCommand(CLI::App& app) {
    sub = app.add_subcommand("perception-report", "Score the vision against rendered ground truth");
    sub->add_option("--layouts", prep.layouts, "Randomised layouts per scene")->capture_default_str();
    sub->add_option("--seed", prep.seed, "Layout seed")->capture_default_str();
    sub->add_option("--scenes", prep.scenes, "Scenes (names or paths)")->capture_default_str();
    sub->add_option("--out,-o", prep.out_dir, "Output directory")->capture_default_str();
    sub->add_option("--realism", prep_realism,
                    "Simulated camera images: clean, realistic (noise, blur, exposure, shadows; "
                    "docs/realistic_renders.md) or both (two reports and realism.md side by side)")
        ->check(CLI::IsMember({"clean", "realistic", "both"}))
        ->capture_default_str();
    sub->add_option("--realism-set", prep_realism_set,
                    "KEY=VALUE over the realistic preset (repeatable): shadows, msaa_samples, gain_jitter, "
                    "gamma_jitter, psf_sigma_px, full_well_e, read_noise_dn, seed");
    // --real: score a real rectified pair against a Middlebury-format disparity image instead.
    sub->add_option("--real", real_pair, "Real rectified pair LEFT RIGHT (with --calib, --gt-disparity)")->expected(2);
    sub->add_option("--calib", real.calibration_file, "Calibration of the real pair (rectified)");
    sub->add_option("--gt-disparity", real.gt_disparity, "Ground-truth disparity image (Middlebury: px, 0 = unknown)");
    sub->add_option("--gt-scale", real.gt_scale, "Ground-truth image size / image size (its values are divided by it)")
        ->capture_default_str();
    sub->add_option("--downscale", real.downscale, "Shrink the real images by this factor first (INTER_AREA)")
        ->capture_default_str();
    sub->add_option("--runs", real.runs, "Timing runs on one thread (real pair)")->capture_default_str();
    sub->add_flag("--scale-table", real.scale_table,
                  "Real pair: also score scales 1, 2, 3 and all three, accuracy beside time (real_scales.csv)");
    sub->add_flag("--own-disparity-range", own_range,
                  "Real pair: keep the front end's own disparity range instead of BM/SGBM's [0, n)");
    sub->add_option("--param", fe_params, "Front-end parameter KEY=VALUE (repeatable; see real_pair_report.h)");
  }
  int Run() override {
    for (const std::string& kv : fe_params) tb::SetFrontEndParam(kv, &prep.params);
    real.params = prep.params;
    if (!real_pair.empty()) {
      real.left_image = real_pair[0];
      real.right_image = real_pair[1];
      real.out_dir = prep.out_dir;
      real.same_disparity_range = !own_range;
      return tb::RunRealPairReport(real);
    }
    if (!real.calibration_file.empty() || !real.gt_disparity.empty() || real.scale_table) {
      throw std::runtime_error("perception-report: --calib / --gt-disparity / --scale-table need --real LEFT RIGHT");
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

 private:
  tb::PerceptionReportOptions prep;
  std::string prep_realism = "clean";
  std::vector<std::string> prep_realism_set;
  tb::RealPairOptions real;
  std::vector<std::string> real_pair;
  std::vector<std::string> fe_params;
  bool own_range = false;
};

class ExperimentCommand final : public Command {
 public:
  explicit ExperimentCommand(CLI::App& app) {
    sub = app.add_subcommand("experiment", "Run one of the paper's tactile experiments");
    sub->add_option("file", ex_file, "Experiment scenario (scenarios/tactile/*.yaml)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--out,-o", ex_out, "Output directory")->capture_default_str();
  }
  int Run() override { return tb::RunTactileExperiment(ex_file, ex_out); }

 private:
  std::string ex_file, ex_out = "results/tactile";
};

class VerifyCommand final : public Command {
 public:
  explicit VerifyCommand(CLI::App& app) {
    sub = app.add_subcommand("verify", "Surfaces from vision verified by touch (white box, campaign)");
    sub->add_option("--scenes", ver.scenes, "Scenes (names or paths)")->capture_default_str();
    sub->add_option("--held-out", ver.held_out, "Scenes reported as held-out rows");
    sub->add_option("--layouts", ver.layouts, "Randomised layouts per scene (0: as modelled)")->capture_default_str();
    sub->add_option("--seed", ver.seed, "First layout seed")->capture_default_str();
    sub->add_option("--fingertips", ver.fingertips, "Probe sensor: microjoystick or micronav")->capture_default_str();
    sub->add_option("--out,-o", ver.out_dir, "Output directory")->capture_default_str();
    sub->add_option("--agree-tolerance", ver.run.probe_params.agree_tolerance,
                    "m: a contact confirms the mono only this close to it (0: any contact, as the paper)")
        ->capture_default_str();
    sub->add_flag("--first-no-contact-rejects", ver.run.probe_params.first_no_contact_rejects,
                  "The first probe without contact rejects its surface, even after confirming contacts (the "
                  "paper's rule)");
    sub->add_option("--min-friction", ver.run.probe_params.min_friction,
                    "Lower bound of the objects' friction: a no-contact after contacts that pushed within "
                    "atan(this) of straight down (they cannot have slid anything) rejects the surface (0: off, "
                    "every later no-contact is one vote)")
        ->capture_default_str();
    sub->add_option("--max-tilt", ver.run.probe_params.max_tilt_deg,
                    "deg: tilt approaches up to this from the normal where the straight one is blocked (0: never)")
        ->capture_default_str();
    sub->add_flag("!--plan-edges-only", ver.run.plan_with_monos,
                  "The planner avoids the 3D edges only, not the monos of the other predicted surfaces");
    sub->add_flag("!--no-plan", ver.run.plan_probes,
                  "Approach every candidate mono straight along its normal, without checking the path against "
                  "what vision saw");
    ver.db = tb::CampaignOptions{}.db_path;  // the same default store as `testbed run`
    sub->add_option("--db", ver.db,
                    "SQLite results database for the verify_runs/verify_surfaces/verify_probes rows (created if "
                    "missing; '' = none)")
        ->capture_default_str();
  }
  int Run() override { return tb::RunVerify(ver); }

 private:
  tb::VerifyOptions ver;
};

class ServeRobotCommand final : public Command {
 public:
  explicit ServeRobotCommand(CLI::App& app) {
    sub = app.add_subcommand("serve-robot",
                             "Serve a scene's simulated robot over the loopback robot protocol, for `run --robot`");
    sub->add_option("--scene", opts.scene, "MJCF scene the robot simulates")->required()->check(CLI::ExistingFile);
    sub->add_option("--port", opts.port, "TCP port on 127.0.0.1 (0: any free one, printed)")
        ->capture_default_str()
        ->check(CLI::Range(0, 65535));
    sub->add_option("--clients", opts.max_clients, "Stop after serving this many clients (-1: until a signal)")
        ->capture_default_str();
    sub->add_option("--idle-timeout", opts.idle_timeout_s, "Drop a client silent for this many seconds (-1: never)")
        ->capture_default_str();
  }
  int Run() override {
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    opts.stop = &g_interrupt;
    // The address on stdout (one line, flushed), so a script can start a client as soon as it appears.
    opts.on_listening = [](int port) {
      std::printf("serve-robot: listening on tcp://127.0.0.1:%d\n", port);
      std::fflush(stdout);
    };
    return tb::ServeRobot(opts);
  }

 private:
  tb::RobotServerOptions opts;
};

class BirthCommand final : public Command {
 public:
  explicit BirthCommand(CLI::App& app) {
    sub = app.add_subcommand("birth",
                             "Grasp, then turn the object in front of the cameras and accumulate its 3D primitives");
    sub->add_option("scenario", birth_opts.scenario, "Scenario YAML (its grasps start the runs)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--out,-o", birth_opts.out_dir, "Output directory")->capture_default_str();
    sub->add_option("--db", birth_opts.db, "SQLite results database for the birth_runs rows (created if missing)");
    sub->add_option("--layout", birth_opts.layout, "Randomised layout of the scenario")->capture_default_str();
    sub->add_option("--grasp", birth_opts.grasps, "Grasp name to run (repeatable; default: all)");
    sub->add_option("--frames", birth_opts.params.frames, "Frames (the first is unmoved)")->capture_default_str();
    sub->add_option("--step", birth_opts.params.step_deg, "Rotation per frame [deg]")->capture_default_str();
    sub->add_option("--axis", birth_axis, "Rotation axis X Y Z (world frame, through the TCP; default 0 0 1)")
        ->expected(3);
    sub->add_option("--r2d", birth_opts.params.accumulator.confirm.r2d_px, "Confirmation radius r_2D [px]")
        ->capture_default_str();
    sub->add_option("--t-theta", birth_opts.params.accumulator.confirm.t_theta_deg, "Confirmation angle t_theta [deg]")
        ->capture_default_str();
    sub->add_option("--confirm-disparity", birth_opts.params.accumulator.confirm.disparity_px,
                    "Depth test of a confirmation [px]: the two 2D hits must be a stereo candidate pair of the frame "
                    "within this of the prediction's disparity; 0: off (the 2D test alone)")
        ->capture_default_str();
    sub->add_option("--keep", birth_opts.params.accumulator.bayes.keep,
                    "Confidence cut of eq. 12 after the first 5 predictions (0.5: 4 of 5 confirmations survive; "
                    "0.3: 3 of 5)")
        ->capture_default_str();
    sub->add_option("--depth-rescue", birth_opts.params.accumulator.depth_rescue,
                    "A frozen primitive below the cut survives with at least this many depth-consistent "
                    "confirmations; 0: off")
        ->capture_default_str();
    sub->add_flag("--paper-rules", birth_paper_rules,
                  "The confirmation and cut before the depth test: t_theta 15 deg, no depth test, 4 of 5 "
                  "confirmations (keep 0.5), no contour generators; overrides --t-theta, --confirm-disparity, --keep "
                  "and --contour-generators");
    sub->add_option("--contour-generators", birth_opts.params.accumulator.generator_min,
                    "Keep a primitive that stays where it was born in both images in at least this many of its "
                    "first 5 frames and lies inside the model: an occluding contour of a surface turning about its "
                    "axis, whose view rays are tangent to a circle about the turn axis: a true surface point at its "
                    "birth (beyond the paper); 0: off")
        ->capture_default_str();
    sub->add_flag("--compete-hypotheses", birth_opts.params.accumulator.compete_hypotheses,
                  "With --hypotheses K > 1: the hypotheses of one 2D primitive compete, only the best-confirmed one "
                  "survives once one is in the model");
    sub->add_flag("!--no-images", birth_opts.images, "No per-frame PNGs and no video");
    sub->add_option("--variant", birth_opts.variants,
                    "Parameter study: another accumulator on the same frames, NAME:key=value,... (keys r2d, t_theta, "
                    "keep, margin, keep_unreliable, explain_nearest, disparity, compete, all_hypotheses, generator, "
                    "generator_ray_tol, sweep; repeatable; "
                    "all_hypotheses=1 needs --hypotheses K > 1 to have alternatives to read)");
    sub->add_option("--min-disparity", birth_opts.front_end.matching.min_disparity,
                    "Stereo disparity search range, lower end [px] (the front end's StereoMatchParams)")
        ->capture_default_str();
    sub->add_option("--max-disparity", birth_opts.front_end.matching.max_disparity,
                    "Stereo disparity search range, upper end [px] (widened to reach the held object, --hand-reach)")
        ->capture_default_str();
    sub->add_option("--hand-reach", birth_opts.params.hand_reach,
                    "The held object lies within this of the TCP [m]: the disparity range is widened to reach it; 0: "
                    "off")
        ->capture_default_str();
    sub->add_flag("!--explain-all", birth_opts.params.accumulator.explain_nearest_only,
                  "A confirmed prediction explains every 2D primitive within r_2D (the reading before), not only the "
                  "nearest one in each image");
    sub->add_flag("--merge", birth_opts.merge,
                  "Merge each later grasp's model of an object with its first grasp's (by the robot's TCP poses at "
                  "the closures) and score the union");
    sub->add_flag("--refine", birth_opts.params.accumulator.refine_positions,
                  "Average each confirmed primitive's position over the views that confirm it (beyond the paper)");
    sub->add_flag("!--keep-unreliable-depth", birth_opts.params.accumulator.skip_unreliable_depth,
                  "Also accumulate primitives along the epipolar lines (depth not fixed by stereo)");
    sub->add_option("--hypotheses", birth_hypotheses,
                    "Stereo hypotheses kept per primitive (K); K > 1 lets all of them compete in the accumulator "
                    "(docs/primitives_stereo.md, Multiple hypotheses)")
        ->capture_default_str();
    sub->add_option("--hypothesis-margin", birth_opts.front_end.hypotheses.margin,
                    "With --hypotheses K > 1: how much worse (combined distance d_m) than the best an alternative may "
                    "be (MultiHypothesisParams.margin)")
        ->capture_default_str();
    sub->add_option("--calibration", birth_opts.calibration,
                    "Camera pose: 'model' (the scene's) or 'estimated' (hand-eye calibration by the robot first)")
        ->capture_default_str();
    sub->add_flag("--pixel-truth-edges", birth_opts.pixel_truth_edges,
                  "Score against pixel-centre true edges at their pixel's depth, the gripper's contact outline "
                  "included (the referee before 2026-12-25), instead of edges refined onto the exact geometry");
  }
  int Run() override {
    birth_opts.front_end.hypotheses.max_hypotheses = birth_hypotheses;  // validated by RunBirth
    birth_opts.params.accumulator.all_hypotheses = birth_hypotheses > 1;
    if (birth_paper_rules) {
      const tb::objectbirth::AccumulatorParams paper = tb::objectbirth::AccumulatorParams::Paper();
      birth_opts.params.accumulator.confirm.t_theta_deg = paper.confirm.t_theta_deg;
      birth_opts.params.accumulator.confirm.disparity_px = paper.confirm.disparity_px;
      birth_opts.params.accumulator.bayes.keep = paper.bayes.keep;
      birth_opts.params.accumulator.generator_min = paper.generator_min;
    }
    if (!birth_axis.empty()) birth_opts.params.axis = Eigen::Vector3d(birth_axis[0], birth_axis[1], birth_axis[2]);
    return tb::RunBirth(birth_opts);
  }

 private:
  tb::BirthOptions birth_opts;
  std::vector<double> birth_axis;
  int birth_hypotheses = 1;
  bool birth_paper_rules = false;
};

int Main(int argc, char** argv) {
  tb::RegisterOracleGraspSource();  // generator "ega_oracle": the reflex on ground-truth primitives
  CLI::App app{"Headless grasp testbed: scripted grasp campaigns on MuJoCo scenes, success-rate tables."};
  app.require_subcommand(1);
  app.set_version_flag("--version", tb::CodeVersion());
  std::vector<std::unique_ptr<Command>> commands;  // in the order --help lists them
  commands.push_back(std::make_unique<RunCommand>(app));
  commands.push_back(std::make_unique<ReplayCommand>(app));
  commands.push_back(std::make_unique<ReportCommand>(app));
  commands.push_back(std::make_unique<ValidateCommand>(app));
  commands.push_back(std::make_unique<CampaignsCommand>(app));
  commands.push_back(std::make_unique<MergeCommand>(app));
  commands.push_back(std::make_unique<BenchCommand>(app));
  commands.push_back(std::make_unique<CalibrateCommand>(app));
  commands.push_back(std::make_unique<PerceiveCommand>(app));
  commands.push_back(std::make_unique<PerceptionReportCommand>(app));
  commands.push_back(std::make_unique<ExperimentCommand>(app));
  commands.push_back(std::make_unique<VerifyCommand>(app));
  commands.push_back(std::make_unique<BirthCommand>(app));
  commands.push_back(std::make_unique<ServeRobotCommand>(app));

  CLI11_PARSE(app, argc, argv);

  for (const std::unique_ptr<Command>& c : commands) {
    if (c->parsed()) return c->Run();
  }
  return 0;
}

}  // namespace

// A command's error (and any other exception) is reported, exit status 1.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "error: unknown exception\n");
  }
  return 1;
}
