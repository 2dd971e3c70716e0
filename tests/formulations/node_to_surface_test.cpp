// Node-to-surface contact (formulations/node_to_surface/, docs/formulation.md §11):
// projections of points onto straight superelliptic elements against closed forms
// (circle: radial distance; a point above a flat face of an n = 10 section) and onto
// twisted, deformed elements against points built on their normals and against dense
// sampling; a new point deep inside a near-rectangle lands on the near face; residual
// and tangent of the pair kernel against finite differences with the projections
// re-solved at every perturbed state (and the tangent without the projection
// sensitivity failing them), and of a pair through the formulation; crossing
// cantilevers against the rigid limit of (7.4); parallel beams pressed together; a
// contact sliding across element ends; registry names, settings and their errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_factory.hpp"
#include "formulations/node_to_surface/nts_contact.hpp"
#include "formulations/node_to_surface/nts_pair_kernel.hpp"
#include "formulations/node_to_surface/nts_projection.hpp"
#include "formulations/registry.hpp"
#include "tests/formulations/msms_test_support.hpp"
#include "tests/support/finite_difference.hpp"
#include "tests/support/formulation_pair.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

// The nearest sample of Γ to p over ζ ∈ [−1.1, 1.1], θ ∈ [0, 2π): a 200 × 200 grid,
// then 5 zooms of ±2 cells around the best sample (each 200 × 200). Samples lie on the
// surface, so the result is never below the true distance; after the zooms the cells
// are ~1e-13 wide in ζ (times |Γ,ζ| ~ 1 m) and in θ (times |Γ,θ| < 0.1 m).
double sampled_distance(const BeamSurface& surface, const Vec3& p) {
  constexpr int kSamples = 200;
  double zeta_low = -1.1, zeta_high = 1.1, theta_low = 0.0, theta_high = 2.0 * kPi;
  double best = 1e300, best_zeta = 0.0, best_theta = 0.0;
  for (int pass = 0; pass < 6; ++pass) {
    const double dz = (zeta_high - zeta_low) / kSamples;
    const double dt = (theta_high - theta_low) / kSamples;
    for (int i = 0; i <= kSamples; ++i) {
      for (int j = 0; j <= kSamples; ++j) {
        const double zeta = zeta_low + i * dz, theta = theta_low + j * dt;
        const double d = (surface.position(zeta, theta) - p).norm();
        if (d < best) {
          best = d;
          best_zeta = zeta;
          best_theta = theta;
        }
      }
    }
    zeta_low = best_zeta - 2 * dz;
    zeta_high = best_zeta + 2 * dz;
    theta_low = best_theta - 2 * dt;
    theta_high = best_theta + 2 * dt;
  }
  return best;
}

// ---------------------------------------------------------------------------
// 1. Projections.

TEST(NtsProjectionTest, CircularSectionGivesTheRadialDistance) {
  constexpr double kRadius = 0.05;
  const SuperellipseSection circle(kRadius, kRadius, 2.0);
  // Along x, e1 = y, e2 = z: c(θ) = R (cos θ ŷ + sin θ ẑ).
  const BeamSurface master(
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, circle));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_gap = 0.0, worst_zeta = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const double x = 0.9 * u(rng);
    const double phi = kPi * (1.0 + u(rng));
    // From deep inside (0.2 R from the axis) to 3 R away.
    const double rho = kRadius * (0.2 + 1.4 * (1.0 + u(rng)));
    const Vec3 p(x, rho * std::cos(phi), rho * std::sin(phi));
    const Vec3 radial(0.0, std::cos(phi), std::sin(phi));
    const NtsProjection s = project_onto_surface(master, p, nts_initial_guess(master, p, radial));
    ASSERT_EQ(s.status, LocalStatus::converged) << "trial " << trial;
    EXPECT_NEAR(s.c[0], x, 1e-10);
    EXPECT_NEAR(s.gap, rho - kRadius, 1e-12) << "trial " << trial;
    EXPECT_LT((s.normal - radial).norm(), 1e-10);
    worst_gap = std::max(worst_gap, std::abs(s.gap - (rho - kRadius)));
    worst_zeta = std::max(worst_zeta, std::abs(s.c[0] - x));
    // From the antipode (a maximum of the distance along θ) with ζ off by 0.6: the
    // safeguards leave the stationary point and find the same projection.
    const NtsProjection far = project_onto_surface(
        master, p, Eigen::Vector2d(std::clamp(x + 0.6, -1.0, 1.0), wrap_angle(phi + kPi)));
    ASSERT_EQ(far.status, LocalStatus::converged) << "trial " << trial;
    EXPECT_NEAR(far.gap, rho - kRadius, 1e-12) << "trial " << trial;
  }
  char text[64];
  std::snprintf(text, sizeof text, "gap %.1e m, zeta %.1e", worst_gap, worst_zeta);
  RecordProperty("worst_errors", text);
}

