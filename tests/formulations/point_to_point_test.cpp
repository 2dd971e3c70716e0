// Point-to-point contact (formulations/point_to_point/, docs/formulation.md §9):
// closest points of straight and curved centerlines against closed forms and dense
// sampling, near-parallel and outside-element classification, residual and tangent
// against finite differences with the closest points re-solved at every perturbed
// state (all four linear/quadratic combinations; and through the formulation), and the
// cross-check with MS-MS: straight circular elements with equal end rotations give the
// same gap and force.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "formulations/msms/msms_local_problem.hpp"
#include "formulations/msms/msms_pair_kernel.hpp"
#include "formulations/point_to_point/ptp_pair_kernel.hpp"
#include "tests/formulations/msms_test_support.hpp"
#include "tests/support/finite_difference.hpp"
#include "tests/support/formulation_pair.hpp"

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;

// A straight centerline from p to q with N nodes (middle node at the midpoint).
template <int N>
Centerline<N> straight(const Vec3& p, const Vec3& q) {
  Centerline<N> c;
  c.nodes[0] = p;
  c.nodes[1] = q;
  if constexpr (N == 3) c.nodes[2] = 0.5 * (p + q);
  return c;
}

// A along x through the origin; B in the plane z = height at `angle` to A, crossing
// above A's point ξ_A = xi_a at its own ξ_B = xi_b. Both have length 2.
template <int NA, int NB>
std::pair<Centerline<NA>, Centerline<NB>> crossing(double height, double angle, double xi_a,
                                                   double xi_b) {
  const Vec3 ta = Vec3::UnitX();
  const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 top(0.0, 0.0, height);
  return {straight<NA>(-(1.0 + xi_a) * ta, (1.0 - xi_a) * ta),
          straight<NB>(top - (1.0 + xi_b) * tb, top + (1.0 - xi_b) * tb)};
}

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

TEST(PtpLocalProblemTest, StraightCrossingLinesGiveTheirClosedFormClosestPoints) {
  std::mt19937 rng(101);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PtpLocalOptions options;
  for (int trial = 0; trial < 200; ++trial) {
    const double angle = (2.0 + 88.0 * (0.5 + 0.5 * u(rng))) * kPi / 180.0;
    const double xi_a = 0.8 * u(rng), xi_b = 0.8 * u(rng), height = 0.05 + 0.1 * (1.0 + u(rng));
    const auto [a, b] = crossing<2, 2>(height, angle, xi_a, xi_b);
    const Eigen::Vector2d start =
        chord_closest_parameters(a.nodes[0], a.nodes[1], b.nodes[0], b.nodes[1]);
    const PtpLocalSolution<2, 2> s = solve_ptp_local_problem(a, b, start, 0.05, options);
    ASSERT_EQ(s.status, LocalStatus::converged) << "trial " << trial;
    EXPECT_NEAR(s.c[0], xi_a, 1e-10);
    EXPECT_NEAR(s.c[1], xi_b, 1e-10);
    EXPECT_NEAR(s.distance, height, 1e-12);
    // From a poor start (both ends) Newton still finds it.
    const PtpLocalSolution<2, 2> far =
        solve_ptp_local_problem(a, b, Eigen::Vector2d(-1.0, 1.0), 0.05, options);
    ASSERT_EQ(far.status, LocalStatus::converged) << "trial " << trial;
    EXPECT_NEAR(far.distance, height, 1e-12);
  }
}

TEST(PtpLocalProblemTest, CurvedCenterlineMatchesDenseSampling) {
  // A quadratic element whose middle node is lifted (a parabola) under a straight
  // linear element at 60°: the closest distance against a dense 2-D sampling.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Centerline<3> a = straight<3>(Vec3(-1, 0, 0), Vec3(1, 0, 0));
    a.nodes[2] += Vec3(0.0, 0.05 * (1 + trial % 3), 0.1) + random_vector(rng, 0.02);
    const double angle = kPi / 3.0;
    const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
    const Vec3 top(0.1 * trial / 20.0, 0.0, 0.35);
    const Centerline<2> b = straight<2>(top - tb, top + tb);
    const PtpLocalSolution<3, 2> s =
        solve_ptp_local_problem(a, b, Eigen::Vector2d(0.0, 0.0), 0.05, PtpLocalOptions{});
    ASSERT_EQ(s.status, LocalStatus::converged);
    double sampled = 1e300;
    for (int i = 0; i <= 2000; ++i) {
      for (int j = 0; j <= 2000; ++j) {
        sampled = std::min(
            sampled, (a.position(-1.0 + i * 1e-3) - b.position(-1.0 + j * 1e-3)).squaredNorm());
      }
    }
    sampled = std::sqrt(sampled);
    EXPECT_LE(s.distance, sampled + 1e-14);
    EXPECT_GT(s.distance, sampled - 2e-6);  // grid spacing 1e-3: second-order closeness
  }
}

