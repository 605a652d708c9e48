#include "evaluation/perception_realism.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "reporting/output_files.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

// One CSV line; fields in double quotes may hold commas and doubled quotes (as the report writes them).
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        out.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

struct Summary {
  std::vector<std::string> columns;                              // after "scene"
  std::vector<std::string> scenes;                               // in file order
  std::map<std::string, std::map<std::string, std::string>> at;  // scene -> column -> value
};

Summary ReadSummary(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open (the perception report should have written it)");
  Summary s;
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(path + ": empty");
  const std::vector<std::string> head = SplitCsv(line);
  s.columns.assign(head.begin() + 1, head.end());
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> v = SplitCsv(line);
    if (v.size() != head.size())
      throw std::runtime_error(path + ": a row has " + std::to_string(v.size()) + " fields, the header " +
                               std::to_string(head.size()));
    s.scenes.push_back(v[0]);
    for (size_t i = 1; i < v.size(); ++i) s.at[v[0]][head[i]] = v[i];
  }
  return s;
}

std::string Change(const std::string& a, const std::string& b) {
  char* ea = nullptr;
  char* eb = nullptr;
  const double x = std::strtod(a.c_str(), &ea), y = std::strtod(b.c_str(), &eb);
  if (a.empty() || b.empty() || *ea != '\0' || *eb != '\0' || !std::isfinite(x) || !std::isfinite(y)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.4g", y - x);
  return buf;
}

std::string Describe(const ImageRealism& r) {
  std::ostringstream o;
  o << "shadows " << (r.shadows ? "on" : "off") << ", MSAA " << r.msaa_samples << ", exposure gain ±"
    << 100 * r.gain_jitter << " %, gamma ±" << r.gamma_jitter << ", PSF σ " << r.psf_sigma_px << " px, full well "
    << r.full_well_e << " e⁻ at 255 DN, read noise " << r.read_noise_dn << " DN, seed " << r.seed;
  return o.str();
}

}  // namespace

const std::vector<std::string>& RealismKeyMetrics() {
  static const std::vector<std::string> k = {"matched_correct_nonh_frac", "ori3d_nonh_median_deg", "pos3d_nonh_p90_mm",
                                             "pos3d_nonh_median_mm",      "within_1px_frac",       "dist2d_median_px",
                                             "auc_combined_nonh",         "left_per_pair"};
  return k;
}

RealismComparisonResult MakeRealismComparison(const PerceptionReportOptions& options, const ImageRealism& realistic) {
  ImageRealism on = realistic;
  on.enabled = true;
  try {
    ValidateImageRealism(on);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("perception report: camera ") + e.what());
  }
  if (options.out_dir.empty()) throw std::runtime_error("perception report: out_dir: empty");
  const fs::path dir(options.out_dir);
  PerceptionReportOptions clean_o = options, real_o = options;
  clean_o.camera.realism = ImageRealism{};
  clean_o.out_dir = (dir / "clean").string();
  real_o.camera.realism = on;
  real_o.out_dir = (dir / "realistic").string();

  RealismComparisonResult r;
  r.clean = MakePerceptionReport(clean_o);
  r.realistic = MakePerceptionReport(real_o);
  const Summary a = ReadSummary((dir / "clean" / "summary.csv").string());
  const Summary b = ReadSummary((dir / "realistic" / "summary.csv").string());

  std::ostringstream csv, md;
  csv << "scene,metric,clean,realistic\n";
  for (const std::string& scene : a.scenes) {
    for (const std::string& c : a.columns) {
      const std::string x = a.at.at(scene).at(c);
      const std::string y = b.at.count(scene) && b.at.at(scene).count(c) ? b.at.at(scene).at(c) : "";
      csv << scene << "," << c << "," << x << "," << y << "\n";
    }
  }
  md << "# Perception report: clean against realistic renders\n\n"
     << "The same " << options.layouts << " layouts per scene (seed " << options.seed
     << "), the same front end; only the simulated camera differs. Clean: the render as drawn ("
     << (options.camera.render.shadows ? "shadows on" : "no shadows") << ", MSAA " << options.camera.render.msaa_samples
     << ", no noise). Realistic: " << Describe(on)
     << " (docs/realistic_renders.md). Full reports: `clean/report.md`, `realistic/report.md`.\n\n"
     << "## Key metrics\n\n| scene | metric | clean | realistic | change |\n|---|---|---|---|---|\n";
  for (const std::string& scene : a.scenes) {
    for (const std::string& k : RealismKeyMetrics()) {
      if (!a.at.at(scene).count(k)) continue;
      const std::string x = a.at.at(scene).at(k);
      const std::string y = b.at.count(scene) && b.at.at(scene).count(k) ? b.at.at(scene).at(k) : "";
      md << "| " << scene << " | " << k << " | " << x << " | " << y << " | " << Change(x, y) << " |\n";
    }
  }
  md << "\n## Every summary column, all scenes pooled\n\n| metric | clean | realistic | change "
        "|\n|---|---|---|---|\n";
  if (a.at.count("all")) {
    for (const std::string& c : a.columns) {
      const std::string x = a.at.at("all").at(c);
      const std::string y = b.at.count("all") && b.at.at("all").count(c) ? b.at.at("all").at(c) : "";
      md << "| " << c << " | " << x << " | " << y << " | " << Change(x, y) << " |\n";
    }
  }
  reporting::OutputFiles files;
  files.Add((dir / "realism.csv").string(), csv.str());
  files.Add((dir / "realism.md").string(), md.str());
  files.Commit();
  for (const auto& f : files.files()) r.files.push_back(f.first);
  return r;
}

int RunRealismComparison(const PerceptionReportOptions& options, const ImageRealism& realistic) {
  const RealismComparisonResult r = MakeRealismComparison(options, realistic);
  std::printf(
      "perception report, clean | realistic: %d | %d pairs; 3D median non-horizontal %.2f | %.2f mm; AUC "
      "combined non-horizontal %.3f | %.3f -> %s/realism.md\n",
      r.clean.pairs, r.realistic.pairs, r.clean.median_3d_error_nonh_mm, r.realistic.median_3d_error_nonh_mm,
      r.clean.auc_combined_nonh, r.realistic.auc_combined_nonh, options.out_dir.c_str());
  return 0;
}

}  // namespace tb
