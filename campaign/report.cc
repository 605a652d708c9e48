#include "campaign/report.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace tb {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Ratio(int num, int den) { return den > 0 ? static_cast<double>(num) / den : kNaN; }

void Count(const TrialRecord& r, SuccessRow* row) {
  ++row->trials;
  if (!HasVerdict(r.outcome)) {
    ++row->sim_errors;
    return;
  }
  ++row->tested;
  if (r.gt_success) ++row->gt_successes;
  if (IsRobotSuccess(r.outcome)) ++row->robot_successes;
}

void Finish(SuccessRow* row) {
  row->gt_ci = Wilson95(row->gt_successes, row->tested);
  row->robot_ci = Wilson95(row->robot_successes, row->tested);
}

// ---------------------------------------------------------------------------------------------
// Text helpers

std::string Fixed(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string Pct(double fraction) {
  if (std::isnan(fraction)) return "n/a";
  return Fixed(100.0 * fraction, 1) + " %";
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Md(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out.empty() ? "(none)" : out;
}

std::string MdCell(int successes, int tested, const Interval& ci) {
  if (tested == 0) return "0/0 | n/a";
  return std::to_string(successes) + "/" + std::to_string(tested) + " (" + Pct(Ratio(successes, tested)) + ") | " +
         Fixed(100.0 * ci.lo, 1) + "-" + Fixed(100.0 * ci.hi, 1) + " %";
}

std::string CsvRateColumns(const SuccessRow& r) {
  return std::to_string(r.trials) + "," + std::to_string(r.sim_errors) + "," + std::to_string(r.tested) + "," +
         std::to_string(r.gt_successes) + "," + Fixed(r.gt_rate(), 6) + "," + Fixed(r.gt_ci.lo, 6) + "," +
         Fixed(r.gt_ci.hi, 6) + "," + std::to_string(r.robot_successes) + "," + Fixed(r.robot_rate(), 6) + "," +
         Fixed(r.robot_ci.lo, 6) + "," + Fixed(r.robot_ci.hi, 6);
}
constexpr const char* kCsvRateHeader =
    "trials,sim_errors,tested,gt_successes,gt_rate,gt_ci_lo,gt_ci_hi,robot_successes,robot_rate,robot_ci_lo,"
    "robot_ci_hi";

void WriteFile(const fs::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot create report file");
  out << content;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": error writing report file");
}

// ---------------------------------------------------------------------------------------------
// Files

std::string SuccessCsv(const std::vector<SuccessRow>& rows, bool scene, bool type) {
  std::ostringstream o;
  if (scene) o << "scene,";
  if (type) o << "grasp_type,";
  o << kCsvRateHeader << "\n";
  for (const auto& r : rows) {
    if (scene) o << CsvField(r.scene) << ",";
    if (type) o << CsvField(r.grasp_type) << ",";
    o << CsvRateColumns(r) << "\n";
  }
  return o.str();
}

std::string OutcomesCsv(const ReportTables& t) {
  std::ostringstream o;
  o << "grasp_type,trials";
  for (const Outcome oc : AllOutcomes()) o << "," << ToString(oc);
  o << "\n";
  for (const auto& r : t.outcomes_by_type) {
    o << CsvField(r.grasp_type) << "," << r.trials;
    for (const int c : r.counts) o << "," << c;
    o << "\n";
  }
  return o.str();
}

std::string ConfusionCsv(const ReportTables& t) {
  std::ostringstream o;
  const BinaryConfusion& c = t.confusion;
  o << "table,robot_verdict,gt_success,gt_failure,total\n";
  o << "binary,success," << c.tp << "," << c.fp << "," << (c.tp + c.fp) << "\n";
  o << "binary,not_success," << c.fn << "," << c.tn << "," << (c.fn + c.tn) << "\n";
  for (const auto& r : t.outcome_confusion)
    o << "outcome," << ToString(r.outcome) << "," << r.gt_success << "," << r.gt_failure << ","
      << (r.gt_success + r.gt_failure) << "\n";
  return o.str();
}

std::string PlotData(const ReportTables& t) {
  std::ostringstream o;
  o << "# scene gt_pct gt_lo_pct gt_hi_pct robot_pct robot_lo_pct robot_hi_pct (tested = 0 plots as 0)\n";
  for (const auto& r : t.by_scene) {
    std::string name;
    for (const char c : r.scene) name += (c == '"') ? '\'' : c;
    const auto pct = [](double v) { return Fixed(std::isnan(v) ? 0.0 : 100.0 * v, 3); };
    o << "\"" << name << "\" " << pct(r.gt_rate()) << " " << pct(r.gt_ci.lo) << " " << pct(r.gt_ci.hi) << " "
      << pct(r.robot_rate()) << " " << pct(r.robot_ci.lo) << " " << pct(r.robot_ci.hi) << "\n";
  }
  return o.str();
}

constexpr const char* kPlotScript =
    R"gp(# Generated by the campaign report. Run inside this directory: gnuplot success_by_scene.gp
# Success rate by scene, ground truth and robot verdict, with Wilson 95 % intervals.
set terminal png size 900,540
set output 'success_by_scene.png'
set termoption noenhanced
set title 'Success by scene (bars: rate, whiskers: Wilson 95 % interval)'
set ylabel 'success rate (%)'
set yrange [0:105]
set style data histogram
set style histogram errorbars gap 2 lw 1
set style fill solid 0.6 border -1
set boxwidth 0.9
set grid ytics
set key top right
set xtics rotate by -20
plot 'success_by_scene.dat' using 2:3:4:xtic(1) title 'ground truth', \
     '' using 5:6:7 title 'robot verdict'
)gp";