TEST(NtsProjectionTest, PointAboveAFlatFaceOfASquarishSection) {
  // n = 10, a = 0.04 along global y, b = 0.02 along global z: the top face z ≈ b is flat
  // up to |y| ≈ 0.3 a: z_s(y) = b (1 − |y/a|¹⁰)^(1/10) with slope s, |s| ≤ 1e-5 there.
  constexpr double a = 0.04, b = 0.02, n = 10.0;
  const SuperellipseSection section(a, b, n);
  const BeamSurface master(
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, section));
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const double x = 0.9 * u(rng);
    const double y = 0.3 * a * u(rng);
    // Above the face (up to 2.5 b away) and inside below it (down to 0.4 b deep).
    const double h =
        trial % 2 == 0 ? 1e-4 + 0.025 * (1.0 + u(rng)) : -1e-4 - 0.2 * b * (1.0 + u(rng));
    const Vec3 p(x, y, b + h);
    const double w = std::pow(std::abs(y / a), n);
    const double surface_z = b * std::pow(1.0 - w, 1.0 / n);
    const double slope =
        (b / a) * std::pow(std::abs(y / a), n - 1.0) * std::pow(1.0 - w, 1.0 / n - 1.0);
    // Distance along the tilted normal to second order in the slope.
    const double expected = (b + h - surface_z) / std::sqrt(1.0 + slope * slope);
    const NtsProjection s =
        project_onto_surface(master, p, nts_initial_guess(master, p, Vec3::UnitZ()));
    ASSERT_EQ(s.status, LocalStatus::converged) << "trial " << trial;
    EXPECT_NEAR(s.gap, expected, 1e-12) << "trial " << trial << " h " << h;
    EXPECT_NEAR(s.c[0], x, 1e-10);
    EXPECT_GT(s.normal.z(), 1.0 - 1e-9);
    worst = std::max(worst, std::abs(s.gap - expected));
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.1e m", worst);
  RecordProperty("worst_gap_error", text);
}

// A twisted, deformed element: end rotations twisted by 0.4 rad against each other,
// random Q⁰ and α perturbations, displaced nodes.
ElementSurfaceNodes deformed_element(std::mt19937& rng, const SuperellipseSection& section) {
  ElementSurfaceNodes e =
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.3, section);
  e.rotation_converged[1] = rotation_about_axis(Vec3::UnitX(), 0.4) * e.rotation_converged[1];
  for (int i = 0; i < 2; ++i) {
    e.position[i] += random_vector(rng, 0.02);
    e.rotation_converged[i] =
        rotation_from_vector(random_vector(rng, 0.05)) * e.rotation_converged[i];
    e.alpha[i] = random_vector(rng, 0.05);
  }
  return e;
}

// Points built on the normal of a surface point, p = Γ(c₀) + d ν(c₀), project back onto
// c₀ with gap d (outside and inside, |d| below the radius of curvature); the distance
// is also the minimum of a dense sampling of the whole element surface.
TEST(NtsProjectionTest, TwistedDeformedElementsAgainstNormalsAndDenseSampling) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<SuperellipseSection> sections{
      {0.06, 0.03, 2.0}, {0.05, 0.04, 2.5}, {0.05, 0.03, 6.0}};
  double worst_gap = 0.0, worst_sampling = 0.0;
  int sampled = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const SuperellipseSection& section = sections[trial % sections.size()];
    const BeamSurface master(deformed_element(rng, section));
    const Eigen::Vector2d c0(0.85 * u(rng), kPi * (1.0 + u(rng)));
    const SurfacePoint q = master.evaluate(c0[0], c0[1]);
    const Vec3 normal = BeamSurface::outward_normal(q);
    // Outside up to 0.5 b; inside down to 0.3 b (within the section's curvature radius).
    const double d = trial % 3 == 2 ? -0.3 * section.b() * (0.5 + 0.5 * u(rng))
                                    : 0.5 * section.b() * (0.02 + 0.49 * (1.0 + u(rng)));
    const Vec3 p = q.position + d * normal;
    const NtsProjection s = project_onto_surface(master, p, nts_initial_guess(master, p, -normal));
    ASSERT_EQ(s.status, LocalStatus::converged) << "trial " << trial;
    EXPECT_NEAR(s.gap, d, 1e-12) << "trial " << trial;
    EXPECT_NEAR(s.c[0], c0[0], 1e-9);
    EXPECT_NEAR(std::remainder(s.c[1] - c0[1], 2.0 * kPi), 0.0, 1e-9);
    worst_gap = std::max(worst_gap, std::abs(s.gap - d));
    if (d > 0.0 && trial % 3 == 0) {
      // Dense sampling: never below the projection's distance, and within the zoomed
      // grid's resolution of it.
      const double sampling = sampled_distance(master, p);
      EXPECT_GE(sampling, s.distance - 1e-14);
      EXPECT_LT(sampling - s.distance, 1e-10);
      worst_sampling = std::max(worst_sampling, sampling - s.distance);
      ++sampled;
    }
  }
  EXPECT_GE(sampled, 15);
  char text[96];
  std::snprintf(text, sizeof text, "gap vs normal construction %.1e m, vs dense sampling %.1e m",
                worst_gap, worst_sampling);
  RecordProperty("worst_errors", text);
}

TEST(NtsProjectionTest, OutsideTheElementAndOnTheAxisAreClassified) {
  const SuperellipseSection circle(0.05, 0.05, 2.0);
  const BeamSurface master(
      straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, circle));
  // Beyond the end (x = 1.5: ζ = 1.5) and within the possible-neighbour band (ζ = 1.05).
  const Vec3 beyond(1.5, 0.0, 0.08);
  EXPECT_EQ(
      project_onto_surface(master, beyond, nts_initial_guess(master, beyond, Vec3::UnitZ())).status,
      LocalStatus::outside_element);
  const Vec3 band(1.05, 0.0, 0.08);
  const NtsProjection s =
      project_onto_surface(master, band, nts_initial_guess(master, band, Vec3::UnitZ()));
  EXPECT_EQ(s.status, LocalStatus::converged);
  EXPECT_NEAR(s.c[0], 1.05, 1e-10);
  // On the axis of a circle every θ is a closest point: not unique.
  const Vec3 axis(0.3, 0.0, 0.0);
  EXPECT_EQ(project_onto_surface(master, axis, Eigen::Vector2d(0.0, 1.0)).status,
            LocalStatus::near_parallel);
}

// ---------------------------------------------------------------------------
// 2. The pair kernel.

NtsElement at_rest(const ElementSurfaceNodes& nodes) {
  NtsElement element;
  element.nodes = nodes;
  element.position_converged = nodes.position;
  return element;
}

