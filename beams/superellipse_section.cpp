// Superelliptical cross-section: boundary curve and section constants
// (docs/formulation.md (3.1)–(3.5), (2.15)–(2.18)). See superellipse_section.hpp for the
// formulas.
#include "beams/superellipse_section.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace bc {

namespace {

void require_parameter(const char* context, bool ok, const char* name, double value,
                       const char* expected) {
  if (ok) return;
  std::ostringstream message;
  message << context << ": parameter " << name << " = " << value << " is invalid; expected "
          << expected;
  throw std::invalid_argument(message.str());
}

// Exact Saint-Venant constant of the ellipse with semi-axes a, b.
double ellipse_torsion_constant(double a, double b) {
  return std::numbers::pi * a * a * a * b * b * b / (a * a + b * b);
}

// Boundary abscissa x_b(y) = a (1 − |y/b|ⁿ)^(1/n) of the first quadrant.
double boundary_x(double a, double b, double n, double y) {
  const double t = std::min(1.0, std::abs(y) / b);
  return a * std::pow(std::max(0.0, 1.0 - std::pow(t, n)), 1.0 / n);
}

// One finite-difference solve of the Prandtl stress function on the first
// quadrant [0, a] × [0, b] with `cells` cells along x and along y (spacings
// a/cells, b/cells). Returns J = 2 ∫φ dA over the whole section.
//
// 1. Unknowns: grid nodes strictly inside the section whose distances to the
//    boundary along +x and +y both exceed a tiny fraction of the spacing (nodes
//    closer than that are taken as boundary nodes, φ = 0, an O(1e-9 h) change).
// 2. Each unknown gets the Shortley–Weller five-point stencil
//      φ_xx ≈ 2/(h⁻+h⁺) [ (φ⁺ − φ)/h⁺ − (φ − φ⁻)/h⁻ ]
//    whose +x / +y arm h⁺ ends on the curved boundary (φ = 0) when the grid
//    neighbour is not an unknown. The −x / −y neighbour of an unknown is always
//    an unknown (both boundary distances only grow towards the axes); on the axes x = 0 and y = 0
//    the symmetry φ(−x) = φ(x) mirrors the +arm, giving 2(φ⁺ − φ)/h⁺².
//    The scheme is second-order accurate in the maximum norm.
// 3. ∇²φ = −2 is solved with a sparse LU factorization (the stencil is not
//    symmetric at cut cells).
// 4. ∫φ dA over the quadrant: along each grid row the trapezoidal rule over the
//    unknowns and the last, shorter interval to the boundary point x_b(y) where
//    φ = 0; then the trapezoidal rule over the rows (the row at y = b has zero
//    length). At x = 0 and y = 0 the even symmetry of φ makes the trapezoidal
//    end correction vanish, and the cut end is second order, so the quadrature
//    is second order like the solve: J_h − J ≈ C h² (measured: the error drops
//    by 4.0 per halving of h), which the Richardson step removes.
double torsion_constant_on_grid(double a, double b, double n, int cells) {
  const double hx = a / cells;
  const double hy = b / cells;
  const int nodes_per_line = cells + 1;
  const double min_arm_fraction = 1e-9;

  auto node_id = [nodes_per_line](int i, int j) { return j * nodes_per_line + i; };
  std::vector<int> unknown_index(static_cast<std::size_t>(nodes_per_line * nodes_per_line), -1);
  std::vector<double> row_boundary_x(static_cast<std::size_t>(nodes_per_line));
  std::vector<double> column_boundary_y(static_cast<std::size_t>(nodes_per_line));
  for (int k = 0; k < nodes_per_line; ++k) {
    row_boundary_x[static_cast<std::size_t>(k)] = boundary_x(a, b, n, k * hy);
    column_boundary_y[static_cast<std::size_t>(k)] = boundary_x(b, a, n, k * hx);
  }

  int unknowns = 0;
  for (int j = 0; j < nodes_per_line; ++j) {
    for (int i = 0; i < nodes_per_line; ++i) {
      const double gap_x = row_boundary_x[static_cast<std::size_t>(j)] - i * hx;
      const double gap_y = column_boundary_y[static_cast<std::size_t>(i)] - j * hy;
      if (gap_x > min_arm_fraction * hx && gap_y > min_arm_fraction * hy) {
        unknown_index[static_cast<std::size_t>(node_id(i, j))] = unknowns++;
      }
    }
  }

  auto index_of = [&](int i, int j) -> int {
    if (i >= nodes_per_line || j >= nodes_per_line) return -1;
    return unknown_index[static_cast<std::size_t>(node_id(i, j))];
  };

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(unknowns) * 5);
  // Adds the stencil of one direction to the equation of unknown `row`: `step`
  // is the grid spacing, `gap` the distance to the boundary
  // along the + direction, `plus`/`minus` the neighbour unknowns (−1: none).
  auto add_direction = [&](int row, bool on_symmetry_axis, double step, double gap, int plus,
                           int minus) {
    const double arm_plus = plus >= 0 ? step : std::min(step, gap);
    if (on_symmetry_axis) {
      const double c = 2.0 / (arm_plus * arm_plus);
      triplets.emplace_back(row, row, c);
      if (plus >= 0) triplets.emplace_back(row, plus, -c);
      return;
    }
    const double arm_minus = step;
    const double c_plus = 2.0 / (arm_plus * (arm_minus + arm_plus));
    const double c_minus = 2.0 / (arm_minus * (arm_minus + arm_plus));
    triplets.emplace_back(row, row, c_plus + c_minus);
    if (plus >= 0) triplets.emplace_back(row, plus, -c_plus);
    triplets.emplace_back(row, minus, -c_minus);
  };

