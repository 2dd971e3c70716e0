// Point-to-point local problem (docs/formulation.md §9, (9.1)–(9.4)): the closest
// points of two element centerlines x_A(ξ), x_B(η) (all nodes of each element, so
// 3-node elements are curved; formulations/search/centerline.hpp).
//
// Unknowns c = (ξ, η) minimize f = ½ |r|², r = x_A(ξ) − x_B(η):
//   P = ∂f/∂c = [ r·x_A,ξ ,  −r·x_B,η ]                                         (9.1)
//   H = [ x_A,ξ·x_A,ξ + r·x_A,ξξ     −x_A,ξ·x_B,η          ]
//       [ −x_A,ξ·x_B,η               x_B,η·x_B,η − r·x_B,ηη ]                      (9.2)
// Newton on the column-scaled system (D = diag(1/|x_A,ξ|, 1/|x_B,η|), so D P = [r·t̂_A,
// −r·t̂_B] is a length), shifted when D H D is not positive definite, each step bounded
// by |Δξ|, |Δη| ≤ 0.5 and accepted by an Armijo backtracking on f. Converged when
// max |D P| ≤ tolerance·ℓ (plus a round-off floor 64 ε (|x_A| + |x_B|)), ℓ the larger
// radius of the two sections.
//
// The closest point is not unique for parallel tangents (H singular): the problem is
// reported near_parallel as soon as the angle φ between the tangents at an iterate,
// sin φ = |x_A,ξ × x_B,η| / (|x_A,ξ| |x_B,η|), is below `parallel_angle`, and the pair
// does not act (9.4).
//
// Classification (first match wins): not_converged (non-finite values); outside_element
// (|ξ| or |η| > 1 + zeta_tolerance at the end, or an iterate beyond |4|: the closest
// points belong to neighbouring elements); near_parallel; intersection_root (the
// centerlines meet, |r| ≤ 1e-12 ℓ: the normal is undefined); not_converged (iteration
// cap, or no descent); converged.
#pragma once

#include <Eigen/Dense>

#include "formulations/contact_formulation.hpp"
#include "formulations/search/centerline.hpp"

namespace bc {

struct PtpLocalOptions {
  double tolerance = 1e-12;  ///< on |r·t̂|, relative to ℓ
  int max_iterations = 50;
  double parallel_angle = 0.0174532925199432958;  ///< [rad], 1°: below it near_parallel
  double zeta_tolerance = 0.1;  ///< |ξ| ≤ 1 + this counts as inside (possible neighbours)
};

template <int NA, int NB>
struct PtpLocalSolution {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();  ///< (ξ, η)
  LocalStatus status = LocalStatus::not_converged;
  int iterations = 0;
  CenterlinePoint<NA> a;            ///< x_A and its derivatives at ξ
  CenterlinePoint<NB> b;            ///< x_B and its derivatives at η
  Vec3 r = Vec3::Zero();            ///< x_A − x_B [m]
  double distance = 0.0;            ///< |r| [m]
  double sin_angle = 0.0;           ///< sin φ between the tangents at the solution
  bool residual_converged = false;  ///< max |D P| within the tolerance at c
};

/// Solve and classify the closest-point problem of two centerlines.
/// @param start         initial (ξ, η): the pair's last solution, or chord_closest_parameters
/// @param length_scale  ℓ [m], > 0 (the larger section radius)
template <int NA, int NB>
PtpLocalSolution<NA, NB> solve_ptp_local_problem(const Centerline<NA>& a, const Centerline<NB>& b,
                                                 const Eigen::Vector2d& start, double length_scale,
                                                 const PtpLocalOptions& options);

}  // namespace bc
