// ROC curves of a score against binary labels, with items that a filter removed beforehand.
//
// Each item has a score (higher = more confident it is positive), a label and a `kept` flag. An item
// is accepted at threshold τ iff kept and score ≥ τ; TPR = accepted positives / ALL positives,
// FPR = accepted negatives / ALL negatives, so a curve over filtered items ends below (1, 1) at
// (kept negatives / N, kept positives / P) — as the thresholded curves of [G] Fig. 6b do.
// Points: one per distinct score (ties enter together, i.e. a diagonal step), from (0, 0) to the end.
// auc = trapezoidal area under the points (= the Mann–Whitney probability that a random positive
// outscores a random negative, ties counting ½, when nothing is filtered); chance = 0.5.
#pragma once

#include <string>
#include <vector>

namespace tb {

struct RocPoint {
  double threshold = 0, fpr = 0, tpr = 0;
};

struct RocCurve {
  std::string name;
  std::vector<RocPoint> points;      // increasing fpr/tpr, starting at (0, 0)
  int positives = 0, negatives = 0;  // all items, kept or not
  int kept_positives = 0, kept_negatives = 0;
  double auc = 0;
  // TPR at a given FPR (linear interpolation; the end TPR beyond the curve's last FPR).
  double TprAt(double fpr) const;
};

// Throws std::invalid_argument if the sizes differ. `kept` empty = all kept.
RocCurve ComputeRoc(const std::string& name, const std::vector<double>& scores, const std::vector<char>& positive,
                    const std::vector<char>& kept = {});

// At most max_points points, evenly spaced in the item order, always keeping the first and last
// (for CSV and plots; the AUC is computed on the full curve).
std::vector<RocPoint> Thin(const std::vector<RocPoint>& points, size_t max_points);

}  // namespace tb