std::vector<NtsPointHistory> histories_of(const NtsPairResult& result) {
  std::vector<NtsPointHistory> histories;
  for (const NtsPointState& s : result.points) histories.push_back({s.c, s.valid, s.active});
  return histories;
}

// A new slave point deep inside a near-rectangle, nearer to its top face (0.008) than to
// its side face (0.015), although it lies further towards the side (|y/a| = 0.7 > |z/b|
// = 0.6): it must land on the top face, the closest point (dense sampling).
TEST(NtsPairKernelTest, NewPointDeepInsideANearRectangleLandsOnTheNearFace) {
  const SuperellipseSection master_section(0.05, 0.02, 10.0);
  const SuperellipseSection thin(0.001, 0.001, 2.0);
  const NtsElement master =
      at_rest(straight_element(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3::UnitY(), 0.0, master_section));
  const NtsElement slave = at_rest(straight_element(
      Vec3(-0.5, 0.035, 0.012), Vec3(0.5, 0.035, 0.012), Vec3::UnitY(), 0.0, thin));
  const NtsSlaveGrid grid = make_nts_slave_grid(thin, 2, 8, ZetaRule::uniform);
  NtsPairResult result;
  nts_pair_kernel(slave, grid, master, 1e9, {}, NtsProjectionOptions{}, false, result);
  ASSERT_EQ(result.active.size(), 16u);
  const BeamSurface master_surface(master.nodes);
  int single_start_elsewhere = 0;
  for (const NtsActivePoint& point : result.active) {
    EXPECT_GT(point.projection.normal.z(), 0.95) << "point " << point.point;
    const double sampling = sampled_distance(master_surface, point.slave_point);
    EXPECT_NEAR(point.projection.distance, sampling, 1e-10) << "point " << point.point;
    EXPECT_NEAR(point.projection.gap, -point.projection.distance, 1e-15);
    // The single start (support or radial angle) alone reaches another face.
    const NtsProjection single =
        project_onto_surface(master_surface, point.slave_point,
                             nts_initial_guess(master_surface, point.slave_point, -Vec3::UnitZ()));
    if (single.distance > point.projection.distance + 1e-6) ++single_start_elsewhere;
  }
  // The configuration exercises the restarts: from the single start some points reach
  // the side face (measured: 2 of 16).
  EXPECT_GT(single_start_elsewhere, 0);
  RecordProperty("single_start_on_another_face", single_start_elsewhere);
}

// A along x (length 2) as the slave, B crossing above it at a random angle and
// penetrating by `depth`, both then deformed (nodes, Q⁰, α), with a non-zero
// displacement increment (x⁰ ≠ x), so that the frozen area is not the current one.
struct Pose {
  NtsElement slave, master;
};

Pose random_pose(std::mt19937& rng, const SuperellipseSection& sa, const SuperellipseSection& sb,
                 double depth) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double angle = 0.5 * kPi + 0.8 * u(rng);
  const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 top(0.0, 0.0, sa.b() + sb.b() - depth);
  const double za = 0.5 * u(rng), zb = 0.5 * u(rng);
  Pose pose;
  pose.slave = at_rest(straight_element(-(1.0 + za) * Vec3::UnitX(), (1.0 - za) * Vec3::UnitX(),
                                        Vec3::UnitY(), 0.2 * u(rng), sa));
  pose.master = at_rest(straight_element(top - (1.0 + zb) * tb, top + (1.0 - zb) * tb,
                                         Vec3::UnitZ().cross(tb), 0.2 * u(rng), sb));
  for (NtsElement* e : {&pose.slave, &pose.master}) {
    for (int i = 0; i < 2; ++i) {
      e->nodes.position[i] += random_vector(rng, 0.005);
      e->position_converged[i] = e->nodes.position[i] - random_vector(rng, 0.01);
      e->nodes.rotation_converged[i] =
          rotation_from_vector(random_vector(rng, 0.05)) * e->nodes.rotation_converged[i];
      e->nodes.alpha[i] = random_vector(rng, 0.06);
    }
  }
  return pose;
}

// The pose with DOF increments δ added: u to the positions, α additively.
Pose perturbed(const Pose& pose, const Eigen::VectorXd& delta) {
  Pose p = pose;
  NtsElement* elements[2] = {&p.slave, &p.master};
  for (int e = 0; e < 2; ++e) {
    for (int i = 0; i < 2; ++i) {
      elements[e]->nodes.position[i] += delta.segment<3>(12 * e + 6 * i);
      elements[e]->nodes.alpha[i] += delta.segment<3>(12 * e + 6 * i + 3);
    }
  }
  return p;
}

class NtsKernelDerivativesTest : public ::testing::Test {
 protected:
  static const SuperellipseSection& section(int i) {
    static const std::vector<SuperellipseSection> sections{
        {0.2, 0.1, 2.0}, {0.1, 0.1, 2.0}, {0.15, 0.1, 2.5}, {0.12, 0.08, 3.0}, {0.1, 0.12, 6.0}};
    return sections[static_cast<std::size_t>(i) % sections.size()];
  }
};

constexpr double kPressure = 1e8;  // ε_p [N/m³]; the relative errors do not depend on it