std::string FindOnPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / exe;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

// Runs `exe script` with `dir` as working directory; returns its exit status (-1 if it did not run).
int RunIn(const fs::path& dir, const std::string& exe, const std::string& script) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execl(exe.c_str(), exe.c_str(), script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Markdown(const ReportTables& t, const std::vector<CampaignInfo>& infos, bool have_plot,
                     const std::string& extra) {
  std::ostringstream o;
  int planned = 0;
  for (const CampaignInfo& c : infos) planned += c.total_trials;
  if (infos.size() == 1) {
    const CampaignInfo& info = infos.front();
    o << "# Campaign " << info.id << ": " << Md(info.name) << "\n\n";
    o << "| | |\n|---|---|\n";
    o << "| campaign id | " << info.id << " |\n";
    o << "| name | " << Md(info.name) << " |\n";
    o << "| scene | " << Md(info.scene) << " |\n";
    o << "| code version | " << Md(info.code_version) << " |\n";
    o << "| seed | " << info.seed << " |\n";
    o << "| scenario hash | " << Md(info.scenario_hash) << " |\n";
    o << "| created at | " << Md(info.created_at) << " |\n";
    o << "| finished | " << (info.finished ? "yes" : "no") << " |\n";
    o << "| trials stored / planned | " << t.overall.trials << " / " << info.total_trials << " |\n\n";
  } else {
    o << "# Report over " << infos.size() << " campaigns\n\n";
    o << "| campaign id | name | scene | seed | code version | scenario hash | created at | finished | planned trials "
         "|\n";
    o << "|--:|---|---|--:|---|---|---|---|--:|\n";
    for (const CampaignInfo& c : infos) {
      o << "| " << c.id << " | " << Md(c.name) << " | " << Md(c.scene) << " | " << c.seed << " | " << Md(c.code_version)
        << " | " << Md(c.scenario_hash) << " | " << Md(c.created_at) << " | " << (c.finished ? "yes" : "no") << " | "
        << c.total_trials << " |\n";
    }
    o << "\nTrials stored / planned: " << t.overall.trials << " / " << planned
      << ". The resolved scenario of each campaign is in `scenarios/<id>_<name>.yaml`.\n\n";
  }
  o << "Success is given as successful/tested with the Wilson 95 % score interval. Trials that ended in "
       "`sim_error` have no verdict: they are excluded from *tested* and counted separately. *Ground truth* "
       "is the simulator's lift-and-hold check; *robot* is the robot's own verdict (outcome `success`).\n\n";
  if (t.empty_slots > 0) {
    o << "Slots the grasp source left without a grasp (stored as `unreachable`, \"the grasp source produced no "
         "grasp for this slot\"): "
      << t.empty_slots << ", left out of every table below.\n\n";
  }
  o << extra;

  const auto success_table = [&o](const std::vector<SuccessRow>& rows, bool scene, bool type, const SuccessRow* total) {
    if (scene) o << "| scene ";
    if (type) o << "| grasp type ";
    o << "| tested | sim errors | ground truth | GT 95 % CI | robot | robot 95 % CI |\n";
    if (scene) o << "|---";
    if (type) o << "|---";
    o << "|--:|--:|--:|--:|--:|--:|\n";
    const auto line = [&](const SuccessRow& r, bool is_total) {
      if (scene) o << "| " << (is_total ? "**all**" : Md(r.scene)) << " ";
      if (type) o << "| " << (is_total && !scene ? "**all**" : (is_total ? "" : Md(r.grasp_type))) << " ";
      o << "| " << r.tested << " | " << r.sim_errors << " | " << MdCell(r.gt_successes, r.tested, r.gt_ci) << " | "
        << MdCell(r.robot_successes, r.tested, r.robot_ci) << " |\n";
    };
    for (const auto& r : rows) line(r, false);
    if (total) line(*total, true);
    o << "\n";
  };

  o << "## Success by scene\n\n";
  success_table(t.by_scene, true, false, &t.overall);
  if (have_plot) o << "![Success by scene](success_by_scene.png)\n\n";
  o << "## Success by grasp type\n\n";
  success_table(t.by_type, false, true, &t.overall);
  o << "## Success by scene and grasp type\n\n";
  success_table(t.by_scene_type, true, true, nullptr);

  o << "## Outcome classes by grasp type\n\n| grasp type | trials";
  for (const Outcome oc : AllOutcomes()) o << " | " << ToString(oc);
  o << " |\n|---|--:";
  for (int i = 0; i < kOutcomeCount; ++i) o << "|--:";
  o << "|\n";
  for (const auto& r : t.outcomes_by_type) {
    o << "| " << Md(r.grasp_type) << " | " << r.trials;
    for (const int c : r.counts) o << " | " << c;
    o << " |\n";
  }
  o << "\n";

  const BinaryConfusion& c = t.confusion;
  o << "## Robot verdict vs ground truth\n\n";
  o << "Sim-error trials excluded (" << t.overall.sim_errors << ").\n\n";
  o << "| robot verdict | GT success | GT failure | total |\n|---|--:|--:|--:|\n";
  o << "| success | " << c.tp << " | " << c.fp << " | " << (c.tp + c.fp) << " |\n";
  o << "| not success | " << c.fn << " | " << c.tn << " | " << (c.fn + c.tn) << " |\n";
  o << "| total | " << (c.tp + c.fn) << " | " << (c.fp + c.tn) << " | " << c.total() << " |\n\n";
  o << "- precision (robot says success and it was): " << Pct(c.precision()) << "\n";
  o << "- recall (true successes the robot recognised): " << Pct(c.recall()) << "\n";
  o << "- accuracy: " << Pct(c.accuracy()) << "\n\n";
  o << "### Outcome class vs ground truth\n\n| outcome | GT success | GT failure | total "
       "|\n|---|--:|--:|--:|\n";
  for (const auto& r : t.outcome_confusion)
    o << "| " << ToString(r.outcome) << " | " << r.gt_success << " | " << r.gt_failure << " | "
      << (r.gt_success + r.gt_failure) << " |\n";
  o << "\nFiles: success_by_scene.csv, success_by_type.csv, success_by_scene_type.csv, outcomes_by_type.csv, "
       "confusion.csv, scenario.yaml (the resolved scenario).\n";
  return o.str();
}

// A process killed while writing a report leaves ".<name>.tmp-<pid>-<n>" (or its ".old") behind:
// remove those whose process is gone, so they do not pile up. A live writer's are left alone.
void RemoveStaleTemporaries(const fs::path& parent, const std::string& name) {
  const std::string prefix = "." + name + ".tmp-";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(f.c_str() + prefix.size(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours)
    stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

// Replaces `out` by `tmp` (see the header's atomicity note). `tmp` is gone afterwards.
void Publish(const fs::path& tmp, const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) {
    fs::rename(tmp, out, ec);
    if (ec) throw std::runtime_error(out.string() + ": moving the finished report into place: " + ec.message());
    return;
  }
  if (!fs::is_directory(out, ec)) throw std::runtime_error(out.string() + ": exists and is not a directory");
  if (!fs::is_empty(out, ec) && !fs::exists(out / "report.md", ec))
    throw std::runtime_error(out.string() + ": refusing to replace a non-empty directory that holds no report.md");
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, out.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(tmp, ec);  // now the old report
    return;
  }
  // No atomic exchange on this file system: move the old one aside first.
  fs::path old = tmp;
  old += ".old";
  fs::rename(out, old, ec);
  if (ec) throw std::runtime_error(out.string() + ": moving the previous report aside: " + ec.message());
  fs::rename(tmp, out, ec);
  if (ec) {
    std::error_code ignore;
    fs::rename(old, out, ignore);
    throw std::runtime_error(out.string() + ": moving the finished report into place: " + ec.message());
  }
  fs::remove_all(old, ec);
}

}  // namespace

