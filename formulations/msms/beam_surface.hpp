// External surface of one beam element for the MS-MS contact (docs/formulation.md
// (3.6)–(3.11)).
//
// Only the two end nodes of the element are used (also for 3-node elements), (3.6):
//   N1 = (1 − ζ)/2,  N2 = (1 + ζ)/2,  R_i = Q(α_i) Q⁰_i   (current node rotations)
//   Γ(ζ, θ) = N1 x_1 + N2 x_2 + (N1 R_1 + N2 R_2) c(θ)
// or, with hermite_length L > 0 (the smooth option, (3.13)–(3.15)), a cubic Hermite axis
// whose end tangents are the nodes' directors d_i = R_i e3, so that the axis is tangent-
// continuous across element ends (the nodes' rotations are shared):
//   Γ(ζ, θ) = Σ_i [ H_i x_i + R_i (N_i c(θ) + L T_i e3) ]
// with H_1 = h00(s), H_2 = h01(s), T_1 = h10(s), T_2 = h11(s), s = (1 + ζ)/2.
// with the superelliptical section boundary c(θ) (beams/superellipse_section.hpp).
// The rotation tensors, not the rotation vectors, are interpolated, so the
// interpolated Q(ζ) is not orthogonal between the nodes.
//
// Element DOFs d_e = [u_1, α_1, u_2, α_2] (12): u_i the displacement increment
// (x_i = x⁰_i + u_i), α_i the incremental Rodrigues vector of node i. Provided:
//   * Γ, Γ,ζ, Γ,θ and the second convective derivatives Γ,ζθ, Γ,θθ (Γ,ζζ = 0), (3.7);
//   * ∂Γ/∂d_e (3×12), (3.9):  u_i block N_i I,  α_i block ∂(Q(α_i) v_i)/∂α_i with
//     v_i = Q⁰_i N_i c(θ), i.e. −skew(Q(α_i) v_i) Ξ(α_i) (the rotated_vector_jacobian
//     formula, evaluated with R_i and Ξ(α_i) cached at construction); for the Hermite
//     axis H_i I and v_i = Q⁰_i (N_i c(θ) + L T_i e3), (3.14);
//   * ∂²(w·Γ)/∂d_e² (12×12) for a fixed vector w, (3.10): only the α_i α_i blocks,
//     rotated_vector_hessian(α_i, v_i, w);
//   * ∂²(w·Γ)/∂c∂d_e (2×12), rows ζ and θ, (3.11): row ζ = wᵀ ∂(∂Γ/∂d_e)/∂ζ
//     (N_i' = ∓½), row θ = wᵀ ∂Γ/∂d_e with c(θ) replaced by c'(θ);
//   * the outward unit normal (Γ,θ × Γ,ζ)/|Γ,θ × Γ,ζ| (3.8): outward from the axis
//     when θ turns counter-clockwise about the section's local e3 and the element
//     runs from node 1 to node 2 along e3 (checked in beam_surface_test).
// Units: positions in m, α dimensionless, θ in rad, ζ dimensionless.
#pragma once

#include <array>

#include <Eigen/Dense>

#include "beams/rotation.hpp"
#include "beams/superellipse_section.hpp"