  for (int j = 0; j < nodes_per_line; ++j) {
    for (int i = 0; i < nodes_per_line; ++i) {
      const int row = index_of(i, j);
      if (row < 0) continue;
      const double gap_x = row_boundary_x[static_cast<std::size_t>(j)] - i * hx;
      const double gap_y = column_boundary_y[static_cast<std::size_t>(i)] - j * hy;
      add_direction(row, i == 0, hx, gap_x, index_of(i + 1, j), i > 0 ? index_of(i - 1, j) : -1);
      add_direction(row, j == 0, hy, gap_y, index_of(i, j + 1), j > 0 ? index_of(i, j - 1) : -1);
    }
  }

  Eigen::SparseMatrix<double> negative_laplacian(unknowns, unknowns);
  negative_laplacian.setFromTriplets(triplets.begin(), triplets.end());
  negative_laplacian.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> solver;
  solver.compute(negative_laplacian);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error(
        "superellipse_torsion_constant_numeric: sparse LU factorization failed");
  }
  const Eigen::VectorXd phi = solver.solve(Eigen::VectorXd::Constant(unknowns, 2.0));

  double quadrant_integral = 0.0;
  for (int j = 0; j < nodes_per_line; ++j) {
    const double x_end = row_boundary_x[static_cast<std::size_t>(j)];
    double row_integral = 0.0;
    double last_x = 0.0;
    double last_value = 0.0;
    for (int i = 0; i < nodes_per_line; ++i) {
      const int k = index_of(i, j);
      if (k < 0) break;
      const double value = phi[k];
      if (i > 0) row_integral += 0.5 * hx * (last_value + value);
      last_x = i * hx;
      last_value = value;
    }
    // φ = 0 at the boundary point, or at the next grid node if that node was
    // taken as a boundary node (step 1).
    const double x_stop = std::min(x_end, last_x + hx);
    if (index_of(0, j) >= 0) row_integral += 0.5 * (x_stop - last_x) * last_value;
    const double weight = (j == 0 || j == cells) ? 0.5 * hy : hy;
    quadrant_integral += weight * row_integral;
  }
  return 2.0 * 4.0 * quadrant_integral;
}

}  // namespace

double superellipse_torsion_constant_numeric(double a, double b, double n) {
  const char* context = "superellipse_torsion_constant_numeric";
  require_parameter(context, std::isfinite(a) && a > 0.0, "a", a, "a finite value > 0");
  require_parameter(context, std::isfinite(b) && b > 0.0, "b", b, "a finite value > 0");
  require_parameter(context, std::isfinite(n) && n >= 2.0, "n", n, "a finite value >= 2");
  // Second-order scheme: J_h = J + C h² + o(h²), so (4 J_{h/2} − J_h) / 3
  // removes the leading error term. With 32 and 64 cells per quadrant side the
  // extrapolated J is within 1.5e-6 (relative) of the exact ellipse value and
  // within ~1.3e-5 of a 128/256-cell extrapolation for 2 ≤ n ≤ 50 and aspect
  // ratios up to 8, at about 10 ms per call.
  const int coarse_cells = 32;
  const double j_coarse = torsion_constant_on_grid(a, b, n, coarse_cells);
  const double j_fine = torsion_constant_on_grid(a, b, n, 2 * coarse_cells);
  return (4.0 * j_fine - j_coarse) / 3.0;
}