const std::array<Outcome, kOutcomeCount>& AllOutcomes() {
  static const std::array<Outcome, kOutcomeCount> all = {
      Outcome::kSuccess,         Outcome::kEarlyContact,  Outcome::kClosedEmpty, Outcome::kTooWide,
      Outcome::kOpenedNoContact, Outcome::kNoSideContact, Outcome::kLost,        Outcome::kUnreachable,
      Outcome::kSimError,        Outcome::kHardwareFault};
  return all;
}

int OutcomeIndex(Outcome o) {
  const auto& all = AllOutcomes();
  for (int i = 0; i < kOutcomeCount; ++i) {
    if (all[static_cast<size_t>(i)] == o) return i;
  }
  throw std::logic_error("OutcomeIndex: outcome missing from AllOutcomes()");
}

bool IsEmptySlot(const TrialRecord& r) {
  return r.grasp_name.empty() && r.grasp_type.empty() && r.outcome == Outcome::kUnreachable;
}

double SuccessRow::gt_rate() const { return Ratio(gt_successes, tested); }
double SuccessRow::robot_rate() const { return Ratio(robot_successes, tested); }
double BinaryConfusion::precision() const { return Ratio(tp, tp + fp); }
double BinaryConfusion::recall() const { return Ratio(tp, tp + fn); }
double BinaryConfusion::accuracy() const { return Ratio(tp + tn, total()); }

