// Wilson score interval for a binomial proportion (95 %, z = 1.959964).
// Input: `successes` out of `n` trials (0 <= successes <= n). Output: [lo, hi] within [0, 1].
// n = 0 gives the uninformative {0, 1}. Throws std::invalid_argument on counts out of range.
#pragma once

namespace tb {

struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};

Interval Wilson95(int successes, int n);
// Same with an arbitrary z (two-sided normal quantile), e.g. 2.575829 for 99 %.
Interval WilsonInterval(int successes, int n, double z);

}  // namespace tb
