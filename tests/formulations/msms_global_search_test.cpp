// The global fallback of the MS-MS local problem (docs/formulation.md (4.22)–(4.24)):
// the box minimizer finds the global minimum of a two-well function, the signed
// distance (4.23) matches closed forms and dense sampling of the section boundary,
// and the global start lands on the exact contact of crossing prisms.
#include "formulations/msms/msms_global_search.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "formulations/msms/msms_contact.hpp"
#include "tests/support/prism_gap_oracle.hpp"

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;

ElementSurfaceNodes straight_element(const Vec3& start, const Vec3& end, const Mat3& frame,
                                     const SuperellipseSection* section) {
  ElementSurfaceNodes nodes;
  nodes.position = {start, end};
  nodes.rotation_converged = {frame, frame};
  nodes.alpha = {Vec3::Zero(), Vec3::Zero()};
  nodes.section = section;
  return nodes;
}

TEST(BoxGlobalMinimizerTest, FindsTheDeeperOfTwoWells) {
  // f = (x² − 1)² + 0.3 x + y²: wells near x = ±1, the one at x < 0 deeper. A local
  // method from the box centre (x = 0, a maximum along x) may take either.
  const auto f = [](std::span<const double> x) {
    return std::pow(x[0] * x[0] - 1.0, 2) + 0.3 * x[0] + x[1] * x[1];
  };
  const std::array<double, 2> lower{-2.0, -2.0};
  const std::array<double, 2> upper{2.5, 2.0};
  const BoxMinimum minimum = minimize_on_box(f, lower, upper);
  ASSERT_TRUE(minimum.found);
  // The exact minimizer: 4x(x² − 1) + 0.3 = 0 near −1, by Newton.
  double x = -1.0;
  for (int it = 0; it < 50; ++it) x -= (4.0 * x * (x * x - 1.0) + 0.3) / (12.0 * x * x - 4.0);
  EXPECT_NEAR(minimum.x[0], x, 1e-6);
  EXPECT_NEAR(minimum.x[1], 0.0, 1e-6);
  EXPECT_NEAR(minimum.value, std::pow(x * x - 1.0, 2) + 0.3 * x, 1e-10);
  EXPECT_LE(minimum.evaluations, 400 + 200);
  // A function that is never finite: nothing found, no exception.
  const BoxMinimum none =
      minimize_on_box([](std::span<const double>) { return std::nan(""); }, lower, upper);
  EXPECT_FALSE(none.found);
  EXPECT_THROW(minimize_on_box(f, lower, std::array<double, 2>{-3.0, 2.0}), std::invalid_argument);
}

TEST(MsmsGlobalSearchTest, SignedDistanceToACircularPrismIsExact) {
  const SuperellipseSection circle(0.1, 0.1, 2.0);
  const BeamSurface surface(
      straight_element(Vec3(0, 0, -1), Vec3(0, 0, 1), Mat3::Identity(), &circle));
  for (const double r : {0.0, 0.03, 0.0999, 0.1001, 0.25, 1.0}) {
    for (const double phi : {0.0, 0.7, 2.0, 4.5}) {
      const Vec3 p(r * std::cos(phi), r * std::sin(phi), 0.37);
      const SurfaceProjection projection = project_on_surface(surface, p, 1.0);
      EXPECT_NEAR(projection.signed_distance, r - 0.1, 1e-13) << r << " " << phi;
      EXPECT_NEAR(projection.zeta, 0.37, 1e-13);
      EXPECT_EQ(projection.inside, r < 0.1);
    }
  }
  // Beyond the end: the plane is clamped at ζ = 1, the distance is to the end circle.
  const SurfaceProjection beyond = project_on_surface(surface, Vec3(0.05, 0.0, 1.3), 1.0);
  EXPECT_FALSE(beyond.inside);
  EXPECT_NEAR(beyond.zeta, 1.0, 1e-15);
  EXPECT_NEAR(beyond.signed_distance, std::hypot(0.05, 0.3), 1e-12);
}

