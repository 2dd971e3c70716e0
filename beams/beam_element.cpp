// Geometrically exact beam element: stress-free initial history, internal forces,
// exact consistent tangent and commit of a sub-step (docs/formulation.md §2: initial
// history (2.13), derivatives (2.10)–(2.12), commit (2.14); the kinematics are
// written out in beam_element.hpp).
//
// Every Gauss point works on the generalized strains z = (x', α, α') (9 values):
//   1. η(x', α) = Q⁰ᵀ Q(α)ᵀ x' − e3 − η_free,  κ(α, α') = κ⁰ + Q⁰ᵀ Ξ(α)ᵀ α'  (2.6), (2.7).
//   2. B_z = ∂(η, κ)/∂z, (2.10), with (Ξᵀ = h (I − ½ skew α), ∇h = −½ h² α)
//        ∂η/∂x' = Qᵀ,   ∂η/∂α = Q⁰ᵀ skew(Q(α)ᵀ x') Ξ(α)ᵀ,
//        ∂κ/∂α' = Q⁰ᵀ Ξᵀ,  ∂κ/∂α = Q⁰ᵀ [ (α' − ½ α×α') ∇hᵀ + ½ h skew(α') ].
//   3. With ñ = Q⁰ n and m̃ = Q⁰ m held fixed, the geometric (stress) terms (2.12) are the
//      second derivatives of  n·η = x'·Q(α) ñ + const  and  m·κ = h(α) s + const,
//      s = m̃·α' − ½ α·(α'×m̃):
//        ∂²/∂x'∂α  = −skew(Q(α) ñ) Ξ                    (rotated_vector_jacobian)
//        ∂²/∂α²    = rotated_vector_hessian(α, ñ, x') + s ∇²h + ∇h ∇ₐsᵀ + ∇ₐs ∇hᵀ
//        ∂²/∂α'∂α  = ∇ₐ's ∇hᵀ − ½ h skew(m̃)
//      with ∇ₐs = −½ α'×m̃, ∇ₐ's = m̃ + ½ α×m̃, ∇²h = −½ h² I + ½ h³ α αᵀ.
//   4. z depends linearly on the element DOFs (2.4): x' = Σ N_i' x_i, α = Σ N_i α_i,
//      α' = Σ N_i' α_i, so the nodal blocks follow from the 3×3 blocks of
//      ∂²W/∂z² = B_zᵀ C B_z + (geometric terms) by the shape-function weights.
#include "beams/beam_element.hpp"

#include "beams/shape_functions.hpp"

#include <cmath>

