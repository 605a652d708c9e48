#include "evaluation/roc.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace tb {

RocCurve ComputeRoc(const std::string& name, const std::vector<double>& scores, const std::vector<char>& positive,
                    const std::vector<char>& kept) {
  if (scores.size() != positive.size() || (!kept.empty() && kept.size() != scores.size())) {
    throw std::invalid_argument("ComputeRoc(" + name + "): scores, labels and kept flags differ in size");
  }
  RocCurve c;
  c.name = name;
  std::vector<size_t> order;
  for (size_t i = 0; i < scores.size(); ++i) {
    (positive[i] ? c.positives : c.negatives)++;
    if (kept.empty() || kept[i]) {
      order.push_back(i);
      (positive[i] ? c.kept_positives : c.kept_negatives)++;
    }
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] > scores[b]; });
  const double P = std::max(1, c.positives), N = std::max(1, c.negatives);
  c.points.push_back({order.empty() ? 0.0 : scores[order.front()], 0.0, 0.0});
  int tp = 0, fp = 0;
  for (size_t k = 0; k < order.size();) {
    const double s = scores[order[k]];
    while (k < order.size() && scores[order[k]] == s) {
      (positive[order[k]] ? tp : fp)++;
      ++k;
    }
    c.points.push_back({s, fp / N, tp / P});
  }
  for (size_t k = 1; k < c.points.size(); ++k) {
    c.auc += (c.points[k].fpr - c.points[k - 1].fpr) * 0.5 * (c.points[k].tpr + c.points[k - 1].tpr);
  }
  return c;
}

double RocCurve::TprAt(double fpr) const {
  if (points.empty()) return 0.0;
  for (size_t k = 1; k < points.size(); ++k) {
    if (points[k].fpr >= fpr) {
      const RocPoint& a = points[k - 1];
      const RocPoint& b = points[k];
      if (b.fpr == a.fpr) return b.tpr;
      return a.tpr + (b.tpr - a.tpr) * (fpr - a.fpr) / (b.fpr - a.fpr);
    }
  }
  return points.back().tpr;
}

std::vector<RocPoint> Thin(const std::vector<RocPoint>& points, size_t max_points) {
  if (points.size() <= max_points || max_points < 2) return points;
  std::vector<RocPoint> out;
  const double step = static_cast<double>(points.size() - 1) / static_cast<double>(max_points - 1);
  for (size_t k = 0; k < max_points; ++k) out.push_back(points[static_cast<size_t>(std::lround(k * step))]);
  out.back() = points.back();
  return out;
}

}  // namespace tb
