// Closed-form references the harness compares runs against (docs/harness.md
// "References"). One implementation, used by the suite tables.
//
// Crossing cantilevers (docs/formulation.md (7.4)–(7.4d), the scenes
// benchmarks/scenes/validation/crossing_cantilevers_*.toml, the stress scenes
// benchmarks/scenes/stress/{crossing_angle,flat_faces,slenderness,penalty}/): two
// straight horizontal beams crossing in plan at any angle θ > 0, each clamped at its
// start, the second one's clamp moved rigidly down by d in the first step so that
// the surfaces would overlap by δ₀ = d − g₀ at the crossing.
//
// Leading order (7.4): with each cantilever's Timoshenko compliance at the crossing
// (7.4a), c = L³/(3 E I₁) + L/(k G A), the penalty force is F = δ₀ / (c_A + c_B + 1/ε).
//
// With the contact point off the crossing (7.4b)–(7.4d): the bending slopes tilt the
// two surfaces against each other, so the closest point moves from the crossing to
// where the sections' own slopes balance the tilt (for flat faces, n ≫ 2, towards a
// corner of the faces' overlap); there each cantilever is loaded at a shorter
// distance from its clamp and off its axis (torsion). The force and the point solve
// the small nonlinear system (7.4d) of linear beam theory; this is the harness's
// reference (crossing_cantilevers_contact).
// Units SI.
#pragma once

#include "benchmarks/harness/scene.hpp"

#include <Eigen/Dense>

namespace bc {

/// One cantilever of the pair, in plan: clamp, unit axis t and lateral n = e_z × t,
/// its section (a horizontal, b vertical, exponent n) and stiffnesses.
struct CrossingCantilever {
  Eigen::Vector2d clamp = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
  double a = 0.0, b = 0.0, exponent = 2.0;  ///< section semi-axes [m], n
  double bending = 0.0;                     ///< E I₁ [N m²]
  double shear = 0.0;                       ///< k G A [N]
  double torsion = 0.0;                     ///< G J [N m²]
  double length = 0.0;                      ///< clamp → free end [m]
};

struct CrossingCantilevers {
  double length_a = 0.0, length_b = 0.0;          ///< clamp → crossing [m]
  double initial_gap = 0.0;                       ///< g₀ between the surfaces [m]
  double overlap = 0.0;                           ///< δ₀ = push − g₀ [m]
  double compliance_a = 0.0, compliance_b = 0.0;  ///< (7.4) at the crossing [m/N]
  CrossingCantilever beam_a, beam_b;
};

/// The single contact point of (7.4d) and its force.
struct CrossingContact {
  double force = 0.0;                       ///< F [N]
  Eigen::Vector2d point;                    ///< the contact point in plan [m]
  double axial_a = 0.0, axial_b = 0.0;      ///< clamp → point along each axis [m]
  double lateral_a = 0.0, lateral_b = 0.0;  ///< offset of the point from each axis [m]
  int iterations = 0;                       ///< Newton iterations of (7.4d)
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

/// The contact point and force of (7.4b)–(7.4d) for a point penalty ε [N/m] > 0.
/// Throws std::invalid_argument if the system has no solution its Newton iteration
/// finds, or only one with the point beyond a beam's end (the harness then leaves the
/// reference blank).
CrossingContact crossing_cantilevers_contact(const CrossingCantilevers& geometry, double penalty);

}  // namespace bc
