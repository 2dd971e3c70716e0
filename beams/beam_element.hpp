// Geometrically exact 3-D beam element (Simo–Reissner kinematics, docs/formulation.md §2),
// updated-Lagrangian with incremental Rodrigues vectors interpolated along the element.
//
// At a Gauss point, with shape functions N_i(ξ), N_i' = dN_i/ds (reference arc length s),
// docs/formulation.md (2.3)–(2.9):
//   x' = Σ N_i' x_i,  α = Σ N_i α_i,  α' = Σ N_i' α_i,  Q = Q(α) Q⁰_gp
//   η  = Qᵀ x' − e3 − η_free               (axial/shear strain, material frame)
//   κ  = κ⁰_gp + Q⁰_gpᵀ Ξ(α)ᵀ α'           (curvature, material frame; Qᵀ Q' = skew κ)
//   n  = diag(G A_s1, G A_s2, E A) η,   m = diag(E I1, E I2, G J) κ
//   Π  = Σ_gp w_gp J_gp ½ (ηᵀ n + κᵀ m)
// The residual is ∂Π/∂d and the tangent ∂²Π/∂d² (symmetric) with d = [u_i, α_i]
// per node, (2.10)–(2.12). η_free is η of the stress-free reference configuration
// (zero for straight beams), set with the initial history (2.13); a converged
// sub-step is committed by (2.14). Reduced integration: 1 Gauss point (linear),
// 2 (quadratic). Kernels are fixed-size and allocation-free.
#pragma once

#include <array>

#include <Eigen/Dense>

#include "beams/model.hpp"
#include "beams/rotation.hpp"

namespace bc {

/// Diagonal section stiffness: [G A_s1, G A_s2, E A] and [E I1, E I2, G J].
struct SectionStiffness {
  Vec3 strain = Vec3::Zero();     ///< [N]
  Vec3 curvature = Vec3::Zero();  ///< [N m²]
  static SectionStiffness from(const SuperellipseSection& section, const Material& material);
};

/// History of one Gauss point (the converged state of the last sub-step).
struct GaussPointState {
  double xi = 0.0;                   ///< parent coordinate in [−1, 1]
  double weight = 0.0;               ///< Gauss weight × reference Jacobian ds/dξ [m]
  double jacobian = 1.0;             ///< ds/dξ in the reference configuration [m]
  Mat3 rotation = Mat3::Identity();  ///< Q⁰ at the Gauss point
  Vec3 curvature = Vec3::Zero();     ///< κ⁰ (material frame) [1/m]
  Vec3 strain_free = Vec3::Zero();   ///< η of the stress-free configuration
};

/// All history of one element. Gauss points: 1 (linear) or 2 (quadratic).
struct BeamElementState {
  std::array<GaussPointState, 2> gauss{};
  int gauss_count = 0;
};

/// Residual, tangent and strain energy of an element with NumNodes nodes.
template <int NumNodes>
struct BeamElementResult {
  static constexpr int kDofs = kDofsPerNode * NumNodes;
  Eigen::Matrix<double, kDofs, 1> residual;
  Eigen::Matrix<double, kDofs, kDofs> tangent;
  double energy = 0.0;
};

/// Initial (stress-free) history of an element from its reference node positions
/// and rotations, in element node order (ends first, then the middle node); (2.13).
template <int NumNodes>
BeamElementState initial_beam_element_state(const std::array<Vec3, NumNodes>& positions,
                                            const std::array<Mat3, NumNodes>& rotations);

/// Internal forces (and the tangent if `with_tangent`) of one element.
/// @param positions  current node positions x_i = x⁰_i + u_i, element node order
/// @param alphas     incremental Rodrigues vectors α_i of the sub-step
/// @param result     residual ∂Π/∂d [N, N m], energy Π [J] and, only if
///                   `with_tangent`, tangent ∂²Π/∂d² (otherwise left untouched)
template <int NumNodes>
void beam_element_forces(const BeamElementState& state, const SectionStiffness& stiffness,
                         const std::array<Vec3, NumNodes>& positions,
                         const std::array<Vec3, NumNodes>& alphas, bool with_tangent,
                         BeamElementResult<NumNodes>& result);

/// Commit a converged sub-step into the history: Q⁰_gp ← Q(α_gp) Q⁰_gp, κ⁰_gp ← κ (2.14).
template <int NumNodes>
void commit_beam_element_state(BeamElementState& state, const std::array<Vec3, NumNodes>& alphas);

/// Strains η and curvatures κ [1/m] at each Gauss point (material frame), as in
/// beam_element_forces, for output and tests; entries past gauss_count are zero.
template <int NumNodes>
void beam_element_strains(const BeamElementState& state,
                          const std::array<Vec3, NumNodes>& positions,
                          const std::array<Vec3, NumNodes>& alphas, std::array<Vec3, 2>& strain,
                          std::array<Vec3, 2>& curvature);

}  // namespace bc
