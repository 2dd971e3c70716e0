// Tests of beams/rotation.hpp (docs/formulation.md (1.1)–(1.7)): the Rodrigues
// rotation Q(α) (1.2) against the Euler–Rodrigues formula, the spin matrix Ξ(α) (1.3),
// first and second derivatives of Q(α)v (1.4), (1.5) by finite differences, the
// inverse maps (1.6), and many-turn updated-Lagrangian composition (1.7). Singular
// cases are named: near zero, near π.
#include "beams/rotation.hpp"
#include "tests/support/finite_difference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace bc {
namespace {

constexpr double pi = std::numbers::pi;

Vec3 random_unit_vector(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Vec3 v;
  do {
    v = Vec3(normal(rng), normal(rng), normal(rng));
  } while (v.norm() < 1e-3);
  return v.normalized();
}

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> uniform(-scale, scale);
  return Vec3(uniform(rng), uniform(rng), uniform(rng));
}

Vec3 rodrigues_vector(const Vec3& unit_axis, double angle) {
  return 2.0 * std::tan(0.5 * angle) * unit_axis;
}

// The shared checker's five-point difference of a vector- or matrix-valued f(t) at t = 0.
template <class F>
auto five_point_difference(const F& f, double step) {
  return test_support::derivative(f, step, test_support::Stencil::five_point);
}

// Angles that cover generic values and both singular ends of one step.
std::vector<double> test_angles(std::mt19937& rng) {
  std::vector<double> angles = {0.0, 1e-12, -1e-8, 1e-8,      1e-4,
                                0.5, -2.0,  3.0,   pi - 1e-6, -(pi - 1e-6)};
  std::uniform_real_distribution<double> uniform(-pi + 1e-3, pi - 1e-3);
  for (int k = 0; k < 40; ++k) angles.push_back(uniform(rng));
  return angles;
}

TEST(Rotation, SkewAndAxialAreInverseAndGiveTheCrossProduct) {
  std::mt19937 rng(11);
  for (int k = 0; k < 20; ++k) {
    const Vec3 v = random_vector(rng, 3.0);
    const Vec3 w = random_vector(rng, 3.0);
    EXPECT_LT((skew(v) * w - v.cross(w)).norm(), 1e-14);
    EXPECT_LT((axial(skew(v)) - v).norm(), 1e-15);
    EXPECT_EQ((skew(v) + skew(v).transpose()).norm(), 0.0);
  }
}

TEST(Rotation, RodriguesRotationMatchesEulerRodriguesIncludingNearZeroAndNearPi) {
  std::mt19937 rng(1);
  for (const double angle : test_angles(rng)) {
    const Vec3 axis = random_unit_vector(rng);
    const Mat3 q = rodrigues_rotation(rodrigues_vector(axis, angle));
    const Mat3 reference = rotation_about_axis(axis, angle);
    EXPECT_LT((q - reference).norm(), 1e-14) << "angle " << angle;
    EXPECT_LT((q.transpose() * q - Mat3::Identity()).norm(), 1e-14) << "angle " << angle;
    EXPECT_NEAR(q.determinant(), 1.0, 1e-14) << "angle " << angle;
    EXPECT_LT((q * axis - axis).norm(), 1e-14) << "the axis is fixed, angle " << angle;
  }
}

TEST(Rotation, NearZeroTheRotationIsTheLinearizedOne) {
  std::mt19937 rng(2);
  for (int k = 0; k < 10; ++k) {
    const Vec3 alpha = 1e-8 * random_unit_vector(rng);
    const Mat3 linearized = Mat3::Identity() + skew(alpha);
    EXPECT_LT((rodrigues_rotation(alpha) - linearized).norm(), 1e-15);
  }
}

TEST(Rotation, XiGivesTheSpatialSpinOfQ) {
  // ω = Ξ(α) α̇ with skew(ω) = Q̇ Qᵀ, along α(t) = α₀ + t β.
  std::mt19937 rng(3);
  for (const double angle : test_angles(rng)) {
    const Vec3 axis = random_unit_vector(rng);
    const Vec3 alpha = rodrigues_vector(axis, angle);
    // Near π, |α| ~ 4e6: scale the direction and the step with |α|.
    const double scale = std::max(1.0, alpha.norm());
    const Vec3 beta = scale * random_vector(rng, 1.0);
    const double step = 1e-3;
    const Mat3 q_dot = five_point_difference(
        [&](double t) -> Mat3 { return rodrigues_rotation(alpha + t * beta); }, step);
    const Mat3 spin = q_dot * rodrigues_rotation(alpha).transpose();
    const Vec3 omega = rodrigues_xi(alpha) * beta;
    const double size = std::max(omega.norm(), 1e-12);
    EXPECT_LT((spin + spin.transpose()).norm() / size, 1e-8) << "angle " << angle;
    EXPECT_LT((axial(spin) - omega).norm() / size, 1e-8) << "angle " << angle;
  }
}

