#include "examples/perception_stage/table_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tb::examples {

void TableFilterParams::ValidateOrThrow() const {
  if (!std::isfinite(table_z)) throw std::invalid_argument("TableFilterParams.table_z: expected a finite height");
  if (!std::isfinite(min_height) || !std::isfinite(max_height) || min_height > max_height)
    throw std::invalid_argument(
        "TableFilterParams.min_height/max_height: expected finite values with min <= max, got " +
        std::to_string(min_height) + " > " + std::to_string(max_height));
}

int FilterByTableHeight(const TableFilterParams& params, ReflexInput* input) {
  params.ValidateOrThrow();
  const size_t n = input->primitives.size();
  std::vector<int> new_index(n, -1);  // old index -> new index, -1 if dropped
  ReflexInput out;
  for (size_t k = 0; k < n; ++k) {
    const double h = input->primitives[k].X.z() - params.table_z;
    if (!(h >= params.min_height && h <= params.max_height)) continue;  // NaN heights are dropped too
    new_index[k] = static_cast<int>(out.primitives.size());
    out.primitives.push_back(input->primitives[k]);
    if (k < input->source.size()) out.source.push_back(input->source[k]);
    if (k < input->image_direction.size()) out.image_direction.push_back(input->image_direction[k]);
  }
  for (const auto& [a, b] : input->links) {
    const int na = new_index.at(static_cast<size_t>(a)), nb = new_index.at(static_cast<size_t>(b));
    if (na >= 0 && nb >= 0) out.links.emplace_back(na, nb);
  }
  const int dropped = static_cast<int>(n - out.primitives.size());
  *input = std::move(out);
  return dropped;
}

}  // namespace tb::examples
