// Point-to-point penalty contact of one element pair (Wriggers & Zavarise 1997;
// docs/formulation.md §9, (9.5)–(9.10)): a pure function of the two elements' node
// positions.
//
// Pair DOFs d = [x_A1 … x_A,NA, x_B1 … x_B,NB], the displacement DOFs of every node
// (3 per node; rotations do not enter). With the closest points c* = (ξ*, η*) of the
// centerlines (ptp_local_problem.hpp), r = x_A(ξ*) − x_B(η*), ρ = |r|, n = r/ρ (from B
// towards A) and the section radii R_A, R_B:
//   g = ρ − R_A − R_B,   active ⇔ g < 0 and the local problem converged inside both
//   elements and not near-parallel                                                (9.5)
//   W = ½ ε g²                                                                      (9.6)
//   residual = ∂W/∂d = ε g J_rᵀ n,   J_r = ∂r/∂d = [N_i(ξ*) I … | −N_j(η*) I …]    (9.7)
//   tangent  = ε ( J_rᵀ n nᵀ J_r + g (h_dd − h_cdᵀ h_cc⁻¹ h_cd) )                   (9.8)
// with the derivatives of h = ρ at fixed c and the closest-point sensitivity
// ∂c*/∂d = −h_cc⁻¹ h_cd (envelope theorem: h_c = 0 at c*):
//   h_dd = J_rᵀ (I − n nᵀ) J_r / ρ
//   h_cd = r_cᵀ (I − n nᵀ) J_r / ρ + [ N_i'(ξ*) nᵀ … | 0 ; 0 | −N_j'(η*) nᵀ … ],
//          r_c = [x_A,ξ, −x_B,η]
//   h_cc = r_cᵀ (I − n nᵀ) r_c / ρ + diag(n·x_A,ξξ, −n·x_B,ηη)                       (9.9)
// The force on A is −ε g n at x_A(ξ*) (pointing from B to A), B gets the opposite;
// the contact points on the surfaces are x_A − R_A n and x_B + R_B n           (9.10)
// Units: ε in N/m.
#pragma once

#include <Eigen/Dense>

#include "formulations/point_to_point/ptp_local_problem.hpp"

namespace bc {

template <int NA, int NB>
struct PtpPairResult {
  static constexpr int kDofs = 3 * (NA + NB);
  PtpLocalSolution<NA, NB> local;
  bool active = false;
  double gap = 0.0;                ///< g = ρ − R_A − R_B [m]
  double energy = 0.0;             ///< W [J]
  Vec3 normal = Vec3::Zero();      ///< n, from B towards A
  Vec3 force_on_a = Vec3::Zero();  ///< −ε g n [N]
  Eigen::Matrix<double, kDofs, 1> residual = Eigen::Matrix<double, kDofs, 1>::Zero();
  Eigen::Matrix<double, kDofs, kDofs> tangent = Eigen::Matrix<double, kDofs, kDofs>::Zero();
};

/// Point-to-point contact of one element pair.
/// @param radius_a, radius_b  section radii [m] (circular, or an equivalent radius)
/// @param start               start of the closest-point search (last solution or chord guess)
/// @param with_tangent        compute `tangent` (otherwise left zero)
template <int NA, int NB>
void ptp_pair_kernel(const Centerline<NA>& a, const Centerline<NB>& b, double radius_a,
                     double radius_b, double penalty, const Eigen::Vector2d& start,
                     const PtpLocalOptions& options, bool with_tangent, PtpPairResult<NA, NB>& out);

}  // namespace bc
