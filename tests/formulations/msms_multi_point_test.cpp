// Multi-point MS-MS (formulations/msms/msms_multi_point.hpp, docs/formulation.md
// (5.11)–(5.16)): the blend λ and its derivatives against finite differences, the ring
// point's exact gap for parallel straight beams, its residual and tangent against finite
// differences, and the whole formulation (single point, ring points and blend together)
// against finite differences in the blend zone and below it.
#include "formulations/msms/msms_multi_point.hpp"
#include "formulations/contact_factory.hpp"
#include "tests/formulations/msms_test_support.hpp"
#include "tests/support/finite_difference.hpp"
#include "tests/support/formulation_pair.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPenalty = 1e5;

struct Pair {
  ElementSurfaceNodes a, b;
};

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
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

// A along x from −1 to 1; B of length 2 at `angle_deg` to A about the vertical, its
// centre above A's ζ = `shift`, the axes 2b − depth apart (b vertical on both); then
// (with rng) deformed by random node offsets, Q⁰ perturbations and α increments.
Pair near_parallel_pair(const SuperellipseSection& section, double angle_deg, double depth,
                        double shift, std::mt19937* rng) {
  const double angle = angle_deg * kPi / 180.0;
  const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 centre(shift, 0.0, 2.0 * section.b() - depth);
  Pair pair;
  pair.a = straight_element(-Vec3::UnitX(), Vec3::UnitX(), Vec3::UnitY(), 0.0, section);
  pair.b = straight_element(centre - tb, centre + tb, Vec3::UnitZ().cross(tb), 0.0, section);
  if (rng != nullptr) {
    for (ElementSurfaceNodes* e : {&pair.a, &pair.b}) {
      for (int i = 0; i < 2; ++i) {
        e->position[i] += random_vector(*rng, 0.002);
        e->rotation_converged[i] =
            rotation_from_vector(random_vector(*rng, 0.03)) * e->rotation_converged[i];
        e->alpha[i] = random_vector(*rng, 0.03);
      }
    }
  }
  return pair;
}

// Four ring points, blended between 2° and 5° (the defaults, set here so that the tests
// below keep their angles in that range).
MsmsMultiPointOptions four_points() {
  MsmsMultiPointOptions options;
  options.points = 4;
  options.full_angle_deg = 2.0;
  options.off_angle_deg = 5.0;
  return options;
}

TEST(MsmsMultiPointBlendTest, WeightIsOneBelowTheFullAngleZeroAboveTheOffAngle) {
  const SuperellipseSection circle(0.05, 0.05, 2.0);
  const MsmsMultiPointOptions options = four_points();
  EXPECT_EQ(
      msms_multi_point_blend(near_parallel_pair(circle, 0.0, 0.01, 0.0, nullptr).a,
                             near_parallel_pair(circle, 0.0, 0.01, 0.0, nullptr).b, options, true)
          .weight,
      1.0);
  for (double angle : {0.5, 1.9, 178.5}) {
    const Pair pair = near_parallel_pair(circle, angle, 0.01, 0.0, nullptr);
    EXPECT_EQ(msms_multi_point_blend(pair.a, pair.b, options, true).weight, 1.0) << angle;
  }
  for (double angle : {5.1, 30.0, 90.0, 174.0}) {
    const Pair pair = near_parallel_pair(circle, angle, 0.01, 0.0, nullptr);
    EXPECT_EQ(msms_multi_point_blend(pair.a, pair.b, options, true).weight, 0.0) << angle;
  }
  // Between the two, strictly decreasing in the angle; 1/2 at sin² halfway.
  double last = 1.0;
  for (double angle = 2.1; angle < 5.0; angle += 0.2) {
    const Pair pair = near_parallel_pair(circle, angle, 0.01, 0.0, nullptr);
    const double weight = msms_multi_point_blend(pair.a, pair.b, options, false).weight;
    EXPECT_GT(weight, 0.0);
    EXPECT_LT(weight, last) << angle;
    last = weight;
  }
  const double x_half =
      0.5 * (std::pow(std::sin(2.0 * kPi / 180.0), 2) + std::pow(std::sin(5.0 * kPi / 180.0), 2));
  const Pair half =
      near_parallel_pair(circle, std::asin(std::sqrt(x_half)) * 180.0 / kPi, 0.01, 0.0, nullptr);
  EXPECT_NEAR(msms_multi_point_blend(half.a, half.b, options, false).weight, 0.5, 1e-12);
  // Off: no ring points, whatever the angle.
  const Pair parallel = near_parallel_pair(circle, 0.0, 0.01, 0.0, nullptr);
  EXPECT_EQ(msms_multi_point_blend(parallel.a, parallel.b, MsmsMultiPointOptions{}, true).weight,
            0.0);
}