TEST_F(NtsKernelDerivativesTest, ResidualAndTangentMatchFiniteDifferences) {
  std::mt19937 rng(41);
  double worst_residual = 0.0, worst_tangent = 0.0, worst_asymmetry = 0.0;
  int points_checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const SuperellipseSection& sa = section(trial);
    const SuperellipseSection& sb = section(trial + 2);
    const Pose pose = random_pose(rng, sa, sb, 0.03);
    const NtsSlaveGrid grid = make_nts_slave_grid(sa, 40, 32, ZetaRule::gauss);
    const NtsProjectionOptions options;
    NtsPairResult base;
    nts_pair_kernel(pose.slave, grid, pose.master, kPressure, {}, options, true, base);
    ASSERT_GE(base.active.size(), 3u) << "trial " << trial;
    points_checked += static_cast<int>(base.active.size());
    const std::vector<NtsPointHistory> start = histories_of(base);
    const test_support::Evaluator evaluate = [&](const Eigen::VectorXd& delta, bool with_tangent) {
      const Pose p = perturbed(pose, delta);
      NtsPairResult r;
      nts_pair_kernel(p.slave, grid, p.master, kPressure, start, options, with_tangent, r);
      EXPECT_EQ(r.active.size(), base.active.size()) << "the active set changed";
      return test_support::Evaluated{r.energy, r.residual, r.tangent};
    };
    const test_support::DerivativeErrors errors =
        test_support::check_derivatives(evaluate, Eigen::VectorXd::Constant(kNtsPairDofs, 1e-6));
    EXPECT_LT(errors.residual, 1e-7) << "trial " << trial;
    EXPECT_LT(errors.tangent, 1e-6) << "trial " << trial << ": " << errors.worst;
    EXPECT_LT(errors.asymmetry, 1e-14);
    worst_residual = std::max(worst_residual, errors.residual);
    worst_tangent = std::max(worst_tangent, errors.tangent);
    worst_asymmetry = std::max(worst_asymmetry, errors.asymmetry);
  }
  char text[96];
  std::snprintf(text, sizeof text, "residual %.2e tangent %.2e asymmetry %.1e over %d points",
                worst_residual, worst_tangent, worst_asymmetry, points_checked);
  RecordProperty("worst_fd_errors", text);
}

TEST_F(NtsKernelDerivativesTest, DroppingTheProjectionSensitivityBreaksTheTangent) {
  std::mt19937 rng(43);
  const SuperellipseSection& sa = section(2);
  const SuperellipseSection& sb = section(3);
  const Pose pose = random_pose(rng, sa, sb, 0.03);
  const NtsSlaveGrid grid = make_nts_slave_grid(sa, 40, 32, ZetaRule::gauss);
  NtsPairResult base;
  nts_pair_kernel(pose.slave, grid, pose.master, kPressure, {}, NtsProjectionOptions{}, true, base);
  ASSERT_GE(base.active.size(), 3u);
  // The residual ε_p dA (∂e/∂d)ᵀ e with every master point frozen at its base projection:
  // its derivative is the tangent without the sensitivity ∂c*/∂d.
  const test_support::Evaluator frozen = [&](const Eigen::VectorXd& delta, bool) {
    const Pose p = perturbed(pose, delta);
    const BeamSurface slave(p.slave.nodes), master(p.master.nodes);
    Eigen::VectorXd residual = Eigen::VectorXd::Zero(kNtsPairDofs);
    double energy = 0.0;
    for (const NtsActivePoint& point : base.active) {
      const SurfacePoint s = slave.evaluate(point.slave_c[0], point.slave_c[1]);
      const SurfacePoint q = master.evaluate(point.projection.c[0], point.projection.c[1]);
      const Vec3 e = s.position - q.position;
      const double scale = kPressure * point.area;
      residual.head<12>() += scale * slave.dof_jacobian(s).transpose() * e;
      residual.tail<12>() -= scale * master.dof_jacobian(q).transpose() * e;
      energy += 0.5 * scale * e.squaredNorm();
    }
    return test_support::Evaluated{energy, residual, Eigen::MatrixXd(base.tangent)};
  };
  // Same residual at the base state: they differ only in the derivative.
  EXPECT_LT((frozen(Eigen::VectorXd::Zero(kNtsPairDofs), false).residual - base.residual).norm(),
            1e-9 * base.residual.norm());
  const test_support::DerivativeErrors errors =
      test_support::check_derivatives(frozen, Eigen::VectorXd::Constant(kNtsPairDofs, 1e-6));
  EXPECT_GT(errors.tangent, 1e-3);
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", errors.tangent);
  RecordProperty("tangent_error_without_sensitivity", text);
}

TEST_F(NtsKernelDerivativesTest, ForcesBalanceAndPushOutOfTheMaster) {
  std::mt19937 rng(47);
  const Pose pose = random_pose(rng, section(0), section(1), 0.03);
  const NtsSlaveGrid grid = make_nts_slave_grid(section(0), 8, 16, ZetaRule::gauss);
  NtsPairResult result;
  nts_pair_kernel(pose.slave, grid, pose.master, kPressure, {}, NtsProjectionOptions{}, false,
                  result);
  ASSERT_FALSE(result.active.empty());
  for (const NtsActivePoint& point : result.active) {
    const NtsProjection& s = point.projection;
    EXPECT_LT(s.gap, 0.0);
    // f = −ε_p dA e = ε_p dA |g| ν_B: out of the master, of magnitude ε_p dA |g|.
    EXPECT_LT((point.force_on_slave - kPressure * point.area * -s.gap * s.normal).norm(),
              1e-9 * point.force_on_slave.norm());
    // The nodal forces on the slave sum to it, those on the master to its opposite.
    const Vec3 on_slave = -(point.residual.segment<3>(0) + point.residual.segment<3>(6));
    const Vec3 on_master = -(point.residual.segment<3>(12) + point.residual.segment<3>(18));
    EXPECT_LT((on_slave - point.force_on_slave).norm(), 1e-9 * point.force_on_slave.norm());
    EXPECT_LT((on_slave + on_master).norm(), 1e-9 * point.force_on_slave.norm());
    EXPECT_NEAR(point.energy, 0.5 * kPressure * point.area * s.gap * s.gap, 1e-12 * point.energy);
  }
  // B lies above A: the force on A's points points down.
  Vec3 total = Vec3::Zero();
  for (const NtsActivePoint& point : result.active) total += point.force_on_slave;
  EXPECT_LT(total.z(), 0.0);
}

