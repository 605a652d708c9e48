#include "campaign/wilson.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tb {

Interval WilsonInterval(int successes, int n, double z) {
  if (n < 0 || successes < 0 || successes > n)
    throw std::invalid_argument("Wilson interval: expected 0 <= successes <= n, got " + std::to_string(successes) +
                                "/" + std::to_string(n));
  if (n == 0) return {0.0, 1.0};
  const double nn = n;
  const double p = successes / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // The formula gives exactly 0 / 1 at the extremes only up to rounding; pin them.
  Interval out{std::max(0.0, centre - half), std::min(1.0, centre + half)};
  if (successes == 0) out.lo = 0.0;
  if (successes == n) out.hi = 1.0;
  return out;
}

Interval Wilson95(int successes, int n) { return WilsonInterval(successes, n, 1.959964); }

}  // namespace tb
