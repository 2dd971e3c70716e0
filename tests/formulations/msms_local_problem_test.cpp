// MS-MS local problem (formulations/msms/msms_local_problem.hpp): derivatives of
// f against finite differences, exact gaps of crossing circular and elliptic beams
// (separated, penetrating, from scratch and by continuation), the flat-face case
// against a brute-force search of both surfaces, and the special statuses.
#include "formulations/msms/msms_local_problem.hpp"
#include "formulations/msms/msms_local_problem_internal.hpp"
#include "tests/formulations/msms_test_support.hpp"
#include "tests/support/finite_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace bc {
namespace {

using namespace internal;  // the local problem's internals under test

constexpr double kPi = std::numbers::pi;

// A along global x with the crossing point at ζ_A = zeta_a; B in a horizontal plane
// at height `height`, at angle `angle` to A, crossing point at ζ_B = zeta_b. Both
// have length 2 and section e1 horizontal, e2 vertical (b semi-axis vertical).
struct CrossingPair {
  ElementSurfaceNodes a, b;
};

CrossingPair crossing_pair(const SuperellipseSection& sa, const SuperellipseSection& sb,
                           double height, double angle, double zeta_a, double zeta_b,
                           double twist_a = 0.0, double twist_b = 0.0) {
  const Vec3 ta = Vec3::UnitX();
  const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 top(0.0, 0.0, height);
  CrossingPair pair;
  pair.a = straight_element(-(1.0 + zeta_a) * ta, (1.0 - zeta_a) * ta, Vec3::UnitZ().cross(ta),
                            twist_a, sa);
  pair.b = straight_element(top - (1.0 + zeta_b) * tb, top + (1.0 - zeta_b) * tb,
                            Vec3::UnitZ().cross(tb), twist_b, sb);
  return pair;
}

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

ElementSurfaceNodes random_nodes(std::mt19937& rng, const SuperellipseSection& section,
                                 const Vec3& centre) {
  ElementSurfaceNodes nodes;
  const Mat3 frame = rotation_from_vector(random_vector(rng, kPi));
  nodes.position[0] = centre - frame.col(2) + random_vector(rng, 0.1);
  nodes.position[1] = centre + frame.col(2) + random_vector(rng, 0.1);
  for (int i = 0; i < 2; ++i) {
    nodes.rotation_converged[i] = rotation_from_vector(random_vector(rng, 0.2)) * frame;
    nodes.alpha[i] = random_vector(rng, 0.3);
  }
  nodes.section = &section;
  return nodes;
}

double objective(const BeamSurface& a, const BeamSurface& b, const Eigen::Vector4d& c) {
  return 0.5 * (a.position(c[0], c[1]) - b.position(c[2], c[3])).squaredNorm();
}

TEST(MsmsLocalProblemTest, ResidualAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SuperellipseSection sections[] = {SuperellipseSection(0.2, 0.1, 2.0),
                                          SuperellipseSection(0.1, 0.15, 2.5),
                                          SuperellipseSection(0.12, 0.1, 6.0)};
  const Eigen::VectorXd steps = Eigen::VectorXd::Constant(4, 1e-6);
  for (int trial = 0; trial < 12; ++trial) {
    const BeamSurface a(random_nodes(rng, sections[trial % 3], Vec3::Zero()));
    const BeamSurface b(random_nodes(rng, sections[(trial + 1) % 3], random_vector(rng, 0.5)));
    const Eigen::Vector4d c(u(rng), 3.0 * u(rng) + 3.2, u(rng), 3.0 * u(rng) + 3.2);
    const MsmsLocalEvaluation ev = evaluate_msms_local(a, b, c);
    EXPECT_NEAR((ev.hessian - ev.hessian.transpose()).norm(), 0.0, 1e-14);
    // f and its gradient at c + δc; the tolerances are relative to max(max |·|, 1).
    const auto f = [&](const Eigen::VectorXd& dc) { return objective(a, b, c + dc); };
    const auto gradient = [&](const Eigen::VectorXd& dc) -> Eigen::VectorXd {
      return evaluate_msms_local(a, b, c + dc).residual;
    };
    const test_support::Comparison residual =
        test_support::compare(ev.residual, test_support::gradient(f, steps), 1.0);
    EXPECT_LT(residual.error, 1e-6) << "trial " << trial << ": " << residual.worst;
    const test_support::Comparison hessian =
        test_support::compare(ev.hessian, test_support::jacobian(gradient, steps), 1.0);
    EXPECT_LT(hessian.error, 1e-6) << "trial " << trial << ": " << hessian.worst;
  }
}

TEST(MsmsLocalProblemTest, NormalAlignmentJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SuperellipseSection sa(0.2, 0.1, 2.0);
  const SuperellipseSection sb(0.1, 0.15, 3.0);
  for (int trial = 0; trial < 10; ++trial) {
    const BeamSurface a(random_nodes(rng, sa, Vec3::Zero()));
    const BeamSurface b(random_nodes(rng, sb, random_vector(rng, 0.5)));
    const Eigen::Vector4d c(u(rng), 3.0 * u(rng) + 3.2, u(rng), 3.0 * u(rng) + 3.2);
    Eigen::Vector4d e;
    Eigen::Matrix4d jac;
    msms_normal_alignment_system(a, b, c, e, jac);
    const Eigen::MatrixXd fd = test_support::jacobian(
        [&](const Eigen::VectorXd& dc) -> Eigen::VectorXd {
          Eigen::Vector4d moved;
          Eigen::Matrix4d unused;
          msms_normal_alignment_system(a, b, c + dc, moved, unused);
          return moved;
        },
        Eigen::VectorXd::Constant(4, 1e-6));
    const test_support::Comparison comparison = test_support::compare(jac, fd, 1.0);
    EXPECT_LT(comparison.error, 1e-6) << "trial " << trial << ": " << comparison.worst;
  }
}

TEST(MsmsLocalProblemTest, CrossingCircularBeamsHaveExactGapFromScratch) {
  // Two straight circular beams: gap = centreline distance − 2R exactly, normal
  // along the common perpendicular; separated and penetrating, random angle,
  // crossing positions and twists, started from msms_initial_guess only.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double radius = 0.1;
  const SuperellipseSection circle(radius, radius, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double height =
        trial % 2 == 0 ? 0.2 + 0.1 * std::abs(u(rng)) : 0.2 - 0.03 * std::abs(u(rng));
    const double angle = 0.3 + 2.5 * std::abs(u(rng));
    const double zeta_a = 0.8 * u(rng);
    const double zeta_b = 0.8 * u(rng);
    const CrossingPair pair =
        crossing_pair(circle, circle, height, angle, zeta_a, zeta_b, kPi * u(rng), kPi * u(rng));
    const MsmsLocalSolution s =
        solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false);
    ASSERT_EQ(s.status, LocalStatus::converged) << "trial " << trial << " height " << height;
    EXPECT_NEAR(s.gap, height - 2.0 * radius, 1e-12) << "trial " << trial;
    EXPECT_NEAR(s.c[0], zeta_a, 1e-10);
    EXPECT_NEAR(s.c[2], zeta_b, 1e-10);
    EXPECT_NEAR((s.normal - Vec3(0.0, 0.0, -1.0)).norm(), 0.0, 1e-10);
    EXPECT_NEAR((s.point_a - s.point_b - s.gap * s.normal).norm(), 0.0, 1e-14);
    // Inertia and conditioning of D H D, D = diag(1/|∂g/∂c_i|), against an eigen-solve:
    // the measure is a lower bound of min|λ|/(|g|/ℓ) within a factor 2.
    const MsmsLocalEvaluation ev =
        evaluate_msms_local(BeamSurface(pair.a), BeamSurface(pair.b), s.c);
    const Eigen::Vector4d d = ev.jacobian.colwise().norm().cwiseInverse().transpose();
    const Eigen::Matrix4d hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(hs);
    EXPECT_EQ(s.negative_hessian_eigenvalues, (eig.eigenvalues().array() < 0.0).count());
    EXPECT_EQ(s.negative_hessian_eigenvalues > 0, height < 2.0 * radius) << "trial " << trial;
    const double exact_measure =
        eig.eigenvalues().cwiseAbs().minCoeff() / (std::abs(s.gap) / radius);
    EXPECT_LE(s.near_parallel_measure, exact_measure * (1 + 1e-9));
    EXPECT_GE(s.near_parallel_measure, 0.5 * exact_measure * (1 - 1e-9));
  }
}

