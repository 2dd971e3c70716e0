// MS-MS penalty pair kernel (docs/formulation.md §5, (5.1)–(5.10)); see msms_pair_kernel.hpp.
#include "formulations/msms/msms_pair_kernel.hpp"

#include "formulations/msms/msms_local_problem_internal.hpp"

namespace bc {

using internal::msms_column_scaling;
using internal::msms_hessian_pseudo_inverse;
using internal::msms_section_size;
using internal::MsmsLocalEvaluation;

void internal::msms_penalty_response(const BeamSurface& a, const BeamSurface& b,
                                     const MsmsLocalEvaluation& ev, double penalty,
                                     const Eigen::Matrix4d& h_inverse, bool with_tangent,
                                     MsmsPairVector& residual, MsmsPairMatrix& tangent,
                                     double& energy, Vec3& force_on_a, Vec3& moment_on_a) {
  // 1. Gap vector and its DOF Jacobian ∂g/∂d = [J_A, −J_B] at c*.
  const Vec3& g = ev.g;
  Eigen::Matrix<double, 3, kMsmsPairDofs> dg_dd;
  dg_dd.leftCols<12>() = a.dof_jacobian(ev.a);
  dg_dd.rightCols<12>() = -b.dof_jacobian(ev.b);

  // 2. Energy, residual, force and moment on A.
  energy = 0.5 * penalty * g.squaredNorm();
  residual.noalias() = penalty * (dg_dd.transpose() * g);
  force_on_a = -penalty * g;
  moment_on_a = (ev.a.position - ev.a.axis_point).cross(force_on_a);
  if (!with_tangent) return;

  // 3. F_cd = Gᵀ ∂g/∂d + Σ_k g_k ∂²g_k/∂c∂d (4×24).
  //    (Coefficient-based lazy products: these fixed sizes are too small for GEMM.)
  Eigen::Matrix<double, 4, kMsmsPairDofs> f_cd;
  f_cd.noalias() = ev.jacobian.transpose().lazyProduct(dg_dd);
  f_cd.block<2, 12>(0, 0) += a.contracted_mixed_hessian(ev.a, g);
  f_cd.block<2, 12>(2, 12) += b.contracted_mixed_hessian(ev.b, -g);

  // 4. K = ε [(∂g/∂d)ᵀ(∂g/∂d) − F_dc H⁻¹ F_cd] + the two contracted DOF Hessians of
  //    ε g (linear in the contracted vector, so ε is folded in), the first two as one
  //    product [∂g/∂d; F_cd]ᵀ [ε ∂g/∂d; −ε H⁻¹ F_cd] (7 inner terms). K is symmetric:
  //    only its lower triangle is computed, then mirrored.
  Eigen::Matrix<double, 7, kMsmsPairDofs> left;
  Eigen::Matrix<double, 7, kMsmsPairDofs> right;
  left.topRows<3>() = dg_dd;
  left.bottomRows<4>() = f_cd;
  right.topRows<3>() = penalty * dg_dd;
  right.bottomRows<4>().noalias() = (-penalty * h_inverse).lazyProduct(f_cd);
  tangent.triangularView<Eigen::Lower>() = left.transpose().lazyProduct(right);
  const Vec3 force_vector = penalty * g;
  for (int node = 0; node < 2; ++node) {
    // Only the α_i α_i blocks of the contracted DOF Hessians are non-zero (symmetric).
    tangent.block<3, 3>(6 * node + 3, 6 * node + 3) +=
        a.contracted_rotation_hessian(ev.a, force_vector, node);
    tangent.block<3, 3>(12 + 6 * node + 3, 12 + 6 * node + 3) +=
        b.contracted_rotation_hessian(ev.b, -force_vector, node);
  }
  tangent.triangularView<Eigen::StrictlyUpper>() = tangent.transpose();
}

void msms_pair_kernel(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b, double penalty,
                      const Eigen::Vector4d& start, bool was_penetrating,
                      const MsmsLocalOptions& options, bool with_tangent, MsmsPairResult& out) {
  const BeamSurface surface_a(a);
  const BeamSurface surface_b(b);
  MsmsLocalEvaluation ev;
  out.local = internal::solve_msms_local_problem(surface_a, surface_b, start, was_penetrating,
                                                 options, &ev);
  out.active = out.local.in_contact;
  out.energy = 0.0;
  out.force_on_a.setZero();
  out.moment_on_a_about_axis_point.setZero();
  if (!out.active || !with_tangent) out.tangent.setZero();
  if (!out.active) {
    out.residual.setZero();
    return;
  }

  // The sensitivity ∂c*/∂d = −H⁻¹ F_cd uses H⁻¹ = D (D H D)⁻¹ D with
  // D = diag(1/|∂g/∂c_i|). A near_parallel pair (singular D H D) uses the
  // pseudo-inverse instead: eigen-directions with |λ| ≤ near_parallel_tolerance·|g|/ℓ
  // (the classification threshold) are dropped.
  Eigen::Matrix4d h_inverse = Eigen::Matrix4d::Zero();
  if (with_tangent && out.local.status == LocalStatus::near_parallel) {
    const double reference =
        std::max(ev.g.norm() / msms_section_size(surface_a, surface_b), 1e-300);
    h_inverse = msms_hessian_pseudo_inverse(ev, options.near_parallel_tolerance * reference);
  } else if (with_tangent) {
    const Eigen::Vector4d d = msms_column_scaling(ev);
    const Eigen::Matrix4d hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
    // Pivoted LU, not the closed-form (cofactor) 4×4 inverse: near a contact with a
    // small gap D H D has eigenvalues O(|g|/ℓ) next to O(1) (condition ~ℓ/|g|), and
    // the unpivoted cofactor formula loses enough digits that the large, cancelling
    // terms of F_dc H⁻¹ F_cd leave a tangent error of ~1e-3 relative (global Newton
    // converging linearly instead of quadratically).
    h_inverse = d.asDiagonal() * hs.fullPivLu().inverse() * d.asDiagonal();
  }
  internal::msms_penalty_response(surface_a, surface_b, ev, penalty, h_inverse, with_tangent,
                                  out.residual, out.tangent, out.energy, out.force_on_a,
                                  out.moment_on_a_about_axis_point);
}

}  // namespace bc