TEST(MsmsGlobalSearchTest, SignedDistanceMatchesDenseSamplingOfTheBoundary) {
  // Tilted straight prisms with elongated superelliptical sections; the reference is
  // the distance to 200 000 samples of the boundary of the section plane through p.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double n : {2.0, 4.0, 10.0}) {
    const SuperellipseSection section(0.2, 0.08, n);
    const Mat3 frame = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const Vec3 start(0.1, -0.2, 0.3);
    const double half_length = 1.5;
    const BeamSurface surface(
        straight_element(start, start + 2 * half_length * frame.col(2), frame, &section));
    constexpr int kSamples = 100000;
    for (int k = 0; k < 30; ++k) {
      const double y1 = 0.35 * unit(rng), y2 = 0.2 * unit(rng), zeta = 0.9 * unit(rng);
      const Vec3 axis = start + (1.0 + zeta) * half_length * frame.col(2);
      const Vec3 p = axis + y1 * frame.col(0) + y2 * frame.col(1);
      double nearest = 1e300;
      for (int i = 0; i < kSamples; ++i) {
        const Eigen::Vector3d c = section.point(2.0 * kPi * i / kSamples).c;
        nearest = std::min(nearest, std::hypot(y1 - c[0], y2 - c[1]));
      }
      const bool inside = std::pow(std::abs(y1 / 0.2), n) + std::pow(std::abs(y2 / 0.08), n) < 1;
      const SurfaceProjection projection = project_on_surface(surface, p, 1.0);
      EXPECT_EQ(projection.inside, inside) << n << " " << k;
      EXPECT_NEAR(projection.zeta, zeta, 1e-12);
      // Sampling spacing ≤ 2π·0.2/1e5 ≈ 1.3e-5: its distance is within ~1e-8 of the true one.
      EXPECT_NEAR(std::abs(projection.signed_distance), nearest, 1e-8) << n << " " << k;
      EXPECT_LE(std::abs(projection.signed_distance), nearest + 1e-15) << n << " " << k;
    }
  }
}

TEST(MsmsGlobalSearchTest, GlobalStartOfCrossingPrismsIsTheExactContact) {
  // Two prisms crossing at 20°, separated and penetrating: the minimizer of (4.22)
  // and its projection are the exact contact points of (4.20) to the polish tolerance.
  const SuperellipseSection section_a(0.15, 0.1, 2.0);  // curved at the contact
  const SuperellipseSection section_b(0.1, 0.1, 2.0);
  for (const double gap : {0.02, -0.03}) {
    test_support::StraightPrism a, b;
    a.frame = Mat3::Identity();
    a.half_length = 1.0;
    a.a = 0.15, a.b = 0.1, a.n = 2.0;
    const double angle = 20.0 * kPi / 180.0;
    b.frame = Eigen::AngleAxisd(angle, Vec3::UnitX()).toRotationMatrix();  // m = ±e_x
    b.half_length = 1.2;
    b.a = b.b = 0.1;
    b.n = 2.0;
    b.centre = Vec3(0.15 + 0.1 + gap, 0.05, 0.2);
    const test_support::PrismGapReference reference = test_support::crossing_prism_gap(a, b);
    ASSERT_NEAR(reference.gap, gap, 1e-12);
    const ElementSurfaceNodes na =
        straight_element(a.centre - a.frame.col(2), a.centre + a.frame.col(2), a.frame, &section_a);
    const ElementSurfaceNodes nb = straight_element(
        b.centre - 1.2 * b.frame.col(2), b.centre + 1.2 * b.frame.col(2), b.frame, &section_b);
    const MsmsGlobalStart start = msms_global_start(BeamSurface(na), BeamSurface(nb), 1.1);
    ASSERT_TRUE(start.found);
    EXPECT_NEAR(start.signed_distance, gap, 1e-7) << gap;
    // Φ is flat to second order at its minimum: the minimizer is known to about √(noise).
    EXPECT_NEAR(start.c[0], reference.zeta_a, 1e-3) << gap;
    EXPECT_NEAR(start.c[2], reference.zeta_b, 1e-3) << gap;
    // It is in the basin of the exact root: the local Newton from it (no fallback) ends there.
    MsmsLocalOptions options;
    options.zeta_tolerance = kPossibleNeighbourZeta;
    options.global_fallback = false;
    const MsmsLocalSolution polished =
        solve_msms_local_problem(na, nb, start.c, gap < 0.0, options);
    EXPECT_EQ(polished.status, LocalStatus::converged) << gap;
    EXPECT_NEAR(polished.gap, gap, 1e-12) << gap;
    EXPECT_NEAR(polished.c[0], reference.zeta_a, 1e-10) << gap;
    EXPECT_NEAR(polished.c[2], reference.zeta_b, 1e-10) << gap;
  }
}

}  // namespace
}  // namespace bc
