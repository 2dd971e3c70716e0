// Line-to-line contact (formulations/line_to_line/, docs/formulation.md §10):
// Gauss–Legendre rules, the penalty laws (C¹, φ' = −f), projections onto straight and
// curved centerlines, the segmentation at the master's end normal planes, residual and
// tangent of a Gauss point against finite differences with the projection re-solved
// (all four linear/quadratic combinations, both penalty laws, the regularized band
// included), the same for a whole pair through the formulation (segmentation and all
// Gauss points), and the resultant of a uniformly pressed parallel overlap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "beams/gauss_legendre.hpp"
#include "formulations/line_to_line/ltl_kernel.hpp"
#include "tests/support/finite_difference.hpp"
#include "tests/support/formulation_pair.hpp"

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;

template <int N>
Centerline<N> straight(const Vec3& p, const Vec3& q) {
  Centerline<N> c;
  c.nodes[0] = p;
  c.nodes[1] = q;
  if constexpr (N == 3) c.nodes[2] = 0.5 * (p + q);
  return c;
}

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

TEST(GaussLegendreTest, IntegratesPolynomialsOfDegreeTwoNMinusOneExactly) {
  for (int n = 1; n <= 32; ++n) {
    const GaussRule rule = gauss_legendre(n);
    double weights = 0.0;
    for (int i = 0; i < n; ++i) weights += rule.weights[i];
    EXPECT_NEAR(weights, 2.0, 1e-14) << n;
    for (int degree = 0; degree <= 2 * n - 1; ++degree) {
      double integral = 0.0;
      for (int i = 0; i < n; ++i) integral += rule.weights[i] * std::pow(rule.points[i], degree);
      const double exact = degree % 2 == 1 ? 0.0 : 2.0 / (degree + 1);
      EXPECT_NEAR(integral, exact, 2e-14) << "n = " << n << ", degree " << degree;
    }
    for (int i = 1; i < n; ++i) EXPECT_LT(rule.points[i - 1], rule.points[i]);
  }
  EXPECT_THROW(gauss_legendre(0), std::invalid_argument);
  EXPECT_THROW(gauss_legendre(65), std::invalid_argument);
}

TEST(LinePenaltyLawTest, LawsAreContinuousWithTheirDerivatives) {
  for (const LinePenaltyLaw kind : {LinePenaltyLaw::linear, LinePenaltyLaw::quadratic}) {
    const LinePenalty law{kind, 3e6, 0.004};
    for (double g = -0.02; g <= 0.01; g += 1.37e-4) {
      double phi, d_phi, dd_phi;
      law.evaluate(g, phi, d_phi, dd_phi);
      const double fd = test_support::derivative(
          [&](double t) {
            double phi_t, d_phi_t, dd_phi_t;
            law.evaluate(g + t, phi_t, d_phi_t, dd_phi_t);
            return phi_t;
          },
          1e-7);
      EXPECT_NEAR(fd, d_phi, 1e-6 * 3e6 * 0.02) << g;
      EXPECT_LE(d_phi, 0.0);  // the load pushes apart
      EXPECT_EQ(law.acts(g), d_phi != 0.0 || (kind == LinePenaltyLaw::linear && g < 0.0)) << g;
    }
  }
  // The quadratic law at g = 0 carries ε g₀/2 and meets the linear branch with slope −ε.
  const LinePenalty quadratic{LinePenaltyLaw::quadratic, 2.0, 0.5};
  double phi, d_phi, dd_phi;
  quadratic.evaluate(-1e-12, phi, d_phi, dd_phi);
  EXPECT_NEAR(-d_phi, 0.5, 1e-9);
  EXPECT_NEAR(dd_phi, 2.0, 1e-12);
  quadratic.evaluate(1e-12, phi, d_phi, dd_phi);
  EXPECT_NEAR(-d_phi, 0.5, 1e-9);
  EXPECT_NEAR(dd_phi, 2.0, 1e-9);
  quadratic.evaluate(0.5, phi, d_phi, dd_phi);
  EXPECT_EQ(d_phi, 0.0);
  EXPECT_FALSE(quadratic.acts(0.5));
  EXPECT_TRUE(quadratic.acts(0.49));
}

TEST(LtlProjectionTest, ProjectsOntoStraightAndCurvedCenterlines) {
  const Centerline<2> line = straight<2>(Vec3(-1, 0, 0), Vec3(1, 0, 0));
  for (double x = -0.9; x <= 0.9; x += 0.15) {
    const CenterlineProjection<2> p = project_onto_centerline(
        Vec3(x, 0.3, -0.2), line, chord_projection_start(Vec3(x, 0.3, -0.2), line), 0.1, {});
    ASSERT_EQ(p.status, LocalStatus::converged);
    EXPECT_NEAR(p.eta, x, 1e-12);
    EXPECT_NEAR(p.distance, std::hypot(0.3, 0.2), 1e-12);
  }
  // An arc through three nodes: a point on the normal through the middle node.
  Centerline<3> arc = straight<3>(Vec3(-1, 0, 0), Vec3(1, 0, 0));
  arc.nodes[2] = Vec3(0, 0.2, 0);
  const CenterlineProjection<3> p =
      project_onto_centerline(Vec3(0, 0.5, 0), arc, 0.4, 0.1, ProjectionOptions{});
  ASSERT_EQ(p.status, LocalStatus::converged);
  EXPECT_NEAR(p.eta, 0.0, 1e-12);
  EXPECT_NEAR(p.distance, 0.3, 1e-12);
  // Beyond the extension the point belongs to another element.
  const CenterlineProjection<2> far =
      project_onto_centerline(Vec3(3.5, 0.1, 0), line, 0.0, 0.1, ProjectionOptions{});
  EXPECT_EQ(far.status, LocalStatus::outside_element);
}