namespace {

// Largest distance of the boundary from the centre (between the axes for n > 2).
double bounding_radius_of(double a, double b, double n) {
  const double major = std::max(a, b);
  const double minor = std::min(a, b);
  if (n == 2.0) return major;
  const double log_s = 2.0 / (n - 2.0) * std::log(major / minor);
  const double s_pow_minus_n = std::exp(-n * log_s);
  const double u = std::pow(1.0 + s_pow_minus_n, -1.0 / n);
  const double minor_over_s = minor * std::exp(-log_s);
  return u * std::sqrt(major * major + minor_over_s * minor_over_s);
}

// superellipse_torsion_constant_numeric(a, b, n), solved once per process for each
// (a, b, n): reading a scene builds its sections again (a bench expands every run of a
// suite from its scene file), and the two sparse solves dominate that (about 10 ms in
// Release, 0.5 s under ASan + UBSan). The value is the function's own, bit for bit; the
// table is bounded (cleared when full) so that a fuzzer feeding random sections cannot
// grow it without limit.
double cached_torsion_constant_numeric(double a, double b, double n) {
  constexpr std::size_t kMaxEntries = 256;
  static std::mutex mutex;
  static std::map<std::array<double, 3>, double> cache;
  const std::array<double, 3> key{a, b, n};
  {
    const std::lock_guard lock(mutex);
    const auto found = cache.find(key);
    if (found != cache.end()) return found->second;
  }
  const double torsion = superellipse_torsion_constant_numeric(a, b, n);
  const std::lock_guard lock(mutex);
  if (cache.size() >= kMaxEntries) cache.clear();
  cache.emplace(key, torsion);
  return torsion;
}

}  // namespace

SuperellipseSection::SuperellipseSection(double a, double b, double n, double shear_factor)
    : a_(a), b_(b), n_(n), shear_factor_(shear_factor) {
  const char* context = "SuperellipseSection";
  require_parameter(context, std::isfinite(a) && a > 0.0, "a", a, "a finite semi-axis > 0 [m]");
  require_parameter(context, std::isfinite(b) && b > 0.0, "b", b, "a finite semi-axis > 0 [m]");
  require_parameter(context, std::isfinite(n) && n >= 2.0, "n", n, "a finite exponent >= 2");
  require_parameter(context, std::isfinite(shear_factor) && shear_factor > 0.0, "shear_factor",
                    shear_factor, "a finite value > 0");

  const double g1 = std::tgamma(1.0 / n);
  const double g3 = std::tgamma(3.0 / n);
  area_ = 4.0 * a * b * g1 * g1 / (n * n * std::tgamma(1.0 + 2.0 / n));
  const double inertia_factor = 4.0 * g1 * g3 / (n * n * std::tgamma(1.0 + 4.0 / n));
  inertia_1_ = inertia_factor * a * b * b * b;
  inertia_2_ = inertia_factor * a * a * a * b;
  torsion_ = n == 2.0 ? ellipse_torsion_constant(a, b) : cached_torsion_constant_numeric(a, b, n);
  bounding_radius_ = bounding_radius_of(a, b, n);
}

