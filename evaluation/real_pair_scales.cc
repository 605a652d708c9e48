#include "evaluation/real_pair_scales.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "reporting/format.h"

namespace tb {
namespace {

std::string F(double v, int prec = 3) { return reporting::FixedOr(v, prec, "n/a"); }
std::string Pct(double f) { return std::isfinite(f) ? F(100 * f, 1) + "%" : "n/a"; }
double Frac(int a, int b) { return b > 0 ? static_cast<double>(a) / b : std::nan(""); }

}  // namespace

std::string ScaleSettingName(const std::vector<int>& scales) {
  std::string s;
  for (int k : scales) s += (s.empty() ? "" : "+") + std::to_string(k);
  return s;
}

std::vector<RealScaleRow> ScoreRealPairScales(const RealPairOptions& options) {
  std::vector<RealScaleRow> rows;
  for (const std::vector<int>& setting : std::vector<std::vector<int>>{{1}, {2}, {3}, {1, 2, 3}}) {
    RealPairOptions o = options;
    o.out_dir.clear();
    o.params.scales = setting;
    const RealPairResult r = ScoreRealPair(o);
    const RealMethodScore* ours = r.Find("ours", "all");
    if (ours == nullptr) throw std::logic_error("real pair scales: no 'ours/all' score");
    RealScaleRow row;
    row.scales = setting;
    row.left = r.left;
    row.ours = *ours;
    row.ours_over_1px_sgbm_valid = r.ours_over_1px_sgbm_valid;
    row.ours_ms = r.ours_ms;
    row.bm_ms = r.bm_ms;
    row.sgbm_ms = r.sgbm_ms;
    rows.push_back(row);
  }
  return rows;
}

std::string RealScalesCsv(const std::vector<RealScaleRow>& rows) {
  std::ostringstream csv;
  csv << "scales,left_primitives,matched,matched_frac,scored,median_abs_px,over_1px_frac,over_2px_frac,"
         "over_1px_frac_sgbm_valid,ms_one_thread,bm_ms,sgbm_ms,ratio_bm\n";
  for (const RealScaleRow& r : rows) {
    csv << ScaleSettingName(r.scales) << "," << r.ours.left_primitives << "," << r.ours.matched << ","
        << F(Frac(r.ours.matched, r.ours.left_primitives), 4) << "," << r.ours.scored << "," << F(r.ours.median_abs, 4)
        << "," << F(r.ours.over_1px, 4) << "," << F(r.ours.over_2px, 4) << "," << F(r.ours_over_1px_sgbm_valid, 4)
        << "," << F(r.ours_ms, 2) << "," << F(r.bm_ms, 2) << "," << F(r.sgbm_ms, 2) << ","
        << F(r.bm_ms > 0 ? r.ours_ms / r.bm_ms : std::nan(""), 3) << "\n";
  }
  return csv.str();
}

std::string RealScalesSection(const std::vector<RealScaleRow>& rows, int runs) {
  std::ostringstream md;
  md << "\n## Scales\n\n"
     << "[P]'s three filter scales, each alone and all three processed independently and concatenated "
        "(`real_scales.csv`); every other parameter as above. Population: all matched left primitives with "
        "ground truth. Times: one thread, median of "
     << runs << " runs, BM and SGBM measured in the same run.\n\n"
     << "| scales | left primitives | matched | median abs [px] | > 1 px | > 2 px | > 1 px where SGBM is valid | ms "
        "| / StereoBM |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const RealScaleRow& r : rows) {
    md << "| " << ScaleSettingName(r.scales) << " | " << r.ours.left_primitives << " | "
       << Pct(Frac(r.ours.matched, r.ours.left_primitives)) << " | " << F(r.ours.median_abs, 3) << " | "
       << Pct(r.ours.over_1px) << " | " << Pct(r.ours.over_2px) << " | " << Pct(r.ours_over_1px_sgbm_valid) << " | "
       << F(r.ours_ms, 1) << " | " << F(r.bm_ms > 0 ? r.ours_ms / r.bm_ms : std::nan(""), 2) << "x |\n";
  }
  return md.str();
}

}  // namespace tb