TEST(Rotation, TransposedQTimesXiIsTransposedXi) {
  std::mt19937 rng(4);
  for (const double angle : test_angles(rng)) {
    const Vec3 alpha = rodrigues_vector(random_unit_vector(rng), angle);
    const Mat3 xi = rodrigues_xi(alpha);
    const double size = std::max(xi.norm(), 1e-300);
    EXPECT_LT((rodrigues_rotation(alpha).transpose() * xi - xi.transpose()).norm() / size, 1e-13)
        << "angle " << angle;
  }
}

TEST(Rotation, RotatedVectorJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  double worst = 0.0;
  for (const double angle : test_angles(rng)) {
    const Vec3 alpha = rodrigues_vector(random_unit_vector(rng), angle);
    const Vec3 v = random_vector(rng, 2.0);
    const double step = 1e-3 * std::max(1.0, alpha.norm());
    const Mat3 jacobian = rotated_vector_jacobian(alpha, v);
    Mat3 difference;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k);
      difference.col(k) = five_point_difference(
          [&](double t) -> Vec3 { return rodrigues_rotation(alpha + t * e) * v; }, step);
    }
    const double error = (jacobian - difference).norm() / jacobian.norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, 1e-9) << "angle " << angle;
  }
  EXPECT_GT(worst, 0.0);
}

TEST(Rotation, RotatedVectorHessianMatchesFiniteDifferencesAndIsSymmetric) {
  std::mt19937 rng(6);
  for (const double angle : test_angles(rng)) {
    const Vec3 alpha = rodrigues_vector(random_unit_vector(rng), angle);
    const Vec3 v = random_vector(rng, 2.0);
    const Vec3 w = random_vector(rng, 2.0);
    const double step = 1e-3 * std::max(1.0, alpha.norm());
    const Mat3 hessian = rotated_vector_hessian(alpha, v, w);
    // Column k: ∂/∂α_k of the gradient ∇(w · Q v) = Jᵀ w, J checked above.
    Mat3 difference;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k);
      difference.col(k) = five_point_difference(
          [&](double t) -> Vec3 {
            return rotated_vector_jacobian(alpha + t * e, v).transpose() * w;
          },
          step);
    }
    const double size = hessian.norm();
    ASSERT_GT(size, 0.0);
    EXPECT_LT((hessian - difference).norm() / size, 1e-8) << "angle " << angle;
    EXPECT_LT((hessian - hessian.transpose()).norm() / size, 1e-15) << "angle " << angle;
  }
}

TEST(Rotation, RotatedVectorHessianAtZeroIsTheSecondOrderTerm) {
  // Q(α) v = v + α×v + ½ α×(α×v) + O(|α|³)  ⇒  ∇²(w·Qv)(0) = ½(w vᵀ + v wᵀ) − (v·w) I.
  const Vec3 v(0.3, -1.2, 0.7);
  const Vec3 w(-0.4, 0.5, 2.0);
  Mat3 expected = 0.5 * (w * v.transpose() + v * w.transpose());
  expected.diagonal().array() -= v.dot(w);
  EXPECT_LT((rotated_vector_hessian(Vec3::Zero(), v, w) - expected).norm(), 1e-15);
}

TEST(Rotation, RodriguesFromMatrixInvertsRodriguesRotation) {
  std::mt19937 rng(7);
  for (const double angle : test_angles(rng)) {
    const Vec3 alpha = rodrigues_vector(random_unit_vector(rng), angle);
    const Vec3 recovered = rodrigues_from_matrix(rodrigues_rotation(alpha));
    const double size = std::max(alpha.norm(), 1e-300);
    // Near π (|α| ~ 4e6) the map amplifies rounding by ~|α|.
    const double tolerance = 1e-14 * std::max(1.0, alpha.norm());
    EXPECT_LT((recovered - alpha).norm() / size, tolerance) << "angle " << angle;
  }
  EXPECT_EQ(rodrigues_from_matrix(Mat3::Identity()), Vec3::Zero());
}