TEST(MsmsLocalProblemTest, PaperCaseOneEllipticGapSeparatedAndPenetrating) {
  // Paper's case 1: crossing at right angle, axes 0.3 apart, a = 0.2, b = 0.1 vertical.
  const SuperellipseSection ellipse(0.2, 0.1, 2.0);
  const CrossingPair apart = crossing_pair(ellipse, ellipse, 0.3, 0.5 * kPi, 0.0, 0.0);
  const MsmsLocalSolution s1 =
      solve_msms_local_problem(apart.a, apart.b, msms_initial_guess(apart.a, apart.b), false);
  ASSERT_EQ(s1.status, LocalStatus::converged);
  EXPECT_NEAR(s1.gap, 0.1, 1e-13);
  EXPECT_NEAR((s1.point_a - Vec3(0, 0, 0.1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s1.point_b - Vec3(0, 0, 0.2)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s1.negative_hessian_eigenvalues, 0);  // a separated minimum

  // Pressed by 0.11: penetration 0.01, from scratch and by continuation.
  const CrossingPair pressed = crossing_pair(ellipse, ellipse, 0.19, 0.5 * kPi, 0.0, 0.0);
  const MsmsLocalSolution s2 = solve_msms_local_problem(
      pressed.a, pressed.b, msms_initial_guess(pressed.a, pressed.b), false);
  ASSERT_EQ(s2.status, LocalStatus::converged);
  EXPECT_NEAR(s2.gap, -0.01, 1e-13);
  EXPECT_NEAR((s2.normal - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
  const MsmsLocalSolution s3 = solve_msms_local_problem(pressed.a, pressed.b, s1.c, true);
  ASSERT_EQ(s3.status, LocalStatus::converged);
  EXPECT_NEAR(s3.gap, -0.01, 1e-13);
  EXPECT_GE(s3.negative_hessian_eigenvalues, 1);  // the penetrating root is a saddle of f
}

TEST(MsmsLocalProblemTest, StartsOnTheFarSidesReachTheSeparatedMinimum) {
  // Paper case 1 (gap 0.1) started at critical points on the wrong sides: A's bottom
  // with B's bottom (s < 0, normals parallel) and A's bottom with B's top (s = −0.5,
  // normals anti-parallel, but B's point is not inside A): neither is a contact.
  const SuperellipseSection ellipse(0.2, 0.1, 2.0);
  const CrossingPair pair = crossing_pair(ellipse, ellipse, 0.3, 0.5 * kPi, 0.0, 0.0);
  for (const Eigen::Vector4d& start : {Eigen::Vector4d(0.0, 1.5 * kPi, 0.0, 1.5 * kPi),
                                       Eigen::Vector4d(0.0, 1.5 * kPi, 0.0, 0.5 * kPi)}) {
    ASSERT_LT(evaluate_msms_local(BeamSurface(pair.a), BeamSurface(pair.b), start).residual.norm(),
              1e-15);
    const MsmsLocalSolution s = solve_msms_local_problem(pair.a, pair.b, start, false);
    ASSERT_EQ(s.status, LocalStatus::converged);
    EXPECT_NEAR(s.gap, 0.1, 1e-12);
  }
}

TEST(MsmsLocalProblemTest, ContinuationThroughTouchingFollowsTheExactGap) {
  const double radius = 0.1;
  const SuperellipseSection circle(radius, radius, 2.0);
  const double angle = 1.1;
  CrossingPair pair = crossing_pair(circle, circle, 0.26, angle, 0.2, -0.3, 0.4, -1.0);
  Eigen::Vector4d c = msms_initial_guess(pair.a, pair.b);
  bool penetrating = false;
  for (int step = 0; step <= 20; ++step) {
    const double height = 0.26 - 0.005 * step;  // 0.26 → 0.16, through 0.2
    pair = crossing_pair(circle, circle, height, angle, 0.2, -0.3, 0.4, -1.0);
    const MsmsLocalSolution s = solve_msms_local_problem(pair.a, pair.b, c, penetrating);
    if (std::abs(height - 2 * radius) < 1e-12) {
      // Exactly touching: g = 0 with anti-parallel normals is reported as a contact with s = 0.
      EXPECT_NE(s.status, LocalStatus::not_converged);
      EXPECT_NEAR(s.gap, 0.0, 1e-12);
      continue;
    }
    ASSERT_EQ(s.status, LocalStatus::converged) << "height " << height;
    EXPECT_NEAR(s.gap, height - 2 * radius, 1e-12) << "height " << height;
    c = s.c;
    penetrating = s.gap < 0.0;
  }
  EXPECT_TRUE(penetrating);
}

// Independent reference: the minimum distance between dense samplings of two
// surface patches, zoomed in around the best pair (ζ, θ ranges per surface).
double brute_force_distance(const BeamSurface& a, const BeamSurface& b, Eigen::Vector4d centre,
                            Eigen::Vector4d half_width) {
  double best = std::numeric_limits<double>::infinity();
  for (int level = 0; level < 40; ++level) {
    const int n = level == 0 ? 60 : 17;
    std::vector<Vec3> pa, pb;
    std::vector<Eigen::Vector2d> ca, cb;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double s = -1.0 + 2.0 * i / (n - 1);
        const double t = -1.0 + 2.0 * j / (n - 1);
        const Eigen::Vector2d qa(centre[0] + s * half_width[0], centre[1] + t * half_width[1]);
        const Eigen::Vector2d qb(centre[2] + s * half_width[2], centre[3] + t * half_width[3]);
        ca.push_back(qa);
        cb.push_back(qb);
        pa.push_back(a.position(qa[0], qa[1]));
        pb.push_back(b.position(qb[0], qb[1]));
      }
    }
    std::size_t best_i = 0, best_j = 0;
    best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pa.size(); ++i) {
      for (std::size_t j = 0; j < pb.size(); ++j) {
        const double d = (pa[i] - pb[j]).squaredNorm();
        if (d < best) {
          best = d;
          best_i = i;
          best_j = j;
        }
      }
    }
    centre << ca[best_i], cb[best_j];
    half_width *= level == 0 ? 0.1 : 0.5;
  }
  return std::sqrt(best);
}

TEST(MsmsLocalProblemTest, FlatFacesFindTheTrueMinimum) {
  // n = 2.5 on A and 3 on B, flat faces towards each other, sections twisted so the
  // contact is near (not at) the flat points, small gaps: the solution must be the
  // global minimum found by the brute-force search, not a distant critical point.
  const SuperellipseSection sa(0.15, 0.1, 2.5);
  const SuperellipseSection sb(0.12, 0.08, 3.0);
  struct Case {
    double height, angle, twist_a, twist_b;
  };
  const Case cases[] = {{0.21, 1.2, 0.2, -0.15}, {0.2, 0.7, -0.3, 0.1}, {0.215, 1.57, 0.25, 0.2}};
  for (const Case& k : cases) {
    const CrossingPair pair =
        crossing_pair(sa, sb, k.height, k.angle, 0.1, -0.2, k.twist_a, k.twist_b);
    const MsmsLocalSolution s =
        solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false);
    ASSERT_EQ(s.status, LocalStatus::converged);
    const BeamSurface a(pair.a), b(pair.b);
    const double reference =
        brute_force_distance(a, b, Eigen::Vector4d(0.1, 0.5 * kPi, -0.2, 1.5 * kPi),
                             Eigen::Vector4d(0.5, 1.2, 0.5, 1.2));
    EXPECT_GT(s.gap, 0.0);
    EXPECT_LT(s.gap, 0.05);
    EXPECT_NEAR(s.gap, reference, 1e-9) << "height " << k.height;
  }
}

