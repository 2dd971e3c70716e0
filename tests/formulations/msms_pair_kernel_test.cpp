// MS-MS penalty pair kernel (formulations/msms/msms_pair_kernel.hpp): residual
// against finite differences of W(d) with c* re-solved at every perturbed d,
// tangent against finite differences of the residual, symmetry, A/B swap,
// equilibrium of the nodal forces, the paper's case-1 force, inactive pairs.
#include "formulations/msms/msms_pair_kernel.hpp"
#include "formulations/msms/msms_local_problem_internal.hpp"
#include "tests/formulations/msms_test_support.hpp"
#include "tests/support/finite_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

namespace bc {
namespace {

using namespace internal;  // the local problem's internals under test

constexpr double kPi = std::numbers::pi;
constexpr double kPenalty = 1e5;

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

struct Pair {
  ElementSurfaceNodes a, b;
};

// A along x, B crossing above at a random angle, penetrating by about `depth`,
// then deformed: random node offsets, random Q⁰ perturbations and α increments.
Pair random_penetrating_pair(std::mt19937& rng, const SuperellipseSection& sa,
                             const SuperellipseSection& sb, double depth) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double angle = 0.5 * kPi + 0.8 * u(rng);
  const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 top(0.0, 0.0, sa.b() + sb.b() - depth);
  const double za = 0.5 * u(rng);
  const double zb = 0.5 * u(rng);
  Pair pair;
  pair.a = straight_element(-(1.0 + za) * Vec3::UnitX(), (1.0 - za) * Vec3::UnitX(), Vec3::UnitY(),
                            0.2 * u(rng), sa);
  pair.b = straight_element(top - (1.0 + zb) * tb, top + (1.0 - zb) * tb, Vec3::UnitZ().cross(tb),
                            0.2 * u(rng), sb);
  for (ElementSurfaceNodes* e : {&pair.a, &pair.b}) {
    for (int i = 0; i < 2; ++i) {
      e->position[i] += random_vector(rng, 0.005);
      e->rotation_converged[i] =
          rotation_from_vector(random_vector(rng, 0.05)) * e->rotation_converged[i];
      e->alpha[i] = random_vector(rng, 0.06);
    }
  }
  return pair;
}

// The pair with DOF increments δ (24: [u, α] per node, A's two nodes first) added.
Pair perturbed(const Pair& pair, const Eigen::VectorXd& delta) {
  Pair p = pair;
  for (int k = 0; k < 4; ++k) {
    ElementSurfaceNodes& e = k < 2 ? p.a : p.b;
    e.position[k % 2] += delta.segment<3>(6 * k);
    e.alpha[k % 2] += delta.segment<3>(6 * k + 3);
  }
  return p;
}

class MsmsPairKernelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sections_ = new std::vector<std::unique_ptr<SuperellipseSection>>();
    sections_->push_back(std::make_unique<SuperellipseSection>(0.2, 0.1, 2.0));
    sections_->push_back(std::make_unique<SuperellipseSection>(0.1, 0.1, 2.0));
    sections_->push_back(std::make_unique<SuperellipseSection>(0.15, 0.1, 2.5));
    sections_->push_back(std::make_unique<SuperellipseSection>(0.12, 0.08, 3.0));
    sections_->push_back(std::make_unique<SuperellipseSection>(0.1, 0.12, 6.0));
  }
  static void TearDownTestSuite() {
    delete sections_;
    sections_ = nullptr;
  }
  static const SuperellipseSection& section(int i) {
    return *(*sections_)[static_cast<std::size_t>(i) % sections_->size()];
  }
  static std::vector<std::unique_ptr<SuperellipseSection>>* sections_;
};

std::vector<std::unique_ptr<SuperellipseSection>>* MsmsPairKernelTest::sections_ = nullptr;

