// Eq. 12 against the posterior table computed from the paper's constants (docs/objectbirth.md).
#include <catch2/catch.hpp>

#include <stdexcept>

#include "algorithms/objectbirth/bayes_confidence.h"

using tb::objectbirth::BayesParams;
using tb::objectbirth::BayesPosterior;

TEST_CASE("eq. 12 reproduces the oracle table for alpha 0.46, beta 0.83, gamma 0.41", "[objectbirth]") {
  // Rows n = 0..5, columns m = 0..n; the table's printed precision (3 decimals, 4 for n = 5, m <= 1).
  const double table[6][6] = {{0.460},
                              {0.197, 0.633},
                              {0.066, 0.332, 0.777},
                              {0.020, 0.125, 0.502, 0.876},
                              {0.006, 0.040, 0.225, 0.671, 0.935},
                              {0.0017, 0.0117, 0.077, 0.370, 0.805, 0.967}};
  for (int n = 0; n <= 5; ++n) {
    for (int m = 0; m <= n; ++m) {
      // n = 3, m = 2: the closed form gives 0.50147, which the table rounds to 0.502 (half-way
      // rounding of 0.5015); allow that last digit there.
      const double tol = (n == 5 && m <= 1) ? 0.00005 : (n == 3 && m == 2) ? 0.001 : 0.0005;
      INFO("n = " << n << ", m = " << m);
      CHECK(BayesPosterior(n, m) == Approx(table[n][m]).margin(tol));
    }
  }
}

TEST_CASE("with the 0.5 cut at n = 5 a primitive survives iff m >= 4", "[objectbirth]") {
  const BayesParams p;
  for (int m = 0; m <= 5; ++m) CHECK((BayesPosterior(5, m, p) >= p.keep) == (m >= 4));
}

TEST_CASE("eq. 12 against its closed form for other constants, no underflow for long histories", "[objectbirth]") {
  BayesParams p;
  p.alpha = 0.3, p.beta = 0.9, p.gamma = 0.2;
  const double a = 0.9 * 0.9 * 0.1 * 0.3, b = 0.2 * 0.2 * 0.8 * 0.7;  // n = 3, m = 2
  CHECK(BayesPosterior(3, 2, p) == Approx(a / (a + b)).epsilon(1e-12));
  CHECK(BayesPosterior(2000, 2000, p) == Approx(1.0));
  CHECK(BayesPosterior(2000, 0, p) == Approx(0.0).margin(1e-12));
}

TEST_CASE("bad counts and constants are named errors", "[objectbirth]") {
  CHECK_THROWS_AS(BayesPosterior(2, 3), std::invalid_argument);
  CHECK_THROWS_AS(BayesPosterior(-1, 0), std::invalid_argument);
  BayesParams p;
  p.beta = 1.0;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("BayesParams.beta"));
  p = BayesParams{};
  p.window = 0;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("BayesParams.window"));
}
