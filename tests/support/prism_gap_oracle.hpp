// Exact signed gap of two straight superelliptical prisms of unbounded length: the
// reference of the MS-MS local problem sweep (docs/formulation.md §4, "The pose sweep",
// (4.19)–(4.21)). A test oracle, not part of the program.
//
// Signed distance of two convex bodies as the best separating (or least overlapping)
// slab, for unit directions v and the section support functions h (7.5):
//   s = max_v φ(v),   φ(v) = v·(x_B − x_A) − h_A(v) − h_B(v)                  (4.19)
// (the sections are centrally symmetric, so h(−v) = h(v); s > 0 is the distance, s < 0
// minus the least translation that separates the bodies).
//  * Crossing axes t_A ∦ t_B: for unbounded prisms only v = ±m, m = t_A × t_B/|·|, has a
//    finite support, so (4.19) is closed form, with m oriented so that v·Δ ≥ 0 (4.20).
//    The contact points are the support points of A along m and of B along −m, their
//    axial positions the unique pair that makes Γ_B − Γ_A parallel to m.
//  * Parallel axes: (4.19) over the unit circle of the section plane, by dense
//    sampling and golden-section refinement of every sampled local maximum (4.21); the
//    axial position of the contact is not unique.
// The gap of the unbounded prisms is the MS-MS gap of the straight elements whenever
// the contact points lie inside both elements (|ζ| ≤ 1), because the MS-MS surfaces
// (3.6) of straight elements with equal end rotations are these lateral surfaces.
#pragma once

#include <vector>

#include "beams/rotation.hpp"

namespace bc::test_support {

/// A straight prism: axis point `centre`, section frame (e1: a, e2: b, e3: axis) and
/// half-length (the element's ζ = ±1 at centre ± half_length e3).
struct StraightPrism {
  Vec3 centre = Vec3::Zero();
  Mat3 frame = Mat3::Identity();
  double half_length = 1.0;
  double a = 1.0, b = 1.0, n = 2.0;
};

struct PrismGapReference {
  double gap = 0.0;                     ///< exact signed gap s (4.19) [m]
  Vec3 direction = Vec3::Zero();        ///< maximizing v: unit, from A towards B
  double zeta_a = 0.0, zeta_b = 0.0;    ///< axial positions of the contact (crossing only)
  double theta_a = 0.0, theta_b = 0.0;  ///< section angles of the support points
  /// Parallel axes: the values of φ at every other (refined) local maximum of φ on the
  /// circle (other critical points of the 2-D problem); empty for crossing axes.
  std::vector<double> other_maxima;
};

/// Support point of the section of `prism` in the global direction v (relative to the
/// axis point, global coordinates) and the section angle θ with c(θ) at that point.
Vec3 section_support(const StraightPrism& prism, const Vec3& v, double* theta = nullptr);

/// (4.20): exact gap of two prisms with non-parallel axes.
PrismGapReference crossing_prism_gap(const StraightPrism& a, const StraightPrism& b);

/// (4.21): gap of two prisms with parallel axes (b.frame.col(2) = ±a.frame.col(2)).
/// @param samples  directions of the global sampling of the circle
PrismGapReference parallel_prism_gap(const StraightPrism& a, const StraightPrism& b,
                                     int samples = 720);

}  // namespace bc::test_support