TEST(MsmsLocalProblemTest, UntwistedFlatFacesAreSingular) {
  // Exactly flat against flat (θ = π/2 on n > 2 sections): the gap is exact but H is
  // singular (zero curvature in both rolling directions); reported as near_parallel.
  const SuperellipseSection sa(0.15, 0.1, 2.5);
  const SuperellipseSection sb(0.12, 0.08, 3.0);
  const CrossingPair pair = crossing_pair(sa, sb, 0.21, 1.2, 0.0, 0.0);
  const MsmsLocalSolution s =
      solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false);
  EXPECT_EQ(s.status, LocalStatus::near_parallel);
  EXPECT_NEAR(s.gap, 0.21 - 0.1 - 0.08, 1e-12);
  EXPECT_TRUE(s.residual_converged);
  EXPECT_FALSE(s.in_contact);  // separated
  // Pressed together by 0.005 the same flat-on-flat pair is a contact that acts.
  const CrossingPair pressed = crossing_pair(sa, sb, 0.175, 1.2, 0.0, 0.0);
  const MsmsLocalSolution p = solve_msms_local_problem(
      pressed.a, pressed.b, msms_initial_guess(pressed.a, pressed.b), false);
  EXPECT_EQ(p.status, LocalStatus::near_parallel);
  EXPECT_NEAR(p.gap, -0.005, 1e-12);
  EXPECT_TRUE(p.in_contact);
}