TEST(NtsSlaveGridTest, GaussAndUniformRulesIntegrateTheSurfaceArea) {
  // Σ dA over the slave points of a straight circular element is its lateral area 2πRL;
  // Gauss–Legendre nodes are exact for polynomials up to degree 2n − 1.
  std::vector<double> x, w;
  gauss_legendre(7, x, w);
  double moment = 0.0, weight = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    moment += w[i] * std::pow(x[i], 12);
    weight += w[i];
  }
  EXPECT_NEAR(weight, 2.0, 1e-14);
  EXPECT_NEAR(moment, 2.0 / 13.0, 1e-14);
  EXPECT_NEAR(x[3], 0.0, 0.0);
  const SuperellipseSection circle(0.05, 0.05, 2.0);
  const NtsElement element =
      at_rest(straight_element(Vec3(0, 0, 0), Vec3(0.6, 0, 0), Vec3::UnitY(), 0.0, circle));
  const BeamSurface surface(element.nodes);
  for (const ZetaRule rule : {ZetaRule::gauss, ZetaRule::uniform}) {
    const NtsSlaveGrid grid = make_nts_slave_grid(circle, 5, 12, rule);
    double area = 0.0;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 12; ++j) {
        const SurfacePoint p = surface.evaluate(grid.zeta[i], grid.theta[j]);
        area += p.d_zeta.cross(p.d_theta).norm() * grid.zeta_weight[i] * grid.theta_weight;
      }
    }
    EXPECT_NEAR(area, 2.0 * kPi * 0.05 * 0.6, 1e-14) << to_string(rule);
  }
  const NtsSlaveGrid uniform = make_nts_slave_grid(circle, 4, 8, ZetaRule::uniform);
  EXPECT_THAT(uniform.zeta, ::testing::ElementsAre(-0.75, -0.25, 0.25, 0.75));
  EXPECT_NEAR(uniform.theta[0], kPi / 8.0, 1e-15);
}

constexpr double kParallelLoad = 100.0;  // N, total on B (section 4)

// ---------------------------------------------------------------------------
// 3. Crossing cantilevers (benchmarks/scenes/validation/crossing_cantilevers_*.toml).

// The force of (7.4) in the rigid limit ε → ∞: δ₀ / (c_A + c_B), with the Timoshenko
// compliance (7.2) of each cantilever at the crossing (b vertical on both beams).
double rigid_limit_force(const Scene& scene) {
  const Model& model = scene.model;
  const auto compliance = [&](int beam, double length) {
    const SuperellipseSection& section = model.sections[model.beams[beam].section].section;
    const Material& material = model.materials[model.beams[beam].material];
    return std::pow(length, 3) / (3.0 * material.youngs_modulus * section.inertia_1()) +
           length / (section.shear_area() * material.shear_modulus());
  };
  const Beam& a = model.beams[0];
  const Beam& b = model.beams[1];
  const Vec3 clamp_a = model.nodes[a.nodes.front()].reference_position;
  const Vec3 clamp_b = model.nodes[b.nodes.front()].reference_position;
  const Vec3 ta = (model.nodes[a.nodes.back()].reference_position - clamp_a).normalized();
  const Vec3 tb = (model.nodes[b.nodes.back()].reference_position - clamp_b).normalized();
  const double gap = (clamp_b - clamp_a).z() - model.sections[a.section].section.b() -
                     model.sections[b.section].section.b();
  const double overlap = -model.steps.front().motions.front().displacement.z() - gap;
  return overlap /
         (compliance(0, (clamp_b - clamp_a).dot(ta)) + compliance(1, (clamp_a - clamp_b).dot(tb)));
}

FormulationTable nts_table(double penalty, int points_zeta, int points_theta,
                           const std::string& rule = "gauss", bool symmetric = false) {
  FormulationTable table;
  table["penalty"] = SettingValue{penalty, 0};
  table["points_zeta"] = SettingValue{static_cast<long long>(points_zeta), 0};
  table["points_theta"] = SettingValue{static_cast<long long>(points_theta), 0};
  table["zeta_rule"] = SettingValue{rule, 0};
  table["symmetric"] = SettingValue{symmetric, 0};
  return table;
}

struct ContactRun {
  SolveResult result;
  ModelState state;
  std::vector<ContactReport> reports;  // of the last converged sub-step
  ContactStatistics statistics;
  SettingsUsed used;
};

ContactRun solve_with(const Scene& scene, const ContactSettings& settings) {
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, settings);
  EXPECT_NE(contact, nullptr);
  EXPECT_EQ(contact->name(), "node_to_surface");
  ContactRun run{{}, initial_state(scene.model), {}, {}, contact->settings_used()};
  run.result = solve_static(scene.model, run.state, contact.get(), SolveObserver{});
  run.reports = contact->reports();
  run.statistics = contact->statistics();
  return run;
}

Vec3 total_force_on_a(const std::vector<ContactReport>& reports) {
  Vec3 total = Vec3::Zero();
  for (const ContactReport& report : reports) total += report.force_on_a;
  return total;
}

struct CrossingForce {
  double error = 0.0;    // | |F| − F_rigid | / F_rigid
  double lateral = 0.0;  // |F_x, F_y| / |F|
  int points = 0;        // active slave points
};

// The contact force of a crossing scene run with node-to-surface and `table`.
CrossingForce crossing_force(const std::string& file, const FormulationTable& table) {
  SCOPED_TRACE(file);
  Scene scene = read_scene(scene_path(file));
  ContactSettings settings = scene.contact;
  settings.formulation = "node_to_surface";
  settings.tables["node_to_surface"] = table;
  const ContactRun run = solve_with(scene, settings);
  EXPECT_TRUE(run.result.converged) << run.result.failure;
  EXPECT_EQ(run.statistics.status_counts[static_cast<int>(LocalStatus::not_converged)], 0);
  const Vec3 force = total_force_on_a(run.reports);
  const double expected = rigid_limit_force(scene);
  EXPECT_LT(force.z(), 0.0);  // B pushes A down
  return {std::abs(force.norm() - expected) / expected,
          std::hypot(force.x(), force.y()) / force.norm(), static_cast<int>(run.reports.size())};
}

