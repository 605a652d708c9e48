#include "campaign/campaign_report.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "reporting/csv.h"
#include "reporting/format.h"
#include "reporting/gnuplot.h"
#include "reporting/markdown.h"
#include "reporting/output_files.h"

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

// Rates and bounds in CSV: an empty cell for NaN (nothing tested).
std::string Fixed(double v, int digits) { return reporting::FixedOr(v, digits, ""); }

std::string Pct(double fraction) {
  if (std::isnan(fraction)) return "n/a";
  return Fixed(100.0 * fraction, 1) + " %";
}

std::string Md(const std::string& s) {
  const std::string out = reporting::MarkdownCell(s);
  return out.empty() ? "(none)" : out;
}

// "successes/tested (rate)" and its Wilson interval, two table cells.
std::string MdRate(int successes, int tested) {
  if (tested == 0) return "0/0";
  return std::to_string(successes) + "/" + std::to_string(tested) + " (" + Pct(Ratio(successes, tested)) + ")";
}
std::string MdInterval(int tested, const Interval& ci) {
  if (tested == 0) return "n/a";
  return Fixed(100.0 * ci.lo, 1) + "-" + Fixed(100.0 * ci.hi, 1) + " %";
}

// A table whose first `keys` columns are text and the others right-aligned numbers.
reporting::MarkdownTable MdTable(std::vector<std::string> header, size_t keys) {
  reporting::MarkdownTable md;
  md.align.assign(header.size(), reporting::Align::kRight);
  for (size_t i = 0; i < keys && i < header.size(); ++i) md.align[i] = reporting::Align::kNone;
  md.header = std::move(header);
  return md;
}

std::vector<std::string> CsvRateFields(const SuccessRow& r) {
  return {std::to_string(r.trials), std::to_string(r.sim_errors),
          std::to_string(r.tested), std::to_string(r.gt_successes),
          Fixed(r.gt_rate(), 6),    Fixed(r.gt_ci.lo, 6),
          Fixed(r.gt_ci.hi, 6),     std::to_string(r.robot_successes),
          Fixed(r.robot_rate(), 6), Fixed(r.robot_ci.lo, 6),
          Fixed(r.robot_ci.hi, 6)};
}
const std::vector<std::string> kCsvRateHeader = {"trials",     "sim_errors",  "tested",     "gt_successes",
                                                 "gt_rate",    "gt_ci_lo",    "gt_ci_hi",   "robot_successes",
                                                 "robot_rate", "robot_ci_lo", "robot_ci_hi"};

void WriteFile(const fs::path& path, const std::string& content) { reporting::WriteFileAtomic(path.string(), content); }

// ---------------------------------------------------------------------------------------------
// Files

std::string SuccessCsv(const std::vector<SuccessRow>& rows, bool scene, bool type) {
  std::vector<std::string> header;
  if (scene) header.push_back("scene");
  if (type) header.push_back("grasp_type");
  header.insert(header.end(), kCsvRateHeader.begin(), kCsvRateHeader.end());
  reporting::CsvTable csv(header);
  for (const auto& r : rows) {
    std::vector<std::string> fields;
    if (scene) fields.push_back(r.scene);
    if (type) fields.push_back(r.grasp_type);
    const std::vector<std::string> rates = CsvRateFields(r);
    fields.insert(fields.end(), rates.begin(), rates.end());
    csv.AddRow(fields);
  }
  return csv.str();
}

std::string OutcomesCsv(const ReportTables& t) {
  std::vector<std::string> header = {"grasp_type", "trials"};
  for (const Outcome oc : AllOutcomes()) header.push_back(ToString(oc));
  reporting::CsvTable csv(header);
  for (const auto& r : t.outcomes_by_type) {
    std::vector<std::string> fields = {r.grasp_type, std::to_string(r.trials)};
    for (const int c : r.counts) fields.push_back(std::to_string(c));
    csv.AddRow(fields);
  }
  return csv.str();
}