TEST(MsmsLocalProblemTest, HessianPseudoInverse) {
  // Regular H: the pseudo-inverse is H⁻¹. Flat on flat: two directions dropped and
  // the Moore-Penrose identities H P H = H, P H P = P hold (P symmetric).
  const SuperellipseSection ellipse(0.2, 0.1, 2.0);
  const CrossingPair regular = crossing_pair(ellipse, ellipse, 0.19, 1.1, 0.2, -0.1, 0.3, -0.2);
  const MsmsLocalSolution sr = solve_msms_local_problem(
      regular.a, regular.b, msms_initial_guess(regular.a, regular.b), false);
  ASSERT_EQ(sr.status, LocalStatus::converged);
  const MsmsLocalEvaluation er =
      evaluate_msms_local(BeamSurface(regular.a), BeamSurface(regular.b), sr.c);
  int dropped = -1;
  const Eigen::Matrix4d pr =
      msms_hessian_pseudo_inverse(er, 1e-6 * std::abs(sr.gap) / 0.2, &dropped);
  EXPECT_EQ(dropped, 0);
  EXPECT_LT((er.hessian * pr - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-9);

  const SuperellipseSection square(0.1, 0.1, 3.0);
  const CrossingPair flat = crossing_pair(square, square, 0.196, 0.5 * kPi, 0.0, 0.0);
  const MsmsLocalSolution sf =
      solve_msms_local_problem(flat.a, flat.b, msms_initial_guess(flat.a, flat.b), false);
  ASSERT_EQ(sf.status, LocalStatus::near_parallel);
  const MsmsLocalEvaluation ef =
      evaluate_msms_local(BeamSurface(flat.a), BeamSurface(flat.b), sf.c);
  const Eigen::Matrix4d pf =
      msms_hessian_pseudo_inverse(ef, 1e-6 * std::abs(sf.gap) / 0.1, &dropped);
  EXPECT_EQ(dropped, 2);
  EXPECT_TRUE(pf.allFinite());
  const double h_scale = ef.hessian.cwiseAbs().maxCoeff();
  const double p_scale = pf.cwiseAbs().maxCoeff();
  EXPECT_LT((pf - pf.transpose()).cwiseAbs().maxCoeff(), 1e-12 * p_scale);
  EXPECT_LT((ef.hessian * pf * ef.hessian - ef.hessian).cwiseAbs().maxCoeff(), 1e-9 * h_scale);
  EXPECT_LT((pf * ef.hessian * pf - pf).cwiseAbs().maxCoeff(), 1e-9 * p_scale);
}

TEST(MsmsLocalProblemTest, ParallelBeamsAreNearParallel) {
  const SuperellipseSection circle(0.1, 0.1, 2.0);
  for (double angle : {0.0, 1e-5}) {
    const CrossingPair pair = crossing_pair(circle, circle, 0.3, angle, 0.1, 0.0);
    const MsmsLocalSolution s =
        solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false);
    EXPECT_EQ(s.status, LocalStatus::near_parallel) << "angle " << angle;
  }
  // Sweep of small crossing angles through the threshold: the classification (with
  // the cheap conditioning bound first) is the one of the exact eigenvalues.
  int near_parallel_count = 0;
  for (int k = 0; k <= 24; ++k) {
    const double angle = 1e-6 * std::pow(10.0, 0.25 * k);  // 1e-6 … 1
    const CrossingPair pair = crossing_pair(circle, circle, 0.3, angle, 0.1, 0.0);
    const MsmsLocalSolution s =
        solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false);
    const MsmsLocalEvaluation ev =
        evaluate_msms_local(BeamSurface(pair.a), BeamSurface(pair.b), s.c);
    const Eigen::Vector4d d = ev.jacobian.colwise().norm().cwiseInverse().transpose();
    const Eigen::Matrix4d hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
    const double exact_measure =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(hs).eigenvalues().cwiseAbs().minCoeff() /
        (ev.g.norm() / 0.1);
    const bool expected = exact_measure <= MsmsLocalOptions{}.near_parallel_tolerance;
    EXPECT_EQ(s.status == LocalStatus::near_parallel, expected) << "angle " << angle;
    if (expected) {
      EXPECT_NEAR(s.near_parallel_measure, exact_measure, 1e-9 * exact_measure + 1e-15);
      ++near_parallel_count;
    } else {
      EXPECT_EQ(s.status, LocalStatus::converged) << "angle " << angle;
    }
  }
  EXPECT_GT(near_parallel_count, 2);
  EXPECT_LT(near_parallel_count, 22);
  // A clear crossing angle of the same pair is a proper contact.
  const CrossingPair crossing = crossing_pair(circle, circle, 0.3, 0.3, 0.1, 0.0);
  const MsmsLocalSolution s = solve_msms_local_problem(
      crossing.a, crossing.b, msms_initial_guess(crossing.a, crossing.b), false);
  EXPECT_EQ(s.status, LocalStatus::converged);
  EXPECT_NEAR(s.gap, 0.1, 1e-12);
}