ReportTables BuildReport(const std::vector<TrialRecord>& records) {
  ReportTables t;
  std::map<std::string, SuccessRow> scenes, types;
  std::map<std::pair<std::string, std::string>, SuccessRow> scene_types;
  std::map<std::string, OutcomeRow> outcomes;
  std::array<OutcomeConfusionRow, kOutcomeCount> by_class{};
  for (int i = 0; i < kOutcomeCount; ++i)
    by_class[static_cast<size_t>(i)].outcome = AllOutcomes()[static_cast<size_t>(i)];

  for (const TrialRecord& r : records) {
    if (IsEmptySlot(r)) {
      ++t.empty_slots;
      continue;
    }
    Count(r, &t.overall);
    Count(r, &scenes[r.scene]);
    Count(r, &types[r.grasp_type]);
    Count(r, &scene_types[{r.scene, r.grasp_type}]);
    OutcomeRow& orow = outcomes[r.grasp_type];
    ++orow.trials;
    ++orow.counts[static_cast<size_t>(OutcomeIndex(r.outcome))];
    if (!HasVerdict(r.outcome)) continue;
    const bool robot = IsRobotSuccess(r.outcome);
    if (robot && r.gt_success) ++t.confusion.tp;
    if (robot && !r.gt_success) ++t.confusion.fp;
    if (!robot && r.gt_success) ++t.confusion.fn;
    if (!robot && !r.gt_success) ++t.confusion.tn;
    auto& cls = by_class[static_cast<size_t>(OutcomeIndex(r.outcome))];
    ++(r.gt_success ? cls.gt_success : cls.gt_failure);
  }
  Finish(&t.overall);
  for (auto& [scene, row] : scenes) {
    row.scene = scene;
    Finish(&row);
    t.by_scene.push_back(row);
  }
  for (auto& [type, row] : types) {
    row.grasp_type = type;
    Finish(&row);
    t.by_type.push_back(row);
  }
  for (auto& [key, row] : scene_types) {
    row.scene = key.first;
    row.grasp_type = key.second;
    Finish(&row);
    t.by_scene_type.push_back(row);
  }
  for (auto& [type, row] : outcomes) {
    row.grasp_type = type;
    t.outcomes_by_type.push_back(row);
  }
  for (const auto& cls : by_class) {
    if (HasVerdict(cls.outcome)) t.outcome_confusion.push_back(cls);
  }
  return t;
}

