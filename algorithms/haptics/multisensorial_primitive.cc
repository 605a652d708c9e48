#include "algorithms/haptics/multisensorial_primitive.h"

#include <algorithm>
#include <cmath>

namespace tb::haptics {

double NormalDisagreement(const VisualMono& mono, const TactilePrimitive& tactile) {
  const double nm = mono.n.norm() * tactile.n.norm();
  if (!(nm > 0.0)) {
    return std::nan("");
  }
  const double c = std::min(1.0, std::abs(mono.n.dot(tactile.n)) / nm);
  return std::acos(c);
}

double OffsetAlongNormal(const VisualMono& mono, const TactilePrimitive& tactile) {
  const double len = mono.n.norm();
  if (!(len > 0.0)) {
    return std::nan("");
  }
  return (tactile.X - mono.M).dot(mono.n) / len;
}

}  // namespace tb::haptics
