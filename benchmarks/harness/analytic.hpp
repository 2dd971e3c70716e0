// Closed-form references the harness compares runs against (docs/harness.md
// "References"). One implementation, used by the suite tables.
//
// Crossing cantilevers (docs/formulation.md (7.4), the scenes
// benchmarks/scenes/validation/crossing_cantilevers_*.toml, the stress scenes
// benchmarks/scenes/stress/{crossing_angle,flat_faces,slenderness,penalty}/): two
// straight horizontal beams crossing in plan at any angle θ > 0, each clamped at its
// start, the second one's clamp moved rigidly down by d in the first step so that
// the surfaces would overlap by δ₀ = d − g₀ at the crossing. With each cantilever's
// Timoshenko compliance at the crossing point (7.4a),
//   c = L³/(3 E I₁) + L/(k G A)     (L: clamp → crossing in plan along the beam axis),
// the penalty contact force is
//   F = δ₀ / (c_A + c_B + 1/ε).
// Units SI.
#pragma once

#include "benchmarks/harness/scene.hpp"

namespace bc {

struct CrossingCantilevers {
  double length_a = 0.0, length_b = 0.0;          ///< clamp → crossing [m]
  double initial_gap = 0.0;                       ///< g₀ between the surfaces [m]
  double overlap = 0.0;                           ///< δ₀ = push − g₀ [m]
  double compliance_a = 0.0, compliance_b = 0.0;  ///< [m/N]
};

/// The crossing-cantilever data of a scene. Throws std::invalid_argument saying
/// what does not fit when the scene is not of that form: two straight horizontal
/// beams that are not parallel (|t_A × t_B| ≥ 1e-9) and cross in plan beyond both
/// clamps and before both ends, each held in all DOFs at its start, the second above
/// the first (b semi-axes vertical, along global z), one step moving the second
/// beam's start by a vertical displacement only.
CrossingCantilevers crossing_cantilevers(const Scene& scene);

/// F = δ₀ / (c_A + c_B + 1/ε) [N] for a point penalty ε [N/m] > 0.
double crossing_cantilevers_force(const CrossingCantilevers& geometry, double penalty);

}  // namespace bc
