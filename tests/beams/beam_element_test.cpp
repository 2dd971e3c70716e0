// Tests of the geometrically exact beam element (beams/beam_element.hpp,
// docs/formulation.md (2.3)–(2.14)) for the 2-node and 3-node elements: residual and
// tangent against central finite differences (7.8), rigid motions, objectivity,
// constant curvature against closed forms, curved stress-free references (2.13) and
// commits (2.14).
#include "beams/beam_element.hpp"
#include "tests/support/finite_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace bc {
namespace {

template <int NumNodes>
using DofVector = Eigen::Matrix<double, kDofsPerNode * NumNodes, 1>;
template <int NumNodes>
using DofMatrix = Eigen::Matrix<double, kDofsPerNode * NumNodes, kDofsPerNode * NumNodes>;

/// Position of each node along the element as a fraction of its length, in
/// element node order (ends first, then the middle node).
template <int NumNodes>
std::array<double, NumNodes> node_fractions() {
  if constexpr (NumNodes == 2) {
    return {0.0, 1.0};
  } else {
    return {0.0, 1.0, 0.5};
  }
}

template <int NumNodes>
struct Geometry {
  std::array<Vec3, NumNodes> positions;
  std::array<Mat3, NumNodes> rotations;
};

/// Frame with e3 along `axis` and e1 turned by `roll` about it from a fixed choice.
Mat3 frame_along(const Vec3& axis, double roll) {
  const Vec3 e3 = axis.normalized();
  const Vec3 helper = std::abs(e3.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (helper - helper.dot(e3) * e3).normalized();
  Mat3 frame;
  frame.col(0) = e1;
  frame.col(1) = e3.cross(e1);
  frame.col(2) = e3;
  return frame * rotation_about_axis(Vec3::UnitZ(), roll);
}

template <int NumNodes>
Geometry<NumNodes> straight_geometry(const Vec3& start, const Mat3& frame, double length) {
  Geometry<NumNodes> geometry;
  const std::array<double, NumNodes> fractions = node_fractions<NumNodes>();
  for (int i = 0; i < NumNodes; ++i) {
    geometry.positions[i] = start + fractions[i] * length * frame.col(2);
    geometry.rotations[i] = frame;
  }
  return geometry;
}

/// Circular arc of radius `radius` starting at `start` with section frame
/// `start_frame` (its e3 is the start tangent), turning by `angle` about the unit
/// `axis` (orthogonal to the start tangent); sections are carried along the arc.
template <int NumNodes>
Geometry<NumNodes> arc_geometry(const Vec3& start, const Mat3& start_frame, const Vec3& axis,
                                double radius, double angle) {
  Geometry<NumNodes> geometry;
  const Vec3 to_center = axis.cross(start_frame.col(2)).normalized() * radius;
  const Vec3 center = start + to_center;
  const std::array<double, NumNodes> fractions = node_fractions<NumNodes>();
  for (int i = 0; i < NumNodes; ++i) {
    const Mat3 turn = rotation_about_axis(axis, fractions[i] * angle);
    geometry.positions[i] = center - turn * to_center;
    geometry.rotations[i] = turn * start_frame;
  }
  return geometry;
}

Vec3 random_vector(std::mt19937& rng, double bound) {
  std::uniform_real_distribution<double> uniform(-bound, bound);
  return Vec3(uniform(rng), uniform(rng), uniform(rng));
}

Mat3 random_rotation(std::mt19937& rng, double min_angle, double max_angle) {
  std::uniform_real_distribution<double> angle(min_angle, max_angle);
  Vec3 axis = random_vector(rng, 1.0);
  while (axis.norm() < 0.1) axis = random_vector(rng, 1.0);
  return rotation_about_axis(axis, angle(rng));
}

/// Stiffness of similar magnitude in every component, so that a finite-difference
/// check sees every term of the residual and tangent.
SectionStiffness balanced_stiffness() {
  SectionStiffness stiffness;
  stiffness.strain = Vec3(3.0, 2.0, 5.0);
  stiffness.curvature = Vec3(1.5, 0.7, 1.1);
  return stiffness;
}

/// Steel superellipse section a = 0.2 m, b = 0.1 m, n = 2.5.
SectionStiffness steel_stiffness() {
  Material steel;
  steel.youngs_modulus = 2e11;
  steel.poisson_ratio = 0.3;
  return SectionStiffness::from(SuperellipseSection(0.2, 0.1, 2.5), steel);
}

/// One element with a history and a current state: reference → optional committed
/// sub-step → current positions and increments.
template <int NumNodes>
struct ElementCase {
  Geometry<NumNodes> reference;
  BeamElementState state;
  std::array<Vec3, NumNodes> base_positions;  ///< x⁰ of the current sub-step
  std::array<Vec3, NumNodes> positions;       ///< x
  std::array<Vec3, NumNodes> alphas;          ///< α
};

template <int NumNodes>
Geometry<NumNodes> random_reference(std::mt19937& rng, bool curved) {
  std::uniform_real_distribution<double> roll(-3.0, 3.0);
  const Vec3 start = random_vector(rng, 1.0);
  Vec3 direction = random_vector(rng, 1.0);
  while (direction.norm() < 0.1) direction = random_vector(rng, 1.0);
  const Mat3 frame = frame_along(direction, roll(rng));
  if (!curved) return straight_geometry<NumNodes>(start, frame, 1.3);
  const Vec3 axis = frame * Vec3(std::cos(0.7), std::sin(0.7), 0.0);
  return arc_geometry<NumNodes>(start, frame, axis, 1.1, 1.2);
}

/// Random deformed state: perturbed positions, increments up to ~1 in size and,
/// if `committed`, a random sub-step already committed into the history.
template <int NumNodes>
ElementCase<NumNodes> random_case(std::mt19937& rng, bool curved, bool committed) {
  ElementCase<NumNodes> element;
  element.reference = random_reference<NumNodes>(rng, curved);
  element.state = initial_beam_element_state<NumNodes>(element.reference.positions,
                                                       element.reference.rotations);
  element.base_positions = element.reference.positions;
  if (committed) {
    std::array<Vec3, NumNodes> step_alphas;
    for (int i = 0; i < NumNodes; ++i) {
      step_alphas[i] = random_vector(rng, 0.4);
      element.base_positions[i] += random_vector(rng, 0.1);
    }
    commit_beam_element_state<NumNodes>(element.state, step_alphas);
  }
  for (int i = 0; i < NumNodes; ++i) {
    element.positions[i] = element.base_positions[i] + random_vector(rng, 0.15);
    element.alphas[i] = random_vector(rng, 0.6);
  }
  return element;
}

template <int NumNodes>
BeamElementResult<NumNodes> evaluate(const ElementCase<NumNodes>& element,
                                     const SectionStiffness& stiffness,
                                     const DofVector<NumNodes>& increment, bool with_tangent) {
  std::array<Vec3, NumNodes> positions = element.positions;
  std::array<Vec3, NumNodes> alphas = element.alphas;
  for (int i = 0; i < NumNodes; ++i) {
    positions[i] += increment.template segment<3>(6 * i);
    alphas[i] += increment.template segment<3>(6 * i + 3);
  }
  BeamElementResult<NumNodes> result;
  result.tangent.setZero();
  beam_element_forces<NumNodes>(element.state, stiffness, positions, alphas, with_tangent, result);
  return result;
}

/// The element as the function under test of the shared checker: DOFs [u, α] per node
/// perturbed additively from the case's current state.
template <int NumNodes>
test_support::Evaluator element_evaluator(const ElementCase<NumNodes>& element,
                                          const SectionStiffness& stiffness) {
  return [&element, &stiffness](const Eigen::VectorXd& delta, bool with_tangent) {
    const BeamElementResult<NumNodes> result =
        evaluate<NumNodes>(element, stiffness, DofVector<NumNodes>(delta), with_tangent);
    return test_support::Evaluated{result.energy, result.residual, result.tangent};
  };
}

template <int NumNodes>
void check_derivatives_by_finite_differences(const SectionStiffness& stiffness, unsigned seed) {
  std::mt19937 rng(seed);
  for (const bool curved : {false, true}) {
    for (const bool committed : {false, true}) {
      for (int trial = 0; trial < 4; ++trial) {
        const ElementCase<NumNodes> element = random_case<NumNodes>(rng, curved, committed);
        const test_support::DerivativeErrors errors = test_support::check_derivatives(
            element_evaluator<NumNodes>(element, stiffness),
            Eigen::VectorXd::Constant(kDofsPerNode * NumNodes, 1e-6));
        SCOPED_TRACE(testing::Message()
                     << "curved " << curved << " committed " << committed << " trial " << trial);
        EXPECT_LT(errors.residual, 1e-6) << errors.worst_residual;
        EXPECT_LT(errors.tangent, 1e-6) << errors.worst;
        EXPECT_LT(errors.fd_asymmetry, 1e-6);
        EXPECT_EQ(errors.asymmetry, 0.0);
      }
    }
  }
}

TEST(BeamElement, ResidualAndTangentMatchFiniteDifferencesLinear) {
  check_derivatives_by_finite_differences<2>(balanced_stiffness(), 11);
}

TEST(BeamElement, ResidualAndTangentMatchFiniteDifferencesQuadratic) {
  check_derivatives_by_finite_differences<3>(balanced_stiffness(), 12);
}

TEST(BeamElement, ResidualAndTangentMatchFiniteDifferencesSteelSection) {
  check_derivatives_by_finite_differences<2>(steel_stiffness(), 13);
  check_derivatives_by_finite_differences<3>(steel_stiffness(), 14);
}

template <int NumNodes>
void check_residual_without_tangent() {
  std::mt19937 rng(21);
  const ElementCase<NumNodes> element = random_case<NumNodes>(rng, true, true);
  const DofVector<NumNodes> zero = DofVector<NumNodes>::Zero();
  const BeamElementResult<NumNodes> full =
      evaluate<NumNodes>(element, balanced_stiffness(), zero, true);
  const BeamElementResult<NumNodes> partial =
      evaluate<NumNodes>(element, balanced_stiffness(), zero, false);
  EXPECT_EQ(full.energy, partial.energy);
  EXPECT_EQ((full.residual - partial.residual).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(full.energy, 0.0);
}

TEST(BeamElement, ResidualWithoutTangentIsTheSame) {
  check_residual_without_tangent<2>();
  check_residual_without_tangent<3>();
}

template <int NumNodes>
double max_strain(const BeamElementState& state, const std::array<Vec3, NumNodes>& positions,
                  const std::array<Vec3, NumNodes>& alphas, double length) {
  std::array<Vec3, 2> strain;
  std::array<Vec3, 2> curvature;
  beam_element_strains<NumNodes>(state, positions, alphas, strain, curvature);
  double largest = 0.0;
  for (int g = 0; g < 2; ++g) {
    largest = std::max(
        {largest, strain[g].cwiseAbs().maxCoeff(), length * curvature[g].cwiseAbs().maxCoeff()});
  }
  return largest;
}

template <int NumNodes>
void check_rigid_motions(bool curved) {
  const SectionStiffness stiffness = steel_stiffness();
  const double force_scale = stiffness.strain.maxCoeff();  // force of a unit strain [N]
  std::mt19937 rng(curved ? 31 : 32);
  for (int trial = 0; trial < 6; ++trial) {
    const Geometry<NumNodes> reference = random_reference<NumNodes>(rng, curved);
    BeamElementState state =
        initial_beam_element_state<NumNodes>(reference.positions, reference.rotations);
    const double length = 1.3;

    // Rigid translation.
    std::array<Vec3, NumNodes> positions = reference.positions;
    std::array<Vec3, NumNodes> alphas{};
    const Vec3 translation = random_vector(rng, 2.0);
    for (auto& x : positions) x += translation;
    alphas.fill(Vec3::Zero());
    BeamElementResult<NumNodes> result;
    beam_element_forces<NumNodes>(state, stiffness, positions, alphas, true, result);
    EXPECT_LT(result.residual.cwiseAbs().maxCoeff(), 1e-9 * force_scale);
    EXPECT_LT(result.energy, 1e-18 * force_scale * length);

    // Large rigid rotation about an arbitrary point, then commit and rotate again.
    std::array<Vec3, NumNodes> base = reference.positions;
    for (int step = 0; step < 3; ++step) {
      const Mat3 rotation = random_rotation(rng, 0.5, 2.5);
      const Vec3 pivot = random_vector(rng, 2.0);
      for (int i = 0; i < NumNodes; ++i) {
        positions[i] = rotation * (base[i] - pivot) + pivot;
        alphas[i] = rodrigues_from_matrix(rotation);
      }
      SCOPED_TRACE(testing::Message() << "trial " << trial << " step " << step);
      beam_element_forces<NumNodes>(state, stiffness, positions, alphas, true, result);
      EXPECT_LT(max_strain<NumNodes>(state, positions, alphas, length), 1e-12);
      EXPECT_LT(result.residual.cwiseAbs().maxCoeff(), 1e-9 * force_scale);
      commit_beam_element_state<NumNodes>(state, alphas);
      base = positions;
    }
  }
}

TEST(BeamElement, RigidMotionsAreStressFreeStraightReference) {
  check_rigid_motions<2>(false);
  check_rigid_motions<3>(false);
}

TEST(BeamElement, RigidMotionsAreStressFreeCurvedReference) {
  check_rigid_motions<2>(true);
  check_rigid_motions<3>(true);
}

/// blockdiag(R, …, R): a change of observer x → R x + c acting on DOF vectors.
template <int NumNodes>
DofMatrix<NumNodes> block_rotation(const Mat3& rotation) {
  DofMatrix<NumNodes> blocks = DofMatrix<NumNodes>::Zero();
  for (int b = 0; b < 2 * NumNodes; ++b) blocks.template block<3, 3>(3 * b, 3 * b) = rotation;
  return blocks;
}

/// Change of observer (x → R x + c for every position, Q → R Q for every rotation,
/// α → R α): strains, curvatures and energy unchanged, forces and tangent rotate.
template <int NumNodes>
void check_observer_change(bool curved) {
  std::mt19937 rng(curved ? 41 : 42);
  const SectionStiffness stiffness = balanced_stiffness();
  for (int trial = 0; trial < 4; ++trial) {
    const Geometry<NumNodes> reference = random_reference<NumNodes>(rng, curved);
    const Mat3 rotation = random_rotation(rng, 0.5, 2.5);
    const Vec3 shift = random_vector(rng, 2.0);
    std::array<Vec3, NumNodes> step_alphas;
    std::array<Vec3, NumNodes> positions;
    std::array<Vec3, NumNodes> alphas;
    for (int i = 0; i < NumNodes; ++i) {
      step_alphas[i] = random_vector(rng, 0.4);
      positions[i] = reference.positions[i] + random_vector(rng, 0.2);
      alphas[i] = random_vector(rng, 0.6);
    }
    Geometry<NumNodes> moved_reference;
    std::array<Vec3, NumNodes> moved_step_alphas;
    std::array<Vec3, NumNodes> moved_positions;
    std::array<Vec3, NumNodes> moved_alphas;
    for (int i = 0; i < NumNodes; ++i) {
      moved_reference.positions[i] = rotation * reference.positions[i] + shift;
      moved_reference.rotations[i] = rotation * reference.rotations[i];
      moved_step_alphas[i] = rotation * step_alphas[i];
      moved_positions[i] = rotation * positions[i] + shift;
      moved_alphas[i] = rotation * alphas[i];
    }
    BeamElementState state =
        initial_beam_element_state<NumNodes>(reference.positions, reference.rotations);
    BeamElementState moved_state =
        initial_beam_element_state<NumNodes>(moved_reference.positions, moved_reference.rotations);
    commit_beam_element_state<NumNodes>(state, step_alphas);
    commit_beam_element_state<NumNodes>(moved_state, moved_step_alphas);

    std::array<Vec3, 2> strain, curvature, moved_strain, moved_curvature;
    beam_element_strains<NumNodes>(state, positions, alphas, strain, curvature);
    beam_element_strains<NumNodes>(moved_state, moved_positions, moved_alphas, moved_strain,
                                   moved_curvature);
    BeamElementResult<NumNodes> result, moved_result;
    beam_element_forces<NumNodes>(state, stiffness, positions, alphas, true, result);
    beam_element_forces<NumNodes>(moved_state, stiffness, moved_positions, moved_alphas, true,
                                  moved_result);
    const DofMatrix<NumNodes> blocks = block_rotation<NumNodes>(rotation);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    for (int g = 0; g < state.gauss_count; ++g) {
      EXPECT_LT((strain[g] - moved_strain[g]).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((curvature[g] - moved_curvature[g]).cwiseAbs().maxCoeff(), 1e-12);
    }
    EXPECT_GT(result.energy, 0.0);
    EXPECT_NEAR(moved_result.energy, result.energy, 1e-12 * result.energy);
    EXPECT_LT((moved_result.residual - blocks * result.residual).cwiseAbs().maxCoeff(),
              1e-12 * result.residual.cwiseAbs().maxCoeff());
    EXPECT_LT(
        (moved_result.tangent - blocks * result.tangent * blocks.transpose()).cwiseAbs().maxCoeff(),
        1e-12 * result.tangent.cwiseAbs().maxCoeff());
  }
}

TEST(BeamElement, ObserverChangeLeavesStrainsUnchanged) {
  check_observer_change<2>(false);
  check_observer_change<3>(false);
  check_observer_change<2>(true);
  check_observer_change<3>(true);
}

/// A rigid rotation superposed on a deformed state within the sub-step (x → R x + c,
/// Q(α_i) → R Q(α_i)) leaves η and κ unchanged when the nodes share one increment α
/// (interpolated increments of different nodes are objective only to second order,
/// the known property of interpolating incremental rotation vectors).
template <int NumNodes>
void check_superposed_rotation(bool curved) {
  std::mt19937 rng(curved ? 51 : 52);
  for (int trial = 0; trial < 4; ++trial) {
    const ElementCase<NumNodes> element = random_case<NumNodes>(rng, curved, true);
    const Vec3 common_alpha = random_vector(rng, 0.6);
    std::array<Vec3, NumNodes> alphas;
    alphas.fill(common_alpha);
    const Mat3 rotation = random_rotation(rng, 0.5, 2.5);
    const Vec3 pivot = random_vector(rng, 2.0);
    std::array<Vec3, NumNodes> moved_positions;
    std::array<Vec3, NumNodes> moved_alphas;
    for (int i = 0; i < NumNodes; ++i) {
      moved_positions[i] = rotation * (element.positions[i] - pivot) + pivot;
      moved_alphas[i] = rodrigues_from_matrix(rotation * rodrigues_rotation(common_alpha));
    }
    std::array<Vec3, 2> strain, curvature, moved_strain, moved_curvature;
    beam_element_strains<NumNodes>(element.state, element.positions, alphas, strain, curvature);
    beam_element_strains<NumNodes>(element.state, moved_positions, moved_alphas, moved_strain,
                                   moved_curvature);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    for (int g = 0; g < element.state.gauss_count; ++g) {
      EXPECT_GT(strain[g].norm(), 1e-2);
      EXPECT_GT(curvature[g].norm(), 1e-2);
      EXPECT_LT((strain[g] - moved_strain[g]).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((curvature[g] - moved_curvature[g]).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(BeamElement, SuperposedRigidRotationLeavesStrainsUnchanged) {
  check_superposed_rotation<2>(false);
  check_superposed_rotation<3>(false);
  check_superposed_rotation<2>(true);
  check_superposed_rotation<3>(true);
}

/// Straight element of length L bent symmetrically: node rotations −Θ/2, +Θ/2 (and 0
/// at the middle node) about material axis `axis_index`. With a = 2 tan(Θ/4) the
/// interpolated increment is α(ξ) = a ξ e, so κ = h(α) α' exactly:
///   2 nodes (ξ = 0):        κ = 2a/L
///   3 nodes (ξ = ±1/√3):    κ = 4/(4 + a²/3) · 2a/L
/// and both tend to Θ/L = 1/R (second order in Θ).
template <int NumNodes>
void check_constant_curvature(int axis_index, double angle) {
  const double length = 1.7;
  const Mat3 frame = frame_along(Vec3(0.3, -0.5, 0.8), 0.4);
  const Vec3 axis = frame.col(axis_index);
  const Geometry<NumNodes> reference =
      straight_geometry<NumNodes>(Vec3(0.1, 0.2, 0.3), frame, length);
  const BeamElementState state =
      initial_beam_element_state<NumNodes>(reference.positions, reference.rotations);
  const double radius = length / angle;
  const std::array<double, NumNodes> fractions = node_fractions<NumNodes>();
  std::array<Vec3, NumNodes> positions;
  std::array<Vec3, NumNodes> alphas;
  const Vec3 middle = reference.positions[0] + 0.5 * length * frame.col(2);
  // Bending: arc through the middle of the element, symmetric about it (the
  // positions only matter for η, which stays small for this inextensible bending).
  // Twist (axis_index 2): the axis stays straight.
  const Vec3 to_center = axis.cross(frame.col(2)) * radius;
  for (int i = 0; i < NumNodes; ++i) {
    const Mat3 turn = rotation_about_axis(axis, (fractions[i] - 0.5) * angle);
    positions[i] =
        axis_index == 2 ? reference.positions[i] : Vec3(middle + to_center - turn * to_center);
    alphas[i] = rodrigues_from_matrix(turn);
  }
  std::array<Vec3, 2> strain, curvature;
  beam_element_strains<NumNodes>(state, positions, alphas, strain, curvature);
  const double a = 2.0 * std::tan(angle / 4.0);
  const double expected =
      NumNodes == 2 ? 2.0 * a / length : 4.0 / (4.0 + a * a / 3.0) * 2.0 * a / length;
  for (int g = 0; g < state.gauss_count; ++g) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(curvature[g](k), k == axis_index ? expected : 0.0, 1e-12 / length);
    }
    const double curvature_error = std::abs(curvature[g](axis_index) * radius - 1.0);
    if constexpr (NumNodes == 2) {
      // tan(Θ/4)/(Θ/4) − 1 ≈ Θ²/48; the chord shortens by sin(Θ/2)/(Θ/2).
      EXPECT_LT(curvature_error, angle * angle / 40.0);
      const double axial = axis_index == 2 ? 0.0 : std::sin(angle / 2.0) / (angle / 2.0) - 1.0;
      EXPECT_LT((strain[g] - axial * Vec3::UnitZ()).cwiseAbs().maxCoeff(), 1e-12);
    } else {
      // Fourth order in Θ for κ (≈ 3.5e-4 Θ⁴), third order for η (≈ 6e-3 Θ³).
      EXPECT_LT(curvature_error, 5e-4 * std::pow(angle, 4));
      EXPECT_LT(strain[g].norm(), 1e-2 * std::pow(angle, 3));
    }
  }
}

TEST(BeamElement, BentArcHasConstantCurvatureAboutTheBendingAxis) {
  for (const double angle : {0.2, 0.8, 1.5}) {
    for (int axis_index = 0; axis_index < 3; ++axis_index) {
      SCOPED_TRACE(testing::Message() << "angle " << angle << " axis " << axis_index);
      check_constant_curvature<2>(axis_index, angle);
      check_constant_curvature<3>(axis_index, angle);
    }
  }
}

/// A curved (arc) reference is stress-free as built, and bending it into an arc of
/// another radius (same length, same start) gives κ ≈ 1/R₂ − 1/R₁ about the arc axis.
template <int NumNodes>
void check_curved_reference() {
  const SectionStiffness stiffness = steel_stiffness();
  const Mat3 frame = frame_along(Vec3(-0.2, 0.9, 0.4), 1.1);
  const Vec3 axis = frame.col(1);
  const Vec3 start(0.5, -0.3, 0.2);
  const double length = 0.9;
  const double radius = 1.2;
  const double new_radius = 0.8;
  const Geometry<NumNodes> reference =
      arc_geometry<NumNodes>(start, frame, axis, radius, length / radius);
  const BeamElementState state =
      initial_beam_element_state<NumNodes>(reference.positions, reference.rotations);
  for (int g = 0; g < state.gauss_count; ++g) {
    EXPECT_GT(state.gauss[g].strain_free.norm(), 1e-4);  // the chord of a quadratic arc
  }
  std::array<Vec3, NumNodes> alphas{};
  alphas.fill(Vec3::Zero());
  BeamElementResult<NumNodes> result;
  beam_element_forces<NumNodes>(state, stiffness, reference.positions, alphas, true, result);
  EXPECT_LT(max_strain<NumNodes>(state, reference.positions, alphas, length), 1e-14);
  EXPECT_LT(result.energy, 1e-20 * stiffness.strain.maxCoeff() * length);
  EXPECT_LT(result.residual.cwiseAbs().maxCoeff(), 1e-9 * stiffness.strain.maxCoeff());

  const Geometry<NumNodes> bent =
      arc_geometry<NumNodes>(start, frame, axis, new_radius, length / new_radius);
  for (int i = 0; i < NumNodes; ++i) {
    alphas[i] = rodrigues_from_matrix(bent.rotations[i] * reference.rotations[i].transpose());
  }
  std::array<Vec3, 2> strain, curvature;
  beam_element_strains<NumNodes>(state, bent.positions, alphas, strain, curvature);
  const double expected = 1.0 / new_radius - 1.0 / radius;
  for (int g = 0; g < state.gauss_count; ++g) {
    EXPECT_NEAR(curvature[g](0), 0.0, 1e-12);
    EXPECT_NEAR(curvature[g](2), 0.0, 1e-12);
    if constexpr (NumNodes == 2) {
      // Increment 0 and 2 tan(Δ/2) at the nodes, Δ the change of the end angle;
      // the reference length of the linear element is the chord.
      const double end_turn = length / new_radius - length / radius;
      const double t = std::tan(end_turn / 2.0);
      const double chord = 2.0 * radius * std::sin(length / radius / 2.0);
      EXPECT_NEAR(curvature[g](1), 4.0 / (4.0 + t * t) * 2.0 * t / chord, 1e-12);
      EXPECT_NEAR(curvature[g](1), expected, 0.03 * expected);
    } else {
      // Measured: 1.0e-4 relative in κ, |η| = 2.2e-3.
      EXPECT_NEAR(curvature[g](1), expected, 3e-4 * expected);
      EXPECT_LT(strain[g].norm(), 5e-3);
    }
  }
}

TEST(BeamElement, CurvedReferenceIsStressFree) {
  check_curved_reference<2>();
  check_curved_reference<3>();
}

/// Committing a sub-step and evaluating the next one at zero increment reproduces
/// energy, strains and translational forces of the committed state.
template <int NumNodes>
void check_commit_then_zero_increment() {
  const SectionStiffness stiffness = balanced_stiffness();
  std::mt19937 rng(61);
  for (int trial = 0; trial < 4; ++trial) {
    ElementCase<NumNodes> element = random_case<NumNodes>(rng, trial % 2 == 1, true);
    BeamElementResult<NumNodes> before, after;
    std::array<Vec3, 2> strain_before, curvature_before, strain_after, curvature_after;
    beam_element_forces<NumNodes>(element.state, stiffness, element.positions, element.alphas, true,
                                  before);
    beam_element_strains<NumNodes>(element.state, element.positions, element.alphas, strain_before,
                                   curvature_before);
    commit_beam_element_state<NumNodes>(element.state, element.alphas);
    std::array<Vec3, NumNodes> zero{};
    zero.fill(Vec3::Zero());
    beam_element_forces<NumNodes>(element.state, stiffness, element.positions, zero, true, after);
    beam_element_strains<NumNodes>(element.state, element.positions, zero, strain_after,
                                   curvature_after);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    EXPECT_GT(before.energy, 1e-3);
    EXPECT_NEAR(after.energy, before.energy, 1e-12 * before.energy);
    for (int g = 0; g < element.state.gauss_count; ++g) {
      EXPECT_LT((strain_after[g] - strain_before[g]).cwiseAbs().maxCoeff(), 1e-13);
      EXPECT_LT((curvature_after[g] - curvature_before[g]).cwiseAbs().maxCoeff(), 1e-13);
    }
    for (int i = 0; i < NumNodes; ++i) {
      EXPECT_LT(
          (after.residual.template segment<3>(6 * i) - before.residual.template segment<3>(6 * i))
              .cwiseAbs()
              .maxCoeff(),
          1e-12 * before.residual.cwiseAbs().maxCoeff());
    }
  }
}

TEST(BeamElement, CommitThenZeroIncrementKeepsEnergy) {
  check_commit_then_zero_increment<2>();
  check_commit_then_zero_increment<3>();
}

TEST(BeamElement, GaussPointsAndWeights) {
  const Mat3 frame = frame_along(Vec3(1.0, 2.0, -0.5), 0.3);
  const Geometry<2> linear = straight_geometry<2>(Vec3::Zero(), frame, 2.4);
  const BeamElementState linear_state =
      initial_beam_element_state<2>(linear.positions, linear.rotations);
  ASSERT_EQ(linear_state.gauss_count, 1);
  EXPECT_EQ(linear_state.gauss[0].xi, 0.0);
  EXPECT_NEAR(linear_state.gauss[0].jacobian, 1.2, 1e-14);
  EXPECT_NEAR(linear_state.gauss[0].weight, 2.4, 1e-14);
  EXPECT_LT((linear_state.gauss[0].rotation - frame).cwiseAbs().maxCoeff(), 1e-14);

  // Quarter circle of radius R: the quadratic interpolant's Jacobian at ±1/√3.
  const double radius = 0.7;
  const double angle = std::numbers::pi / 2.0;
  const Geometry<3> arc = arc_geometry<3>(Vec3::Zero(), frame, frame.col(0), radius, angle);
  const BeamElementState arc_state = initial_beam_element_state<3>(arc.positions, arc.rotations);
  ASSERT_EQ(arc_state.gauss_count, 2);
  const double chord = 2.0 * radius * std::sin(angle / 2.0);  // |x1 − x0|
  const double sagitta = radius * (1.0 - std::cos(angle / 2.0));
  for (int g = 0; g < 2; ++g) {
    const double xi = arc_state.gauss[g].xi;
    EXPECT_NEAR(std::abs(xi), 1.0 / std::sqrt(3.0), 1e-15);
    // dx/dξ = (x1 − x0)/2 + ξ (x0 + x1 − 2 x2): chord part and sagitta part are orthogonal.
    const double expected = std::hypot(0.5 * chord, 2.0 * xi * sagitta);
    EXPECT_NEAR(arc_state.gauss[g].jacobian, expected, 1e-14);
    EXPECT_NEAR(arc_state.gauss[g].weight, expected, 1e-14);
    // Q⁰ interpolates the nodal rotations: the turn about the arc axis at ξ.
    const double turn =
        2.0 * std::atan(0.5 * (0.5 * xi * (xi + 1.0)) * 2.0 * std::tan(angle / 2.0) +
                        0.5 * (1.0 - xi * xi) * 2.0 * std::tan(angle / 4.0));
    EXPECT_LT((arc_state.gauss[g].rotation - rotation_about_axis(frame.col(0), turn) * frame)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-14);
  }
}

TEST(BeamElement, SectionStiffnessFromSectionAndMaterial) {
  Material steel;
  steel.youngs_modulus = 2e11;
  steel.poisson_ratio = 0.3;
  const double shear_modulus = 2e11 / 2.6;
  const SuperellipseSection section(0.2, 0.1, 2.5, 0.85);
  const SectionStiffness stiffness = SectionStiffness::from(section, steel);
  EXPECT_DOUBLE_EQ(stiffness.strain(0), shear_modulus * 0.85 * section.area());
  EXPECT_DOUBLE_EQ(stiffness.strain(1), shear_modulus * 0.85 * section.area());
  EXPECT_DOUBLE_EQ(stiffness.strain(2), 2e11 * section.area());
  EXPECT_DOUBLE_EQ(stiffness.curvature(0), 2e11 * section.inertia_1());
  EXPECT_DOUBLE_EQ(stiffness.curvature(1), 2e11 * section.inertia_2());
  EXPECT_DOUBLE_EQ(stiffness.curvature(2), shear_modulus * section.torsion_constant());

  // Ellipse (n = 2): closed forms A = πab, I1 = πab³/4, I2 = πa³b/4, J = πa³b³/(a²+b²).
  const double a = 0.2;
  const double b = 0.1;
  const double pi = std::numbers::pi;
  const SectionStiffness ellipse = SectionStiffness::from(SuperellipseSection(a, b, 2.0), steel);
  EXPECT_NEAR(ellipse.strain(2), 2e11 * pi * a * b, 1e-10 * ellipse.strain(2));
  EXPECT_NEAR(ellipse.strain(0), shear_modulus * pi * a * b, 1e-10 * ellipse.strain(0));
  EXPECT_NEAR(ellipse.curvature(0), 2e11 * pi * a * b * b * b / 4.0, 1e-10 * ellipse.curvature(0));
  EXPECT_NEAR(ellipse.curvature(1), 2e11 * pi * a * a * a * b / 4.0, 1e-10 * ellipse.curvature(1));
  EXPECT_NEAR(ellipse.curvature(2), shear_modulus * pi * std::pow(a * b, 3) / (a * a + b * b),
              1e-10 * ellipse.curvature(2));
}

}  // namespace
}  // namespace bc