TEST(Rotation, RotationVectorFromMatrixNearZero) {
  std::mt19937 rng(8);
  for (const double angle : {1e-15, 1e-12, 1e-8, 1e-4}) {
    const Vec3 rotation_vector = angle * random_unit_vector(rng);
    const Vec3 recovered = rotation_vector_from_matrix(rotation_from_vector(rotation_vector));
    EXPECT_LT((recovered - rotation_vector).norm() / angle, 1e-10) << "angle " << angle;
  }
  EXPECT_EQ(rotation_vector_from_matrix(Mat3::Identity()), Vec3::Zero());
  EXPECT_EQ(rotation_from_vector(Vec3::Zero()), Mat3::Identity());
}

TEST(Rotation, RotationVectorFromMatrixNearPi) {
  std::mt19937 rng(9);
  for (const double gap : {1e-3, 1e-6, 1e-9}) {
    const Vec3 axis = random_unit_vector(rng);
    const double angle = pi - gap;
    const Vec3 recovered = rotation_vector_from_matrix(rotation_about_axis(axis, angle));
    EXPECT_NEAR(recovered.norm(), angle, 1e-9) << "gap " << gap;
    EXPECT_LT((recovered.normalized() - axis).norm(), 1e-8) << "gap " << gap;
    // Past π the same rotation is reported with the opposite axis and angle 2π − φ.
    const Vec3 beyond = rotation_vector_from_matrix(rotation_about_axis(axis, pi + gap));
    EXPECT_NEAR(beyond.norm(), pi - gap, 1e-9) << "gap " << gap;
    EXPECT_LT((beyond.normalized() + axis).norm(), 1e-8) << "gap " << gap;
  }
  // Exactly π: the axis is determined up to its sign.
  const Vec3 axis = Vec3(1.0, 2.0, -2.0) / 3.0;
  const Vec3 half_turn = rotation_vector_from_matrix(rotation_about_axis(axis, pi));
  EXPECT_NEAR(half_turn.norm(), pi, 1e-12);
  EXPECT_NEAR(std::abs(half_turn.normalized().dot(axis)), 1.0, 1e-12);
}

TEST(Rotation, RotationVectorFromMatrixInvertsRotationFromVector) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> uniform(1e-3, pi - 1e-3);
  for (int k = 0; k < 50; ++k) {
    const Vec3 rotation_vector = uniform(rng) * random_unit_vector(rng);
    const Mat3 r = rotation_from_vector(rotation_vector);
    EXPECT_LT((r - rotation_about_axis(rotation_vector, rotation_vector.norm())).norm(), 1e-14);
    EXPECT_LT((rotation_vector_from_matrix(r) - rotation_vector).norm(), 1e-13);
  }
}

// Updated-Lagrangian composition Q ← Q(α_step) Q of `steps` equal steps.
Mat3 compose_steps(const Vec3& unit_axis, double total_angle, int steps) {
  const Vec3 alpha_step = rodrigues_vector(unit_axis, total_angle / steps);
  const Mat3 q_step = rodrigues_rotation(alpha_step);
  Mat3 q = Mat3::Identity();
  for (int k = 0; k < steps; ++k) q = q_step * q;
  return q;
}

TEST(Rotation, EightPiInSixtyFourStepsReturnsToIdentity) {
  std::mt19937 rng(12);
  const std::vector<Vec3> axes = {Vec3::UnitZ(), Vec3::UnitX(), random_unit_vector(rng),
                                  random_unit_vector(rng)};
  for (const Vec3& axis : axes) {
    EXPECT_LT((compose_steps(axis, 8.0 * pi, 64) - Mat3::Identity()).norm(), 1e-12);
    EXPECT_LT((compose_steps(axis, 4.0 * pi, 32) - Mat3::Identity()).norm(), 1e-12);
    // Partial turn: 5 of the 64 steps is 5π/8 about the axis.
    const Mat3 partial = compose_steps(axis, 5.0 * pi / 8.0, 5);
    EXPECT_LT((partial - rotation_about_axis(axis, 5.0 * pi / 8.0)).norm(), 1e-14);
    EXPECT_LT((rotation_vector_from_matrix(partial) - 5.0 * pi / 8.0 * axis).norm(), 1e-13);
  }
}

TEST(Rotation, ManyStepsAboutChangingAxesStayOrthogonal) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  Mat3 q = Mat3::Identity();
  Mat3 reference = Mat3::Identity();
  for (int k = 0; k < 200; ++k) {
    const Vec3 axis = random_unit_vector(rng);
    const double angle = uniform(rng);
    q = rodrigues_rotation(rodrigues_vector(axis, angle)) * q;
    reference = rotation_about_axis(axis, angle) * reference;
  }
  EXPECT_LT((q.transpose() * q - Mat3::Identity()).norm(), 1e-13);
  EXPECT_LT((q - reference).norm(), 1e-12);
}

}  // namespace
}  // namespace bc