MsmsPairResult kernel(const Pair& pair, const Eigen::Vector4d& start, bool was_penetrating) {
  MsmsPairResult result;
  msms_pair_kernel(pair.a, pair.b, kPenalty, start, was_penetrating, MsmsLocalOptions{}, true,
                   result);
  return result;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// The kernel at the pair perturbed by δ, c* re-solved from `start` (the base solution,
// continued as penetrating); every perturbed state must still be in contact.
test_support::Evaluator pair_evaluator(const Pair& pair, const Eigen::Vector4d& start) {
  return [&pair, start](const Eigen::VectorXd& delta, bool) {
    const MsmsPairResult r = kernel(perturbed(pair, delta), start, true);
    EXPECT_TRUE(r.active) << "status " << static_cast<int>(r.local.status) << " iterations "
                          << r.local.iterations;
    return test_support::Evaluated{r.energy, r.residual, r.tangent};
  };
}

TEST_F(MsmsPairKernelTest, ResidualAndTangentMatchFiniteDifferences) {
  std::mt19937 rng(31);
  double worst_residual = 0.0;
  double worst_tangent = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Pair pair = random_penetrating_pair(rng, section(trial), section(trial + 2), 0.03);
    const MsmsPairResult base = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
    ASSERT_TRUE(base.active) << "trial " << trial << " status "
                             << static_cast<int>(base.local.status);
    const test_support::DerivativeErrors errors = test_support::check_derivatives(
        pair_evaluator(pair, base.local.c), Eigen::VectorXd::Constant(kMsmsPairDofs, 1e-6));
    worst_residual = std::max(worst_residual, errors.residual);
    worst_tangent = std::max(worst_tangent, errors.tangent);
    EXPECT_LT(errors.residual, 1e-6) << "trial " << trial << ": " << errors.worst_residual;
    EXPECT_LT(errors.tangent, 1e-6) << "trial " << trial << ": " << errors.worst;
    EXPECT_LT(errors.asymmetry, 1e-10);
  }
  std::ostringstream summary;
  summary << std::scientific << worst_residual << " " << worst_tangent;
  RecordProperty("worst_residual_and_tangent_fd_errors", summary.str());
}