TEST(MsmsLocalProblemTest, ContactBeyondTheElementEndIsOutside) {
  const SuperellipseSection circle(0.1, 0.1, 2.0);
  // Crossing point of the axes at ζ_A = 1.4 (beyond node 2 of A).
  const CrossingPair pair = crossing_pair(circle, circle, 0.25, 1.0, 1.4, 0.0);
  const MsmsLocalSolution s =
      solve_msms_local_problem(pair.a, pair.b, msms_initial_guess(pair.a, pair.b), false);
  EXPECT_EQ(s.status, LocalStatus::outside_element);
  EXPECT_GT(s.c[0], 1.0);
  // The same pair with the crossing just inside is a contact.
  const CrossingPair inside = crossing_pair(circle, circle, 0.25, 1.0, 0.999, 0.0);
  const MsmsLocalSolution s2 =
      solve_msms_local_problem(inside.a, inside.b, msms_initial_guess(inside.a, inside.b), false);
  EXPECT_EQ(s2.status, LocalStatus::converged);
  EXPECT_NEAR(s2.c[0], 0.999, 1e-10);
}

TEST(MsmsLocalProblemTest, PointRunningFarOutOfTheElementStopsEarly) {
  // Axes crossing at ζ_A = 3 (far beyond node 2 of A): the minimization leaves the
  // element and stops at the first iterate beyond 1.25 that moves outwards, instead
  // of following the point to ζ_A = 3 (about 8 iterations).
  const SuperellipseSection circle(0.1, 0.1, 2.0);
  const CrossingPair far = crossing_pair(circle, circle, 0.25, 1.0, 3.0, 0.0);
  const MsmsLocalSolution s =
      solve_msms_local_problem(far.a, far.b, msms_initial_guess(far.a, far.b), false);
  EXPECT_EQ(s.status, LocalStatus::outside_element);
  EXPECT_GT(s.c[0], 1.25);
  EXPECT_LE(s.iterations, 2);
  EXPECT_FALSE(s.in_contact);
  // A pair whose history lies far outside (ζ = 4.5, a stale minimum of the extended
  // surfaces) but whose contact is inside: the start is replaced by the chord guess.
  const CrossingPair inside = crossing_pair(circle, circle, 0.19, 1.0, 0.3, -0.2, 0.5, -0.7);
  const Eigen::Vector4d stale(4.5, 1.0, 4.5, 4.0);
  const MsmsLocalSolution t = solve_msms_local_problem(inside.a, inside.b, stale, false);
  ASSERT_EQ(t.status, LocalStatus::converged);
  EXPECT_NEAR(t.gap, -0.01, 1e-12);
  EXPECT_NEAR(t.c[0], 0.3, 1e-10);
  EXPECT_TRUE(t.in_contact);
  const MsmsLocalSolution from_guess =
      solve_msms_local_problem(inside.a, inside.b, msms_initial_guess(inside.a, inside.b), false);
  EXPECT_EQ(t.iterations,
            from_guess.iterations);  // walking back from 4.5 would take ≥ 8 steps of 0.5
}