void WriteReport(const ReportTables& tables, const CampaignInfo& info, const std::string& out_dir) {
  WriteReport(tables, std::vector<CampaignInfo>{info}, out_dir);
}

void WriteReport(const ReportTables& tables, const std::vector<CampaignInfo>& infos, const std::string& out_dir) {
  WriteReport(tables, infos, out_dir, {});
}

bool RunGnuplot(const std::string& dir, const std::string& script, const std::string& png, std::string* why) {
  const std::string gnuplot = FindOnPath("gnuplot");
  if (gnuplot.empty()) {
    if (why) *why = "gnuplot not found on PATH (install gnuplot-nox)";
    return false;
  }
  const int rc = RunIn(dir, gnuplot, script);
  std::error_code ec;
  if (rc == 0 && fs::exists(fs::path(dir) / png, ec)) return true;
  if (why) *why = "gnuplot failed (exit status " + std::to_string(rc) + ")";
  return false;
}

void WriteReport(const ReportTables& tables, const std::vector<CampaignInfo>& infos, const std::string& out_dir,
                 const std::vector<ReportSection>& sections) {
  if (infos.empty()) throw std::runtime_error("report: expected at least one campaign");
  if (out_dir.empty()) throw std::runtime_error("report: expected an output directory, got ''");
  fs::path out = fs::absolute(fs::path(out_dir)).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();  // "dir/" -> "dir"
  const fs::path parent = out.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error(parent.string() + ": creating report parent directory: " + ec.message());

  RemoveStaleTemporaries(parent, out.filename().string());
  static std::atomic<int> counter{0};
  const fs::path tmp =
      parent / ("." + out.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec) || ec)
    throw std::runtime_error(tmp.string() + ": creating temporary report directory: " + ec.message());
  try {
    WriteFile(tmp / "success_by_scene.csv", SuccessCsv(tables.by_scene, true, false));
    WriteFile(tmp / "success_by_type.csv", SuccessCsv(tables.by_type, false, true));
    WriteFile(tmp / "success_by_scene_type.csv", SuccessCsv(tables.by_scene_type, true, true));
    WriteFile(tmp / "outcomes_by_type.csv", OutcomesCsv(tables));
    WriteFile(tmp / "confusion.csv", ConfusionCsv(tables));
    if (infos.size() == 1) {
      WriteFile(tmp / "scenario.yaml", infos.front().scenario_yaml);
    } else {
      fs::create_directory(tmp / "scenarios");
      for (const CampaignInfo& c : infos) {
        std::string stem = c.name;
        for (char& ch : stem) {
          if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
        }
        WriteFile(tmp / "scenarios" / (std::to_string(c.id) + "_" + stem + ".yaml"), c.scenario_yaml);
      }
    }
    WriteFile(tmp / "success_by_scene.dat", PlotData(tables));
    WriteFile(tmp / "success_by_scene.gp", kPlotScript);

    bool have_plot = false;
    const std::string gnuplot = FindOnPath("gnuplot");
    if (tables.by_scene.empty()) {
      std::cerr << "report: no trials, so no plot (success_by_scene.gp written)\n";
    } else if (gnuplot.empty()) {
      std::cerr << "report: gnuplot not found on PATH (install gnuplot-nox); wrote "
                << (out / "success_by_scene.gp").string() << " but no PNG\n";
    } else {
      const int rc = RunIn(tmp, gnuplot, "success_by_scene.gp");
      have_plot = rc == 0 && fs::exists(tmp / "success_by_scene.png", ec);
      if (!have_plot) std::cerr << "report: gnuplot failed (exit status " << rc << "); success_by_scene.png not made\n";
    }
    std::string extra;
    for (const ReportSection& section : sections) {
      if (section) extra += section(tmp.string());
    }
    WriteFile(tmp / "report.md", Markdown(tables, infos, have_plot, extra));
    Publish(tmp, out);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace tb
