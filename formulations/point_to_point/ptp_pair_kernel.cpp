// Point-to-point penalty pair kernel (docs/formulation.md §9); see ptp_pair_kernel.hpp.
#include "formulations/point_to_point/ptp_pair_kernel.hpp"

#include <algorithm>

namespace bc {

template <int NA, int NB>
void ptp_pair_kernel(const Centerline<NA>& a, const Centerline<NB>& b, double radius_a,
                     double radius_b, double penalty, const Eigen::Vector2d& start,
                     const PtpLocalOptions& options, bool with_tangent,
                     PtpPairResult<NA, NB>& out) {
  constexpr int kDofs = PtpPairResult<NA, NB>::kDofs;
  out.local = solve_ptp_local_problem(a, b, start, std::max(radius_a, radius_b), options);
  const PtpLocalSolution<NA, NB>& local = out.local;
  out.residual.setZero();
  out.tangent.setZero();
  out.energy = 0.0;
  out.force_on_a.setZero();
  const double rho = local.distance;
  out.normal = rho > 0.0 ? Vec3(local.r / rho) : Vec3::Zero();
  out.gap = rho - radius_a - radius_b;
  out.active = local.status == LocalStatus::converged && out.gap < 0.0;
  if (!out.active) return;

  // 1. J_r = ∂r/∂d (3 × kDofs) and ∂g/∂d = J_rᵀ n.
  const Vec3& n = out.normal;
  Eigen::Matrix<double, 3, kDofs> jr = Eigen::Matrix<double, 3, kDofs>::Zero();
  for (int i = 0; i < NA; ++i)
    jr.template block<3, 3>(0, 3 * i).diagonal().setConstant(local.a.shape.value[i]);
  for (int j = 0; j < NB; ++j) {
    jr.template block<3, 3>(0, 3 * (NA + j)).diagonal().setConstant(-local.b.shape.value[j]);
  }
  const Eigen::Matrix<double, kDofs, 1> g_d = jr.transpose() * n;

  // 2. Energy, residual, force.
  const double g = out.gap;
  out.energy = 0.5 * penalty * g * g;
  out.residual = penalty * g * g_d;
  out.force_on_a = -penalty * g * n;
  if (!with_tangent) return;

  // 3. Second derivatives of h = ρ (9.9) and the sensitivity term.
  // (I − n nᵀ)/ρ formed once: dividing every entry of the products below by ρ would cost
  // more than the products. Coefficient-based products: at these fixed sizes Eigen's
  // default (blocked GEMM with packing) costs more than the arithmetic.
  const Mat3 projector = (Mat3::Identity() - n * n.transpose()) / rho;
  Eigen::Matrix<double, 3, 2> r_c;
  r_c.col(0) = local.a.tangent;
  r_c.col(1) = -local.b.tangent;
  const Eigen::Matrix<double, 3, kDofs> projected_jr = projector * jr;
  const Eigen::Matrix<double, kDofs, kDofs> h_dd = jr.transpose().lazyProduct(projected_jr);
  Eigen::Matrix<double, 2, kDofs> h_cd = r_c.transpose() * projected_jr;
  for (int i = 0; i < NA; ++i) {
    h_cd.template block<1, 3>(0, 3 * i) += local.a.shape.derivative[i] * n.transpose();
  }
  for (int j = 0; j < NB; ++j) {
    h_cd.template block<1, 3>(1, 3 * (NA + j)) -= local.b.shape.derivative[j] * n.transpose();
  }
  Eigen::Matrix2d h_cc = r_c.transpose() * projector * r_c;
  h_cc(0, 0) += n.dot(local.a.curvature);
  h_cc(1, 1) -= n.dot(local.b.curvature);
  // h_cc⁻¹ in closed form: det h_cc ≈ |x_A,ξ × x_B,η|²/ρ² at an active point, bounded away
  // from 0 by the near-parallel test (9.4).
  Eigen::Matrix2d h_cc_inverse;
  h_cc_inverse << h_cc(1, 1), -h_cc(0, 1), -h_cc(1, 0), h_cc(0, 0);
  h_cc_inverse /= h_cc(0, 0) * h_cc(1, 1) - h_cc(0, 1) * h_cc(1, 0);
  const Eigen::Matrix<double, 2, kDofs> sensitivity = h_cc_inverse.lazyProduct(h_cd);
  out.tangent =
      penalty * (g_d * g_d.transpose() + g * (h_dd - h_cd.transpose().lazyProduct(sensitivity)));
  out.tangent = 0.5 * (out.tangent + out.tangent.transpose()).eval();
}

// The element pairs that occur: linear and quadratic elements on either side.
template void ptp_pair_kernel<2, 2>(const Centerline<2>&, const Centerline<2>&, double, double,
                                    double, const Eigen::Vector2d&, const PtpLocalOptions&, bool,
                                    PtpPairResult<2, 2>&);
template void ptp_pair_kernel<2, 3>(const Centerline<2>&, const Centerline<3>&, double, double,
                                    double, const Eigen::Vector2d&, const PtpLocalOptions&, bool,
                                    PtpPairResult<2, 3>&);
template void ptp_pair_kernel<3, 2>(const Centerline<3>&, const Centerline<2>&, double, double,
                                    double, const Eigen::Vector2d&, const PtpLocalOptions&, bool,
                                    PtpPairResult<3, 2>&);
template void ptp_pair_kernel<3, 3>(const Centerline<3>&, const Centerline<3>&, double, double,
                                    double, const Eigen::Vector2d&, const PtpLocalOptions&, bool,
                                    PtpPairResult<3, 3>&);

}  // namespace bc
