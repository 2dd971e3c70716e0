// Independent distance between two convex "section prisms", for verifying the
// local closest-point problems of the formulations (docs/formulation.md §7,
// "Independent distance computation", (7.5)–(7.7): libccd GJK on the exact convex
// section prism, dense sampling).
//
// Section prism: a straight element whose two end sections have the same
// rotation R. Its surface (docs/formulation.md (3.6) with R_1 = R_2 = R) is
//   Γ(ζ, θ) = x(ζ) + R c(θ),   x(ζ) on the segment [start, end],
// and the convex body is the segment ⊕ the superelliptical disc
//   D = { R [x, y, 0]ᵀ : |x/a|ⁿ + |y/b|ⁿ ≤ 1 },  n ≥ 2
// (lateral surface plus the two flat end caps). The axis end − start need not be
// along R e3: a sheared prism is still convex.
//
// Support function (exact, closed form; (7.5)). For a direction d, let (d1, d2) be its
// components on R e1, R e2 and g = (a d1, b d2). Maximizing g·(u, v) over
// |u|ⁿ + |v|ⁿ ≤ 1 is Hölder's inequality with the dual exponent p = n/(n − 1):
//   h_D(d) = ‖g‖_p,   u = sign(g1) |g1|^(p−1) / ‖g‖_p^(p−1)   (v likewise),
// the support point is R [a u, b v, 0]ᵀ, and for the prism
//   s(d) = (start if d·(end − start) ≤ 0, else end) + s_D(d).
//
// Distance: FCL's libccd-based GJK (fcl::detail::GJKSignedDistance, a detail API
// wrapped only in convex_distance.cpp; libccd 2.1 itself has no GJK distance),
// EPA for the penetration depth when the bodies overlap. For separated bodies the
// result is bracketed: distance = |point_a − point_b| for points of the two
// bodies (an upper bound), lower_bound = the width of a separating slab (7.6)
//   f(v) = −h_A(v) − h_B(−v)   (unit v; h the support value, ∇f = s_B(−v) − s_A(v)),
// maximized by ascent on the sphere from GJK's direction (a certificate: the exact
// distance lies in [lower_bound, distance]; the ascent's support pairs may also
// lower the upper bound, which GJK already had tight in every tested case).
//
// The brute-force cross-check by dense sampling is a test oracle, not part of the
// program: tests/support/dense_sampling.hpp.
//
// Units: lengths in metres.
#pragma once

#include <Eigen/Dense>

#include "beams/rotation.hpp"

namespace bc {

struct PrismGeometry {
  Vec3 start = Vec3::Zero();         ///< centre of the first end section [m]
  Vec3 end = Vec3::UnitZ();          ///< centre of the second end section [m]
  Mat3 rotation = Mat3::Identity();  ///< section frame → global (e1: a, e2: b)
  double a = 1.0;                    ///< semi-axis along R e1 [m], > 0
  double b = 1.0;                    ///< semi-axis along R e2 [m], > 0
  double n = 2.0;                    ///< exponent, ≥ 2
};

/// Support point (a u, b v) of the superelliptical disc |x/a|ⁿ + |y/b|ⁿ ≤ 1 in
/// the in-plane direction (dx, dy); the centre for a zero direction.
Eigen::Vector2d superellipse_support(double a, double b, double n, double dx, double dy);

/// Boundary point c(θ) = ρ(θ) [a cos θ, b sin θ] with ρ = (|cos θ|ⁿ + |sin θ|ⁿ)^(−1/n).
Eigen::Vector2d superellipse_boundary(double a, double b, double n, double theta);

/// Support point of the prism in the global direction `direction` (any length > 0).
Vec3 prism_support(const PrismGeometry& prism, const Vec3& direction);

struct ConvexDistanceResult {
  bool ok = false;              ///< GJK (or EPA) converged
  bool separated = false;       ///< the bodies do not overlap
  double distance = 0.0;        ///< > 0 separated; −(penetration depth) when overlapping [m]
  double lower_bound = 0.0;     ///< separated only: certified lower bound of the distance [m]
  Vec3 point_a = Vec3::Zero();  ///< closest (or deepest) point of body A, global
  Vec3 point_b = Vec3::Zero();  ///< closest (or deepest) point of body B, global
};

/// Signed distance of two section prisms by GJK / EPA.
/// @param tolerance  GJK stops when an iteration improves the distance by less
///                   than this [m]; EPA stops when its bounds are this close
/// Throws std::invalid_argument for a, b ≤ 0 or n < 2.
ConvexDistanceResult convex_prism_distance(const PrismGeometry& a, const PrismGeometry& b,
                                           double tolerance = 1e-13);

}  // namespace bc