TEST(MsmsLocalProblemTest, StartOnAnIntersectionCurveIsNotAContact) {
  // Circular beams A along x, B along y at height d = 0.19 (penetration 0.01). The
  // point (x, y, z) with y² + z² = R², x² + (z − d)² = R² lies on both surfaces.
  const double radius = 0.1;
  const double d = 0.19;
  const SuperellipseSection circle(radius, radius, 2.0);
  const CrossingPair pair = crossing_pair(circle, circle, d, 0.5 * kPi, 0.0, 0.0);
  const double z = 0.095;
  const double y = std::sqrt(radius * radius - z * z);
  const double x = std::sqrt(radius * radius - (z - d) * (z - d));
  // A: e1 = y, e2 = z, ζ_A = x. B: e1 = z × (cos, sin, 0) = −x, e2 = z, ζ_B = y.
  const Eigen::Vector4d on_curve(x, std::atan2(z, y), y, std::atan2(z - d, -x));
  const BeamSurface a(pair.a), b(pair.b);
  ASSERT_LT((a.position(on_curve[0], on_curve[1]) - b.position(on_curve[2], on_curve[3])).norm(),
            1e-15);
  for (bool was_penetrating : {false, true}) {
    const MsmsLocalSolution s = solve_msms_local_problem(pair.a, pair.b, on_curve, was_penetrating);
    EXPECT_NE(s.status, LocalStatus::not_converged);
    if (s.status == LocalStatus::converged) {
      EXPECT_NEAR(s.gap, d - 2 * radius, 1e-12);  // the true penetrating point, not the start
    } else {
      EXPECT_EQ(s.status, LocalStatus::intersection_root);
    }
  }
}

