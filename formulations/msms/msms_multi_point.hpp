// Multi-point MS-MS for near-parallel element pairs (docs/formulation.md §5,
// "Multi-point MS-MS for near-parallel pairs", (5.11)–(5.16)).
//
// Two beams lying along each other touch on a line, and the single point of (4.1) is
// then not unique (near_parallel). Below a chord angle the pair is carried instead by
// K ring points on A: ring k is A's section at the fixed ζ_k = −1 + (2k + 1)/K (5.12),
// and its local problem has the three unknowns y = [θ_A, ζ_B, θ_B] (the closest or the
// deepest point of that section curve against B's surface), solved on the normal-
// alignment system (4.12) without its ζ_A row and column. A ring point acts in this pair
// only while ζ_B ∈ [−1, 1) (5.13), so the neighbouring pair of B takes it over without
// double counting; its penalty energy carries the weight w_k = 1/K, so that a uniform
// penetration of two parallel elements gives the same force ε δ as one point.
//
// The switch between the single point and the ring points is smooth (5.11), (5.15):
//   λ(d) = S(t), t = (x_off − x)/(x_off − x_full) clamped to [0, 1], S = 10t³ − 15t⁴ + 6t⁵,
//   x = sin² of the angle between the two end-node chords,
//   W = (1 − λ) W_single + λ Σ_k w_k W_k,
// and since λ depends on the end-node positions, its gradient and Hessian enter every
// contribution's residual and tangent (5.16): C² in the DOFs, so Newton stays quadratic
// across the switch. Units: angles in degrees in the options, ζ dimensionless, θ in rad.
//
// Face points (off unless face_points = M > 0; (5.17)): where two flat-faced sections meet
// (both n ≥ face_points_min_exponent) a ring's deepest point jumps across the face as the
// faces' relative tilt changes sign, so its torsional response has no bounded derivative.
// Such a ring is carried instead by M fixed points Γ_A(ζ_k, θ_j) of its section curve, each
// projected on B's surface (two unknowns), acting while inside B, with weight w_k ω_j
// (ω_j: the point's share of the perimeter, times 4): a penalty per unit area across the
// face. These pairs blend with the single point over their own angles
// (face_points_full_angle, face_points_off_angle).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "formulations/msms/beam_surface.hpp"
#include "formulations/msms/msms_local_problem.hpp"
#include "formulations/msms/msms_pair_kernel.hpp"

