// Internals of the MS-MS local problem (msms_local_problem.hpp), shared by the MS-MS
// pair kernel and the tests but not part of the API (namespace bc::internal; this
// header is not installed): the evaluation of g, G, r, H (docs/formulation.md
// (4.2)–(4.4)), the scaling (4.6), the pseudo-inverse of H (5.7), the normal-alignment
// system (4.12)–(4.13) and the solve on prebuilt surfaces.
#pragma once

#include <Eigen/Dense>

#include "formulations/msms/beam_surface.hpp"
#include "formulations/msms/msms_local_problem.hpp"

namespace bc::internal {

/// Values and derivatives of the local problem at one c.
struct MsmsLocalEvaluation {
  SurfacePoint a, b;
  Vec3 g;                                ///< Γ_A − Γ_B [m]
  Eigen::Matrix<double, 3, 4> jacobian;  ///< G = ∂g/∂c [m]
  Eigen::Vector4d residual;              ///< r = Gᵀ g [m²]
  Eigen::Matrix4d hessian;               ///< H [m²]
};

/// Section size ℓ of a pair: the largest semi-axis of the two sections [m].
double msms_section_size(const BeamSurface& a, const BeamSurface& b);

/// Column scaling D = diag(1/|∂g/∂c_i|) of an evaluation [1/m].
Eigen::Vector4d msms_column_scaling(const MsmsLocalEvaluation& evaluation);

/// Pseudo-inverse of H through the scaled Hessian: D (D H D)⁺ D, where (D H D)⁺ keeps
/// only the eigen-directions with |λ| > drop_threshold (dimensionless). Equal to H⁻¹
/// when every |λ| exceeds the threshold. `dropped` (optional) receives the number of
/// directions dropped.
Eigen::Matrix4d msms_hessian_pseudo_inverse(const MsmsLocalEvaluation& evaluation,
                                            double drop_threshold, int* dropped = nullptr);

/// Evaluate g, G, r, H at c.
MsmsLocalEvaluation evaluate_msms_local(const BeamSurface& a, const BeamSurface& b,
                                        const Eigen::Vector4d& c);

/// Normal-alignment residual e(c) of step 2b and its Jacobian ∂e/∂c.
void msms_normal_alignment_system(const BeamSurface& a, const BeamSurface& b,
                                  const Eigen::Vector4d& c, Eigen::Vector4d& residual,
                                  Eigen::Matrix4d& jacobian);

/// θ of the section point whose outward normal points along (dx, dy) in the section
/// frame (the support point facing that direction; used by the starts (4.15)).
double msms_support_angle(const SuperellipseSection& section, double dx, double dy);

/// Whether `point` lies inside the section of `surface` cut at ζ (the penetration
/// plausibility test of (4.11)).
bool msms_point_inside_section(const BeamSurface& surface, double zeta, const Vec3& point);

/// Penalty energy, residual, force and moment on A, and (with_tangent) the tangent of one
/// contact point at the evaluation `ev` of its local problem (5.1)–(5.6), (5.10), with the
/// inverse `h_inverse` of the local Hessian restricted to the free coordinates (H⁻¹, its
/// pseudo-inverse (5.7), or the inverse of a block embedded with zeros for coordinates
/// held fixed, (5.14)). `out.local` and `out.active` are left as they are.
void msms_penalty_response(const BeamSurface& a, const BeamSurface& b,
                           const MsmsLocalEvaluation& ev, double penalty,
                           const Eigen::Matrix4d& h_inverse, bool with_tangent,
                           Eigen::Matrix<double, 24, 1>& residual,
                           Eigen::Matrix<double, 24, 24>& tangent, double& energy, Vec3& force_on_a,
                           Vec3& moment_on_a);

/// Same, on surfaces already built. If `final_evaluation` is non-null it receives
/// the evaluation at the returned c (used by the pair kernel to avoid re-evaluating).
MsmsLocalSolution solve_msms_local_problem(const BeamSurface& a, const BeamSurface& b,
                                           const Eigen::Vector4d& start, bool was_penetrating,
                                           const MsmsLocalOptions& options = {},
                                           MsmsLocalEvaluation* final_evaluation = nullptr);

}  // namespace bc::internal
