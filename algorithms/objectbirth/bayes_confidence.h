// Bayesian confidence of an accumulated 3D primitive (docs/objectbirth.md, "Confidence").
// A primitive that has been predicted in n frames and confirmed in m of them has the posterior
//   p(Π | μ) = β^m (1−β)^(n−m) α / [β^m (1−β)^(n−m) α + γ^m (1−γ)^(n−m) (1−α)]
// with α the prior that a stereo hypothesis is correct, β the chance a correct one is confirmed in a
// frame and γ the chance a wrong one is. Only the first `window` predictions count; then the value is
// frozen and the primitive is forgotten if it is below `keep`.
#pragma once

namespace tb::objectbirth {

struct BayesParams {
  double alpha = 0.46;  // prior p(Π) (the paper's measured value)
  double beta = 0.83;   // p(μ=1 | Π)
  double gamma = 0.41;  // p(μ=1 | ¬Π)
  int window = 5;       // predictions that count, then frozen
  double keep = 0.5;    // frozen below this: forgotten (the paper gives no value: m >= 4 of 5 survives)
  // Throws std::invalid_argument naming "BayesParams.<field>" and the expected range.
  void ValidateOrThrow() const;
};

// The posterior after m confirmations in n predictions (0 <= m <= n). Throws std::invalid_argument
// for m < 0, n < 0 or m > n.
double BayesPosterior(int n, int m, const BayesParams& params = {});

}  // namespace tb::objectbirth