std::string ConfusionCsv(const ReportTables& t) {
  const BinaryConfusion& c = t.confusion;
  const auto n = [](int v) { return std::to_string(v); };
  reporting::CsvTable csv({"table", "robot_verdict", "gt_success", "gt_failure", "total"});
  csv.AddRow({"binary", "success", n(c.tp), n(c.fp), n(c.tp + c.fp)});
  csv.AddRow({"binary", "not_success", n(c.fn), n(c.tn), n(c.fn + c.tn)});
  for (const auto& r : t.outcome_confusion)
    csv.AddRow({"outcome", ToString(r.outcome), n(r.gt_success), n(r.gt_failure), n(r.gt_success + r.gt_failure)});
  return csv.str();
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
    std::vector<std::string> header;
    if (scene) header.push_back("scene");
    if (type) header.push_back("grasp type");
    const size_t keys = header.size();
    for (const char* h : {"tested", "sim errors", "ground truth", "GT 95 % CI", "robot", "robot 95 % CI"})
      header.push_back(h);
    reporting::MarkdownTable md = MdTable(header, keys);
    const auto line = [&](const SuccessRow& r, bool is_total) {
      std::vector<std::string> cells;
      if (scene) cells.push_back(is_total ? "**all**" : Md(r.scene));
      if (type) cells.push_back(is_total && !scene ? "**all**" : (is_total ? "" : Md(r.grasp_type)));
      for (const std::string& cell :
           {std::to_string(r.tested), std::to_string(r.sim_errors), MdRate(r.gt_successes, r.tested),
            MdInterval(r.tested, r.gt_ci), MdRate(r.robot_successes, r.tested), MdInterval(r.tested, r.robot_ci)})
        cells.push_back(cell);
      md.rows.push_back(cells);
    };
    for (const auto& r : rows) line(r, false);
    if (total) line(*total, true);
    o << md.Render() << "\n";
  };

  o << "## Success by scene\n\n";
  success_table(t.by_scene, true, false, &t.overall);
  if (have_plot) o << "![Success by scene](success_by_scene.png)\n\n";
  o << "## Success by grasp type\n\n";
  success_table(t.by_type, false, true, &t.overall);
  o << "## Success by scene and grasp type\n\n";
  success_table(t.by_scene_type, true, true, nullptr);

  std::vector<std::string> outcome_header = {"grasp type", "trials"};
  for (const Outcome oc : AllOutcomes()) outcome_header.push_back(ToString(oc));
  reporting::MarkdownTable outcomes = MdTable(outcome_header, 1);
  for (const auto& r : t.outcomes_by_type) {
    std::vector<std::string> cells = {Md(r.grasp_type), std::to_string(r.trials)};
    for (const int c : r.counts) cells.push_back(std::to_string(c));
    outcomes.rows.push_back(cells);
  }
  o << "## Outcome classes by grasp type\n\n" << outcomes.Render() << "\n";

  const BinaryConfusion& c = t.confusion;
  o << "## Robot verdict vs ground truth\n\n";
  o << "Sim-error trials excluded (" << t.overall.sim_errors << ").\n\n";
  const auto n = [](int v) { return std::to_string(v); };
  reporting::MarkdownTable binary = MdTable({"robot verdict", "GT success", "GT failure", "total"}, 1);
  binary.rows = {{"success", n(c.tp), n(c.fp), n(c.tp + c.fp)},
                 {"not success", n(c.fn), n(c.tn), n(c.fn + c.tn)},
                 {"total", n(c.tp + c.fn), n(c.fp + c.tn), n(c.total())}};
  o << binary.Render() << "\n";
  o << "- precision (robot says success and it was): " << Pct(c.precision()) << "\n";
  o << "- recall (true successes the robot recognised): " << Pct(c.recall()) << "\n";
  o << "- accuracy: " << Pct(c.accuracy()) << "\n\n";
  reporting::MarkdownTable by_class = MdTable({"outcome", "GT success", "GT failure", "total"}, 1);
  for (const auto& r : t.outcome_confusion)
    by_class.rows.push_back({ToString(r.outcome), n(r.gt_success), n(r.gt_failure), n(r.gt_success + r.gt_failure)});
  o << "### Outcome class vs ground truth\n\n" << by_class.Render();
  o << "\nFiles: success_by_scene.csv, success_by_type.csv, success_by_scene_type.csv, outcomes_by_type.csv, "
       "confusion.csv, scenario.yaml (the resolved scenario).\n";
  return o.str();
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

void WriteReport(const ReportTables& tables, const std::vector<CampaignInfo>& infos, const std::string& out_dir,
                 const std::vector<ReportSection>& sections) {
  if (infos.empty()) throw std::runtime_error("report: expected at least one campaign");
  reporting::StagedDirectory stage(out_dir, "report.md");  // removed unless published
  const fs::path& tmp = stage.path();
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
  if (tables.by_scene.empty()) {
    std::cerr << "report: no trials, so no plot (success_by_scene.gp written)\n";
  } else {
    const reporting::PlotResult plot =
        reporting::RunGnuplot({tmp.string(), "success_by_scene.gp", "success_by_scene.png", {}});
    have_plot = plot.ok();
    if (plot.status == reporting::PlotStatus::kMissing) {
      std::cerr << "report: " << plot.message << "; wrote " << (stage.out() / "success_by_scene.gp").string()
                << " but no PNG\n";
    } else if (!have_plot) {
      std::cerr << "report: " << plot.message << "; success_by_scene.png not made\n";
    }
  }
  std::string extra;
  for (const ReportSection& section : sections) {
    if (section) extra += section(tmp.string());
  }
  WriteFile(tmp / "report.md", Markdown(tables, infos, have_plot, extra));
  stage.Publish();
}

}  // namespace tb
