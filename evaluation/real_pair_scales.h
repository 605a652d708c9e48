// The real pair scored at each of [P]'s scale settings, accuracy beside time (docs/primitives_stereo.md
// §Scales): scale 1, 2 and 3 alone and all three together (each processed on its own, the results
// concatenated), every other front-end parameter as given. Each row is one ScoreRealPair run, so its
// times (one thread) and the BM / SGBM references are measured in the same run.
#pragma once

#include <string>
#include <vector>

#include "evaluation/real_pair_report.h"

namespace tb {

struct RealScaleRow {
  std::vector<int> scales;  // the setting, e.g. {2} or {1, 2, 3}
  size_t left = 0;          // left primitives (all scales of the setting)
  RealMethodScore ours;     // population "all"
  double ours_over_1px_sgbm_valid = 0;
  double ours_ms = 0, bm_ms = 0, sgbm_ms = 0;  // one thread, same run
};

// The four settings {1}, {2}, {3}, {1, 2, 3}. `options.params.scales` is replaced; nothing is written.
std::vector<RealScaleRow> ScoreRealPairScales(const RealPairOptions& options);

// "1", "2", "1+2+3".
std::string ScaleSettingName(const std::vector<int>& scales);

// real_scales.csv (one row per setting) and the report's Markdown section.
std::string RealScalesCsv(const std::vector<RealScaleRow>& rows);
std::string RealScalesSection(const std::vector<RealScaleRow>& rows, int runs);

}  // namespace tb