// NTS resolves a point-like contact only through the slave points next to it: the force
// falls short of the rigid limit by the overlap the nearest points need before they
// engage, (offset)²/(2 × radius of curvature) per direction, relative to δ₀ = 1 mm, plus the
// penalty's own approach F/(ε_p dA). Measured with ε_p = 1e14 N/m³ (Gauss points, the
// crossing between points): circular 8.7 %, 2.1 %, 0.61 % for 16 × 64, 32 × 128, 64 × 256
// points per element; elliptic (flatter, radius a²/b = 0.08 m) 0.84 % for 32 × 128,
// 0.35 % for 48 × 192. With a slave point on the crossing a coarse grid is exact.
// Only a few points act, each pushing along B's normal at its projection, tilted by
// (offset)/(radius of curvature) from the vertical: the resultant leans by a few per
// cent (measured 1.4 % circular 64 × 256, 0.6 % elliptic 48 × 192).
TEST(NtsCrossingCantileversTest, ForceReachesTheRigidLimitWithEnoughSlavePoints) {
  const std::string circular = "validation/crossing_cantilevers_circular.toml";
  const std::string elliptic = "validation/crossing_cantilevers_elliptic.toml";
  constexpr double kStiff = 1e14;  // ε_p [N/m³]
  const CrossingForce coarse = crossing_force(circular, nts_table(kStiff, 16, 64));
  const CrossingForce middle = crossing_force(circular, nts_table(kStiff, 32, 128));
  const CrossingForce fine = crossing_force(circular, nts_table(kStiff, 64, 256));
  EXPECT_GT(coarse.error, middle.error);
  EXPECT_GT(middle.error, fine.error);
  EXPECT_LT(fine.error, 0.01);
  EXPECT_LT(fine.lateral, 0.03);
  const CrossingForce ellipse = crossing_force(elliptic, nts_table(kStiff, 32, 128));
  EXPECT_LT(ellipse.error, 0.01);
  const CrossingForce ellipse_fine = crossing_force(elliptic, nts_table(kStiff, 48, 192));
  EXPECT_LT(ellipse_fine.error, 0.005);
  EXPECT_LT(ellipse_fine.lateral, 0.03);
  // 9 × 18 uniform points put one at ζ = 0, θ = π/2: on the crossing. Its stiffness
  // ε_p dA = 1e14 × 4.7e-5 m² leaves 1.3e-4.
  const CrossingForce aligned = crossing_force(circular, nts_table(kStiff, 9, 18, "uniform"));
  EXPECT_LT(aligned.error, 1e-3);
  EXPECT_EQ(aligned.points, 1);
  // Its normal is the true one, tilted by the slopes of the deflected axes at the
  // crossing, φ_A ≈ 1.06e-3 and φ_B ≈ 6.1e-4 (the scene's comment): √(φ_A² + φ_B²).
  EXPECT_NEAR(aligned.lateral, std::hypot(1.06e-3, 6.1e-4), 0.05 * std::hypot(1.06e-3, 6.1e-4));
  std::ostringstream text;
  text.precision(3);
  text << "circular 16x64 " << 100 * coarse.error << " %, 32x128 " << 100 * middle.error
       << " %, 64x256 " << 100 * fine.error << " % (" << fine.points << " active, lateral "
       << 100 * fine.lateral << " %); elliptic 32x128 " << 100 * ellipse.error << " %, 48x192 "
       << 100 * ellipse_fine.error << " %; aligned 9x18 " << 100 * aligned.error << " %";
  RecordProperty("force_errors", text.str());
}

// ---------------------------------------------------------------------------
// 4. Two parallel beams pressed together along their length.
//
// A (beam 0, the slave): 1 m along x, 10 linear elements, every node clamped (a rigid
// foundation). B: 0.9 m above it, 7 linear elements (its element ends fall between A's),
// surfaces overlapping by 50 µm at rest; B's nodes carry a uniform downward load (end
// nodes half), ux, uy and rx held at B.start, uy at B.end (frictionless contact resists
// neither sliding nor rolling). r = 0.01 on both. With 18 points around the section
// θ = π/2 is a slave row: A's top line carries the contact (the next rows, 0.35 rad
// away, would need an overlap of R φ² ≈ 1.2 mm).
std::string parallel_scene(const std::string& formulation, const std::string& table) {
  std::ostringstream text;
  text << R"([[material]]
name = "steel"
E = 2.0e11
nu = 0.3
[[section]]
name = "round"
a = 0.01
b = 0.01
n = 2
shear_factor = 0.9
[[beam]]
name = "A"
start = [0.0, 0.0, 0.0]
end = [1.0, 0.0, 0.0]
elements = 10
element_type = "linear"
section = "round"
material = "steel"
b_axis = [0.0, 0.0, 1.0]
[[beam]]
name = "B"
start = [0.05, 0.0, 0.01995]
end = [0.95, 0.0, 0.01995]
elements = 7
element_type = "linear"
section = "round"
material = "steel"
b_axis = [0.0, 0.0, 1.0]
)";
  for (int node = 0; node <= 10; ++node) text << "[[support]]\nnode = \"A." << node << "\"\n";
  text << R"([[support]]