TEST(LtlSegmentationTest, SlavePartsLieBetweenTheMasterEndPlanes) {
  // Parallel, master shifted by half an element: the slave half over the master.
  const Centerline<2> slave = straight<2>(Vec3(-1, 0, 0), Vec3(1, 0, 0));
  const Centerline<2> master = straight<2>(Vec3(0, 0, 0.1), Vec3(2, 0, 0.1));
  const SlaveSegmentation half = segment_slave(slave, master);
  ASSERT_EQ(half.count, 1);
  EXPECT_NEAR(half.lo[0], 0.0, 1e-14);
  EXPECT_NEAR(half.hi[0], 1.0, 1e-14);
  // Master inside the slave's span: the slave part is the master's extent.
  const Centerline<3> short_master = straight<3>(Vec3(-0.5, 0, 0.1), Vec3(0.25, 0, 0.1));
  const SlaveSegmentation inner = segment_slave(slave, short_master);
  ASSERT_EQ(inner.count, 1);
  EXPECT_NEAR(inner.lo[0], -0.5, 1e-14);
  EXPECT_NEAR(inner.hi[0], 0.25, 1e-14);
  // Crossing at 90°: every slave point projects onto the master's middle (all or nothing).
  const Centerline<2> crossing = straight<2>(Vec3(0.3, -1, 0.1), Vec3(0.3, 1, 0.1));
  const SlaveSegmentation all = segment_slave(slave, crossing);
  ASSERT_EQ(all.count, 1);
  EXPECT_EQ(all.lo[0], -1.0);
  EXPECT_EQ(all.hi[0], 1.0);
  const Centerline<2> beside = straight<2>(Vec3(0.3, 1.5, 0.1), Vec3(0.3, 3.5, 0.1));
  EXPECT_EQ(segment_slave(slave, beside).count, 0);
  // A curved slave: the parts are where x_s(ξ) passes the planes (roots of quadratics).
  Centerline<3> bow = straight<3>(Vec3(-1, 0, 0), Vec3(1, 0, 0));
  bow.nodes[2] = Vec3(0.2, 0.1, 0);
  const SlaveSegmentation curved = segment_slave(bow, master);
  ASSERT_EQ(curved.count, 1);
  // x_s(ξ) = 0.2 (1 − ξ²) + ξ along x: passes x = 0 at ξ = (1 − √1.16)/0.4.
  EXPECT_NEAR(curved.lo[0], (1.0 - std::sqrt(1.16)) / 0.4, 1e-13);
  EXPECT_EQ(curved.hi[0], 1.0);
}

// Residual and tangent of one Gauss point against finite differences, the projection
// re-solved at each perturbed state.
template <int NS, int NM>
void check_point_derivatives(unsigned seed, LinePenaltyLaw kind) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr double kRadius = 0.05;
  const LinePenalty law{kind, 2e6, 0.004};
  double worst_residual = 0.0, worst_tangent = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const double angle = 0.05 + 1.4 * (0.5 + 0.5 * u(rng));
    const Vec3 tm(std::cos(angle), std::sin(angle), 0.0);
    // Gaps between −0.01 and +0.003 (inside the quadratic law's band for g > 0).
    const double height = 2 * kRadius - 0.0035 - 0.0065 * u(rng);
    const double xi = 0.3 * u(rng);
    const Vec3 above(xi, 0.0, height);  // the master passes over the slave point ξ
    Centerline<NS> slave = straight<NS>(Vec3(-1, 0, 0), Vec3(1, 0, 0));
    Centerline<NM> master = straight<NM>(above - tm, above + tm);
    for (Vec3& x : slave.nodes) x += random_vector(rng, 0.003);
    for (Vec3& x : master.nodes) x += random_vector(rng, 0.003);
    LtlPointResult<NS, NM> base;
    const ProjectionOptions options;
    ltl_point_kernel(slave, master, xi, 0.07, kRadius, kRadius, law, 0.0, options, true, base);
    if (!base.acts) continue;
    ++checked;
    const test_support::Evaluator evaluate = [&](const Eigen::VectorXd& delta, bool with_tangent) {
      Centerline<NS> s = slave;
      Centerline<NM> m = master;
      for (int i = 0; i < NS; ++i) s.nodes[i] += delta.template segment<3>(3 * i);
      for (int j = 0; j < NM; ++j) m.nodes[j] += delta.template segment<3>(3 * (NS + j));
      LtlPointResult<NS, NM> r;
      ltl_point_kernel(s, m, xi, 0.07, kRadius, kRadius, law, base.projection.eta, options,
                       with_tangent, r);
      EXPECT_TRUE(r.acts);
      return test_support::Evaluated{r.energy, r.residual, r.tangent};
    };
    const test_support::DerivativeErrors errors = test_support::check_derivatives(
        evaluate, Eigen::VectorXd::Constant(LtlPointResult<NS, NM>::kDofs, 1e-7));
    EXPECT_LT(errors.residual, 1e-6) << "trial " << trial;
    EXPECT_LT(errors.tangent, 1e-5) << "trial " << trial << ": " << errors.worst;
    EXPECT_LT(errors.asymmetry, 1e-14);
    worst_residual = std::max(worst_residual, errors.residual);
    worst_tangent = std::max(worst_tangent, errors.tangent);
  }
  EXPECT_GE(checked, 10);
  char worst[64];
  std::snprintf(worst, sizeof worst, "%.2e %.2e", worst_residual, worst_tangent);
  ::testing::Test::RecordProperty("worst_fd_errors", worst);
}

