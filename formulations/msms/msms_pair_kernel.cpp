// MS-MS penalty pair kernel (formulation.md §5); see msms_pair_kernel.hpp.
#include "formulations/msms/msms_pair_kernel.hpp"

namespace bc {

void msms_pair_kernel(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b, double penalty,
                      const Eigen::Vector4d& start, bool was_penetrating,
                      const MsmsLocalOptions& options, bool with_tangent, MsmsPairResult& out) {
  const BeamSurface surface_a(a);
  const BeamSurface surface_b(b);
  MsmsLocalEvaluation ev;
  out.local = solve_msms_local_problem(surface_a, surface_b, start, was_penetrating, options, &ev);
  out.active = out.local.status == LocalStatus::converged && out.local.gap < 0.0;
  out.energy = 0.0;
  out.force_on_a.setZero();
  out.moment_on_a_about_axis_point.setZero();
  if (!out.active || !with_tangent) out.tangent.setZero();
  if (!out.active) {
    out.residual.setZero();
    return;
  }

  // 1. Gap vector and its DOF Jacobian ∂g/∂d = [J_A, −J_B] at c*.
  const Vec3& g = ev.g;
  Eigen::Matrix<double, 3, kMsmsPairDofs> dg_dd;
  dg_dd.leftCols<12>() = surface_a.dof_jacobian(ev.a);
  dg_dd.rightCols<12>() = -surface_b.dof_jacobian(ev.b);

  // 2. Energy, residual, force and moment on A.
  out.energy = 0.5 * penalty * g.squaredNorm();
  out.residual.noalias() = penalty * (dg_dd.transpose() * g);
  out.force_on_a = -penalty * g;
  out.moment_on_a_about_axis_point = (ev.a.position - ev.a.axis_point).cross(out.force_on_a);
  if (!with_tangent) return;

  // 3. F_cd = Gᵀ ∂g/∂d + Σ_k g_k ∂²g_k/∂c∂d (4×24).
  //    (Coefficient-based lazy products: these fixed sizes are too small for GEMM.)
  Eigen::Matrix<double, 4, kMsmsPairDofs> f_cd;
  f_cd.noalias() = ev.jacobian.transpose().lazyProduct(dg_dd);
  f_cd.block<2, 12>(0, 0) += surface_a.contracted_mixed_hessian(ev.a, g);
  f_cd.block<2, 12>(2, 12) += surface_b.contracted_mixed_hessian(ev.b, -g);

  // 4. Sensitivity ∂c*/∂d = −H⁻¹ F_cd, with H⁻¹ = D (D H D)⁻¹ D and
  //    D = diag(1/|∂g/∂c_i|) (the scaled 4×4 is well conditioned unless the pair is
  //    near_parallel, which is never active).
  Eigen::Vector4d d;
  for (int i = 0; i < 4; ++i) d[i] = 1.0 / ev.jacobian.col(i).norm();
  const Eigen::Matrix4d hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
  const Eigen::Matrix4d h_inverse = d.asDiagonal() * hs.inverse() * d.asDiagonal();

  // 5. K/ε = (∂g/∂d)ᵀ(∂g/∂d) − F_dc H⁻¹ F_cd + the two contracted DOF Hessians,
  //    the first two as one product [∂g/∂d; F_cd]ᵀ [∂g/∂d; −H⁻¹ F_cd] (7 inner terms).
  Eigen::Matrix<double, 7, kMsmsPairDofs> left;
  Eigen::Matrix<double, 7, kMsmsPairDofs> right;
  left.topRows<3>() = dg_dd;
  left.bottomRows<4>() = f_cd;
  right.topRows<3>() = dg_dd;
  right.bottomRows<4>().noalias() = -h_inverse.lazyProduct(f_cd);
  out.tangent.noalias() = left.transpose().lazyProduct(right);
  out.tangent.topLeftCorner<12, 12>() += surface_a.contracted_dof_hessian(ev.a, g);
  out.tangent.bottomRightCorner<12, 12>() += surface_b.contracted_dof_hessian(ev.b, -g);
  out.tangent *= penalty;
}

}  // namespace bc