TEST(PtpLocalProblemTest, NearParallelAndOutsideElementAreReported) {
  const PtpLocalOptions options;  // 1°
  const auto [a, b] = crossing<2, 2>(0.1, 0.5 * kPi / 180.0, 0.0, 0.0);
  EXPECT_EQ(solve_ptp_local_problem(a, b, Eigen::Vector2d::Zero(), 0.05, options).status,
            LocalStatus::near_parallel);
  const auto [c, d] = crossing<2, 2>(0.1, 2.0 * kPi / 180.0, 0.0, 0.0);
  EXPECT_EQ(solve_ptp_local_problem(c, d, Eigen::Vector2d::Zero(), 0.05, options).status,
            LocalStatus::converged);
  // The crossing lies beyond A's end (ξ_A = 1.5 on the extended line).
  const auto [e, f] = crossing<2, 2>(0.1, 0.5 * kPi, 1.5, 0.0);
  const PtpLocalSolution<2, 2> outside =
      solve_ptp_local_problem(e, f, Eigen::Vector2d::Zero(), 0.05, options);
  EXPECT_EQ(outside.status, LocalStatus::outside_element);
  // Within the possible-neighbour band (|ξ| ≤ 1.1) it still counts as inside.
  const auto [g, h] = crossing<2, 2>(0.1, 0.5 * kPi, 1.05, 0.0);
  EXPECT_EQ(solve_ptp_local_problem(g, h, Eigen::Vector2d::Zero(), 0.05, options).status,
            LocalStatus::converged);
}

// Residual and tangent of the pair kernel against finite differences, with the
// closest points re-solved at every perturbed state.
template <int NA, int NB>
void check_kernel_derivatives(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double kRadius = 0.05;
  constexpr double kPenalty = 1e5;
  double worst_residual = 0.0, worst_tangent = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const double angle = 0.5 * kPi + 1.2 * u(rng);
    // Named references, not a structured binding: the lambda below captures them
    // (clang 14, the sanitizer build's compiler, cannot capture structured bindings).
    auto crossed = crossing<NA, NB>(2 * kRadius - 0.01 - 0.005 * (1 + u(rng)), angle, 0.5 * u(rng),
                                    0.5 * u(rng));
    Centerline<NA>& a = crossed.first;
    Centerline<NB>& b = crossed.second;
    for (Vec3& x : a.nodes) x += random_vector(rng, 0.01);
    for (Vec3& x : b.nodes) x += random_vector(rng, 0.01);
    PtpPairResult<NA, NB> base;
    const PtpLocalOptions options;
    ptp_pair_kernel(a, b, kRadius, kRadius, kPenalty, Eigen::Vector2d::Zero(), options, true, base);
    if (!base.active) continue;
    ++checked;
    const test_support::Evaluator evaluate = [&](const Eigen::VectorXd& delta, bool with_tangent) {
      Centerline<NA> pa = a;
      Centerline<NB> pb = b;
      for (int i = 0; i < NA; ++i) pa.nodes[i] += delta.template segment<3>(3 * i);
      for (int j = 0; j < NB; ++j) pb.nodes[j] += delta.template segment<3>(3 * (NA + j));
      PtpPairResult<NA, NB> r;
      ptp_pair_kernel(pa, pb, kRadius, kRadius, kPenalty, base.local.c, options, with_tangent, r);
      EXPECT_TRUE(r.active);
      return test_support::Evaluated{r.energy, r.residual, r.tangent};
    };
    const test_support::DerivativeErrors errors = test_support::check_derivatives(
        evaluate, Eigen::VectorXd::Constant(PtpPairResult<NA, NB>::kDofs, 1e-6));
    EXPECT_LT(errors.residual, 1e-7) << "trial " << trial;
    EXPECT_LT(errors.tangent, 1e-6) << "trial " << trial << ": " << errors.worst;
    EXPECT_LT(errors.asymmetry, 1e-14);
    worst_residual = std::max(worst_residual, errors.residual);
    worst_tangent = std::max(worst_tangent, errors.tangent);
  }
  EXPECT_GE(checked, 8);
  char worst[64];
  std::snprintf(worst, sizeof worst, "%.2e %.2e", worst_residual, worst_tangent);
  ::testing::Test::RecordProperty("worst_fd_errors", worst);
}