TEST(LtlPointKernelTest, LinearLawMatchesFiniteDifferences) {
  check_point_derivatives<2, 2>(21, LinePenaltyLaw::linear);
  check_point_derivatives<2, 3>(22, LinePenaltyLaw::linear);
  check_point_derivatives<3, 2>(23, LinePenaltyLaw::linear);
  check_point_derivatives<3, 3>(24, LinePenaltyLaw::linear);
}

TEST(LtlPointKernelTest, QuadraticLawMatchesFiniteDifferences) {
  check_point_derivatives<2, 2>(31, LinePenaltyLaw::quadratic);
  check_point_derivatives<3, 3>(34, LinePenaltyLaw::quadratic);
}

// Two parallel straight beams overlapping by 1.4 m, penetrating uniformly by δ: the
// line load is ε_l δ and its resultant ε_l δ L, exactly by any Gauss rule.
TEST(LtlPointKernelTest, UniformlyPressedParallelOverlapGivesTheLineLoadTimesLength) {
  constexpr double kRadius = 0.05, kDepth = 0.002, kPenalty = 1e7;
  const Centerline<3> slave = straight<3>(Vec3(-1, 0, 0), Vec3(1, 0, 0));
  const Centerline<2> master =
      straight<2>(Vec3(-0.4, 0, 2 * kRadius - kDepth), Vec3(1.6, 0, 2 * kRadius - kDepth));
  const SlaveSegmentation parts = segment_slave(slave, master);
  ASSERT_EQ(parts.count, 1);
  const LinePenalty law{LinePenaltyLaw::linear, kPenalty, 0.0};
  for (int points = 1; points <= 6; ++points) {
    const GaussRule rule = gauss_legendre(points);
    Vec3 resultant = Vec3::Zero();
    const double length = parts.hi[0] - parts.lo[0];
    for (int k = 0; k < points; ++k) {
      const double xi = parts.lo[0] + 0.5 * length * (1.0 + rule.points[k]);
      LtlPointResult<3, 2> r;
      // Reference length measure |X,ξ| = 1 for this slave (length 2 over ξ ∈ [−1, 1]).
      ltl_point_kernel(slave, master, xi, 0.5 * length * rule.weights[k], kRadius, kRadius, law,
                       0.0, ProjectionOptions{}, false, r);
      ASSERT_TRUE(r.acts);
      EXPECT_NEAR(r.gap, -kDepth, 1e-15);
      resultant += r.force_on_slave;
    }
    EXPECT_NEAR(resultant.z(), -kPenalty * kDepth * 1.4, 1e-9 * kPenalty * kDepth) << points;
    EXPECT_NEAR(resultant.x(), 0.0, 1e-9);
  }
}

// The pair through the formulation (tests/support/formulation_pair.hpp): segmentation at
// the master's end planes in the converged configuration, segments × Gauss points, the
// slave's reference length measure, every projection re-solved from the chord at each
// perturbed state, against finite differences of ½ Σ |f| |g| over the reported points.
TEST(LtlContactTest, PairThroughTheFormulationMatchesFiniteDifferences) {
  for (const char* element_type : {"linear", "quadratic"}) {
    for (const double angle : {5.0, 15.0}) {
      SCOPED_TRACE(testing::Message() << element_type << " at " << angle << "°");
      test_support::CrossingPair pair;
      pair.formulation = "line_to_line";
      pair.angle_deg = angle;
      pair.element_type = element_type;
      const test_support::PairCheck check = test_support::check_formulation_pair(pair);
      EXPECT_GE(check.reports.size(), 3u);
      EXPECT_GT(check.smallest_gap, 1e-5) << "a point near its kink";
      test_support::expect_matches_finite_differences(check);
    }
  }
}

}  // namespace
}  // namespace bc
