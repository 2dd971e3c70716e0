// Superelliptical beam cross-section |x/a|ⁿ + |y/b|ⁿ = 1, n ≥ 2: boundary curve
// (docs/formulation.md (3.1)–(3.5)) and section constants ((2.15)–(2.18)).
//
// Boundary curve, parameterized by the polar angle θ (periodic on [0, 2π)), (3.2):
//   ρ(θ) = (|cos θ|ⁿ + |sin θ|ⁿ)^(−1/n)
//   c(θ) = ρ(θ) [a cos θ, b sin θ, 0]ᵀ         in the section frame (local e1, e2; axis e3)
// with closed-form derivatives ρ', ρ'', ρ''' and c', c'', c''' ((3.3), (3.4)), and the
// bounding radius (3.5). ρ' and ρ'' are bounded for n ≥ 2 and exact at θ = kπ/2
// where |cos| or |sin| vanishes. ρ''' contains sgn|t|ⁿ⁻³ (t = θ − kπ/2): unbounded
// near kπ/2 for 2 < n < 3, a jump for n = 3, continuous for n > 3; where cos θ or
// sin θ is exactly zero it is returned as 0, the symmetric value (ρ is even about
// every kπ/2).
//
// Section constants (SI units, m², m⁴), (2.15)–(2.18):
//   A  = 4ab Γ(1/n)² / (n² Γ(1 + 2/n))
//   I1 = ∫ y² dA = 4ab³ Γ(1/n) Γ(3/n) / (n² Γ(1 + 4/n))     (bending about e1)
//   I2 = ∫ x² dA = 4a³b Γ(3/n) Γ(1/n) / (n² Γ(1 + 4/n))     (bending about e2)
//   J  = π a³ b³ / (a² + b²) for n = 2 (exact); otherwise the Saint-Venant torsion
//        constant from a finite-difference Prandtl stress-function solve with
//        Richardson extrapolation (superellipse_torsion_constant_numeric(); relative
//        error ~1e-5 or better, ~10 ms, computed in the constructor, once per process for
//        each (a, b, n)).
//   A_s1 = A_s2 = k A, shear factor k (default 1).
#pragma once

#include <Eigen/Dense>

namespace bc {

/// Value and derivatives of a scalar function of θ.
struct ThetaDerivatives {
  double value = 0.0;
  double d1 = 0.0;
  double d2 = 0.0;
  double d3 = 0.0;
};

/// Point c(θ) of the section boundary and its θ-derivatives, in the section frame.
struct SectionPoint {
  Eigen::Vector3d c;   ///< c(θ)
  Eigen::Vector3d c1;  ///< c'(θ)
  Eigen::Vector3d c2;  ///< c''(θ)
  Eigen::Vector3d c3;  ///< c'''(θ)
};

class SuperellipseSection {
 public:
  /// @param a  semi-axis along local e1 [m], > 0
  /// @param b  semi-axis along local e2 [m], > 0
  /// @param n  exponent, ≥ 2 (2: ellipse; large: near-rectangle)
  /// @param shear_factor  k in A_s = k A, > 0
  /// Throws std::invalid_argument on values outside these ranges.
  SuperellipseSection(double a, double b, double n, double shear_factor = 1.0);

  double a() const { return a_; }
  double b() const { return b_; }
  double n() const { return n_; }
  double shear_factor() const { return shear_factor_; }

  /// ρ(θ) and its first three derivatives (d3: see the note at the top of this file).
  ThetaDerivatives rho(double theta) const;
  /// c(θ) and its first three derivatives.
  SectionPoint point(double theta) const;

  double area() const { return area_; }
  double inertia_1() const { return inertia_1_; }  ///< I1 = ∫ y² dA
  double inertia_2() const { return inertia_2_; }  ///< I2 = ∫ x² dA
  double torsion_constant() const { return torsion_; }
  double shear_area() const { return shear_factor_ * area_; }
  /// Replace the stiffness constants by given values (e.g. a true square section
  /// for a beam-only benchmark); the contact surface stays the superellipse.
  /// Values ≤ 0 keep the computed constant. Throws std::invalid_argument on
  /// non-finite values.
  void override_constants(double area, double inertia_1, double inertia_2, double torsion_constant);
  bool constants_overridden() const { return overridden_; }

  /// Radius of the circle with the same area (used by circular-only formulations).
  double equivalent_radius() const;
  /// Largest distance of the boundary from the centre (bounding radius), in closed
  /// form: max(a, b) for n = 2, but for n > 2 the farthest point lies between the
  /// axes (2^(1/2 − 1/n) a for a = b, up to √(a² + b²) as n → ∞).
  double bounding_radius() const { return bounding_radius_; }

 private:
  double a_, b_, n_, shear_factor_;
  double area_ = 0.0, inertia_1_ = 0.0, inertia_2_ = 0.0, torsion_ = 0.0;
  bool overridden_ = false;
  double bounding_radius_ = 0.0;
};

/// Saint-Venant torsion constant of the superellipse by a finite-difference solve of
/// the Prandtl stress function (∇²φ = −2 in the section, φ = 0 on the boundary,
/// J = 2∫φ dA) on a quarter grid (Shortley–Weller stencil at the curved boundary,
/// 32 and 64 cells per side), Richardson-extrapolated over the two grids.
/// Throws std::invalid_argument unless a > 0, b > 0, n ≥ 2 (all finite).
double superellipse_torsion_constant_numeric(double a, double b, double n);

}  // namespace bc
