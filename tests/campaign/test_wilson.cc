// Wilson 95 % score interval against hand-computed values: with z^2 = 3.841459,
// centre = (p + z^2/2n) / (1 + z^2/n), half = z/(1 + z^2/n) * sqrt(p(1-p)/n + z^2/4n^2).
// 5/10 -> [0.2366, 0.7634] is also the value in the usual published tables.
#include "campaign/wilson.h"

#include <catch2/catch.hpp>
#include <stdexcept>

using tb::Wilson95;

TEST_CASE("Wilson95 matches hand-computed intervals", "[campaign][wilson]") {
  struct Case {
    int k, n;
    double lo, hi;
  };
  const Case cases[] = {
      {0, 10, 0.0, 0.277533},       // lo = 0, hi = 2 * (z^2/20) / (1 + z^2/10)
      {5, 10, 0.236593, 0.763407},  // symmetric about 0.5
      {10, 10, 0.722467, 1.0},      // mirror of 0/10
      {1, 3, 0.061492, 0.792340},  {7, 20, 0.181192, 0.567146},
  };
  for (const auto& c : cases) {
    INFO(c.k << "/" << c.n);
    const tb::Interval iv = Wilson95(c.k, c.n);
    CHECK(iv.lo == Approx(c.lo).margin(1e-4));
    CHECK(iv.hi == Approx(c.hi).margin(1e-4));
  }
}

TEST_CASE("Wilson95 of no trials is the whole unit interval", "[campaign][wilson]") {
  const tb::Interval iv = Wilson95(0, 0);
  CHECK(iv.lo == 0.0);
  CHECK(iv.hi == 1.0);
}

TEST_CASE("Wilson95 symmetry: k/n mirrors (n-k)/n", "[campaign][wilson]") {
  for (int n = 1; n <= 30; ++n) {
    for (int k = 0; k <= n; ++k) {
      const tb::Interval a = Wilson95(k, n), b = Wilson95(n - k, n);
      CHECK(a.lo == Approx(1.0 - b.hi).margin(1e-12));
      CHECK(a.lo <= static_cast<double>(k) / n);
      CHECK(a.hi >= static_cast<double>(k) / n);
    }
  }
}

TEST_CASE("Wilson95 rejects impossible counts", "[campaign][wilson]") {
  CHECK_THROWS_AS(Wilson95(4, 3), std::invalid_argument);
  CHECK_THROWS_AS(Wilson95(-1, 3), std::invalid_argument);
}
