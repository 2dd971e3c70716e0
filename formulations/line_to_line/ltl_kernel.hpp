// Line-to-line contact (Meier, Popp & Wall 2016; docs/formulation.md §10): the pure
// geometry and physics of one slave Gauss point and the segmentation of the slave
// element. Pair DOFs d = [x_s1 … x_s,NS, x_m1 … x_m,NM] (displacement DOFs of every
// node of the slave and the master element, 3 per node).
//
// Segmentation (10.1): the part of the slave centerline that belongs to a master
// element is where x_s(ξ) lies between the master's end normal planes,
//   F₋(ξ) = (x_s(ξ) − x_m(−1))·x_m,η(−1) ≥ 0   and   F₊(ξ) = (x_s(ξ) − x_m(+1))·x_m,η(+1) ≤ 0,
// both polynomials in ξ of degree ≤ 2, solved in closed form, in the current
// configuration (as Meier, Popp & Wall do), so a contact sliding past a master end is
// carried over to the neighbouring master element within a Newton iteration. The
// tangent treats the Gauss points as fixed in ξ: it omits the motion of the segment
// boundaries with d, exact whenever no boundary lies where the penalty law acts
// (10.10); across a master end the integrand is continuous, so those terms cancel
// between the two pairs up to the quadrature error.
//
// Gauss point (10.2)–(10.9): the point x_s(ξ_k) is projected orthogonally onto the
// master centerline, (x_s(ξ_k) − x_m(η))·x_m,η(η) = 0 (1 unknown, safeguarded Newton on
// ½|x_s − x_m(η)|²), r = x_s − x_m, ρ = |r|, n = r/ρ, gap g = ρ − R_s − R_m. Energy
// W_k = w_k J_k φ(g) with the quadrature weight w_k, the reference length measure
// J_k = |X_s,ξ(ξ_k)| (slave reference configuration) and the penalty law φ
// (line_penalty_law.hpp). With the projection sensitivity ∂η/∂d = −h_ηη⁻¹ h_ηd:
//   residual = w J φ'(g) J_rᵀ n,   J_r = ∂r/∂d = [N_i(ξ_k) I … | −N_j(η) I …]
//   tangent  = w J ( φ''(g) J_rᵀ n nᵀ J_r + φ'(g) (h_dd − h_ηdᵀ h_ηη⁻¹ h_ηd) )
//   h_dd = J_rᵀ (I − n nᵀ) J_r / ρ,   h_ηd = −x_m,ηᵀ (I − n nᵀ) J_r / ρ − [0 | N_j'(η) nᵀ …]
//   h_ηη = x_m,ηᵀ (I − n nᵀ) x_m,η / ρ − n·x_m,ηη
// The line load on the slave at the point is −φ'(g) n, its resultant over the point
// w J (−φ'(g)) n; the master gets the opposite.
#pragma once

#include <algorithm>
#include <array>

#include <Eigen/Dense>

#include "formulations/contact_formulation.hpp"
#include "formulations/line_to_line/line_penalty_law.hpp"
#include "formulations/search/centerline.hpp"

namespace bc {

struct ProjectionOptions {
  double tolerance = 1e-12;  ///< on |r·t̂_m|, relative to the length scale
  int max_iterations = 50;
  /// |η| ≤ 1 + extension still counts: the segmentation owns the point (on a curved
  /// master the end normal planes and the projection can disagree slightly).
  double extension = 0.5;
};

/// Orthogonal projection of a point onto a centerline.
template <int NM>
struct CenterlineProjection {
  double eta = 0.0;
  LocalStatus status = LocalStatus::not_converged;
  int iterations = 0;
  CenterlinePoint<NM> master;  ///< x_m and its derivatives at η
  Vec3 r = Vec3::Zero();       ///< point − x_m(η) [m]
  double distance = 0.0;       ///< |r| [m]
};

/// Project `point` onto `master` from `start`; statuses: converged, outside_element
/// (|η| beyond 1 + extension), intersection_root (the point lies on the centerline),
/// not_converged.
template <int NM>
CenterlineProjection<NM> project_onto_centerline(const Vec3& point, const Centerline<NM>& master,
                                                 double start, double length_scale,
                                                 const ProjectionOptions& options);

/// Up to three disjoint parts [lo, hi] of the slave's ξ-range that lie between the
/// master's end normal planes (10.1), ascending.
struct SlaveSegmentation {
  int count = 0;
  std::array<double, 3> lo{}, hi{};
};

template <int NS, int NM>
SlaveSegmentation segment_slave(const Centerline<NS>& slave, const Centerline<NM>& master);

template <int NS, int NM>
struct LtlPointResult {
  static constexpr int kDofs = 3 * (NS + NM);
  CenterlineProjection<NM> projection;
  bool acts = false;    ///< the penalty law carries load at this gap and the projection converged
  double gap = 0.0;     ///< g [m]
  double energy = 0.0;  ///< W_k [J]
  Vec3 normal = Vec3::Zero();          ///< n, from the master towards the slave
  Vec3 force_on_slave = Vec3::Zero();  ///< w J (−φ'(g)) n [N]
  Eigen::Matrix<double, kDofs, 1> residual = Eigen::Matrix<double, kDofs, 1>::Zero();
  Eigen::Matrix<double, kDofs, kDofs> tangent = Eigen::Matrix<double, kDofs, kDofs>::Zero();
};

/// One slave Gauss point.
/// @param xi          its slave parameter ξ_k
/// @param weight      w_k J_k [m]: quadrature weight times the reference length measure
/// @param eta_start   start of the projection (the point's last η, or a chord guess)
template <int NS, int NM>
void ltl_point_kernel(const Centerline<NS>& slave, const Centerline<NM>& master, double xi,
                      double weight, double radius_slave, double radius_master,
                      const LinePenalty& law, double eta_start, const ProjectionOptions& options,
                      bool with_tangent, LtlPointResult<NS, NM>& out);

/// Start for the projection of `point` onto a master without history: its projection
/// onto the master's chord, clamped to [−1, 1].
template <int NM>
double chord_projection_start(const Vec3& point, const Centerline<NM>& master) {
  const Vec3 chord = master.nodes[1] - master.nodes[0];
  const double t = (point - master.nodes[0]).dot(chord) / std::max(chord.squaredNorm(), 1e-300);
  return std::clamp(2.0 * t - 1.0, -1.0, 1.0);
}

}  // namespace bc
