// Tests of beams/superellipse_section.hpp (docs/formulation.md (3.2)–(3.5),
// (2.15)–(2.17)): ρ(θ) and c(θ) derivatives (3.3), (3.4) by finite differences and by
// the local expansion at θ = kπ/2, the section constants (2.15) against closed forms
// (circle, ellipse, rectangle limit) and independent quadrature, the numeric torsion
// constant (2.16), (2.17) against the exact ellipse value and the rectangle series,
// the bounding radius (3.5), and argument validation.
#include "beams/superellipse_section.hpp"
#include "tests/support/finite_difference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace bc {
namespace {

constexpr double pi = std::numbers::pi;
const std::vector<double> exponents = {2.0, 2.5, 3.0, 10.0, 20.0};

// The shared checker's five-point difference of f at x.
template <class F>
auto five_point_difference(const F& f, double x, double step) {
  return test_support::derivative([&](double t) { return f(x + t); }, step,
                                  test_support::Stencil::five_point);
}

// Distance of θ from the nearest multiple of π/2.
double distance_to_axis(double theta) { return std::abs(std::remainder(theta, 0.5 * pi)); }

// θ values spread over [−2π, 2π] (seeded) plus the diagonals.
std::vector<double> generic_angles() {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> uniform(-2.0 * pi, 2.0 * pi);
  std::vector<double> angles = {0.25 * pi, 0.75 * pi, -0.25 * pi, 1.25 * pi};
  for (int k = 0; k < 300; ++k) angles.push_back(uniform(rng));
  return angles;
}

// Saint-Venant constant of a 2a × 2b rectangle (exact series), a ≥ b:
// J = (2a)(2b)³/3 [1 − (192/π⁵)(b/a) Σ_{k odd} tanh(kπa/(2b))/k⁵].
double rectangle_torsion_constant(double a, double b) {
  if (a < b) std::swap(a, b);
  double sum = 0.0;
  for (int k = 1; k < 10001; k += 2) {
    const double term = std::tanh(k * pi * a / (2.0 * b)) / std::pow(k, 5);
    sum += term;
    if (term < 1e-18 * sum) break;
  }
  return 2.0 * a * std::pow(2.0 * b, 3) / 3.0 * (1.0 - 192.0 / std::pow(pi, 5) * (b / a) * sum);
}

TEST(SuperellipseRho, DerivativesMatchFiniteDifferencesAwayFromTheAxes) {
  // Away from θ = kπ/2, ρ is smooth for every n: all three derivatives are
  // checked, each against a five-point difference of the one below it.
  for (const double n : exponents) {
    const SuperellipseSection section(1.0, 1.0, n);
    const double step = 1e-4;
    auto value = [&](double t) { return section.rho(t).value; };
    auto d1 = [&](double t) { return section.rho(t).d1; };
    auto d2 = [&](double t) { return section.rho(t).d2; };
    for (const double theta : generic_angles()) {
      if (distance_to_axis(theta) < 1e-2) continue;
      const ThetaDerivatives r = section.rho(theta);
      EXPECT_NEAR(r.d1, five_point_difference(value, theta, step),
                  1e-9 * std::max(1.0, std::abs(r.d1)))
          << "n " << n << " theta " << theta;
      EXPECT_NEAR(r.d2, five_point_difference(d1, theta, step),
                  1e-9 * std::max(1.0, std::abs(r.d2)))
          << "n " << n << " theta " << theta;
      EXPECT_NEAR(r.d3, five_point_difference(d2, theta, step),
                  1e-8 * std::max(1.0, std::abs(r.d3)))
          << "n " << n << " theta " << theta;
    }
  }
}

TEST(SuperellipseRho, ValuesAtTheAxesAndDiagonalsAreExact) {
  for (const double n : exponents) {
    const SuperellipseSection section(2.0, 0.5, n);
    // ρ has period π/2 and is even about every axis: ρ = 1, ρ' = 0, ρ''' = 0 there;
    // ρ'' = 1 for n > 2 (ρ ≈ sec θ − |tan θ|ⁿ/n) and 0 for the circle parameter n = 2.
    const ThetaDerivatives at_zero = section.rho(0.0);
    EXPECT_EQ(at_zero.value, 1.0) << "n " << n;
    EXPECT_EQ(at_zero.d1, 0.0) << "n " << n;
    EXPECT_EQ(at_zero.d2, n == 2.0 ? 0.0 : 1.0) << "n " << n;
    EXPECT_EQ(at_zero.d3, 0.0) << "n " << n;
    for (int k = -4; k <= 4; ++k) {
      const ThetaDerivatives r = section.rho(0.5 * pi * k);
      EXPECT_NEAR(r.value, 1.0, 1e-15) << "n " << n << " k " << k;
      EXPECT_NEAR(r.d1, 0.0, 1e-15) << "n " << n << " k " << k;
      // cos(kπ/2) in double is ~1e-16, not 0: for n = 2.5 that shifts ρ'' by (n−1)|cos|^(n−2).
      EXPECT_NEAR(r.d2, n == 2.0 ? 0.0 : 1.0, n == 2.5 ? 1e-7 : 1e-14) << "n " << n << " k " << k;
      EXPECT_TRUE(std::isfinite(r.d3)) << "n " << n << " k " << k;
    }
    // Diagonal: ρ(π/4) = 2^(1/2 − 1/n), and ρ is even about it, so ρ' = ρ''' = 0.
    const ThetaDerivatives diagonal = section.rho(0.25 * pi);
    EXPECT_NEAR(diagonal.value, std::pow(2.0, 0.5 - 1.0 / n), 1e-15) << "n " << n;
    EXPECT_NEAR(diagonal.d1, 0.0, 1e-13) << "n " << n;
    EXPECT_NEAR(diagonal.d3, 0.0, 1e-12 * n * n * n) << "n " << n;
  }
}

TEST(SuperellipseRho, NearTheAxesTheDerivativesFollowTheLocalExpansion) {
  // With t = θ − kπ/2: ρ = sec t (1 + |tan t|ⁿ)^(−1/n), so with
  // sec t = 1 + t²/2 + 5t⁴/24 + 61t⁶/720 and |tan t|ⁿ = |t|ⁿ (1 + n t²/3 + …):
  //   ρ = sec t − |t|ⁿ/n − q |t|ⁿ⁺² + (n+1)/(2n²) |t|²ⁿ + …,   q = (n/3 + 1/2)/n,
  //   ρ'   = t − sgn(t)|t|ⁿ⁻¹ + (5/6)t³ + …
  //   ρ''  = 1 − (n−1)|t|ⁿ⁻² + (5/2)t² + …
  //   ρ''' = −(n−1)(n−2) sgn(t)|t|ⁿ⁻³ + 5t + …
  // (for n = 2 all of it sums to ρ ≡ 1). The tolerances are twice the first
  // omitted terms plus rounding. This checks the non-smooth terms, where finite
  // differences are weak, directly.
  for (const double n : exponents) {
    const SuperellipseSection section(1.0, 1.0, n);
    const double q = (n / 3.0 + 0.5) / n;
    for (int k = -3; k <= 4; ++k) {
      for (const double offset :
           {1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6, 1e-4, -1e-4, 1e-3, -1e-3}) {
        const double theta = 0.5 * pi * k + offset;
        // sin t from accurately computed trigonometric values (no cancellation).
        const int quadrant = ((k % 4) + 4) % 4;
        const double sin_t = quadrant == 0   ? std::sin(theta)
                             : quadrant == 1 ? -std::cos(theta)
                             : quadrant == 2 ? -std::sin(theta)
                                             : std::cos(theta);
        const double t = std::asin(sin_t);
        const double abs_t = std::abs(t);
        const double sign_t = t > 0.0 ? 1.0 : -1.0;
        const ThetaDerivatives r = section.rho(theta);
        if (n == 2.0) {
          EXPECT_NEAR(r.value, 1.0, 1e-15);
          EXPECT_NEAR(r.d1, 0.0, 1e-15);
          EXPECT_NEAR(r.d2, 0.0, 1e-15);
          EXPECT_NEAR(r.d3, 0.0, 1e-15);
          continue;
        }
        auto power = [abs_t](double e) { return std::pow(abs_t, e); };
        const double expected1 = t - sign_t * power(n - 1.0) + 5.0 / 6.0 * t * t * t;
        const double expected2 = 1.0 - (n - 1.0) * power(n - 2.0) + 2.5 * t * t;
        const double expected3 = -(n - 1.0) * (n - 2.0) * sign_t * power(n - 3.0) + 5.0 * t;
        const double omitted1 = 61.0 / 120.0 * power(5.0) + q * (n + 2.0) * power(n + 1.0) +
                                (n + 1.0) / n * power(2.0 * n - 1.0);
        const double omitted2 = 61.0 / 24.0 * power(4.0) + q * (n + 2.0) * (n + 1.0) * power(n) +
                                (n + 1.0) * (2.0 * n - 1.0) / n * power(2.0 * n - 2.0);
        const double omitted3 =
            61.0 / 6.0 * power(3.0) + q * (n + 2.0) * (n + 1.0) * n * power(n - 1.0) +
            (n + 1.0) * (2.0 * n - 1.0) * (2.0 * n - 2.0) / n * power(2.0 * n - 3.0);
        EXPECT_NEAR(r.d1, expected1, 1e-15 + 1e-14 * std::abs(expected1) + 2.0 * omitted1)
            << "n " << n << " theta " << theta;
        EXPECT_NEAR(r.d2, expected2, 1e-15 + 2.0 * omitted2) << "n " << n << " theta " << theta;
        EXPECT_NEAR(r.d3, expected3, 1e-15 + 1e-14 * std::abs(expected3) + 2.0 * omitted3)
            << "n " << n << " theta " << theta;
      }
    }
  }
}

TEST(SuperellipseRho, DerivativesMatchFiniteDifferencesAcrossTheAxes) {
  // Stencils straddling θ = kπ/2. ρ is C² there with ρ'' only Hölder-continuous
  // of order n − 2 (the term (n−1)|t|ⁿ⁻²), so the differences carry an error of
  // about step^(n−1) (for ρ') and step^(n−2) (for ρ''); the tolerances say so.
  // ρ''' is checked only for n ≥ 5, where ρ⁗ is bounded.
  const double step = 1e-6;
  for (const double n : exponents) {
    const SuperellipseSection section(1.0, 1.0, n);
    auto value = [&](double t) { return section.rho(t).value; };
    auto d1 = [&](double t) { return section.rho(t).d1; };
    auto d2 = [&](double t) { return section.rho(t).d2; };
    const double holder_d1 = n > 2.0 ? 4.0 * std::pow(step, n - 1.0) : 0.0;
    const double holder_d2 = n > 2.0 ? 4.0 * std::pow(step, n - 2.0) : 0.0;
    for (int k = -4; k <= 4; ++k) {
      for (const double offset : {0.0, 1e-12, -1e-12, 1e-9, -1e-9, 3e-7, -3e-7}) {
        const double theta = 0.5 * pi * k + offset;
        const ThetaDerivatives r = section.rho(theta);
        EXPECT_NEAR(r.d1, five_point_difference(value, theta, step), 1e-9 + holder_d1)
            << "n " << n << " theta " << theta;
        EXPECT_NEAR(r.d2, five_point_difference(d1, theta, step), 1e-8 + holder_d2)
            << "n " << n << " theta " << theta;
        if (n >= 5.0) {
          EXPECT_NEAR(r.d3, five_point_difference(d2, theta, step), 1e-7)
              << "n " << n << " theta " << theta;
        }
      }
    }
  }
}

TEST(SuperellipseRho, LargeExponentsStayFinite) {
  for (const double n : {200.0, 2000.0, 1e5}) {
    const SuperellipseSection section(1.0, 1.0, n);
    for (const double theta : generic_angles()) {
      const ThetaDerivatives r = section.rho(theta);
      EXPECT_TRUE(std::isfinite(r.value) && std::isfinite(r.d1) && std::isfinite(r.d2) &&
                  std::isfinite(r.d3))
          << "n " << n << " theta " << theta;
      // Near-square: ρ → 1 / max(|cos θ|, |sin θ|) from below.
      const double limit = 1.0 / std::max(std::abs(std::cos(theta)), std::abs(std::sin(theta)));
      EXPECT_LE(r.value, limit * (1.0 + 1e-15));
      EXPECT_GE(r.value, limit * std::pow(2.0, -1.0 / n) * (1.0 - 1e-15));
    }
  }
}

TEST(SuperellipsePoint, LiesOnTheCurveAndRunsCounterClockwise) {
  for (const double n : exponents) {
    const SuperellipseSection section(0.3, 0.12, n);
    for (const double theta : generic_angles()) {
      const SectionPoint p = section.point(theta);
      const double level =
          std::pow(std::abs(p.c.x() / 0.3), n) + std::pow(std::abs(p.c.y() / 0.12), n);
      EXPECT_NEAR(level, 1.0, 1e-14) << "n " << n << " theta " << theta;
      EXPECT_EQ(p.c.z(), 0.0);
      EXPECT_EQ(p.c1.z(), 0.0);
      // Polar angle of c is the polar angle of (a cos θ, b sin θ): θ increases counter-clockwise.
      EXPECT_GT(p.c.cross(p.c1).z(), 0.0) << "n " << n << " theta " << theta;
      const double polar = std::atan2(p.c.y() / 0.12, p.c.x() / 0.3);
      EXPECT_NEAR(std::remainder(polar - theta, 2.0 * pi), 0.0, 1e-14);
    }
    const SectionPoint right = section.point(0.0);
    EXPECT_LT((right.c - Eigen::Vector3d(0.3, 0.0, 0.0)).norm(), 1e-16);
    const SectionPoint top = section.point(0.5 * pi);
    EXPECT_LT((top.c - Eigen::Vector3d(0.0, 0.12, 0.0)).norm(), 1e-16);
  }
}

TEST(SuperellipsePoint, DerivativesMatchFiniteDifferences) {
  const double a = 0.3;
  const double b = 0.12;
  const double step = 1e-4;
  for (const double n : exponents) {
    const SuperellipseSection section(a, b, n);
    auto c0 = [&](double t) -> Eigen::Vector3d { return section.point(t).c; };
    auto c1 = [&](double t) -> Eigen::Vector3d { return section.point(t).c1; };
    auto c2 = [&](double t) -> Eigen::Vector3d { return section.point(t).c2; };
    for (const double theta : generic_angles()) {
      if (distance_to_axis(theta) < 1e-2) continue;
      const SectionPoint p = section.point(theta);
      EXPECT_LT((p.c1 - five_point_difference(c0, theta, step)).norm(),
                1e-9 * std::max(a, p.c1.norm()))
          << "n " << n << " theta " << theta;
      EXPECT_LT((p.c2 - five_point_difference(c1, theta, step)).norm(),
                1e-9 * std::max(a, p.c2.norm()))
          << "n " << n << " theta " << theta;
      EXPECT_LT((p.c3 - five_point_difference(c2, theta, step)).norm(),
                1e-8 * std::max(a, p.c3.norm()))
          << "n " << n << " theta " << theta;
    }
  }
}

TEST(SuperellipsePoint, EllipseDerivativesAreTheClosedForm) {
  // n = 2: c = [a cos θ, b sin θ], so c'' = −c and c''' = −c'.
  const SuperellipseSection section(0.4, 0.1, 2.0);
  for (const double theta : generic_angles()) {
    const SectionPoint p = section.point(theta);
    EXPECT_LT((p.c - Eigen::Vector3d(0.4 * std::cos(theta), 0.1 * std::sin(theta), 0.0)).norm(),
              1e-15);
    EXPECT_LT((p.c1 - Eigen::Vector3d(-0.4 * std::sin(theta), 0.1 * std::cos(theta), 0.0)).norm(),
              1e-15);
    EXPECT_LT((p.c2 + p.c).norm(), 1e-15);
    EXPECT_LT((p.c3 + p.c1).norm(), 1e-15);
  }
}

TEST(SuperellipseConstants, CircleAndEllipseClosedForms) {
  const double r = 0.05;
  const SuperellipseSection circle(r, r, 2.0, 0.9);
  EXPECT_NEAR(circle.area(), pi * r * r, 1e-15 * r * r);
  EXPECT_NEAR(circle.inertia_1(), pi * std::pow(r, 4) / 4.0, 1e-15 * std::pow(r, 4));
  EXPECT_NEAR(circle.inertia_2(), pi * std::pow(r, 4) / 4.0, 1e-15 * std::pow(r, 4));
  EXPECT_NEAR(circle.torsion_constant(), pi * std::pow(r, 4) / 2.0, 1e-15 * std::pow(r, 4));
  EXPECT_NEAR(circle.shear_area(), 0.9 * pi * r * r, 1e-15 * r * r);
  EXPECT_NEAR(circle.equivalent_radius(), r, 1e-16);
  EXPECT_EQ(circle.bounding_radius(), r);

  const double a = 0.2;
  const double b = 0.05;
  const SuperellipseSection ellipse(a, b, 2.0);
  EXPECT_NEAR(ellipse.area(), pi * a * b, 1e-15 * a * b);
  EXPECT_NEAR(ellipse.inertia_1(), pi * a * b * b * b / 4.0, 1e-15 * a * b * b * b);
  EXPECT_NEAR(ellipse.inertia_2(), pi * a * a * a * b / 4.0, 1e-15 * a * a * a * b);
  const double ellipse_torsion = pi * std::pow(a * b, 3) / (a * a + b * b);
  EXPECT_NEAR(ellipse.torsion_constant(), ellipse_torsion, 1e-15 * ellipse_torsion);
  EXPECT_EQ(ellipse.shear_area(), ellipse.area());
  EXPECT_NEAR(ellipse.equivalent_radius(), std::sqrt(a * b), 1e-16);
  EXPECT_EQ(ellipse.bounding_radius(), a);
  EXPECT_EQ(ellipse.a(), a);
  EXPECT_EQ(ellipse.b(), b);
  EXPECT_EQ(ellipse.n(), 2.0);
  EXPECT_EQ(ellipse.shear_factor(), 1.0);
}

TEST(SuperellipseConstants, GammaFormsMatchQuadratureOfTheBoundary) {
  // Independent: polar sweep x = a r cos θ, y = b r sin θ, r ∈ [0, ρ(θ)]:
  //   A = (ab/2) ∫ρ² dθ,  I1 = (ab³/4) ∫ρ⁴ sin²θ dθ,  I2 = (a³b/4) ∫ρ⁴ cos²θ dθ,
  // by the periodic trapezoidal rule.
  const double a = 0.3;
  const double b = 0.12;
  for (const double n : {2.0, 2.5, 3.0, 4.5, 10.0, 20.0}) {
    const SuperellipseSection section(a, b, n);
    const int points = 20000;
    double sum_area = 0.0;
    double sum_i1 = 0.0;
    double sum_i2 = 0.0;
    for (int k = 0; k < points; ++k) {
      const double theta = 2.0 * pi * k / points;
      const double rho = section.rho(theta).value;
      const double rho4 = std::pow(rho, 4);
      sum_area += rho * rho;
      sum_i1 += rho4 * std::pow(std::sin(theta), 2);
      sum_i2 += rho4 * std::pow(std::cos(theta), 2);
    }
    const double dtheta = 2.0 * pi / points;
    EXPECT_NEAR(section.area() / (0.5 * a * b * sum_area * dtheta), 1.0, 1e-10) << "n " << n;
    EXPECT_NEAR(section.inertia_1() / (0.25 * a * b * b * b * sum_i1 * dtheta), 1.0, 1e-10)
        << "n " << n;
    EXPECT_NEAR(section.inertia_2() / (0.25 * a * a * a * b * sum_i2 * dtheta), 1.0, 1e-10)
        << "n " << n;
  }
}

TEST(SuperellipseConstants, LargeExponentApproachesTheRectangle) {
  // A = 4ab Γ(1+1/n)²/Γ(1+2/n) = 4ab (1 − π²/(6n²) + 2ζ(3)/n³ + …) and
  // I = (4ab³/3) Γ(1+1/n)Γ(1+3/n)/Γ(1+4/n) = (4ab³/3)(1 − π²/(2n²) + 12ζ(3)/n³ + …).
  const double a = 0.3;
  const double b = 0.12;
  double previous_area = 0.0;
  for (const double n : {20.0, 100.0, 1000.0}) {
    const SuperellipseSection section(a, b, n);
    const double rectangle_area = 4.0 * a * b;
    EXPECT_LT(section.area(), rectangle_area);
    EXPECT_NEAR(section.area() / rectangle_area, 1.0 - pi * pi / (6.0 * n * n), 3.0 / (n * n * n))
        << "n " << n;
    EXPECT_LT(section.inertia_1(), 4.0 * a * b * b * b / 3.0);
    EXPECT_LT(section.inertia_2(), 4.0 * a * a * a * b / 3.0);
    const double inertia_ratio = 1.0 - pi * pi / (2.0 * n * n);
    EXPECT_NEAR(section.inertia_1() / (4.0 * a * b * b * b / 3.0), inertia_ratio,
                20.0 / (n * n * n))
        << "n " << n;
    EXPECT_NEAR(section.inertia_2() / (4.0 * a * a * a * b / 3.0), inertia_ratio,
                20.0 / (n * n * n))
        << "n " << n;
    EXPECT_GT(section.area(), previous_area);
    previous_area = section.area();
  }
}

TEST(SuperellipseConstants, BoundingRadiusIsTheLargestDistanceOfTheBoundary) {
  // For n > 2 the farthest point is not an end of a semi-axis: for a square-like
  // section (a = b) it is the diagonal point at 2^(1/2 − 1/n) a.
  EXPECT_NEAR(SuperellipseSection(1.0, 1.0, 4.0).bounding_radius(), std::pow(2.0, 0.25), 1e-15);
  EXPECT_NEAR(SuperellipseSection(1.0, 1.0, 1e6).bounding_radius(), std::sqrt(2.0), 1e-6);
  const double cases[][3] = {{1.0, 1.0, 2.5},   {0.3, 0.12, 2.0}, {0.3, 0.12, 2.001},
                             {0.3, 0.12, 2.5},  {0.3, 0.12, 3.0}, {0.12, 0.3, 10.0},
                             {0.3, 0.12, 20.0}, {1.0, 0.01, 4.0}, {0.3, 0.12, 200.0}};
  for (const auto& c : cases) {
    const SuperellipseSection section(c[0], c[1], c[2]);
    // Dense sampling, then a finer sweep around the best sample.
    const int samples = 50000;
    const double spacing = 2.0 * pi / samples;
    double sampled = 0.0;
    double best_theta = 0.0;
    for (int k = 0; k < samples; ++k) {
      const double distance = section.point(spacing * k).c.norm();
      if (distance > sampled) {
        sampled = distance;
        best_theta = spacing * k;
      }
    }
    for (int k = -5000; k <= 5000; ++k) {
      sampled = std::max(sampled, section.point(best_theta + 2e-4 * spacing * k).c.norm());
    }
    const double radius = section.bounding_radius();
    EXPECT_LE(sampled, radius * (1.0 + 1e-14)) << c[0] << " " << c[1] << " " << c[2];
    EXPECT_GE(sampled, radius * (1.0 - 1e-12)) << c[0] << " " << c[1] << " " << c[2];
    EXPECT_LE(radius, std::hypot(c[0], c[1]));
  }
}

TEST(SuperellipseTorsion, NumericSolveReproducesTheEllipse) {
  for (const auto& [a, b] :
       std::vector<std::pair<double, double>>{{1.0, 1.0}, {0.3, 0.12}, {0.05, 0.2}, {1.0, 0.1}}) {
    const double exact = pi * std::pow(a * b, 3) / (a * a + b * b);
    const double numeric = superellipse_torsion_constant_numeric(a, b, 2.0);
    // Required: 0.5 %. Measured: 1.45e-6 for every aspect ratio (the ellipse is
    // an exact quadratic in grid-scaled coordinates).
    EXPECT_NEAR(numeric / exact, 1.0, 5e-6) << "a " << a << " b " << b;
  }
}

TEST(SuperellipseTorsion, NumericSolveIsSymmetricInTheAxesAndScalesWithTheFourthPower) {
  for (const double n : {2.5, 6.0, 20.0}) {
    const double j = superellipse_torsion_constant_numeric(0.3, 0.12, n);
    const double swapped = superellipse_torsion_constant_numeric(0.12, 0.3, n);
    const double scaled = superellipse_torsion_constant_numeric(3.0, 1.2, n);
    EXPECT_NEAR(swapped / j, 1.0, 2e-5) << "n " << n;
    EXPECT_NEAR(scaled / (1e4 * j), 1.0, 1e-12) << "n " << n;
  }
}

TEST(SuperellipseTorsion, IncreasesWithTheExponentTowardTheRectangle) {
  // The sections are nested (larger n contains smaller n), and torsional rigidity
  // grows with the domain, so J(n) increases to the rectangle value.
  for (const auto& [a, b] :
       std::vector<std::pair<double, double>>{{1.0, 1.0}, {2.0, 1.0}, {0.1, 0.3}}) {
    const double rectangle = rectangle_torsion_constant(a, b);
    double previous = pi * std::pow(a * b, 3) / (a * a + b * b);
    double gap_20 = 0.0;
    double gap_50 = 0.0;
    for (const double n : {2.5, 3.0, 5.0, 10.0, 20.0, 50.0, 200.0}) {
      const double j = SuperellipseSection(a, b, n).torsion_constant();
      EXPECT_GT(j, previous) << "n " << n;
      EXPECT_LT(j, rectangle) << "n " << n;
      previous = j;
      if (n == 20.0) gap_20 = 1.0 - j / rectangle;
      if (n == 50.0) gap_50 = 1.0 - j / rectangle;
    }
    // Measured gaps 1 − J/J_rect: n = 20: 6.7e-4 (1×1), 8.2e-4 (2×1); n = 50: 3.1e-5, 4.0e-5.
    EXPECT_LT(gap_20, 1.2e-3) << "a " << a << " b " << b;
    EXPECT_LT(gap_50, 8e-5) << "a " << a << " b " << b;
  }
  EXPECT_EQ(SuperellipseSection(0.3, 0.1, 4.0).torsion_constant(),
            superellipse_torsion_constant_numeric(0.3, 0.1, 4.0));
}

TEST(SuperellipseTorsion, RectangleSeriesKnownValues) {
  // Square of side 2a: J = 0.1406 (2a)⁴ (Timoshenko & Goodier, k1 = 0.141).
  EXPECT_NEAR(rectangle_torsion_constant(1.0, 1.0) / 16.0, 0.140577, 1e-6);
  // Very thin strip: J → (2a)(2b)³/3 (1 − 0.630 b/a).
  EXPECT_NEAR(rectangle_torsion_constant(100.0, 1.0) / (200.0 * 8.0 / 3.0), 1.0 - 0.6302492 * 0.01,
              1e-8);
}

TEST(SuperellipseSection, InvalidArgumentsThrowWithTheParameterName) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  auto message_of = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  struct Case {
    double a, b, n, k;
    const char* name;
  };
  const std::vector<Case> cases = {{0.0, 1.0, 2.0, 1.0, "a"},
                                   {-1.0, 1.0, 2.0, 1.0, "a"},
                                   {nan, 1.0, 2.0, 1.0, "a"},
                                   {inf, 1.0, 2.0, 1.0, "a"},
                                   {1.0, 0.0, 2.0, 1.0, "b"},
                                   {1.0, -2.0, 2.0, 1.0, "b"},
                                   {1.0, nan, 2.0, 1.0, "b"},
                                   {1.0, 1.0, 1.99, 1.0, "n"},
                                   {1.0, 1.0, 1.0, 1.0, "n"},
                                   {1.0, 1.0, nan, 1.0, "n"},
                                   {1.0, 1.0, inf, 1.0, "n"},
                                   {1.0, 1.0, 2.0, 0.0, "shear_factor"},
                                   {1.0, 1.0, 2.0, -1.0, "shear_factor"},
                                   {1.0, 1.0, 2.0, nan, "shear_factor"}};
  for (const Case& c : cases) {
    const std::string message = message_of([&] { SuperellipseSection(c.a, c.b, c.n, c.k); });
    EXPECT_NE(message.find(std::string("parameter ") + c.name + " "), std::string::npos)
        << "message: '" << message << "'";
  }
  EXPECT_NE(message_of([] { SuperellipseSection(1.0, 1.0, 1.5); }).find(">= 2"), std::string::npos);
  EXPECT_THROW(superellipse_torsion_constant_numeric(-1.0, 1.0, 3.0), std::invalid_argument);
  EXPECT_THROW(superellipse_torsion_constant_numeric(1.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(SuperellipseSection(1e-3, 2e-3, 2.0, 5.0 / 6.0));
}

}  // namespace
}  // namespace bc
