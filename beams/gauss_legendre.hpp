// Gauss–Legendre quadrature on [−1, 1] with n points (exact for polynomials of
// degree 2n − 1): nodes are the roots of the Legendre polynomial P_n, found by
// Newton's method from the Chebyshev-like start cos(π (i − ¼)/(n + ½)), weights
// 2 / ((1 − x²) P_n'(x)²). Used by the line-to-line and node-to-surface contact
// integrations (docs/formulation.md §10, §11).
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace bc {

struct GaussRule {
  std::vector<double> points;   ///< ascending, in (−1, 1)
  std::vector<double> weights;  ///< summing to 2
};

/// The n-point Gauss–Legendre rule, 1 ≤ n ≤ 64 (std::invalid_argument otherwise).
inline GaussRule gauss_legendre(int n) {
  if (n < 1 || n > 64) {
    throw std::invalid_argument("gauss_legendre: need 1 to 64 points, got " + std::to_string(n));
  }
  GaussRule rule;
  rule.points.resize(n);
  rule.weights.resize(n);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      // P_n(x) and P_n'(x) by the three-term recurrence.
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double pn = n == 1 ? x : p1;
      const double pn_minus_1 = n == 1 ? 1.0 : p0;
      derivative = n * (x * pn - pn_minus_1) / (x * x - 1.0);
      const double step = pn / derivative;
      x -= step;
      if (std::abs(step) <= 1e-16) break;
    }
    const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
    rule.points[n - 1 - i] = x;
    rule.points[i] = -x;
    rule.weights[i] = rule.weights[n - 1 - i] = weight;
  }
  return rule;
}

}  // namespace bc