TEST(MsmsMultiPointBlendTest, GradientAndHessianMatchFiniteDifferences) {
  const SuperellipseSection circle(0.05, 0.05, 2.0);
  const MsmsMultiPointOptions options = four_points();
  std::mt19937 rng(5);
  for (double angle : {2.3, 3.0, 3.7, 4.6}) {
    const Pair pair = near_parallel_pair(circle, angle, 0.01, 0.1, &rng);
    const MsmsBlend blend = msms_multi_point_blend(pair.a, pair.b, options, true);
    ASSERT_TRUE(blend.blending()) << angle;
    const Eigen::VectorXd steps = Eigen::VectorXd::Constant(kMsmsPairDofs, 1e-6);
    const Eigen::VectorXd fd_gradient = test_support::gradient(
        [&](const Eigen::VectorXd& d) {
          const Pair p = perturbed(pair, d);
          return msms_multi_point_blend(p.a, p.b, options, false).weight;
        },
        steps);
    const Eigen::MatrixXd fd_hessian = test_support::jacobian(
        [&](const Eigen::VectorXd& d) {
          const Pair p = perturbed(pair, d);
          return Eigen::VectorXd(msms_multi_point_blend(p.a, p.b, options, false).gradient);
        },
        steps);
    const test_support::Comparison g = test_support::compare(blend.gradient, fd_gradient);
    const test_support::Comparison h = test_support::compare(blend.hessian, fd_hessian);
    EXPECT_GT(g.scale, 0.0);
    EXPECT_LT(g.error, 1e-6) << angle << ": " << g.worst;
    EXPECT_LT(h.error, 1e-6) << angle << ": " << h.worst;
    EXPECT_LT((blend.hessian - blend.hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12 * h.scale);
  }
}

TEST(MsmsRingPointTest, ParallelBeamsHaveTheExactGapAtEveryRing) {
  // Parallel straight prisms, B above A: every ring of A meets B at its top, gap −depth,
  // for circles, ellipses and near-rectangles; B shifted so that one ring lies beyond it.
  for (const SuperellipseSection& section :
       {SuperellipseSection(0.05, 0.05, 2.0), SuperellipseSection(0.08, 0.04, 2.0),
        SuperellipseSection(0.06, 0.05, 8.0)}) {
    const double depth = 0.004;
    const Pair pair = near_parallel_pair(section, 0.0, depth, 0.6, nullptr);
    for (int k = 0; k < 4; ++k) {
      const double zeta = msms_ring_zeta(k, 4);
      const MsmsLocalSolution s = solve_msms_ring_point(
          pair.a, pair.b, zeta, msms_ring_initial_guess(pair.a, pair.b, zeta), MsmsLocalOptions{});
      const double zeta_b = zeta - 0.6;
      if (zeta_b < -1.0) {
        EXPECT_EQ(s.status, LocalStatus::outside_element) << k;
        EXPECT_FALSE(s.in_contact);
        continue;
      }
      EXPECT_TRUE(s.status == LocalStatus::converged || s.status == LocalStatus::near_parallel)
          << "ring " << k << " n " << section.n() << " status " << to_string(s.status);
      EXPECT_TRUE(s.in_contact) << k;
      EXPECT_NEAR(s.gap, -depth, 1e-12) << k;
      EXPECT_NEAR(s.c[2], zeta_b, 1e-9) << k;
      EXPECT_NEAR(s.point_a.x(), zeta, 1e-9) << k;
    }
  }
}

TEST(MsmsRingPointTest, SeparatedRingIsReportedButInactive) {
  const SuperellipseSection circle(0.05, 0.05, 2.0);
  const Pair pair = near_parallel_pair(circle, 1.0, -0.01, 0.0, nullptr);
  const MsmsLocalSolution s = solve_msms_ring_point(
      pair.a, pair.b, 0.25, msms_ring_initial_guess(pair.a, pair.b, 0.25), MsmsLocalOptions{});
  EXPECT_EQ(s.status, LocalStatus::converged);
  EXPECT_FALSE(s.in_contact);
  // Axes 0.11 apart at the crossing of the vertical projections; at ζ_A = 0.25 B's axis is
  // 0.25 tan(1°) aside, so the gap is √(0.11² + (0.25 tan 1°)²) − 0.1 (B's ζ_B ⟂ A's ring).
  const double aside = 0.25 * std::sin(kPi / 180.0);
  EXPECT_NEAR(s.gap, std::hypot(0.11, aside) - 0.1, 1e-6);
}

// The ring kernel at the pair perturbed by δ, re-solved from `start` every time.
test_support::Evaluator ring_evaluator(const Pair& pair, double zeta,
                                       const Eigen::Vector4d& start) {
  return [&pair, zeta, start](const Eigen::VectorXd& delta, bool with_tangent) {
    const Pair p = perturbed(pair, delta);
    MsmsPairResult r;
    msms_ring_pair_kernel(p.a, p.b, kPenalty, zeta, start, MsmsLocalOptions{}, with_tangent, r);
    EXPECT_TRUE(r.active) << to_string(r.local.status);
    return test_support::Evaluated{r.energy, r.residual, r.tangent};
  };
}

// The assertions of a point kernel's finite-difference check at one configuration.
void expect_kernel_matches_finite_differences(const test_support::Evaluator& evaluate,
                                              const std::string& where) {
  const test_support::DerivativeErrors errors =
      test_support::check_derivatives(evaluate, Eigen::VectorXd::Constant(kMsmsPairDofs, 1e-7));
  EXPECT_LT(errors.residual, 1e-6) << where << ": " << errors.worst_residual;
  EXPECT_LT(errors.tangent, 1e-6) << where << ": " << errors.worst;
  EXPECT_LT(errors.asymmetry, 1e-10) << where;
}

// The tangent error of `exact` with the coupling between A's first and B's first node
// displacements removed (what a point's sensitivity contributes): the finite-difference
// check must see it.
double tangent_error_without_the_coupling(const test_support::Evaluator& exact) {
  const test_support::Evaluator crippled = [&](const Eigen::VectorXd& delta, bool with_tangent) {
    test_support::Evaluated e = exact(delta, with_tangent);
    if (with_tangent) {
      e.tangent.block<3, 3>(0, 12).setZero();
      e.tangent.block<3, 3>(12, 0).setZero();
    }
    return e;
  };
  return test_support::check_derivatives(crippled, Eigen::VectorXd::Constant(kMsmsPairDofs, 1e-7))
      .tangent;
}

TEST(MsmsRingPointTest, ResidualAndTangentMatchFiniteDifferences) {
  std::mt19937 rng(17);
  int checked = 0;
  for (const SuperellipseSection& section :
       {SuperellipseSection(0.05, 0.05, 2.0), SuperellipseSection(0.07, 0.04, 2.0),
        SuperellipseSection(0.05, 0.06, 3.0)}) {
    for (double angle : {0.0, 0.7, 3.0}) {
      const Pair pair = near_parallel_pair(section, angle, 0.006, 0.1, &rng);
      for (double zeta : {-0.25, 0.25}) {
        MsmsPairResult base;
        msms_ring_pair_kernel(pair.a, pair.b, kPenalty, zeta,
                              msms_ring_initial_guess(pair.a, pair.b, zeta), MsmsLocalOptions{},
                              true, base);
        ASSERT_TRUE(base.active) << angle << " " << zeta << " " << to_string(base.local.status);
        ASSERT_EQ(base.local.status, LocalStatus::converged);
        expect_kernel_matches_finite_differences(
            ring_evaluator(pair, zeta, base.local.c),
            std::to_string(angle) + "° ζ " + std::to_string(zeta));
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 18);
}

TEST(MsmsRingPointTest, TangentWithoutTheRingSensitivityIsWrong) {
  // The check above can fail: dropping the H_yy⁻¹ term of (5.14) is caught.
  std::mt19937 rng(3);
  const SuperellipseSection section(0.05, 0.05, 2.0);
  const Pair pair = near_parallel_pair(section, 0.7, 0.006, 0.1, &rng);
  MsmsPairResult base;
  msms_ring_pair_kernel(pair.a, pair.b, kPenalty, 0.25,
                        msms_ring_initial_guess(pair.a, pair.b, 0.25), MsmsLocalOptions{}, true,
                        base);
  ASSERT_TRUE(base.active);
  EXPECT_GT(tangent_error_without_the_coupling(ring_evaluator(pair, 0.25, base.local.c)), 1e-3);
}

// The whole formulation through the contact layer (single point, ring points, blend):
// two one-element beams crossing at small angles, within the default blend (2° to 5°),
// and at 10° within a blend to 15° (the crossing is short there, and one ring point
// reaches it).
TEST(MsmsMultiPointFormulationTest, PairEvaluationMatchesFiniteDifferencesAcrossTheBlend) {
  for (double angle : {1.0, 3.5, 4.5, 10.0}) {
    const test_support::CrossingPair pair{
        .formulation = "msms",
        .angle_deg = angle,
        .overlap = 0.004,
        .table = angle < 5.0 ? "multi_point = 4" : "multi_point = 4\nmulti_point_off_angle = 15.0"};
    const test_support::PairCheck check = test_support::check_formulation_pair(pair);
    ASSERT_FALSE(check.reports.empty()) << angle;
    int rings = 0;
    for (const ContactReport& report : check.reports) rings += report.point > 0 ? 1 : 0;
    EXPECT_GE(rings, angle < 5.0 ? 2 : 1) << angle;
    EXPECT_EQ(check.reports.size() - rings, angle < 2.0 ? 0u : 1u) << angle;
    test_support::expect_matches_finite_differences(check);
  }
}

TEST(MsmsMultiPointFormulationTest, UniformParallelPenetrationCarriesOnePointsForce) {
  // Parallel beams (angle 0) penetrating uniformly by δ: the ring weights sum to one, so
  // the K ring points together carry ε δ, the force of one regular point.
  test_support::CrossingPair pair;
  pair.formulation = "msms";
  pair.angle_deg = 0.0;
  pair.overlap = 0.004;
  pair.table = "multi_point = 8";
  const Scene scene = test_support::crossing_pair_scene(pair);
  test_support::FormulationPairEvaluator evaluate(scene, initial_state(scene.model));
  evaluate(Eigen::VectorXd::Zero(evaluate.dof_count()), false);
  Vec3 total = Vec3::Zero();
  for (const ContactReport& report : evaluate.reports()) {
    EXPECT_GT(report.point, 0);
    EXPECT_NEAR(report.gap, -0.004, 1e-12);
    total += report.force_on_a;
  }
  // B is shifted along A (crossing_pair_scene: B's own ξ = −0.1 above A's 0.1), so one
  // ring of eight projects beyond B's end and belongs to no pair here.
  EXPECT_EQ(evaluate.reports().size(), 7u);
  EXPECT_NEAR(total.z(), -kPenalty * 0.004 * 7.0 / 8.0, 1e-9 * kPenalty * 0.004);
  EXPECT_NEAR(total.head<2>().norm(), 0.0, 1e-9);
}

// ---- Face points (5.17) ----

TEST(MsmsFacePointTest, WeightsShareThePerimeterAndOneFaceOfASquareCarriesOne) {
  for (const SuperellipseSection& section :
       {SuperellipseSection(0.05, 0.05, 2.0), SuperellipseSection(0.08, 0.04, 2.0),
        SuperellipseSection(0.05, 0.05, 20.0)}) {
    const std::vector<double> weights = msms_face_point_weights(section, 32);
    double total = 0.0;
    for (double w : weights) total += w;
    EXPECT_NEAR(total, 4.0, 1e-12) << section.n();
  }
  // Circle: every point carries 4/M.
  for (double w : msms_face_point_weights(SuperellipseSection(0.05, 0.05, 2.0), 32)) {
    EXPECT_NEAR(w, 4.0 / 32.0, 1e-12);
  }
  // Near-square n = 20: the top face (θ between π/4 and 3π/4) carries 1; the ellipse 2:1
  // puts more than a quarter of the perimeter on its long sides (θ near ±π/2).
  const std::vector<double> square =
      msms_face_point_weights(SuperellipseSection(0.05, 0.05, 20.0), 32);
  const std::vector<double> ellipse =
      msms_face_point_weights(SuperellipseSection(0.08, 0.04, 2.0), 32);
  double top_square = 0.0, top_ellipse = 0.0;
  for (int j = 0; j < 32; ++j) {
    const double theta = msms_face_point_theta(j, 32);
    if (theta > kPi / 4.0 && theta < 3.0 * kPi / 4.0) {
      top_square += square[j];
      top_ellipse += ellipse[j];
    }
  }
  EXPECT_NEAR(top_square, 1.0, 1e-12);
  EXPECT_GT(top_ellipse, 1.2);
}

TEST(MsmsFacePointTest, ParallelPrismsHaveTheExactGapAtEveryFacePoint) {
  // Parallel straight prisms, B above A. Circles: the gap of A's point p is its distance
  // to B's axis minus R, exactly. Near-square n = 20: points on A's top face within half
  // the face of its middle lie −depth below B's bottom face (to (x/a)ⁿ b/n ≈ 2e-9 m).
  const double depth = 0.004;
  {
    const SuperellipseSection circle(0.05, 0.05, 2.0);
    const Pair pair = near_parallel_pair(circle, 0.0, depth, 0.0, nullptr);
    const Vec3 axis_b(0.0, 0.0, 2.0 * circle.b() - depth);
    int acting = 0;
    for (int j = 0; j < 32; ++j) {
      MsmsPairResult r;
      msms_face_point_kernel(pair.a, pair.b, kPenalty, 0.25, msms_face_point_theta(j, 32),
                             Eigen::Vector4d::Zero(), false, MsmsLocalOptions{}, false, r);
      const Vec3 p = r.local.point_a;
      const double exact = std::hypot(p.y() - axis_b.y(), p.z() - axis_b.z()) - circle.a();
      if (exact < -1e-9) {
        ASSERT_TRUE(r.active) << j << " " << to_string(r.local.status);
        EXPECT_NEAR(r.local.gap, exact, 1e-12) << j;
        EXPECT_NEAR(r.energy, 0.5 * kPenalty * exact * exact, 1e-9 * kPenalty * exact * exact);
        ++acting;
      } else if (exact > 1e-9) {
        EXPECT_FALSE(r.active) << j;
      }
    }
    // A's point at φ from its top lies inside B when cos φ > (2R − depth)/(2R) = 0.96,
    // φ < 16.3°: the two points at φ = ±5.6° of the 32 (spacing 11.25°).
    EXPECT_EQ(acting, 2);
  }
  {
    const SuperellipseSection square(0.05, 0.05, 20.0);
    const Pair pair = near_parallel_pair(square, 0.0, depth, 0.0, nullptr);
    int acting = 0;
    for (int j = 0; j < 32; ++j) {
      const double theta = msms_face_point_theta(j, 32);
      MsmsPairResult r;
      msms_face_point_kernel(pair.a, pair.b, kPenalty, -0.25, theta, Eigen::Vector4d::Zero(), false,
                             MsmsLocalOptions{}, false, r);
      if (std::abs(r.local.point_a.y()) <= 0.5 * square.a() && r.local.point_a.z() > 0.0) {
        ASSERT_TRUE(r.active) << j << " " << to_string(r.local.status);
        EXPECT_NEAR(r.local.gap, -depth, 1e-8) << j;
        EXPECT_NEAR(r.local.point_b.y(), r.local.point_a.y(), 1e-8) << j;
        ++acting;
      }
      if (r.local.point_a.z() < 0.0) {
        EXPECT_FALSE(r.active) << j;
      }
    }
    EXPECT_EQ(acting, 4);  // tan θ ≤ 1/2 on the top face: θ − π/2 = ±5.6°, ±16.9°
  }
}

// The face-point kernel at the pair perturbed by δ, re-solved from `start` every time.
test_support::Evaluator face_point_evaluator(const Pair& pair, double zeta, double theta,
                                             const Eigen::Vector4d& start) {
  return [&pair, zeta, theta, start](const Eigen::VectorXd& delta, bool with_tangent) {
    const Pair p = perturbed(pair, delta);
    MsmsPairResult r;
    msms_face_point_kernel(p.a, p.b, kPenalty, zeta, theta, start, true, MsmsLocalOptions{},
                           with_tangent, r);
    EXPECT_TRUE(r.active) << to_string(r.local.status);
    return test_support::Evaluated{r.energy, r.residual, r.tangent};
  };
}

TEST(MsmsFacePointTest, ResidualAndTangentMatchFiniteDifferences) {
  std::mt19937 rng(29);
  int checked = 0;
  for (const SuperellipseSection& section :
       {SuperellipseSection(0.05, 0.05, 2.0), SuperellipseSection(0.07, 0.04, 2.0),
        SuperellipseSection(0.05, 0.06, 3.0), SuperellipseSection(0.05, 0.05, 20.0)}) {
    for (double angle : {0.0, 0.7, 3.0}) {
      const Pair pair = near_parallel_pair(section, angle, 0.006, 0.1, &rng);
      for (double zeta : {-0.25, 0.25}) {
        // The point of A's top facing B, and one a little aside of it.
        for (double theta : {0.5 * kPi, 0.5 * kPi + 0.15}) {
          MsmsPairResult base;
          msms_face_point_kernel(pair.a, pair.b, kPenalty, zeta, theta, Eigen::Vector4d::Zero(),
                                 false, MsmsLocalOptions{}, true, base);
          ASSERT_TRUE(base.active)
              << section.n() << " " << angle << " " << zeta << " " << to_string(base.local.status);
          ASSERT_EQ(base.local.status, LocalStatus::converged);
          expect_kernel_matches_finite_differences(
              face_point_evaluator(pair, zeta, theta, base.local.c),
              "n " + std::to_string(section.n()) + " " + std::to_string(angle) + "° ζ " +
                  std::to_string(zeta) + " θ " + std::to_string(theta));
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 48);
}

TEST(MsmsFacePointTest, TangentWithoutTheProjectionSensitivityIsWrong) {
  // The check above can fail: a tangent without the coupling through the point is caught.
  std::mt19937 rng(5);
  const SuperellipseSection section(0.05, 0.05, 20.0);
  const Pair pair = near_parallel_pair(section, 0.7, 0.006, 0.1, &rng);
  MsmsPairResult base;
  msms_face_point_kernel(pair.a, pair.b, kPenalty, 0.25, 0.5 * kPi, Eigen::Vector4d::Zero(), false,
                         MsmsLocalOptions{}, true, base);
  ASSERT_TRUE(base.active);
  EXPECT_GT(
      tangent_error_without_the_coupling(face_point_evaluator(pair, 0.25, 0.5 * kPi, base.local.c)),
      1e-3);
}

// Face points through the contact layer: near-square sections (n = 20) at 1° (face points
// only) and at 15° within a face-point blend from 5° to 30° (face points and the single
// point). The beams are 2 long and 0.1 wide, so 20 rings (spacing 0.1) are needed.
TEST(MsmsFacePointTest, PairEvaluationMatchesFiniteDifferencesWithFacePoints) {
  for (double angle : {1.0, 15.0}) {
    const test_support::CrossingPair pair{
        .formulation = "msms",
        .angle_deg = angle,
        .n = 20.0,
        .overlap = 0.004,
        .table =
            "multi_point = 20\nface_points = 16\nface_points_full_angle = 5.0\n"
            "face_points_off_angle = 30.0"};
    const test_support::PairCheck check = test_support::check_formulation_pair(pair);
    int face = 0;
    for (const ContactReport& report : check.reports) face += report.point > 0 ? 1 : 0;
    EXPECT_GE(face, 4) << angle;
    EXPECT_EQ(check.reports.size() - face, angle < 5.0 ? 0u : 1u) << angle;
    test_support::expect_matches_finite_differences(check);
  }
}

TEST(MsmsFacePointTest, RejectsRingsFartherApartThanTheNarrowestFlatSection) {
  // Four rings on an element of length 2 are 0.5 apart, and the section is 0.1 wide: a
  // crossing could fall between two rings. The message names the key and what is needed.
  const test_support::CrossingPair pair{.formulation = "msms",
                                        .angle_deg = 1.0,
                                        .n = 20.0,
                                        .overlap = 0.004,
                                        .table = "multi_point = 4\nface_points = 16"};
  // The scene reader builds the formulation's settings, so the scene itself is rejected.
  std::string message = "no exception";
  try {
    test_support::crossing_pair_scene(pair);
  } catch (const std::exception& error) {
    message = error.what();
  }
  EXPECT_NE(message.find("contact.msms.multi_point"), std::string::npos) << message;
  EXPECT_NE(message.find("Raise multi_point to at least 20"), std::string::npos) << message;
  // Round sections have no such limit: their rings act on the deepest point.
  const test_support::CrossingPair round{.formulation = "msms",
                                         .angle_deg = 1.0,
                                         .overlap = 0.004,
                                         .table = "multi_point = 4\nface_points = 16"};
  const Scene round_scene = test_support::crossing_pair_scene(round);
  EXPECT_NO_THROW(make_contact_formulation(round_scene.model, round_scene.contact));
}

TEST(MsmsFacePointTest, RoundSectionsKeepTheirDeepestRingPoint) {
  // Below face_points_min_exponent (default 8) the rings act on their deepest point: a
  // circle at 1° reports one point per ring, never more than K.
  const test_support::CrossingPair pair{.formulation = "msms",
                                        .angle_deg = 1.0,
                                        .overlap = 0.004,
                                        .table = "multi_point = 4\nface_points = 16"};
  const Scene scene = test_support::crossing_pair_scene(pair);
  test_support::FormulationPairEvaluator evaluate(scene, initial_state(scene.model));
  evaluate(Eigen::VectorXd::Zero(evaluate.dof_count()), false);
  ASSERT_FALSE(evaluate.reports().empty());
  for (const ContactReport& report : evaluate.reports()) {
    EXPECT_GE(report.point, 1);
    EXPECT_LE(report.point, 4);
  }
}

}  // namespace
}  // namespace bc