// The same check on the Hermite-axis surfaces ((3.13)–(3.15): Γ,ζζ ≠ 0 enters H, the
// alignment system and the mixed Hessians).
TEST_F(MsmsPairKernelTest, HermiteSurfaceResidualAndTangentMatchFiniteDifferences) {
  std::mt19937 rng(37);
  int checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Pair pair = random_penetrating_pair(rng, section(trial), section(trial + 2), 0.03);
    for (ElementSurfaceNodes* e : {&pair.a, &pair.b}) {
      e->hermite_length = (e->position[1] - e->position[0]).norm();
    }
    // The Hermite axes bow with the random director perturbations, so a few poses are
    // no longer in contact; those are skipped (and counted).
    const MsmsPairResult base = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
    if (!base.active) continue;
    const test_support::DerivativeErrors errors = test_support::check_derivatives(
        pair_evaluator(pair, base.local.c), Eigen::VectorXd::Constant(kMsmsPairDofs, 1e-6));
    EXPECT_LT(errors.residual, 1e-6) << "trial " << trial << ": " << errors.worst_residual;
    EXPECT_LT(errors.tangent, 1e-6) << "trial " << trial << ": " << errors.worst;
    EXPECT_LT(errors.asymmetry, 1e-10);
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST_F(MsmsPairKernelTest, TangentWithoutSensitivityIsWrong) {
  // The −F_dc H⁻¹ F_cd term matters: dropping it breaks the FD agreement (guards
  // against a tangent test that cannot fail).
  std::mt19937 rng(32);
  const Pair pair = random_penetrating_pair(rng, section(0), section(1), 0.03);
  const MsmsPairResult base = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
  ASSERT_TRUE(base.active);
  const BeamSurface a(pair.a), b(pair.b);
  const MsmsLocalEvaluation ev = evaluate_msms_local(a, b, base.local.c);
  Eigen::Matrix<double, 3, 24> dg;
  dg << a.dof_jacobian(ev.a), -b.dof_jacobian(ev.b);
  MsmsPairMatrix f_dd = dg.transpose() * dg;
  f_dd.topLeftCorner<12, 12>() += a.contracted_dof_hessian(ev.a, ev.g);
  f_dd.bottomRightCorner<12, 12>() += b.contracted_dof_hessian(ev.b, -ev.g);
  const double difference = max_abs(base.tangent - kPenalty * f_dd) / max_abs(base.tangent);
  EXPECT_GT(difference, 1e-2);
}

TEST_F(MsmsPairKernelTest, SwappingAAndBGivesTheSameContact) {
  std::mt19937 rng(33);
  for (int trial = 0; trial < 6; ++trial) {
    const Pair pair = random_penetrating_pair(rng, section(trial), section(trial + 1), 0.025);
    const MsmsPairResult ab = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
    const Pair swapped{pair.b, pair.a};
    const MsmsPairResult ba = kernel(swapped, msms_initial_guess(swapped.a, swapped.b), false);
    ASSERT_TRUE(ab.active && ba.active);
    EXPECT_NEAR(ab.local.gap, ba.local.gap, 1e-12);
    EXPECT_NEAR((ab.force_on_a + ba.force_on_a).norm(), 0.0, 1e-9 * ab.force_on_a.norm());
    EXPECT_NEAR((ab.local.point_a - ba.local.point_b).norm(), 0.0, 1e-10);
    EXPECT_NEAR(ab.energy, ba.energy, 1e-12 * ab.energy);
    MsmsPairVector permuted;
    permuted << ba.residual.tail<12>(), ba.residual.head<12>();
    EXPECT_LT(max_abs(ab.residual - permuted) / max_abs(ab.residual), 1e-9);
    MsmsPairMatrix permuted_tangent;
    permuted_tangent << ba.tangent.bottomRightCorner<12, 12>(),
        ba.tangent.bottomLeftCorner<12, 12>(), ba.tangent.topRightCorner<12, 12>(),
        ba.tangent.topLeftCorner<12, 12>();
    EXPECT_LT(max_abs(ab.tangent - permuted_tangent) / max_abs(ab.tangent), 1e-8);
  }
}

TEST_F(MsmsPairKernelTest, NodalForcesAreInEquilibrium) {
  // Nodal force F_i = −r_u,i and spatial moment M_i = −Ξ(α_i)⁻ᵀ r_α,i (δθ = Ξ δα).
  std::mt19937 rng(34);
  for (int trial = 0; trial < 6; ++trial) {
    const Pair pair = random_penetrating_pair(rng, section(trial), section(trial + 3), 0.03);
    const MsmsPairResult r = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
    ASSERT_TRUE(r.active);
    Vec3 force_a = Vec3::Zero(), total_force = Vec3::Zero(), total_moment = Vec3::Zero();
    Vec3 moment_a_about_axis = Vec3::Zero();
    const Vec3 axis_point_a = BeamSurface(pair.a).axis_point(r.local.c[0]);
    for (int k = 0; k < 4; ++k) {
      const ElementSurfaceNodes& e = k < 2 ? pair.a : pair.b;
      const int node = k % 2;
      const Vec3 force = -r.residual.segment<3>(6 * k);
      const Vec3 moment = -rodrigues_xi(e.alpha[node])
                               .transpose()
                               .partialPivLu()
                               .solve(Vec3(r.residual.segment<3>(6 * k + 3)));
      total_force += force;
      total_moment += e.position[node].cross(force) + moment;
      if (k < 2) {
        force_a += force;
        moment_a_about_axis += (e.position[node] - axis_point_a).cross(force) + moment;
      }
    }
    const double scale = r.force_on_a.norm();
    EXPECT_GT(scale, 0.0);
    EXPECT_NEAR((force_a - r.force_on_a).norm(), 0.0, 1e-12 * scale);
    EXPECT_NEAR(total_force.norm(), 0.0, 1e-12 * scale);
    EXPECT_NEAR(total_moment.norm(), 0.0, 1e-11 * scale);
    EXPECT_NEAR((moment_a_about_axis - r.moment_on_a_about_axis_point).norm(), 0.0, 1e-11 * scale);
    // The force on A is ε|s| along the normal from B towards A.
    EXPECT_NEAR((r.force_on_a - kPenalty * (-r.local.gap) * r.local.normal).norm(), 0.0,
                1e-12 * scale);
  }
}

TEST_F(MsmsPairKernelTest, PaperCaseOneForceAndZeroAxisMomentForCircles) {
  const SuperellipseSection& ellipse = section(0);
  // Crossing at right angle, axes 0.19 apart, b = 0.1 vertical: penetration 0.01.
  const Pair pair{
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, ellipse),
      straight_element(Vec3(0, -1, 0.19), Vec3(0, 1, 0.19), -Vec3::UnitX(), 0.0, ellipse)};
  const MsmsPairResult r = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
  ASSERT_TRUE(r.active);
  EXPECT_NEAR(r.local.gap, -0.01, 1e-13);
  EXPECT_NEAR((r.force_on_a - Vec3(0, 0, -kPenalty * 0.01)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.energy, 0.5 * kPenalty * 1e-4, 1e-12);
  EXPECT_NEAR(r.moment_on_a_about_axis_point.norm(), 0.0, 1e-12);

  // Twisted circular beams: the force passes through the axis (zero moment about it);
  // the same twist on the ellipse gives a moment about A's axis.
  const SuperellipseSection& circle = section(1);
  const Pair circles{
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.7, circle),
      straight_element(Vec3(0, -1, 0.19), Vec3(0, 1, 0.19), -Vec3::UnitX(), -0.4, circle)};
  const MsmsPairResult rc = kernel(circles, msms_initial_guess(circles.a, circles.b), false);
  ASSERT_TRUE(rc.active);
  EXPECT_NEAR(rc.moment_on_a_about_axis_point.norm(), 0.0, 1e-10);
  const Pair twisted{
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.3, ellipse),
      straight_element(Vec3(0, -1, 0.16), Vec3(0, 1, 0.16), -Vec3::UnitX(), 0.0, ellipse)};
  const MsmsPairResult rt = kernel(twisted, msms_initial_guess(twisted.a, twisted.b), false);
  ASSERT_TRUE(rt.active);
  EXPECT_GT(std::abs(rt.moment_on_a_about_axis_point.x()), 1e-3 * rt.force_on_a.norm());
}