node = "B.start"
dofs = ["ux", "uy", "rx"]
[[support]]
node = "B.end"
dofs = ["uy"]
[[step]]
name = "press"
end_time = 1.0
substeps = 4
)";
  for (int node = 0; node <= 7; ++node) {
    const double share = (node == 0 || node == 7) ? 0.5 / 7.0 : 1.0 / 7.0;
    text << "  [[step.load]]\n  node = \"B." << node << "\"\n  force = [0.0, 0.0, "
         << -kParallelLoad * share << "]\n";
  }
  text << "[contact]\nformulation = \"" << formulation
       << "\"\npenalty = 1.0e8\n[contact.node_to_surface]\n"
       << table;
  return text.str();
}

TEST(NtsParallelBeamsTest, PressureResultantEqualsTheAppliedLoad) {
  for (const bool symmetric : {false, true}) {
    SCOPED_TRACE(symmetric ? "two-pass" : "one-pass");
    // ε_p = 3e10 N/m³: 100 N over 0.9 m on one line of points 2π r/18 wide → ~1 µm.
    const std::string table =
        std::string("penalty = 3.0e10\npoints_zeta = 8\npoints_theta = 18\n") +
        "symmetric = " + (symmetric ? "true" : "false") + "\n";
    // By alias: the reader resolves "nts" to the registered name.
    const Scene scene = parse_scene(parallel_scene("nts", table), "parallel.toml");
    ASSERT_EQ(scene.contact.formulation, "node_to_surface");
    const ContactRun run = solve_with(scene, scene.contact);
    ASSERT_TRUE(run.result.converged) << run.result.failure;
    EXPECT_EQ(run.result.bisections, 0);
    const Vec3 resultant = total_force_on_a(run.reports);
    // Equilibrium of B (free in uz): the resultant is the applied load to the solver's
    // residual tolerance.
    EXPECT_NEAR(resultant.z(), -kParallelLoad, 1e-6 * kParallelLoad);
    EXPECT_LT(std::hypot(resultant.x(), resultant.y()), 1e-9 * kParallelLoad);
    // Spread over the line: A's top-line points under B's 0.9 m and the 6.4 mm band beyond
    // B's ends (8 per element of 0.1 m: 72); two-pass also B's 7 × 8 bottom-line points.
    EXPECT_EQ(run.reports.size(), symmetric ? 128u : 72u);
    // Each slave point counted once (one pair keeps a point that projects validly onto
    // two neighbouring elements of B).
    std::set<std::pair<int, int>> first_pass;
    for (const ContactReport& report : run.reports) {
      if (report.point < 8 * 18) {
        EXPECT_TRUE(first_pass.insert({report.element_a, report.point}).second)
            << "slave point " << report.point << " of A's element " << report.element_a
            << " reported twice";
      }
    }
    // A uniform load on a rigid foundation, a uniform pressure: each slave element's
    // points carry its length's share of the load (two-pass: half of it per pass), here
    // for A's elements 1–8 (wholly under B) and B's elements 1–5 (away from its ends).
    std::map<int, double> on_a, on_b;
    for (const ContactReport& report : run.reports) {
      const bool first = report.point < 8 * 18;
      (first ? on_a[report.element_a] : on_b[report.element_b]) += -report.force_on_a.z();
    }
    const double passes = symmetric ? 2.0 : 1.0;
    for (int element = 1; element <= 8; ++element) {
      EXPECT_NEAR(on_a[element], kParallelLoad * 0.1 / 0.9 / passes, 2e-3 * kParallelLoad / 9.0)
          << "A's element " << element;
    }
    for (int element = 1; element <= (symmetric ? 5 : 0); ++element) {
      EXPECT_NEAR(on_b[element], kParallelLoad / 7.0 / passes, 2e-3 * kParallelLoad / 7.0)
          << "B's element " << element;
    }
  }
}

// ---------------------------------------------------------------------------
// 5. Sliding across element ends (benchmarks/scenes/stress/sliding_across_elements.toml,
// B turned to 60° as in msms_contact_test.cpp): the crossing moves over A's slave points
// and across B's element ends 2 → 3 → 4, so points are handed over to the neighbouring
// master element and, near its ends, project validly onto two of them.
TEST(NtsSlidingTest, ContactCrossesMasterElementEndsWithoutLossOrDuplicates) {
  const std::string file = scene_path("stress/sliding_across_elements.toml");
  std::string text = read_text(file);
  text = replace_all(text, "start = [0.6, -0.25, 0.042]",
                     "start = [0.475, -0.21650635094610965, 0.042]");
  text = replace_all(text, "end = [0.6, 0.25, 0.042]", "end = [0.725, 0.21650635094610965, 0.042]");
  text = replace_all(text, "displacement = [0.35, 0.0, 0.0]",
                     "displacement = [0.2625, -0.15155444566227676, 0.0]");
  Scene scene = parse_scene(text, file);
  ContactSettings settings = scene.contact;
  settings.formulation = "node_to_surface";
  settings.tables["node_to_surface"] = nts_table(1e13, 64, 256);
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, settings);
  ModelState state = initial_state(scene.model);
  std::vector<std::vector<ContactReport>> substeps;
  std::vector<double> times;
  SolveObserver observer;
  observer.on_substep = [&](const SubstepRecord& record, const ModelState&,
                            const std::vector<NodeReaction>&) {
    substeps.push_back(contact->reports());
    times.push_back(record.time);
  };
  const SolveResult result = solve_static(scene.model, state, contact.get(), observer);
  ASSERT_TRUE(result.converged) << result.failure;
  std::size_t first = 0;
  while (first < substeps.size() && substeps[first].empty()) ++first;
  ASSERT_LT(first, substeps.size());
  std::set<int> elements_b;
  double largest_jump = 0.0, previous = 0.0;
  for (std::size_t k = first; k < substeps.size(); ++k) {
    EXPECT_FALSE(substeps[k].empty()) << "contact lost at t = " << times[k];
    std::set<std::pair<int, int>> points;
    for (const ContactReport& report : substeps[k]) {
      EXPECT_TRUE(points.insert({report.element_a, report.point}).second)
          << "slave point counted twice at t = " << times[k];
      elements_b.insert(report.element_b);
    }
    const double force = total_force_on_a(substeps[k]).norm();
    if (times[k] > 1.0 + 1e-9 && previous > 0.0) {
      largest_jump = std::max(largest_jump, std::abs(force - previous) / previous);
    }
    previous = force;
  }
  EXPECT_EQ(elements_b, (std::set<int>{2, 3, 4}));
  // One drag sub-step moves the crossing by 5 mm along A, about 3 slave rows (1.6 mm
  // apart); the force follows A's compliance and the set of engaged points: measured
  // 1.2 % per sub-step (the MS-MS test allows 2 %; a lost contact jumps by 100 %).
  EXPECT_LT(largest_jump, 0.03);
  char jump[32];
  std::snprintf(jump, sizeof jump, "%.2e", largest_jump);
  RecordProperty("largest_relative_force_jump", jump);
}