// ρ = (|C|ⁿ + |S|ⁿ)^(−1/n) with C = cos θ, S = sin θ. Work with g = ln ρ:
//   f  = |C|ⁿ + |S|ⁿ,   N = C S (|C|ⁿ⁻² − |S|ⁿ⁻²),   f' = −n N,
//   g' = N / f,
//   g'' = N'/f + n N²/f²,
//   g''' = N''/f + 3n N N'/f² + 2n² N³/f³,
// with (using C² |C|ⁿ⁻⁴ = |C|ⁿ⁻²)
//   N'  = |C|ⁿ⁻² (C² − (n−1) S²) − |S|ⁿ⁻² ((n−1) C² − S²),
//   N'' = −(n−2) (|C|ⁿ⁻²/C) S (C² − (n−1) S²) − (n−2) (|S|ⁿ⁻²/S) C ((n−1) C² − S²)
//         − 2n C S (|C|ⁿ⁻² − |S|ⁿ⁻²),
// and ρ' = ρ g', ρ'' = ρ (g'' + g'²), ρ''' = ρ (g''' + 3 g' g'' + g'³).
// N and N' contain only powers |·|ⁿ⁻² ≥ 0 (bounded, and exact where C or S
// vanish). N'' contains |C|ⁿ⁻²/C = sgn(C) |C|ⁿ⁻³: for 2 < n < 3 it grows without
// bound as θ → kπ/2 (ρ''' is unbounded there), for n = 3 it jumps. Where C or S
// is exactly zero, |·|ⁿ⁻²/· is taken as 0: ρ is even about every θ = kπ/2, so
// the returned ρ''' there is 0, the mean of the one-sided limits when they
// exist. (cos θ is never exactly zero for a double θ, so only θ = 0 hits this.)
// All powers are taken of |C|/m, |S|/m with m = max(|C|, |S|) ≥ 1/√2, and f, N,
// N', N'' are scaled by m^(2−n) alike, so nothing under- or overflows for large n.
ThetaDerivatives SuperellipseSection::rho(double theta) const {
  const double n = n_;
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double m = std::max(std::abs(c), std::abs(s));
  const double wc = std::pow(std::abs(c) / m, n - 2.0);  // |C|ⁿ⁻² / mⁿ⁻²
  const double ws = std::pow(std::abs(s) / m, n - 2.0);
  const double wc_over_c = c == 0.0 ? 0.0 : wc / c;
  const double ws_over_s = s == 0.0 ? 0.0 : ws / s;
  const double c2 = c * c;
  const double s2 = s * s;

  const double f = wc * c2 + ws * s2;
  const double num = c * s * (wc - ws);
  const double num1 = wc * (c2 - (n - 1.0) * s2) - ws * ((n - 1.0) * c2 - s2);
  const double num2 = -(n - 2.0) * wc_over_c * s * (c2 - (n - 1.0) * s2) -
                      (n - 2.0) * ws_over_s * c * ((n - 1.0) * c2 - s2) - 2.0 * n * num;

  const double g1 = num / f;
  const double g2 = num1 / f + n * g1 * g1;
  const double g3 = num2 / f + 3.0 * n * g1 * (num1 / f) + 2.0 * n * n * g1 * g1 * g1;

  ThetaDerivatives r;
  // ρ = f^(−1/n) with f = mⁿ (|C/m|ⁿ + |S/m|ⁿ).
  r.value = std::pow(wc * (c2 / (m * m)) + ws * (s2 / (m * m)), -1.0 / n) / m;
  r.d1 = r.value * g1;
  r.d2 = r.value * (g2 + g1 * g1);
  r.d3 = r.value * (g3 + 3.0 * g1 * g2 + g1 * g1 * g1);
  return r;
}

SectionPoint SuperellipseSection::point(double theta) const {
  const ThetaDerivatives r = rho(theta);
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const Eigen::Vector3d e(a_ * c, b_ * s, 0.0);    // e(θ)
  const Eigen::Vector3d e1(-a_ * s, b_ * c, 0.0);  // e'(θ);  e'' = −e, e''' = −e'
  SectionPoint p;
  p.c = r.value * e;
  p.c1 = r.d1 * e + r.value * e1;
  p.c2 = r.d2 * e + 2.0 * r.d1 * e1 - r.value * e;
  p.c3 = r.d3 * e + 3.0 * r.d2 * e1 - 3.0 * r.d1 * e - r.value * e1;
  return p;
}

double SuperellipseSection::equivalent_radius() const {
  return std::sqrt(area_ / std::numbers::pi);
}

// Maximize a²u² + b²v² on uⁿ + vⁿ = 1, u, v ≥ 0 (u = x/a, v = y/b). For n = 2
// the maximum is at an end of a semi-axis: max(a, b). For n > 2 both ends are
// local minima along the curve (there dv/du is unbounded) and the single
// stationary point, a² u²⁻ⁿ = b² v²⁻ⁿ, i.e. u/v = s = (A/B)^(2/(n−2)) with
// A ≥ B the semi-axes ordered, is the maximum: v = (1 + sⁿ)^(−1/n) — written
// with s ≥ 1 as u = (1 + s⁻ⁿ)^(−1/n) so that nothing overflows as n → 2 —
// and R² = u² (A² + B²/s²). (For a = b and n → ∞ this is the corner, √2 a.)
void SuperellipseSection::override_constants(double area, double inertia_1, double inertia_2,
                                             double torsion_constant) {
  for (double value : {area, inertia_1, inertia_2, torsion_constant}) {
    if (!std::isfinite(value)) {
      throw std::invalid_argument("SuperellipseSection: section constants must be finite");
    }
  }
  if (area > 0.0) area_ = area;
  if (inertia_1 > 0.0) inertia_1_ = inertia_1;
  if (inertia_2 > 0.0) inertia_2_ = inertia_2;
  if (torsion_constant > 0.0) torsion_ = torsion_constant;
  overridden_ = true;
}

}  // namespace bc