// Rigid translation of element A along `t` (both end nodes).
MsmsPairVector translation_of_a(const Vec3& t) {
  MsmsPairVector v = MsmsPairVector::Zero();
  v.segment<3>(0) = t;
  v.segment<3>(6) = t;
  return v;
}

// Flat face on flat face (n = 3, a = b = 0.1 as in the paper's case 4, untwisted,
// crossing at right angle), pressed by `depth`: D H D is singular, the contact acts.
Pair flat_on_flat_pair(const SuperellipseSection& section, double depth) {
  return Pair{straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, section),
              straight_element(Vec3(0, -1, 2 * section.b() - depth),
                               Vec3(0, 1, 2 * section.b() - depth), -Vec3::UnitX(), 0.0, section)};
}

TEST_F(MsmsPairKernelTest, FlatOnFlatContactActsWithExactGapAndForce) {
  const SuperellipseSection square(0.1, 0.1, 3.0);
  const double depth = 0.003;
  const Pair pair = flat_on_flat_pair(square, depth);
  const MsmsPairResult r = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
  EXPECT_EQ(r.local.status, LocalStatus::near_parallel);
  EXPECT_TRUE(r.local.residual_converged);
  ASSERT_TRUE(r.active);
  EXPECT_NEAR(r.local.gap, -depth, 1e-13);
  EXPECT_NEAR((r.force_on_a - Vec3(0, 0, -kPenalty * depth)).norm(), 0.0, 1e-9 * kPenalty * depth);
  EXPECT_NEAR(r.energy, 0.5 * kPenalty * depth * depth, 1e-12 * r.energy);
  EXPECT_TRUE(r.tangent.allFinite());
  EXPECT_LT(max_abs(r.tangent - r.tangent.transpose()), 1e-10 * max_abs(r.tangent));
  // Normal stiffness: pressing A against B along z gives ε per unit displacement.
  const MsmsPairVector vz = translation_of_a(Vec3::UnitZ());
  EXPECT_NEAR(vz.dot(r.tangent * vz), kPenalty, 1e-9 * kPenalty);
}