namespace bc {

namespace {

/// Values N_i and parent derivatives dN_i/dξ at ξ, element node order ((2.3)).
template <int NumNodes>
struct ShapeFunctions {
  std::array<double, NumNodes> value{};
  std::array<double, NumNodes> parent_derivative{};
};

template <int NumNodes>
ShapeFunctions<NumNodes> shape_functions(double xi) {
  const LagrangeShape<NumNodes> lagrange = lagrange_shape<NumNodes>(xi);
  return ShapeFunctions<NumNodes>{lagrange.value, lagrange.derivative};
}

/// Gauss points of the reduced rule: 1 point (linear) or 2 points (quadratic).
template <int NumNodes>
int reduced_gauss_rule(std::array<double, 2>& points, std::array<double, 2>& weights) {
  if constexpr (NumNodes == 2) {
    points = {0.0, 0.0};
    weights = {2.0, 0.0};
    return 1;
  } else {
    const double p = 1.0 / std::sqrt(3.0);
    points = {-p, p};
    weights = {1.0, 1.0};
    return 2;
  }
}

/// Interpolated generalized strains z = (x', α, α') at one Gauss point and the
/// shape-function weights that map them to the element DOFs.
template <int NumNodes>
struct GaussPointInterpolation {
  std::array<double, NumNodes> value{};       ///< N_i
  std::array<double, NumNodes> derivative{};  ///< N_i' = dN_i/ds
  Vec3 tangent = Vec3::Zero();                ///< x'
  Vec3 alpha = Vec3::Zero();                  ///< α
  Vec3 alpha_derivative = Vec3::Zero();       ///< α'
};

/// Shape-function weights, α and α' at a Gauss point (x' left at zero).
template <int NumNodes>
GaussPointInterpolation<NumNodes> interpolate_increments(const GaussPointState& gauss_point,
                                                         const std::array<Vec3, NumNodes>& alphas) {
  const ShapeFunctions<NumNodes> shape = shape_functions<NumNodes>(gauss_point.xi);
  GaussPointInterpolation<NumNodes> z;
  const double inverse_jacobian = 1.0 / gauss_point.jacobian;
  for (int i = 0; i < NumNodes; ++i) {
    z.value[i] = shape.value[i];
    z.derivative[i] = shape.parent_derivative[i] * inverse_jacobian;
    z.alpha += z.value[i] * alphas[i];
    z.alpha_derivative += z.derivative[i] * alphas[i];
  }
  return z;
}

/// All of z = (x', α, α') at a Gauss point.
template <int NumNodes>
GaussPointInterpolation<NumNodes> interpolate(const GaussPointState& gauss_point,
                                              const std::array<Vec3, NumNodes>& positions,
                                              const std::array<Vec3, NumNodes>& alphas) {
  GaussPointInterpolation<NumNodes> z = interpolate_increments<NumNodes>(gauss_point, alphas);
  for (int i = 0; i < NumNodes; ++i) z.tangent += z.derivative[i] * positions[i];
  return z;
}

/// η and κ of one Gauss point (step 1 of the file comment).
void gauss_point_strains(const GaussPointState& gauss_point, const Vec3& tangent, const Vec3& alpha,
                         const Vec3& alpha_derivative, Vec3& strain, Vec3& curvature) {
  const Mat3 rotation = rodrigues_rotation(alpha) * gauss_point.rotation;
  strain = rotation.transpose() * tangent - Vec3::UnitZ() - gauss_point.strain_free;
  curvature = gauss_point.curvature + gauss_point.rotation.transpose() *
                                          (rodrigues_xi(alpha).transpose() * alpha_derivative);
}

}  // namespace

SectionStiffness SectionStiffness::from(const SuperellipseSection& section,
                                        const Material& material) {
  const double shear_modulus = material.shear_modulus();
  const double youngs_modulus = material.youngs_modulus;
  SectionStiffness stiffness;
  stiffness.strain = Vec3(shear_modulus * section.shear_area(),
                          shear_modulus * section.shear_area(), youngs_modulus * section.area());
  stiffness.curvature =
      Vec3(youngs_modulus * section.inertia_1(), youngs_modulus * section.inertia_2(),
           shear_modulus * section.torsion_constant());
  return stiffness;
}

template <int NumNodes>
BeamElementState initial_beam_element_state(const std::array<Vec3, NumNodes>& positions,
                                            const std::array<Mat3, NumNodes>& rotations) {
  BeamElementState state;
  std::array<double, 2> points{};
  std::array<double, 2> weights{};
  state.gauss_count = reduced_gauss_rule<NumNodes>(points, weights);

  // Nodal rotations relative to node 0, as Rodrigues vectors (each below π).
  std::array<Vec3, NumNodes> relative{};
  for (int i = 0; i < NumNodes; ++i) {
    relative[i] = rodrigues_from_matrix(rotations[i] * rotations[0].transpose());
  }

  for (int g = 0; g < state.gauss_count; ++g) {
    GaussPointState& gauss_point = state.gauss[g];
    const ShapeFunctions<NumNodes> shape = shape_functions<NumNodes>(points[g]);
    Vec3 parent_tangent = Vec3::Zero();
    Vec3 relative_rotation = Vec3::Zero();
    for (int i = 0; i < NumNodes; ++i) {
      parent_tangent += shape.parent_derivative[i] * positions[i];
      relative_rotation += shape.value[i] * relative[i];
    }
    gauss_point.xi = points[g];
    gauss_point.jacobian = parent_tangent.norm();
    gauss_point.weight = weights[g] * gauss_point.jacobian;
    gauss_point.rotation = rodrigues_rotation(relative_rotation) * rotations[0];
    gauss_point.curvature = Vec3::Zero();
    gauss_point.strain_free =
        gauss_point.rotation.transpose() * (parent_tangent / gauss_point.jacobian) - Vec3::UnitZ();
  }
  return state;
}

template <int NumNodes>
void beam_element_forces(const BeamElementState& state, const SectionStiffness& stiffness,
                         const std::array<Vec3, NumNodes>& positions,
                         const std::array<Vec3, NumNodes>& alphas, bool with_tangent,
                         BeamElementResult<NumNodes>& result) {
  result.residual.setZero();
  if (with_tangent) result.tangent.setZero();
  result.energy = 0.0;

  const auto& strain_stiffness = stiffness.strain;
  const auto& curvature_stiffness = stiffness.curvature;

  for (int g = 0; g < state.gauss_count; ++g) {
    const GaussPointState& gauss_point = state.gauss[g];
    const GaussPointInterpolation<NumNodes> z =
        interpolate<NumNodes>(gauss_point, positions, alphas);
    const Vec3& tangent = z.tangent;
    const Vec3& alpha = z.alpha;
    const Vec3& alpha_derivative = z.alpha_derivative;
    const Mat3& reference_rotation = gauss_point.rotation;

    // Step 1: strains and stress resultants.
    const double h = rodrigues_h(alpha);
    const Mat3 incremental_rotation = rodrigues_rotation(alpha);
    const Mat3 spin_map = rodrigues_xi(alpha);  // Ξ(α)
    const Mat3 rotation = incremental_rotation * reference_rotation;
    const Vec3 pulled_tangent = incremental_rotation.transpose() * tangent;  // Q(α)ᵀ x'
    const Vec3 material_spin = spin_map.transpose() * alpha_derivative;      // Ξᵀ α'
    const Vec3 strain =
        reference_rotation.transpose() * pulled_tangent - Vec3::UnitZ() - gauss_point.strain_free;
    const Vec3 curvature = gauss_point.curvature + reference_rotation.transpose() * material_spin;
    const Vec3 force = strain_stiffness.cwiseProduct(strain);
    const Vec3 moment = curvature_stiffness.cwiseProduct(curvature);
    const Vec3 force_rotated = reference_rotation * force;    // ñ = Q⁰ n
    const Vec3 moment_rotated = reference_rotation * moment;  // m̃ = Q⁰ m
    const double weight = gauss_point.weight;
    result.energy += weight * 0.5 * (strain.dot(force) + curvature.dot(moment));

    // Gradient with respect to z, B_zᵀ (n, m), in vector form:
    //   x': Q(α) ñ,   α: Ξ (ñ × Q(α)ᵀx') + (∂(Ξᵀα')/∂α)ᵀ m̃,   α': Ξ m̃.
    const Vec3 grad_h = -0.5 * h * h * alpha;
    // ∂(Ξᵀα')/∂α = (Ξᵀα'/h) ∇hᵀ + ½ h skew(α') = −½ h (Ξᵀα') αᵀ + ½ h skew(α').
    const Mat3 spin_alpha =
        -0.5 * h * material_spin * alpha.transpose() + 0.5 * h * skew(alpha_derivative);
    const Vec3 grad_tangent = incremental_rotation * force_rotated;
    const Vec3 grad_alpha =
        spin_map * force_rotated.cross(pulled_tangent) + spin_alpha.transpose() * moment_rotated;
    const Vec3 grad_alpha_derivative = spin_map * moment_rotated;
    for (int i = 0; i < NumNodes; ++i) {
      result.residual.template segment<3>(6 * i) += weight * z.derivative[i] * grad_tangent;
      result.residual.template segment<3>(6 * i + 3) +=
          weight * (z.value[i] * grad_alpha + z.derivative[i] * grad_alpha_derivative);
    }
    if (!with_tangent) continue;

    // Step 2: B_z blocks (material frame rows).
    const Mat3 strain_tangent = rotation.transpose();
    const Mat3 strain_alpha =
        reference_rotation.transpose() * skew(pulled_tangent) * spin_map.transpose();
    const Mat3 curvature_alpha = reference_rotation.transpose() * spin_alpha;
    const Mat3 curvature_alpha_derivative = reference_rotation.transpose() * spin_map.transpose();

    // Step 3: Hessian with respect to z, in 3×3 blocks (material + geometric).
    const auto weighted = [](const Vec3& c, const Mat3& b) { return Mat3(c.asDiagonal() * b); };
    const Mat3 cn_strain_tangent = weighted(strain_stiffness, strain_tangent);
    const Mat3 cn_strain_alpha = weighted(strain_stiffness, strain_alpha);
    const Mat3 cm_curvature_alpha = weighted(curvature_stiffness, curvature_alpha);
    const Mat3 cm_curvature_alpha_derivative =
        weighted(curvature_stiffness, curvature_alpha_derivative);

    const double s = moment_rotated.dot(alpha_derivative) -
                     0.5 * alpha.dot(alpha_derivative.cross(moment_rotated));
    const Vec3 grad_s_alpha = -0.5 * alpha_derivative.cross(moment_rotated);
    const Vec3 grad_s_alpha_derivative = moment_rotated + 0.5 * alpha.cross(moment_rotated);
    Mat3 hess_h = 0.5 * h * h * h * alpha * alpha.transpose();
    hess_h.diagonal().array() -= 0.5 * h * h;

    const Mat3 k_tangent_tangent = strain_tangent.transpose() * cn_strain_tangent;
    const Mat3 k_tangent_alpha =
        strain_tangent.transpose() * cn_strain_alpha - skew(grad_tangent) * spin_map;
    const Mat3 k_alpha_alpha = strain_alpha.transpose() * cn_strain_alpha +
                               curvature_alpha.transpose() * cm_curvature_alpha +
                               rotated_vector_hessian(alpha, force_rotated, tangent) + s * hess_h +
                               grad_h * grad_s_alpha.transpose() +
                               grad_s_alpha * grad_h.transpose();
    const Mat3 k_derivative_alpha = curvature_alpha_derivative.transpose() * cm_curvature_alpha +
                                    grad_s_alpha_derivative * grad_h.transpose() -
                                    0.5 * h * skew(moment_rotated);
    const Mat3 k_derivative_derivative =
        curvature_alpha_derivative.transpose() * cm_curvature_alpha_derivative;

    // Step 4: nodal blocks (upper triangle, mirrored below).
    for (int i = 0; i < NumNodes; ++i) {
      const double ni = weight * z.value[i];
      const double di = weight * z.derivative[i];
      for (int j = i; j < NumNodes; ++j) {
        const double nj = z.value[j];
        const double dj = z.derivative[j];
        result.tangent.template block<3, 3>(6 * i, 6 * j) += di * dj * k_tangent_tangent;
        result.tangent.template block<3, 3>(6 * i, 6 * j + 3) += di * nj * k_tangent_alpha;
        result.tangent.template block<3, 3>(6 * i + 3, 6 * j + 3) +=
            ni * nj * k_alpha_alpha + ni * dj * k_derivative_alpha.transpose() +
            di * nj * k_derivative_alpha + di * dj * k_derivative_derivative;
        if (j != i) {
          result.tangent.template block<3, 3>(6 * i + 3, 6 * j) +=
              dj * ni * k_tangent_alpha.transpose();
        }
      }
    }
  }

  if (with_tangent) {
    constexpr int kDofs = BeamElementResult<NumNodes>::kDofs;
    for (int col = 0; col < kDofs; ++col) {
      for (int row = col + 1; row < kDofs; ++row) {
        result.tangent(row, col) = result.tangent(col, row);
      }
    }
  }
}

template <int NumNodes>
void commit_beam_element_state(BeamElementState& state, const std::array<Vec3, NumNodes>& alphas) {
  for (int g = 0; g < state.gauss_count; ++g) {
    GaussPointState& gauss_point = state.gauss[g];
    const GaussPointInterpolation<NumNodes> z =
        interpolate_increments<NumNodes>(gauss_point, alphas);
    gauss_point.curvature +=
        gauss_point.rotation.transpose() * (rodrigues_xi(z.alpha).transpose() * z.alpha_derivative);
    gauss_point.rotation = rodrigues_rotation(z.alpha) * gauss_point.rotation;
  }
}

template <int NumNodes>
void beam_element_strains(const BeamElementState& state,
                          const std::array<Vec3, NumNodes>& positions,
                          const std::array<Vec3, NumNodes>& alphas, std::array<Vec3, 2>& strain,
                          std::array<Vec3, 2>& curvature) {
  strain = {Vec3::Zero(), Vec3::Zero()};
  curvature = {Vec3::Zero(), Vec3::Zero()};
  for (int g = 0; g < state.gauss_count; ++g) {
    const GaussPointInterpolation<NumNodes> z =
        interpolate<NumNodes>(state.gauss[g], positions, alphas);
    gauss_point_strains(state.gauss[g], z.tangent, z.alpha, z.alpha_derivative, strain[g],
                        curvature[g]);
  }
}

template BeamElementState initial_beam_element_state<2>(const std::array<Vec3, 2>&,
                                                        const std::array<Mat3, 2>&);
template BeamElementState initial_beam_element_state<3>(const std::array<Vec3, 3>&,
                                                        const std::array<Mat3, 3>&);
template void beam_element_forces<2>(const BeamElementState&, const SectionStiffness&,
                                     const std::array<Vec3, 2>&, const std::array<Vec3, 2>&, bool,
                                     BeamElementResult<2>&);
template void beam_element_forces<3>(const BeamElementState&, const SectionStiffness&,
                                     const std::array<Vec3, 3>&, const std::array<Vec3, 3>&, bool,
                                     BeamElementResult<3>&);
template void commit_beam_element_state<2>(BeamElementState&, const std::array<Vec3, 2>&);
template void commit_beam_element_state<3>(BeamElementState&, const std::array<Vec3, 3>&);
template void beam_element_strains<2>(const BeamElementState&, const std::array<Vec3, 2>&,
                                      const std::array<Vec3, 2>&, std::array<Vec3, 2>&,
                                      std::array<Vec3, 2>&);
template void beam_element_strains<3>(const BeamElementState&, const std::array<Vec3, 3>&,
                                      const std::array<Vec3, 3>&, std::array<Vec3, 2>&,
                                      std::array<Vec3, 2>&);

}  // namespace bc
