// MS-MS local problem: the contact points of two element surfaces (docs/formulation.md
// §4, (4.1)–(4.18)).
//
// Unknowns c = [ζ_A, θ_A, ζ_B, θ_B] at fixed element DOFs, (4.1)–(4.4):
//   g = Γ_A(ζ_A, θ_A) − Γ_B(ζ_B, θ_B),   f = ½ g·g
//   r = ∂f/∂c = Gᵀ g,   G = [Γ_A,ζ  Γ_A,θ  −Γ_B,ζ  −Γ_B,θ]                     (3×4)
//   H = ∂²f/∂c² = Gᵀ G + Σ_k g_k ∂²g_k/∂c²                                      (4×4)
// At a solution (4.5): n_A = outward normal of A at c_A, signed gap s = −g·n_A,
// `normal` = unit vector with g = s · normal (= g/|g| when apart): it points from
// B towards A, i.e. along the contact force on A.
//
// Scaling (4.6). ℓ = largest semi-axis of the two sections ("section size"). All
// Newton systems are solved in column-scaled form: D = diag(1/|∂g/∂c_i|), so the
// scaled residual D r = [g·t̂_i] has units of length and D H D is dimensionless.
// Convergence (4.7): max_i |g·t̂_i| ≤ tolerance·ℓ (plus a round-off floor of
// 64 ε (|Γ_A| + |Γ_B|)).
//
// Root selection (what is implemented; docs/formulation.md §4 "Root selection"):
//  1. was_penetrating == false → safeguarded minimization of f from `start`:
//     Newton steps on D H D, shifted by (−λ_min + 1e-3·λ_max) when the Cholesky
//     factorization fails (indefinite H; (4.9)), each step scaled so |Δζ| ≤ 0.5 and
//     |Δθ| ≤ 0.5 rad (4.8), then an Armijo backtracking line search on f (4.10) with the
//     round-off level φ_f of f as slack (the full step is taken when H is positive
//     definite and the predicted decrease is below φ_f, or when the search fails and
//     the step reduces the scaled residual). A start from history that leaves the
//     element is repeated once from msms_initial_guess. It reaches a
//     minimum (the separated contact; the distant saddle of flat faces is avoided
//     because every accepted step decreases f). A converged point whose H is not
//     positive definite is accepted when s < 0 and n_A·n_B < 0 (the penetrating
//     saddle, e.g. when the start is already on it); otherwise the iteration leaves it along the
//     eigenvector of the most negative eigenvalue. If |g| drops below
//     intersection_tolerance·ℓ the surfaces intersect (f → 0 on an intersection
//     curve): go to 2b. So does an iterate (after the first) that is already a
//     penetration (s < 0, n_A·n_B < 0, Γ_B inside A's section; (4.11)): the minimization would
//     only slide into the intersection curve, slowly for nearly tangent surfaces.
//  2. A penetrating pair: the wanted root is a saddle of f.
//     a. was_penetrating == true → Newton on r (unshifted H, minimum-norm step (4.9'),
//        same step bound, no line search) from `start` (continuation from the last
//        converged point). If it ends on g ≈ 0, leaves the element or does not
//        converge → 2b.
//     b. "Normal-alignment" system (works from scratch, no history; (4.12)–(4.14)): solve
//          e(c) = [Γ_A,ζ·n_B, Γ_A,θ·n_B, g·Γ_B,ζ, g·Γ_B,θ] = 0
//        by Newton with backtracking on ½|S e|² (S: fixed scaling per iteration).
//        Its roots are exactly the critical points of f with n_A ∥ n_B and g ∥ n_B;
//        points of an intersection curve (g = 0, normals not parallel) are NOT
//        roots, so it cannot slide into them. Tried from `start`, then from
//        msms_initial_guess ((4.15'), (4.16)); the root found is polished by Newton on r
//        (where the system fails from a start, Newton on r from that start is tried).
//        A root must satisfy (4.7) and lie off the intersection curve. Parallel chords
//        without history: eight more starts (4.15''), the root with the largest s kept.
//     A root with s < 0 is taken as a penetration only if n_A·n_B < 0 and Γ_B lies
//     inside A's section at ζ_A or Γ_A inside B's at ζ_B ((4.11); this rejects the
//     far-side critical points, e.g. A's back against B's back, which also have s < 0
//     and anti-parallel normals);
//     otherwise the search goes on (step 1 leaves it, step 2 tries the next start).
//  2c. Global fallback ((4.22)–(4.24), msms_global_search.hpp; options.global_fallback,
//     off by default):
//     when a pair without penetrating history ends not_converged, intersection_root or
//     near_parallel without r = 0 and opposed normals, and the capsules around its
//     chords overlap, the signed distance of A's surface to B's is minimized over A's
//     box by NLopt (DIRECT-L, BOBYQA polish); from the minimizer and its projection on
//     B the minimization (Φ ≥ 0) or the saddle search 2b (Φ < 0) is run once more. Its
//     result replaces the first only if it is converged (or near_parallel with r = 0
//     and opposed normals) and the first was not; global_search /
//     global_search_recovered tell.
//  3. Classification of the final point (first match wins; docs/formulation.md §4
//     "Classification"):
//        not_converged       non-finite values
//        outside_element     |ζ_A| or |ζ_B| > 1 + zeta_tolerance, or the iterate left
//                            the element (see "Leaving the element" below)
//        intersection_root   |g| ≤ intersection_tolerance·ℓ and the normals are not
//                            anti-parallel to the local tolerance (4.17a):
//                            1 + n_A·n_B > max(tolerance, 4ε)
//        near_parallel       min |eig(D H D)| ≤ near_parallel_tolerance · |g|/ℓ (4.17) (tested
//                            first with the bound 1/‖(D H D)⁻¹‖_F ≥ min|λ|/2, the 4×4
//                            eigen-solve only when that bound does not clear it)
//                            (also reported instead of not_converged when the last
//                            iterate satisfies it). Rationale: at every critical
//                            point the columns of G are ⟂ g, so GᵀG has rank ≤ 2 and
//                            the two remaining eigenvalues of D H D come from the
//                            curvature term, O(|g|·curvature). They vanish for
//                            parallel straight axes (axial shift); comparing them with
//                            the largest eigenvalue (O(1)) would flag every small
//                            gap. Exactly flat-to-flat contacts (n > 2 at θ = kπ/2
//                            on both) are also singular and are reported here.
//        not_converged       iteration cap, no root found, or (4.7) fails at the
//                            returned point (`converged` is decided there, never
//                            taken from a phase's exit)
//        normals_not_opposed n_A·n_B ≥ 0
//        converged           otherwise
//     `in_contact` (the pair acts, (4.18)): s < 0, the residual converged (r = 0 at c), both
//     ζ inside the elements and n_A·n_B < 0, with status converged OR near_parallel.
//     A near-parallel contact (flat face on flat face, parallel axes) has a well
//     defined gap and force although its point is not unique; the pair kernel
//     handles its singular H with a pseudo-inverse ((5.7), msms_pair_kernel.hpp).
//
// Leaving the element (outside_element early exit). When an iterate of the
// minimization (step 1) or of the continuation (step 2a) has |ζ| > 1 + zeta_tolerance
// + 0.25 and the last step increased that |ζ|, the closest point is
// running away into the extension of the element: the search stops there and
// reports outside_element (a neighbouring pair owns the point); a minimization from
// a history start is first repeated from msms_initial_guess, and a continuation goes
// on to step 2b, outside_element only if that finds no root. The minimization
// also stops after 8 consecutive iterates with |ζ| > 1 + zeta_tolerance + 0.001 (a slow slide
// towards the intersection of the extended surfaces beyond the element end); the
// pair's history keeps the last iterate, so a point that is really coming back
// continues from there at the next evaluation. A start from a
// non-penetrating history with |ζ| > 1 + zeta_tolerance + 0.25 is not trusted either: the
// extended surfaces have far-away local minima (twisted elements) that would trap a
// pair whose contact comes back into the element; msms_initial_guess is used.
//
// Penetrating pair from scratch (no history): start = msms_initial_guess (closest
// points of the two chords, θ of the support points facing each other),
// was_penetrating = false. Step 1 detects f → 0 and step 2b finds the saddle with
// anti-parallel normals; the sign of s = −g·n_A then tells penetration (s < 0).
// When the two chords intersect the direction between them is undefined: the
// guess then uses t_A × t_B (the sign is a convention: for a pair that
// is penetrating that deep, only its history can tell the side).
#pragma once

