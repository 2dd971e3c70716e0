// Exact gap of two unbounded straight superelliptical prisms ((4.19)–(4.21)); see the
// header.
#include "tests/support/prism_gap_oracle.hpp"

#include "formulations/search/convex_distance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bc::test_support {

Vec3 section_support(const StraightPrism& prism, const Vec3& v, double* theta) {
  const Eigen::Vector2d local = superellipse_support(
      prism.a, prism.b, prism.n, prism.frame.col(0).dot(v), prism.frame.col(1).dot(v));
  if (theta != nullptr) {
    const double angle = std::atan2(local.y() / prism.b, local.x() / prism.a);
    *theta = angle < 0.0 ? angle + 2.0 * std::numbers::pi : angle;
  }
  return prism.frame.col(0) * local.x() + prism.frame.col(1) * local.y();
}

namespace {

// φ(v) of (4.19).
double slab(const StraightPrism& a, const StraightPrism& b, const Vec3& v) {
  return v.dot(b.centre - a.centre) - v.dot(section_support(a, v)) - v.dot(section_support(b, v));
}

}  // namespace

PrismGapReference crossing_prism_gap(const StraightPrism& a, const StraightPrism& b) {
  const Vec3 ta = a.frame.col(2);
  const Vec3 tb = b.frame.col(2);
  Vec3 m = ta.cross(tb).normalized();
  const Vec3 delta = b.centre - a.centre;
  if (m.dot(delta) < 0.0) m = -m;
  PrismGapReference out;
  out.direction = m;
  const Vec3 pa = section_support(a, m, &out.theta_a);
  const Vec3 pb = section_support(b, -m, &out.theta_b);
  out.gap = m.dot(delta) - m.dot(pa) + m.dot(pb);
  // Γ_B − Γ_A = w + z_B t_B − z_A t_A ∥ m, w = Δ + p_B − p_A: z_A t_A − z_B t_B is the
  // component of w in the plane of the axes (the component along m is the gap).
  const Vec3 w = delta + pb - pa;
  Eigen::Matrix<double, 3, 2> axes;
  axes.col(0) = ta;
  axes.col(1) = -tb;
  const Eigen::Vector2d z = axes.colPivHouseholderQr().solve(w - w.dot(m) * m);
  out.zeta_a = z[0] / a.half_length;
  out.zeta_b = z[1] / b.half_length;
  return out;
}

PrismGapReference parallel_prism_gap(const StraightPrism& a, const StraightPrism& b, int samples) {
  const Vec3 e1 = a.frame.col(0);
  const Vec3 e2 = a.frame.col(1);
  const auto phi = [&](double psi) { return slab(a, b, std::cos(psi) * e1 + std::sin(psi) * e2); };
  const double step = 2.0 * std::numbers::pi / samples;
  std::vector<double> values(samples);
  for (int k = 0; k < samples; ++k) values[k] = phi(k * step);
  std::vector<double> maxima_psi, maxima_value;
  for (int k = 0; k < samples; ++k) {
    const double left = values[(k + samples - 1) % samples];
    const double right = values[(k + 1) % samples];
    if (!(values[k] >= left && values[k] > right)) continue;
    // Golden-section refinement on [ψ_k − step, ψ_k + step], which holds the maximum.
    const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
    double lo = (k - 1) * step;
    double hi = (k + 1) * step;
    double x1 = hi - ratio * (hi - lo);
    double x2 = lo + ratio * (hi - lo);
    double f1 = phi(x1);
    double f2 = phi(x2);
    for (int it = 0; it < 80 && hi - lo > 1e-15; ++it) {
      if (f1 < f2) {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + ratio * (hi - lo);
        f2 = phi(x2);
      } else {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - ratio * (hi - lo);
        f1 = phi(x1);
      }
    }
    const double psi = f1 > f2 ? x1 : x2;
    maxima_psi.push_back(psi);
    maxima_value.push_back(std::max({f1, f2, values[k]}));
  }
  PrismGapReference out;
  const auto best = std::max_element(maxima_value.begin(), maxima_value.end());
  const std::size_t index = static_cast<std::size_t>(best - maxima_value.begin());
  out.gap = *best;
  out.direction = std::cos(maxima_psi[index]) * e1 + std::sin(maxima_psi[index]) * e2;
  section_support(a, out.direction, &out.theta_a);
  section_support(b, -out.direction, &out.theta_b);
  for (std::size_t k = 0; k < maxima_value.size(); ++k) {
    if (k != index) out.other_maxima.push_back(maxima_value[k]);
  }
  return out;
}

}  // namespace bc::test_support
