// Clean against realistic renders: the perception report run twice on the same layouts, once with the
// camera's image-realism stage off and once on (sim/render/image_realism_params.h,
// docs/realistic_renders.md), and the two summaries side by side.
//
// Files: out_dir/clean/ and out_dir/realistic/ (each a full perception report, perception_report.h),
// plus out_dir/realism.md (key metrics per scene and every summary column of "all", clean | realistic |
// change) and out_dir/realism.csv (scene, metric, clean, realistic). The layouts, seeds and front-end
// parameters are the same in both runs; only the camera's realism differs.
// Bad input (invalid realism values, and everything MakePerceptionReport refuses) throws
// std::runtime_error before anything is written.
#pragma once

#include <string>
#include <vector>

#include "evaluation/perception_report.h"

namespace tb {

struct RealismComparisonResult {
  PerceptionReportResult clean, realistic;
  std::vector<std::string> files;  // realism.md, realism.csv (the two reports list their own)
};

// options.camera.realism is ignored: the clean run turns it off, the realistic run uses `realistic`.
RealismComparisonResult MakeRealismComparison(const PerceptionReportOptions& options, const ImageRealism& realistic);
// The above plus a summary on stdout. Returns 0.
int RunRealismComparison(const PerceptionReportOptions& options, const ImageRealism& realistic);

// The summary metrics the comparison leads with (column names of summary.csv).
const std::vector<std::string>& RealismKeyMetrics();

}  // namespace tb