TEST(PtpPairKernelTest, ResidualAndTangentMatchFiniteDifferencesLinearLinear) {
  check_kernel_derivatives<2, 2>(11);
}
TEST(PtpPairKernelTest, ResidualAndTangentMatchFiniteDifferencesLinearQuadratic) {
  check_kernel_derivatives<2, 3>(12);
}
TEST(PtpPairKernelTest, ResidualAndTangentMatchFiniteDifferencesQuadraticLinear) {
  check_kernel_derivatives<3, 2>(13);
}
TEST(PtpPairKernelTest, ResidualAndTangentMatchFiniteDifferencesQuadraticQuadratic) {
  check_kernel_derivatives<3, 3>(14);
}

TEST(PtpPairKernelTest, DroppingTheSensitivityTermBreaksTheTangent) {
  // A curved crossing: the sensitivity term is what makes the tangent exact.
  auto crossed = crossing<3, 3>(0.08, 0.6 * kPi, 0.2, -0.3);  // captured below: no binding
  Centerline<3>& a = crossed.first;
  Centerline<3>& b = crossed.second;
  a.nodes[2] += Vec3(0.0, 0.02, 0.03);
  PtpPairResult<3, 3> result;
  ptp_pair_kernel(a, b, 0.05, 0.05, 1e5, Eigen::Vector2d::Zero(), PtpLocalOptions{}, true, result);
  ASSERT_TRUE(result.active);
  // The residual ε g J_rᵀ n with the closest points frozen at the base solution:
  // its derivative is the tangent without the sensitivity ∂c*/∂d.
  const Eigen::Vector2d c = result.local.c;
  const test_support::Evaluator frozen = [&](const Eigen::VectorXd& delta, bool) {
    Centerline<3> pa = a, pb = b;
    for (int i = 0; i < 3; ++i) pa.nodes[i] += delta.segment<3>(3 * i);
    for (int j = 0; j < 3; ++j) pb.nodes[j] += delta.segment<3>(9 + 3 * j);
    const CenterlinePoint<3> xa = pa.evaluate(c[0]);
    const CenterlinePoint<3> xb = pb.evaluate(c[1]);
    const Vec3 r = xa.position - xb.position;
    const double g = r.norm() - 0.1;
    const Vec3 n = r.normalized();
    Eigen::VectorXd residual(18);
    for (int i = 0; i < 3; ++i) residual.segment<3>(3 * i) = 1e5 * g * xa.shape.value[i] * n;
    for (int j = 0; j < 3; ++j) residual.segment<3>(9 + 3 * j) = -1e5 * g * xb.shape.value[j] * n;
    return test_support::Evaluated{0.5 * 1e5 * g * g, residual, result.tangent};
  };
  const test_support::DerivativeErrors errors =
      test_support::check_derivatives(frozen, Eigen::VectorXd::Constant(18, 1e-6));
  // At the base state the frozen residual is the kernel's (same c): it differs only in
  // its derivative, by the sensitivity term.
  EXPECT_LT((frozen(Eigen::VectorXd::Zero(18), false).residual - result.residual).norm(),
            1e-9 * result.residual.norm());
  EXPECT_GT(errors.tangent, 1e-3);
}

