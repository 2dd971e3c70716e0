// Node-to-surface local problem: the projection of one slave point p onto a master
// element surface Γ_B(ζ, θ) (docs/formulation.md §11, (11.3)–(11.7)).
//
// Unknowns c = (ζ, θ) of the master at fixed DOFs; with e = p − Γ_B(c):
//   f = ½ e·e,   r = ∂f/∂c = −G_Bᵀ e,   G_B = [Γ_B,ζ  Γ_B,θ]                      (11.3)
//   H = ∂²f/∂c² = G_BᵀG_B − [ 0  e·Γ_B,ζθ ; e·Γ_B,ζθ  e·Γ_B,θθ ]   (Γ,ζζ = 0)       (11.4)
// Column scaling D = diag(1/|Γ_B,ζ|, 1/|Γ_B,θ|): D r = −[e·t̂_ζ, e·t̂_θ] is a length,
// D H D is dimensionless; converged when ‖D r‖∞ ≤ max(tolerance·ℓ, 64 ε_mach (|p| + |Γ_B|)),
// ℓ = the larger semi-axis of the master section (11.5).
//
// Safeguarded minimization of f, as the MS-MS phase 1 (§4, (4.8)–(4.10)): Newton on
// D H D when its Cholesky pivots exceed 1e-8, otherwise eigenvalue-shifted Newton plus,
// when λ_min(D H D) < −1e-10, a downhill move of ℓ/2 along its eigenvector (from a
// maximum of the distance along θ the gradient has no component there); steps bounded
// by |Δζ| ≤ 0.5, |Δθ| ≤ 0.5 rad; Armijo backtracking on f with a slack for the round-off
// of f, 8 ε_mach (f + (|p| + |Γ_B|) |e|) (11.5); θ wrapped into [0, 2π). A converged point
// that is not a minimum is left along the eigenvector of λ_min. Early exit when the
// point runs out of the element: an
// iterate with |ζ| > 1 + zeta_tolerance + 0.25 moving outwards, 8 consecutive iterates
// beyond 1 + zeta_tolerance + 10⁻³, or |ζ| > 4.
//
// Signed gap g = e·ν_B with the outward unit normal ν_B (3.8) at the solution; there
// e = g ν_B, so f = ½ g² (11.6). Classification (first match wins; docs/formulation.md §11
// "Classification"):
//   not_converged    non-finite values
//   outside_element  the search left the element, or |ζ| > 1 + zeta_tolerance at the end
//   not_converged    iteration cap, or no descent step found
//   near_parallel    λ_min(D H D) ≤ 1e-6 at the converged point: p sits (nearly) at a
//                    centre of curvature of B's surface, so its projection and normal
//                    are not unique (e.g. a point on the axis of a circular beam)
//   converged        otherwise
// intersection_root and normals_not_opposed are not used: g = 0 is a slave point lying
// on the master surface (ν_B is still defined), and the slave's own normal plays no role.
//
// Start without history (11.7): the closest point of the master chord to p (ζ clamped
// to [−1, 1]) and there either the θ whose outward section normal faces p from the axis
// (the support-angle formula (4.16) of the MS-MS chord guess) or the θ of the section
// point on the ray from the axis towards p, whichever lies nearer to p (next to a flat
// face of a near-rectangle the support angle points at a corner).
#pragma once

#include <Eigen/Dense>

#include "formulations/contact_formulation.hpp"
#include "formulations/msms/beam_surface.hpp"

namespace bc {

struct NtsProjectionOptions {
  double tolerance = 1e-12;     ///< on |e·t̂|, relative to the master section size ℓ
  int max_iterations = 50;      ///< Newton iterations per projection
  double zeta_tolerance = 0.1;  ///< |ζ| ≤ 1 + this counts as inside (possible neighbours, (6.5))
};

struct NtsProjection {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();  ///< (ζ, θ) on the master, θ in [0, 2π)
  LocalStatus status = LocalStatus::not_converged;
  int iterations = 0;
  SurfacePoint master;         ///< Γ_B and its convective derivatives at c
  Vec3 normal = Vec3::Zero();  ///< outward unit normal ν_B at c
  double gap = 0.0;            ///< g = (p − Γ_B)·ν_B [m], negative inside B
  double distance = 0.0;       ///< |p − Γ_B| [m]
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();  ///< H at c [m²]
  Eigen::Vector2d scaling = Eigen::Vector2d::Zero();  ///< D = diag(1/|Γ,ζ|, 1/|Γ,θ|) [1/m]
  bool residual_converged = false;                    ///< (11.5) holds at c
};

/// Start for a point without history (11.7): ζ of the closest point of the master chord
/// to `point`, θ of the support angle facing `point` or of the section point on the ray
/// towards it, whichever is nearer. When `point` lies on the master axis (no direction),
/// `fallback_direction` is used instead of the direction towards it.
Eigen::Vector2d nts_initial_guess(const BeamSurface& master, const Vec3& point,
                                  const Vec3& fallback_direction);

/// Project `point` onto the master surface from `start` and classify the result.
NtsProjection project_onto_surface(const BeamSurface& master, const Vec3& point,
                                   const Eigen::Vector2d& start,
                                   const NtsProjectionOptions& options = {});

}  // namespace bc
