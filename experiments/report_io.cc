#include "experiments/report_io.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tb::experiments {
namespace {

namespace fs = std::filesystem;

std::string FindOnPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path p = fs::path(dir) / exe;
    std::error_code ec;
    if (!dir.empty() && fs::is_regular_file(p, ec)) return p.string();
  }
  return "";
}

std::string QuoteShell(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), columns_(header.size()) {
  for (size_t i = 0; i < header.size(); ++i) text_ += (i ? "," : "") + header[i];
  text_ += "\n";
  Flush();
}

void CsvWriter::Row(const std::vector<double>& values) {
  std::vector<std::string> s;
  s.reserve(values.size());
  for (double v : values) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6g", v);
    s.emplace_back(buf);
  }
  Row(s);
}

void CsvWriter::Row(const std::vector<std::string>& values) {
  if (values.size() != columns_) {
    throw std::logic_error(path_ + ": CSV row has " + std::to_string(values.size()) + " values, header has " +
                           std::to_string(columns_));
  }
  for (size_t i = 0; i < values.size(); ++i) text_ += (i ? "," : "") + values[i];
  text_ += "\n";
  Flush();
}

void CsvWriter::Flush() {
  std::ofstream out(path_, std::ios::trunc);
  if (!out) throw std::runtime_error(path_ + ": cannot write CSV file");
  out << text_;
}

std::string Num(double v, int precision) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  std::string s = buf;
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);
  return s;
}

std::string MarkdownTable::Render() const {
  std::ostringstream os;
  os << "|";
  for (const auto& h : header) os << " " << h << " |";
  os << "\n|";
  for (size_t i = 0; i < header.size(); ++i) os << "---|";
  os << "\n";
  for (const auto& r : rows) {
    os << "|";
    for (size_t i = 0; i < header.size(); ++i) os << " " << (i < r.size() ? r[i] : "") << " |";
    os << "\n";
  }
  return os.str();
}

bool RunGnuplot(const std::string& out_dir, const std::string& stem, const std::string& script, std::string* note) {
  const fs::path gp = fs::path(out_dir) / (stem + ".gp");
  {
    std::ofstream out(gp);
    if (!out) throw std::runtime_error(gp.string() + ": cannot write gnuplot script");
    out << script;
  }
  const fs::path png = fs::path(out_dir) / (stem + ".png");
  const std::string gnuplot = FindOnPath("gnuplot");
  if (gnuplot.empty()) {
    if (note) *note = "gnuplot not found on PATH (install gnuplot-nox); " + gp.string() + " written, no PNG";
    return false;
  }
  const std::string cmd =
      "cd " + QuoteShell(out_dir) + " && " + QuoteShell(gnuplot) + " " + QuoteShell(stem + ".gp") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0 || !fs::exists(png)) {
    if (note) *note = "gnuplot failed on " + gp.string() + " (exit status " + std::to_string(rc) + ")";
    return false;
  }
  return true;
}

void WriteMarkdown(const std::string& out_dir, ExperimentReport* report) {
  const fs::path md = fs::path(out_dir) / (report->name + ".md");
  std::ofstream out(md);
  if (!out) throw std::runtime_error(md.string() + ": cannot write report");
  out << report->markdown;
  report->files.push_back(md.string());
}

}  // namespace tb::experiments
