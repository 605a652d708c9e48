// Stage 3 of the experiment stack (experiment_spec.h → experiment_run.h → experiment_report.h): the writers.
//
// Output of an experiment: CSV tables, a gnuplot PNG and a Markdown page with the paper's numbers beside
// the simulated ones. Everything lands in one output directory (created if missing). The CSV, number,
// Markdown and gnuplot code is the reporting library's (reporting/); the experiments use its names.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "reporting/csv.h"
#include "reporting/format.h"
#include "reporting/markdown.h"

namespace tb::experiments {

// A CSV file: header first, one Row() per line; numbers with up to 6 significant digits. The file is
// complete after every row (reporting::CsvFile).
using CsvWriter = reporting::CsvFile;
using reporting::MarkdownTable;

// Fixed with `precision` digits, "nan" for NaN; "-0.000" printed as "0.000" (reporting::FixedUnsignedZero).
inline std::string Num(double v, int precision = 3) { return reporting::FixedUnsignedZero(v, precision); }

// Writes `script` to out_dir/<stem>.gp and, if gnuplot is on PATH, runs it inside out_dir (the script
// writes <stem>.png there; gnuplot's messages go to stdout). Returns true if the PNG exists afterwards;
// otherwise writes a note to `note`.
bool WriteAndPlot(const std::string& out_dir, const std::string& stem, const std::string& script, std::string* note);

// What one experiment run produced.
struct ExperimentReport {
  std::string name;
  std::string kind;
  std::map<std::string, double> metrics;  // headline numbers, by name (also in <name>.md)
  std::vector<std::string> files;         // everything written under out_dir
  std::string markdown;                   // the page's text
  bool plot_ok = false;
};

// Writes report.markdown to out_dir/<name>.md and adds it to report.files.
void WriteMarkdown(const std::string& out_dir, ExperimentReport* report);

}  // namespace tb::experiments