TEST(MsmsLocalProblemTest, InitialGuessOfParallelAndCrossingChords) {
  const SuperellipseSection circle(0.1, 0.1, 2.0);
  // Parallel chords overlapping on x ∈ [0, 1] (A: [−1, 1], B: [0, 2]): middle x = 0.5.
  const ElementSurfaceNodes a =
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, circle);
  const ElementSurfaceNodes b =
      straight_element(Vec3(0, 0, 0.3), Vec3(2, 0, 0.3), Vec3::UnitY(), 0.0, circle);
  const Eigen::Vector4d c = msms_initial_guess(a, b);
  EXPECT_NEAR(c[0], 0.5, 1e-14);
  EXPECT_NEAR(c[2], -0.5, 1e-14);
  // θ: A faces +z (local e2 = e3 × e1 = x × y = z → θ = π/2), B faces −z (θ = 3π/2).
  EXPECT_NEAR(c[1], 0.5 * kPi, 1e-14);
  EXPECT_NEAR(c[3], 1.5 * kPi, 1e-14);
  // Crossing chords: the exact closest points of the axes.
  const SuperellipseSection ellipse(0.2, 0.1, 2.0);
  const CrossingPair pair = crossing_pair(ellipse, ellipse, 0.3, 0.9, 0.35, -0.6);
  const Eigen::Vector4d g = msms_initial_guess(pair.a, pair.b);
  EXPECT_NEAR(g[0], 0.35, 1e-14);
  EXPECT_NEAR(g[2], -0.6, 1e-14);
}

}  // namespace
}  // namespace bc
