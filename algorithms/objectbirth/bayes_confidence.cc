#include "algorithms/objectbirth/bayes_confidence.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tb::objectbirth {

void BayesParams::ValidateOrThrow() const {
  auto open01 = [](const char* field, double v) {
    if (!(v > 0.0 && v < 1.0))
      throw std::invalid_argument(std::string("BayesParams.") + field + ": expected a value in (0, 1), got " +
                                  std::to_string(v));
  };
  open01("alpha", alpha);
  open01("beta", beta);
  open01("gamma", gamma);
  if (window < 1)
    throw std::invalid_argument("BayesParams.window: expected >= 1 frames, got " + std::to_string(window));
  if (!(keep >= 0.0 && keep <= 1.0))
    throw std::invalid_argument("BayesParams.keep: expected a value in [0, 1], got " + std::to_string(keep));
}

double BayesPosterior(int n, int m, const BayesParams& p) {
  if (n < 0 || m < 0 || m > n)
    throw std::invalid_argument("BayesPosterior: expected 0 <= m <= n, got n = " + std::to_string(n) +
                                ", m = " + std::to_string(m));
  // In logs, so long histories do not underflow.
  const double a = m * std::log(p.beta) + (n - m) * std::log1p(-p.beta) + std::log(p.alpha);
  const double b = m * std::log(p.gamma) + (n - m) * std::log1p(-p.gamma) + std::log1p(-p.alpha);
  return 1.0 / (1.0 + std::exp(b - a));
}

}  // namespace tb::objectbirth
