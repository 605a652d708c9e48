#include "algorithms/perception/primitive_distance.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tb {

void ModalityWeights::ValidateOrThrow(const char* owner) const {
  const struct {
    const char* name;
    double value;
  } fields[] = {{"orientation", orientation}, {"phase", phase}, {"colour", colour}, {"flow", flow}, {"patch", patch}};
  for (const auto& f : fields) {
    if (!(f.value >= 0) || !std::isfinite(f.value)) {
      std::ostringstream os;
      os << owner << ".weights." << f.name << ": expected a finite value >= 0 (got " << f.value << ")";
      throw std::invalid_argument(os.str());
    }
  }
  if (!(orientation + phase + colour > 0)) {
    throw std::invalid_argument(std::string(owner) +
                                ".weights: orientation + phase + colour must be > 0 (flow may be missing)");
  }
}

double WrapPhase(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

bool SeamFlipped(const Primitive2D& a, const Primitive2D& b) { return std::abs(a.theta - b.theta) > M_PI / 2; }

AlignedAppearance AlignTo(const Primitive2D& a, const Primitive2D& b) {
  if (SeamFlipped(a, b)) return {WrapPhase(-b.phase), b.c_right, b.c_middle, b.c_left};
  return {b.phase, b.c_left, b.c_middle, b.c_right};
}

ModalityDistances ComputeModalityDistances(const Primitive2D& a, const Primitive2D& b, double flow_epsilon) {
  ModalityDistances d;
  double dt = std::abs(a.theta - b.theta);  // both in [0, π)
  if (dt > M_PI / 2) dt = M_PI - dt;
  d.orientation = dt / (M_PI / 2);
  const AlignedAppearance bb = AlignTo(a, b);
  d.phase = std::abs(WrapPhase(a.phase - bb.phase)) / M_PI;
  const double inv = 1.0 / std::sqrt(3.0);
  double c = cv::norm(a.c_left - bb.c_left) * inv + cv::norm(a.c_right - bb.c_right) * inv;
  int n = 2;
  if (a.is_line && b.is_line) {
    c += cv::norm(a.c_middle - bb.c_middle) * inv;
    ++n;
  }
  d.colour = std::min(1.0, c / n);
  if (a.has_flow && b.has_flow) {
    const cv::Point2d na = a.normal();
    cv::Point2d nb = b.normal();
    if (na.dot(nb) < 0) nb = -nb;
    const double fa = a.flow.dot(na), fb = b.flow.dot(nb);
    d.flow = std::abs(fa - fb) / (std::abs(fa) + std::abs(fb) + flow_epsilon);
    d.has_flow = true;
  }
  return d;
}

double CombinedDistance(const ModalityDistances& d, const ModalityWeights& w) {
  double num = w.orientation * d.orientation + w.phase * d.phase + w.colour * d.colour;
  double den = w.orientation + w.phase + w.colour;
  if (d.has_flow) {
    num += w.flow * d.flow;
    den += w.flow;
  }
  if (d.has_patch) {
    num += w.patch * d.patch;
    den += w.patch;
  }
  return den > 0 ? num / den : 1.0;
}

}  // namespace tb
