// Global fallback of the MS-MS local problem (docs/formulation.md (4.22)–(4.24)).
//
// The contact point of A is where A's surface goes deepest into B (penetration) or
// comes closest to it (separated): the minimum over A's box (ζ_A, θ_A) ∈
// [−ζ_lim, ζ_lim] × [0, 2π] of the signed distance Φ of Γ_A(ζ_A, θ_A) to B's surface,
// (4.22). Φ's stationary points are exactly the alignment roots (4.12): ∇Φ ∥ ν_B
// ⟂ Γ_A,ζ, Γ_A,θ makes ν_A ∥ ν_B, and the projection makes g ∥ ν_B. Φ is evaluated
// by projecting the point on B's section plane through it and onto that section's
// boundary, (4.23); it is minimized by DIRECT-L and a BOBYQA polish
// (search/box_global_minimizer.hpp), and the minimizer with its projection is the
// start of the Newton polish in msms_local_problem.cpp. When the global search is
// called is (4.24) (needs_msms_global_search).
#pragma once

#include <Eigen/Dense>

#include "formulations/msms/beam_surface.hpp"
#include "formulations/msms/msms_local_problem.hpp"
#include "formulations/search/box_global_minimizer.hpp"

namespace bc {

/// The projection of a point on an element surface (4.23).
struct SurfaceProjection {
  double signed_distance = 0.0;  ///< |p − Γ(ζ, θ)|, negative inside the section [m]
  double zeta = 0.0;             ///< section plane through p, clamped to [−ζ_lim, ζ_lim]
  double theta = 0.0;            ///< closest boundary point of that section, [0, 2π)
  bool inside = false;           ///< p inside the section and the plane inside the element
};

/// Signed distance of p to the surface of `surface` within |ζ| ≤ zeta_limit (4.23).
SurfaceProjection project_on_surface(const BeamSurface& surface, const Vec3& p, double zeta_limit);

/// The global minimizer of (4.22) as a start [ζ_A, θ_A, ζ_B, θ_B] of the local problem.
struct MsmsGlobalStart {
  Eigen::Vector4d c = Eigen::Vector4d::Zero();
  double signed_distance = 0.0;  ///< Φ at the minimizer [m]
  int evaluations = 0;
  bool found = false;  ///< a finite Φ was seen
};

MsmsGlobalStart msms_global_start(const BeamSurface& a, const BeamSurface& b, double zeta_limit,
                                  const BoxMinimizerOptions& options = {});

/// (4.24): a local solution that the global search should try to improve on: it
/// failed (not_converged, or near_parallel without (4.7) at its point or without
/// opposed normals) or ended on an intersection curve, and the capsules of radius R
/// around the two chords overlap (otherwise the pair cannot penetrate).
bool needs_msms_global_search(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                              const MsmsLocalSolution& solution);

}  // namespace bc
