#include "experiments/experiment_report.h"

#include <filesystem>
#include <stdexcept>

#include "reporting/gnuplot.h"
#include "reporting/output_files.h"

namespace tb::experiments {

namespace fs = std::filesystem;

bool WriteAndPlot(const std::string& out_dir, const std::string& stem, const std::string& script, std::string* note) {
  const fs::path gp = fs::path(out_dir) / (stem + ".gp");
  try {
    reporting::WriteFileAtomic(gp.string(), script);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(gp.string() + ": cannot write gnuplot script");
  }
  reporting::GnuplotRun run;
  run.dir = out_dir;
  run.script = stem + ".gp";
  run.png = stem + ".png";
  run.process.stderr_to_stdout = true;
  const reporting::PlotResult plot = reporting::RunGnuplot(run);
  if (plot.status == reporting::PlotStatus::kMissing) {
    if (note) *note = plot.message + "; " + gp.string() + " written, no PNG";
    return false;
  }
  if (!plot.ok()) {
    const reporting::ProcessResult& p = plot.process;
    const std::string why = p.status == reporting::ProcessStatus::kExited && p.exit_code != 0
                                ? "exit status " + std::to_string(p.exit_code)
                                : plot.message;
    if (note) *note = "gnuplot failed on " + gp.string() + " (" + why + ")";
    return false;
  }
  return true;
}

void WriteMarkdown(const std::string& out_dir, ExperimentReport* report) {
  const fs::path md = fs::path(out_dir) / (report->name + ".md");
  try {
    reporting::WriteFileAtomic(md.string(), report->markdown);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(md.string() + ": cannot write report");
  }
  report->files.push_back(md.string());
}

}  // namespace tb::experiments