namespace bc {

/// [contact.msms] multi_point, multi_point_full_angle, multi_point_off_angle, face_points,
/// face_points_min_exponent, face_points_full_angle, face_points_off_angle.
struct MsmsMultiPointOptions {
  int points = 0;               ///< ring points per element pair K; 0: off (single point)
  double full_angle_deg = 2.0;  ///< chord angle at and below which only ring points act
  double off_angle_deg = 5.0;   ///< chord angle at and above which only the single point acts
  int face_points = 0;          ///< face points per ring M; 0: each ring acts on its deepest point
  double face_min_exponent = 8.0;     ///< face points only where both sections have n ≥ this
  double face_full_angle_deg = 60.0;  ///< chord angle at and below which face points alone act
  double face_off_angle_deg = 70.0;  ///< chord angle at and above which the single point alone acts
  /// A pair of these two sections carries face points (5.17) instead of ring points.
  bool face_points_for(const SuperellipseSection& a, const SuperellipseSection& b) const {
    return face_points > 0 && a.n() >= face_min_exponent && b.n() >= face_min_exponent;
  }
  bool enabled() const { return points > 0; }
};

/// λ of (5.11) and its derivatives over the pair DOFs (24, layout of msms_pair_kernel.hpp;
/// only the displacement DOFs of the four end nodes are non-zero).
struct MsmsBlend {
  double weight = 0.0;                               ///< λ ∈ [0, 1]: the ring points' share
  MsmsPairVector gradient = MsmsPairVector::Zero();  ///< ∂λ/∂d
  MsmsPairMatrix hessian = MsmsPairMatrix::Zero();   ///< ∂²λ/∂d² (only if with_hessian)
  /// λ is strictly between 0 and 1, where its derivatives may be non-zero.
  bool blending() const { return weight > 0.0 && weight < 1.0; }
};

/// λ(d) of the pair at its current end-node positions (5.11), with its gradient, and its
/// Hessian if `with_hessian` (what a tangent needs).
MsmsBlend msms_multi_point_blend(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                 const MsmsMultiPointOptions& options, bool with_hessian);

/// ζ_k of ring point k of K (5.12).
inline double msms_ring_zeta(int k, int points) { return -1.0 + (2.0 * k + 1.0) / points; }

/// Start of ring point `zeta_a` without history: ζ_B of the projection of A's chord point
/// on B's chord line (not clamped), θ_A and θ_B of the support points facing each other
/// along the common perpendicular. Returns c = [ζ_a, θ_A, ζ_B, θ_B].
Eigen::Vector4d msms_ring_initial_guess(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                        double zeta_a);

/// The local problem of one ring point (5.12)–(5.13): c = [ζ_a, y] with ζ_a held. The
/// status is outside_element when ζ_B ∉ [−1, 1); `in_contact` as (4.18) with that range.
/// @param start  [ζ_a, θ_A, ζ_B, θ_B] (its ζ_A entry is ignored)
MsmsLocalSolution solve_msms_ring_point(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                        double zeta_a, const Eigen::Vector4d& start,
                                        const MsmsLocalOptions& options);

/// Penalty response of one ring point, unweighted (5.14): as msms_pair_kernel, with the
/// sensitivity of the three free coordinates only.
void msms_ring_pair_kernel(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                           double penalty, double zeta_a, const Eigen::Vector4d& start,
                           const MsmsLocalOptions& options, bool with_tangent, MsmsPairResult& out);

/// θ_j = 2π (j + ½)/M of face point j of M on A's section (5.17).
double msms_face_point_theta(int j, int points);

/// ω_j of the M face points (5.17): each point's share of the section's perimeter (midpoint
/// rule in θ), times 4, so that one face of a square carries weight 1 (the force of one
/// point when it penetrates uniformly). Σ_j ω_j = 4.
std::vector<double> msms_face_point_weights(const SuperellipseSection& section, int points);

/// Penalty response of one face point (5.17), unweighted: the fixed point Γ_A(ζ_a, θ_a)
/// projected on B's surface (two unknowns [ζ_B, θ_B], from `start` if `start_valid`, else
/// from the projection in B's section plane), acting while inside B with ζ_B ∈ [−1, 1);
/// the tangent has the sensitivity of [ζ_B, θ_B] only.
void msms_face_point_kernel(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                            double penalty, double zeta_a, double theta_a,
                            const Eigen::Vector4d& start, bool start_valid,
                            const MsmsLocalOptions& options, bool with_tangent,
                            MsmsPairResult& out);
/// Same, on surfaces already built (the contact builds them once per pair, not per point).
void msms_face_point_kernel(const BeamSurface& a, const BeamSurface& b, double penalty,
                            double zeta_a, double theta_a, const Eigen::Vector4d& start,
                            bool start_valid, const MsmsLocalOptions& options, bool with_tangent,
                            MsmsPairResult& out);

/// One contribution scaled into the blend (5.16): with its share σ (1 − λ for the single
/// point, λ w_k for ring point k) and σ's gradient and Hessian, the residual becomes
/// σ r + W ∇σ and the tangent σ K + ∇σ rᵀ + r ∇σᵀ + W ∇²σ (W: the unscaled energy);
/// energy, force and moment are scaled by σ.
void scale_into_blend(double share, const MsmsPairVector& share_gradient,
                      const MsmsPairMatrix& share_hessian, bool with_tangent, MsmsPairResult& out);

}  // namespace bc