#include <Eigen/Dense>

#include "formulations/contact_formulation.hpp"
#include "formulations/msms/beam_surface.hpp"

namespace bc {

struct MsmsLocalOptions {
  double tolerance = 1e-12;               ///< on |g·t̂_i|, relative to the section size ℓ
  int max_iterations = 50;                ///< per phase (minimization / saddle search)
  double intersection_tolerance = 1e-9;   ///< |g| below this × ℓ: on an intersection curve
  double near_parallel_tolerance = 1e-6;  ///< see the header comment (dimensionless)
  double zeta_tolerance = 1e-10;          ///< |ζ| ≤ 1 + this counts as inside the element
  /// After a local solution that (4.24) distrusts, the global search (4.22) and a Newton
  /// polish from its minimizer (msms_global_search.hpp); kept if it solves the problem.
  /// Off by default: on the paper cases it recovers nothing and costs up to 25 % of the
  /// solve (docs/formulation.md, "Global fallback").
  bool global_fallback = false;
  int global_evaluations = 150;  ///< DIRECT-L evaluation cap of the global search
};

struct MsmsLocalSolution {
  Eigen::Vector4d c = Eigen::Vector4d::Zero();  ///< [ζ_A, θ_A, ζ_B, θ_B], θ in [0, 2π)
  LocalStatus status = LocalStatus::not_converged;
  int iterations = 0;          ///< Newton iterations of all phases together
  double gap = 0.0;            ///< signed gap s = −g·n_A [m], negative in penetration
  Vec3 normal = Vec3::Zero();  ///< unit, g = s·normal: from B towards A (force direction on A)
  Vec3 point_a = Vec3::Zero(), point_b = Vec3::Zero();    ///< Γ_A(c_A), Γ_B(c_B) [m]
  Vec3 normal_a = Vec3::Zero(), normal_b = Vec3::Zero();  ///< outward unit normals at the points
  int negative_hessian_eigenvalues =
      0;  ///< inertia of D H D: 0 at a separated minimum, ≥ 1 at a saddle
  /// min |eig(D H D)| / (|g|/ℓ): exact when ≤ 2·near_parallel_tolerance, otherwise the
  /// lower bound 1/‖(D H D)⁻¹‖_F / (|g|/ℓ), within a factor 2 of it (no eigen-solve)
  double near_parallel_measure = 0.0;
  bool residual_converged = false;       ///< r(c) = 0 to the tolerance at the returned c
  bool in_contact = false;               ///< the pair acts (header comment, step 3)
  bool global_search = false;            ///< the global fallback (4.22)–(4.24) was called
  bool global_search_recovered = false;  ///< and its polished minimizer replaced the solution
};

/// Start for a pair without history (4.15)–(4.16), (4.15'): closest points of the two
/// element chords (segments node 1 → node 2, clamped to ζ ∈ [−1, 1]; parallel chords:
/// middle of the overlap), and for each element the θ whose outward section normal
/// points, in that element's interpolated frame at ζ, towards the other chord point.
/// Crossing chords: the normal is ±(h_A × h_B), and the chords are shifted by the
/// section points facing along it before their closest points are taken (exact for
/// straight untwisted elements).
Eigen::Vector4d msms_initial_guess(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b);

/// Solve and classify the local problem (see the header comment for the algorithm).
/// @param start            initial c (last converged c of the pair, or msms_initial_guess)
/// @param was_penetrating  the pair was penetrating (s < 0) at its last converged state
MsmsLocalSolution solve_msms_local_problem(const ElementSurfaceNodes& a,
                                           const ElementSurfaceNodes& b,
                                           const Eigen::Vector4d& start, bool was_penetrating,
                                           const MsmsLocalOptions& options = {});

}  // namespace bc