namespace bc {

/// One element's two END nodes, as the contact surface sees them.
struct ElementSurfaceNodes {
  std::array<Vec3, 2> position;            ///< current x = x⁰ + u of end nodes 1, 2 [m]
  std::array<Mat3, 2> rotation_converged;  ///< Q⁰ of end nodes 1, 2 (section frame → global)
  std::array<Vec3, 2> alpha;               ///< incremental Rodrigues vectors α of end nodes 1, 2
  const SuperellipseSection* section = nullptr;  ///< not owned, must outlive the surface
  /// L of the Hermite axis (3.13) [m], a constant (the reference length of the element's
  /// chord); 0: the chord axis (3.6), the paper's surface.
  double hermite_length = 0.0;
};

using Matrix3x12 = Eigen::Matrix<double, 3, 12>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Matrix2x12 = Eigen::Matrix<double, 2, 12>;

/// Γ and its convective derivatives at one (ζ, θ), with the section point used.
struct SurfacePoint {
  double zeta = 0.0;
  double theta = 0.0;
  SectionPoint section;  ///< c(θ) and its θ-derivatives, section frame
  Vec3 position;         ///< Γ [m]
  Vec3 d_zeta;           ///< Γ,ζ [m]
  Vec3 d_theta;          ///< Γ,θ [m]
  Vec3 d_zeta_theta;     ///< Γ,ζθ [m]
  Vec3 d_theta_theta;    ///< Γ,θθ [m]
  Vec3 d_zeta_zeta;      ///< Γ,ζζ [m]   (0 for the chord axis)
  Vec3 axis_point;       ///< x(ζ) = N1 x_1 + N2 x_2 [m]
};

/// The surface Γ(ζ, θ) of one element in its current configuration.
/// Construction evaluates R_i = Q(α_i) Q⁰_i once; every evaluation is allocation-free.
class BeamSurface {
 public:
  /// @param nodes  end nodes of the element (the section pointer must be non-null)
  explicit BeamSurface(const ElementSurfaceNodes& nodes);

  const ElementSurfaceNodes& nodes() const { return nodes_; }
  const SuperellipseSection& section() const { return *nodes_.section; }
  /// Current rotation R_i = Q(α_i) Q⁰_i of end node i ∈ {0, 1}.
  const Mat3& rotation(int node) const { return rotation_[node]; }
  /// Ξ(α_i) of end node i ∈ {0, 1}.
  const Mat3& xi(int node) const { return xi_[node]; }
  /// Interpolated frame Q(ζ) = N1 R_1 + N2 R_2 (not orthogonal in general).
  Mat3 interpolated_frame(double zeta) const;
  /// Axis point x(ζ) [m]: N1 x_1 + N2 x_2 (3.6), or the Hermite axis (3.13).
  Vec3 axis_point(double zeta) const;
  /// dx/dζ [m].
  Vec3 axis_tangent(double zeta) const;

  /// Γ only [m].
  Vec3 position(double zeta, double theta) const;
  /// Γ, first and second convective derivatives.
  SurfacePoint evaluate(double zeta, double theta) const;
  /// Same, with the section point c(θ) already evaluated (`section` = section().point(θ),
  /// e.g. cached for a fixed θ as the node-to-surface slave points do).
  SurfacePoint evaluate(double zeta, double theta, const SectionPoint& section) const;

  /// Outward unit normal (Γ,θ × Γ,ζ)/|Γ,θ × Γ,ζ| at an evaluated point.
  static Vec3 outward_normal(const SurfacePoint& point);

  /// ∂Γ/∂d_e (3×12) at an evaluated point.
  Matrix3x12 dof_jacobian(const SurfacePoint& point) const;
  /// ∂²(w·Γ)/∂d_e² (12×12, symmetric) for a fixed vector w.
  Matrix12 contracted_dof_hessian(const SurfacePoint& point, const Vec3& w) const;
  /// Its only non-zero blocks: ∂²(w·Γ)/∂α_i² (3×3, symmetric), end node i ∈ {0, 1},
  /// at rows/columns 6 i + 3 … 6 i + 5 of contracted_dof_hessian.
  Mat3 contracted_rotation_hessian(const SurfacePoint& point, const Vec3& w, int node) const;
  /// ∂²(w·Γ)/∂c∂d_e (2×12; row 0: ∂/∂ζ, row 1: ∂/∂θ) for a fixed vector w.
  Matrix2x12 contracted_mixed_hessian(const SurfacePoint& point, const Vec3& w) const;

 private:
  /// Σ_i (position_weights[i] x_i + director_weights[i] R_i e3): the axis and its
  /// ζ-derivatives from the weights of (3.13).
  Vec3 axis_combination(const double (&position_weights)[2],
                        const double (&director_weights)[2]) const;

  ElementSurfaceNodes nodes_;
  std::array<Mat3, 2> rotation_;
  std::array<Mat3, 2> xi_;
};

/// θ wrapped into [0, 2π).
double wrap_angle(double theta);

}  // namespace bc