// ---------------------------------------------------------------------------
// 6. Registry, settings and their errors.

TEST(NtsRegistryTest, NameAliasCapabilityAndSettingsUsed) {
  const FormulationEntry* by_name = find_formulation("node_to_surface");
  ASSERT_NE(by_name, nullptr);
  EXPECT_EQ(find_formulation("nts"), by_name);
  EXPECT_EQ(by_name->documentation, "docs/formulation.md §11");
  EXPECT_EQ(by_name->capability.penalty_unit, "N/m³");
  EXPECT_THAT(formulation_support_table(), HasSubstr("| `node_to_surface` | `nts` |"));
  const Scene scene = parse_scene(parallel_scene("node_to_surface", ""), "defaults.toml");
  ContactSettings by_alias = scene.contact;
  by_alias.formulation = "nts";
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, by_alias);
  ASSERT_NE(contact, nullptr);
  EXPECT_EQ(contact->name(), "node_to_surface");
  std::map<std::string, std::string> used;
  for (const auto& [key, value] : contact->settings_used()) used[key] = value;
  // Default ε_p = [contact] penalty / ℓ², ℓ = 0.01 m: 1e8 / 1e-4.
  EXPECT_EQ(used.at("penalty"), "1e+12");
  EXPECT_THAT(used.at("penalty_source"), HasSubstr("ℓ = 0.01 m"));
  EXPECT_EQ(used.at("points_zeta"), "8");
  EXPECT_EQ(used.at("points_theta"), "16");
  EXPECT_EQ(used.at("zeta_rule"), "gauss");
  EXPECT_EQ(used.at("symmetric"), "false");
  EXPECT_EQ(used.at("local_tolerance"), "1e-12");
  EXPECT_EQ(used.at("local_max_iterations"), "50");
  EXPECT_THAT(used.at("slave"), HasSubstr("element_a"));
}

void expect_settings_error(const std::string& table, const std::string& key,
                           const std::string& message) {
  try {
    parse_scene(parallel_scene("node_to_surface", table), "inline.toml");
    ADD_FAILURE() << "no SceneError; expected key '" << key << "'";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.key(), key) << error.what();
    EXPECT_THAT(error.what(), HasSubstr(message));
    EXPECT_THAT(error.what(), HasSubstr("inline.toml"));
  }
}

TEST(NtsRegistryTest, BadSettingsAreRejectedWithTheirKey) {
  const std::string path = "contact.node_to_surface.";
  expect_settings_error("points_zeta = 0\n", path + "points_zeta",
                        "expected an integer in [1, 64]");
  expect_settings_error("points_zeta = 65\n", path + "points_zeta", "found 65");
  expect_settings_error("points_theta = 3\n", path + "points_theta", "[4, 256]");
  expect_settings_error("points_theta = 16.0\n", path + "points_theta", "expected an integer");
  expect_settings_error("zeta_rule = \"gaus\"\n", path + "zeta_rule", "did you mean 'gauss'?");
  expect_settings_error("symmetric = 1\n", path + "symmetric", "expected a boolean");
  expect_settings_error("penalty = -1.0\n", path + "penalty", "expected a number > 0");
  expect_settings_error("local_tolerance = 0.0\n", path + "local_tolerance",
                        "expected a number in");
  expect_settings_error("local_max_iterations = 0\n", path + "local_max_iterations", "found 0");
  expect_settings_error("points_zta = 4\n", path + "points_zta", "did you mean 'points_zeta'?");
  EXPECT_NO_THROW(
      parse_scene(parallel_scene("node_to_surface", "zeta_rule = \"uniform\"\n"), "ok.toml"));
}

// The pair through the formulation (tests/support/formulation_pair.hpp): every DOF
// [u, α] of the two elements perturbed, every slave point projected afresh at each
// perturbed state (areas frozen at the converged configuration), against finite
// differences of ½ ε_p dA |e|² = ½ |f| |g| per acting point.
TEST(NtsContactTest, PairThroughTheFormulationMatchesFiniteDifferences) {
  for (const double angle : {40.0, 90.0}) {
    SCOPED_TRACE(testing::Message() << angle << "°");
    test_support::CrossingPair pair;
    pair.formulation = "node_to_surface";
    pair.angle_deg = angle;
    pair.a = 0.06;
    pair.n = 2.5;
    pair.overlap = 0.01;
    pair.penalty = 1e10;
    pair.table = "points_zeta = 64\npoints_theta = 32";
    const test_support::PairCheck check = test_support::check_formulation_pair(pair);
    EXPECT_GE(check.reports.size(), 3u);
    EXPECT_GT(check.smallest_gap, 1e-5) << "a point near its kink";
    test_support::expect_matches_finite_differences(check);
  }
}

}  // namespace
}  // namespace bc