TEST(PtpPairKernelTest, ForcesBalanceAndPointFromBTowardsA) {
  const auto [a, b] = crossing<3, 2>(0.09, 0.4 * kPi, 0.1, -0.2);
  PtpPairResult<3, 2> result;
  ptp_pair_kernel(a, b, 0.05, 0.05, 1e5, Eigen::Vector2d::Zero(), PtpLocalOptions{}, true, result);
  ASSERT_TRUE(result.active);
  EXPECT_NEAR(result.gap, 0.09 - 0.1, 1e-12);
  Vec3 on_a = Vec3::Zero(), on_b = Vec3::Zero();
  for (int i = 0; i < 3; ++i) on_a -= result.residual.segment<3>(3 * i);
  for (int j = 0; j < 2; ++j) on_b -= result.residual.segment<3>(9 + 3 * j);
  EXPECT_LT((on_a - result.force_on_a).norm(), 1e-9 * result.force_on_a.norm());
  EXPECT_LT((on_a + on_b).norm(), 1e-9 * result.force_on_a.norm());
  // A lies below B: the force on A points down, with magnitude ε |g|.
  EXPECT_LT(result.force_on_a.z(), 0.0);
  EXPECT_NEAR(result.force_on_a.norm(), 1e5 * 0.01, 1e-9);
}

// Straight circular elements with equal end rotations: the MS-MS surface is the
// cylinder of the point-to-point centerline, so gap and force agree to round-off at
// any angle above the near-parallel threshold.
TEST(PtpCrossCheckTest, MatchesMsmsOnStraightCircularElements) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double kRadius = 0.05;
  const SuperellipseSection circle(kRadius, kRadius, 2.0);
  int compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const double angle_deg = 2.0 + 88.0 * (0.5 + 0.5 * u(rng));
    const double angle = angle_deg * kPi / 180.0;
    const double xi_a = 0.6 * u(rng), xi_b = 0.6 * u(rng);
    const double height = 2 * kRadius - 0.002 * (1.0 + u(rng));
    const auto [a, b] = crossing<2, 2>(height, angle, xi_a, xi_b);
    PtpPairResult<2, 2> ptp;
    ptp_pair_kernel(a, b, kRadius, kRadius, 1e5, Eigen::Vector2d::Zero(), PtpLocalOptions{}, false,
                    ptp);
    const ElementSurfaceNodes sa =
        straight_element(a.nodes[0], a.nodes[1], Vec3::UnitY(), 0.3 * u(rng), circle);
    const ElementSurfaceNodes sb =
        straight_element(b.nodes[0], b.nodes[1], Vec3::UnitZ(), 0.3 * u(rng), circle);
    MsmsLocalOptions msms_options;
    MsmsPairResult msms;
    msms_pair_kernel(sa, sb, 1e5, msms_initial_guess(sa, sb), false, msms_options, false, msms);
    ASSERT_TRUE(ptp.active) << "trial " << trial;
    ASSERT_TRUE(msms.active) << "trial " << trial << " at " << angle_deg << "°";
    EXPECT_NEAR(ptp.gap, msms.local.gap, 1e-12) << "angle " << angle_deg;
    EXPECT_LT((ptp.force_on_a - msms.force_on_a).norm(), 1e-9 * ptp.force_on_a.norm())
        << "angle " << angle_deg;
    EXPECT_NEAR(ptp.local.c[0], msms.local.c[0], 1e-8);
    EXPECT_NEAR(ptp.local.c[1], msms.local.c[2], 1e-8);
    ++compared;
  }
  EXPECT_EQ(compared, 100);
}

// The pair through the formulation (tests/support/formulation_pair.hpp), the closest
// points re-solved from the chords at each perturbed state.
TEST(PtpContactTest, PairThroughTheFormulationMatchesFiniteDifferences) {
  for (const char* element_type : {"linear", "quadratic"}) {
    for (const double angle : {15.0, 40.0, 90.0}) {
      SCOPED_TRACE(testing::Message() << element_type << " at " << angle << "°");
      test_support::CrossingPair pair;
      pair.formulation = "point_to_point";
      pair.angle_deg = angle;
      pair.element_type = element_type;
      const test_support::PairCheck check = test_support::check_formulation_pair(pair);
      EXPECT_EQ(check.reports.size(), 1u);
      test_support::expect_matches_finite_differences(check);
    }
  }
}

}  // namespace
}  // namespace bc
