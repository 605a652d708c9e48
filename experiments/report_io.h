// Output of an experiment: CSV tables, a gnuplot PNG and a Markdown page with the paper's numbers beside
// the simulated ones. Everything lands in one output directory (created if missing).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace tb::experiments {

// A CSV file: header first, one Row() per line; numbers with up to 6 significant digits.
class CsvWriter {
 public:
  // Throws std::runtime_error naming the path if it cannot be written.
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void Row(const std::vector<double>& values);
  void Row(const std::vector<std::string>& values);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  size_t columns_;
  std::string text_;
  void Flush();
};

std::string Num(double v, int precision = 3);  // fixed, "nan" for NaN; "-0.000" printed as "0.000"

// A Markdown table.
struct MarkdownTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string Render() const;
};

// Writes `script` to out_dir/<stem>.gp and, if gnuplot is on PATH, runs it inside out_dir (the script
// writes <stem>.png there). Returns true if the PNG exists afterwards; otherwise writes a note to `note`.
bool RunGnuplot(const std::string& out_dir, const std::string& stem, const std::string& script, std::string* note);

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
