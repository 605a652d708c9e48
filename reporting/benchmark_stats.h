// What the benchmarks and the timed reports measure with: the calling thread's CPU time (other
// processes on a shared machine do not inflate it), and the median over runs.
#pragma once

#include <time.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tb::reporting {

// CPU time of the calling thread [ms] (CLOCK_THREAD_CPUTIME_ID).
inline double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// The median: the middle value, or the mean of the two middle ones for an even count; NaN if empty.
inline double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace tb::reporting
