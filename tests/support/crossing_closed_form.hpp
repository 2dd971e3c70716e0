// Test view of the closed form of two crossing cantilevers pressed together
// (docs/formulation.md (7.4), benchmarks/harness/analytic.hpp): the contact force
// F = δ₀ / (c_A + c_B + 1/ε) with each cantilever's Timoshenko compliance at the
// crossing, c = L³/(3 E I₁) + L/(k G A). Beam 0 (A) along x, beam 1 (B) along y above
// it, both clamped at their start; the first step moves B's clamp by (0, 0, −d).
#pragma once

#include <limits>

#include "benchmarks/harness/scene.hpp"

namespace bc::test_support {

struct CrossingGeometry {
  double length_a = 0.0, length_b = 0.0;                        ///< clamp → crossing [m]
  double overlap = 0.0;                                         ///< δ₀ [m]
  double compliance_a = 0.0, compliance_b = 0.0;                ///< [m/N]
  double bending_stiffness_a = 0.0, bending_stiffness_b = 0.0;  ///< E I₁ [N m²]
  double top_of_a = 0.0, top_of_b = 0.0;                        ///< vertical semi-axes b [m]
  double across_a = 0.0, across_b = 0.0;                        ///< horizontal semi-axes a [m]
  Vec3 clamp_a = Vec3::Zero(), clamp_b = Vec3::Zero();          ///< reference positions
};

/// The closed-form data (benchmarks/harness/analytic.hpp, the one implementation) and
/// the section data the tests also check.
CrossingGeometry crossing_geometry(const Scene& scene);

/// F [N] for a point penalty ε [N/m]; the rigid limit δ₀/(c_A + c_B) for ε = ∞.
double analytic_force(const CrossingGeometry& g,
                      double penalty = std::numeric_limits<double>::infinity());

}  // namespace bc::test_support