TEST_F(MsmsPairKernelTest, DegenerateContactsHaveExactResidualAndSymmetricTangent) {
  // Flat on flat (n = 3 and n = 2.5) and parallel circular beams pressed together
  // (the point slides freely along the axes). The residual is exact (envelope
  // theorem, against FD of W with c* re-solved); the tangent is symmetric and exact
  // along the normal translation of A, which moves no contact point. Along the
  // dropped directions (the point slides over the flat patch / along the axes) the
  // re-solved point is not unique, so the FD of the residual depends on the solver's
  // choice and the pseudo-inverse tangent is not compared with it.
  const SuperellipseSection square(0.1, 0.1, 3.0);
  const SuperellipseSection rounded(0.15, 0.1, 2.5);
  const SuperellipseSection& circle = section(1);
  const std::vector<Pair> pairs = {
      flat_on_flat_pair(square, 0.002), flat_on_flat_pair(rounded, 0.004),
      Pair{straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, circle),
           straight_element(Vec3(-0.8, 0, 0.19), Vec3(1.2, 0, 0.19), Vec3::UnitY(), 0.0, circle)}};
  const double h = 1e-6;
  std::mt19937 rng(35);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Pair& pair = pairs[i];
    const MsmsPairResult base = kernel(pair, msms_initial_guess(pair.a, pair.b), false);
    ASSERT_EQ(base.local.status, LocalStatus::near_parallel) << "pair " << i;
    ASSERT_TRUE(base.active) << "pair " << i;
    const test_support::Evaluator evaluate = pair_evaluator(pair, base.local.c);
    for (int trial = 0; trial < 4; ++trial) {
      MsmsPairVector v = MsmsPairVector::NullaryExpr(
          [&] { return std::uniform_real_distribution<double>(-1.0, 1.0)(rng); });
      if (i == 2) {
        // Parallel axes: any relative rotation sends the point to an element end, so
        // only rigid translations of A and B keep the configuration degenerate.
        for (int node = 1; node < 4; node += 2) v.segment<3>(6 * node) = v.segment<3>(6 * node - 6);
        for (int node = 0; node < 4; ++node) v.segment<3>(6 * node + 3).setZero();
      }
      const test_support::DirectionalErrors errors =
          test_support::check_directional_derivatives(evaluate, v, h);
      EXPECT_LT(errors.residual, 1e-6) << "pair " << i << " trial " << trial;
    }
    EXPECT_LT(max_abs(base.tangent - base.tangent.transpose()), 1e-10 * max_abs(base.tangent));
    // ‖v‖₁ = 2 for the translation: 5e-7 relative to max |K| ‖v‖₁ is 1e-6 max |K|.
    const test_support::DirectionalErrors normal =
        test_support::check_directional_derivatives(evaluate, translation_of_a(Vec3::UnitZ()), h);
    EXPECT_LT(normal.tangent, 5e-7) << "pair " << i << ": " << normal.worst;
  }
}

TEST_F(MsmsPairKernelTest, SeparatedPairIsInactiveButReported) {
  const SuperellipseSection& ellipse = section(0);
  const Pair pair{
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, ellipse),
      straight_element(Vec3(0, -1, 0.3), Vec3(0, 1, 0.3), -Vec3::UnitX(), 0.0, ellipse)};
  MsmsPairResult r;
  r.residual.setOnes();
  r.tangent.setOnes();
  msms_pair_kernel(pair.a, pair.b, kPenalty, msms_initial_guess(pair.a, pair.b), false,
                   MsmsLocalOptions{}, true, r);
  EXPECT_FALSE(r.active);
  EXPECT_EQ(r.local.status, LocalStatus::converged);
  EXPECT_NEAR(r.local.gap, 0.1, 1e-13);
  EXPECT_EQ(r.energy, 0.0);
  EXPECT_EQ(max_abs(r.residual), 0.0);
  EXPECT_EQ(max_abs(r.tangent), 0.0);
  EXPECT_EQ(r.force_on_a.norm(), 0.0);
}

}  // namespace
}  // namespace bc
