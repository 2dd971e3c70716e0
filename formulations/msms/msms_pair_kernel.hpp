// MS-MS penalty contact of one element pair: energy, residual and tangent
// (docs/formulation.md §5, (5.1)–(5.10)), a pure function of the two elements' end nodes.
//
// Pair DOFs d = [u_A1, α_A1, u_A2, α_A2, u_B1, α_B1, u_B2, α_B2] (24).
// With the local solution c* (msms_local_problem.hpp), g = Γ_A − Γ_B and
// ∂g/∂d = [∂Γ_A/∂d_A, −∂Γ_B/∂d_B] (3×24, (5.4)):
//   active  ⇔ MsmsLocalSolution::in_contact (4.18): s < 0, residual converged, inside both
//             elements, normals opposed, status converged or near_parallel
//   W       = ½ ε g·g                                   [J], (5.1)
//   residual = ∂W/∂d = ε (∂g/∂d)ᵀ g                       (24; envelope theorem, r(c*) = 0), (5.2)
//   tangent  = ε (F_dd − F_dc H⁻¹ F_cd)                   (24×24, symmetric), (5.3)
//     F_dd = (∂g/∂d)ᵀ(∂g/∂d) + ∂²(g·Γ_A)/∂d_A² ⊕ ∂²(−g·Γ_B)/∂d_B²  (w held fixed), (5.5)
//     F_cd = Gᵀ (∂g/∂d) + [∂²(g·Γ_A)/∂c_A∂d_A ; ∂²(−g·Γ_B)/∂c_B∂d_B]   (4×24), (5.6)
//   −H⁻¹ F_cd is the sensitivity ∂c*/∂d of the contact point (kept).
// Degenerate H (status near_parallel: flat face on flat face, near-parallel axes).
// The gap is well defined but the point is not unique, so H⁻¹ is replaced by the
// pseudo-inverse D (D H D)⁺ D of the scaled Hessian, dropping the eigen-directions
// with |λ| ≤ near_parallel_tolerance·|g|/ℓ (msms_hessian_pseudo_inverse, (5.7)). The
// residual is still exact (envelope theorem, it does not involve H); the tangent is
// exact in the kept directions, stays symmetric, and omits the (unbounded) rolling
// sensitivity of the dropped ones. Regular pairs use the plain inverse.
// Sign convention as in beams/system_assembly.hpp: the residual is an internal
// force vector (∂W/∂d), so the contact force acting on A is ((5.8), (5.9))
//   force_on_a = −(residual_{u_A1} + residual_{u_A2}) = −ε g,
// a single force at Γ_A(c*_A) pointing from B towards A (= ε |s| · normal); B gets
// −force_on_a at Γ_B. moment_on_a_about_axis_point = (Γ_A − x_A(ζ*_A)) × force_on_a,
// the moment of that force about the axis (chord) point x_A(ζ) = N1 x_A1 + N2 x_A2 (5.10):
// zero for circular sections, non-zero in general.
// An inactive pair has zero energy, residual, tangent, force and moment; its local
// solution is still reported. Units: ε in N/m.
#pragma once

#include <Eigen/Dense>

#include "formulations/msms/beam_surface.hpp"
#include "formulations/msms/msms_local_problem.hpp"

namespace bc {

inline constexpr int kMsmsPairDofs = 24;
using MsmsPairVector = Eigen::Matrix<double, kMsmsPairDofs, 1>;
using MsmsPairMatrix = Eigen::Matrix<double, kMsmsPairDofs, kMsmsPairDofs>;

struct MsmsPairResult {
  MsmsLocalSolution local;
  bool active = false;
  double energy = 0.0;                               ///< W [J]
  MsmsPairVector residual = MsmsPairVector::Zero();  ///< ∂W/∂d [N, N m]
  MsmsPairMatrix tangent = MsmsPairMatrix::Zero();   ///< ∂²W/∂d² (only if with_tangent)
  Vec3 force_on_a = Vec3::Zero();                    ///< −ε g [N]
  Vec3 moment_on_a_about_axis_point = Vec3::Zero();  ///< (Γ_A − x_A(ζ_A)) × force_on_a [N m]
};

/// Penalty contact of one element pair.
/// @param a, b             end nodes of the two elements (A: DOFs 0–11, B: 12–23)
/// @param penalty          ε [N/m], > 0
/// @param start            start of the local problem (last converged c, or msms_initial_guess)
/// @param was_penetrating  the pair was penetrating at its last converged state
/// @param with_tangent     compute `tangent` (otherwise it is left zero)
/// @param out              filled completely on return
void msms_pair_kernel(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b, double penalty,
                      const Eigen::Vector4d& start, bool was_penetrating,
                      const MsmsLocalOptions& options, bool with_tangent, MsmsPairResult& out);

}  // namespace bc
