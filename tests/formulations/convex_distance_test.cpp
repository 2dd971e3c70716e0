// Tests of the independent convex distance (formulations/search/convex_distance.hpp):
// the closed-form superellipse support against dense boundary sampling, GJK
// distances against exact values (crossing circular and elliptical prisms,
// parallel and end-to-end prisms), GJK against dense sampling for rotated n = 4
// prisms, the certified lower bound, EPA penetration depth, A/B symmetry.
#include "formulations/search/convex_distance.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>

#include "tests/support/dense_sampling.hpp"

namespace bc {
namespace {

using test_support::dense_sampled_distance;
using test_support::SampledDistanceResult;

// Section frame [e1, e2, e3]: e3 along `axis`, e2 along the part of `b_direction`
// across it, e1 = e2 × e3.
Mat3 section_frame(const Vec3& axis, const Vec3& b_direction) {
  Mat3 frame;
  frame.col(2) = axis.normalized();
  frame.col(1) = (b_direction - b_direction.dot(frame.col(2)) * frame.col(2)).normalized();
  frame.col(0) = frame.col(1).cross(frame.col(2));
  return frame;
}

PrismGeometry prism(const Vec3& start, const Vec3& end, const Vec3& b_direction, double a, double b,
                    double n) {
  return PrismGeometry{start, end, section_frame(end - start, b_direction), a, b, n};
}

TEST(SuperellipseSupport, EllipseMatchesTheClosedForm) {
  const double a = 0.3, b = 0.1;
  for (int k = 0; k < 24; ++k) {
    const double angle = 2.0 * std::numbers::pi * (k + 0.37) / 24.0;
    const double dx = std::cos(angle), dy = std::sin(angle);
    const Eigen::Vector2d s = superellipse_support(a, b, 2.0, dx, dy);
    const double norm = std::hypot(a * dx, b * dy);
    EXPECT_NEAR(s.x(), a * a * dx / norm, 1e-15);
    EXPECT_NEAR(s.y(), b * b * dy / norm, 1e-15);
  }
}

TEST(SuperellipseSupport, IsOnTheBoundaryAndMaximizesOverDenseSamples) {
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  for (const double n : {2.0, 2.5, 3.0, 4.0, 8.0, 30.0}) {
    const double a = 0.2, b = 0.1;
    for (int trial = 0; trial < 20; ++trial) {
      const double phi = angle(generator);
      const Eigen::Vector2d d(std::cos(phi), std::sin(phi));
      const Eigen::Vector2d s = superellipse_support(a, b, n, 3.0 * d.x(), 3.0 * d.y());
      EXPECT_NEAR(std::pow(std::abs(s.x() / a), n) + std::pow(std::abs(s.y() / b), n), 1.0, 1e-12);
      double best_sampled = -1.0;
      for (int k = 0; k < 20000; ++k) {
        const Eigen::Vector2d c =
            superellipse_boundary(a, b, n, 2.0 * std::numbers::pi * k / 20000);
        best_sampled = std::max(best_sampled, c.dot(d));
      }
      EXPECT_GE(s.dot(d), best_sampled - 1e-14) << "n = " << n;
      EXPECT_LT(s.dot(d) - best_sampled, 1e-6) << "n = " << n;
    }
  }
  // Along the axes the support is the vertex; a zero direction gives the centre.
  EXPECT_NEAR((superellipse_support(0.2, 0.1, 4.0, 1.0, 0.0) - Eigen::Vector2d(0.2, 0.0)).norm(),
              0.0, 1e-15);
  EXPECT_NEAR((superellipse_support(0.2, 0.1, 4.0, 0.0, -2.0) - Eigen::Vector2d(0.0, -0.1)).norm(),
              0.0, 1e-15);
  EXPECT_EQ(superellipse_support(0.2, 0.1, 4.0, 0.0, 0.0), Eigen::Vector2d::Zero());
}

TEST(PrismSupport, MaximizesOverSampledSurfacePoints) {
  const PrismGeometry body =
      prism(Vec3(0.1, -0.2, 0.3), Vec3(0.7, 0.4, 0.1), Vec3(0.3, 1.0, 0.2), 0.2, 0.1, 3.0);
  std::mt19937 generator(11);
  std::normal_distribution<double> gaussian;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 d(gaussian(generator), gaussian(generator), gaussian(generator));
    const double support_value = d.dot(prism_support(body, d));
    double best_sampled = -1e300;
    for (int i = 0; i <= 10; ++i) {
      for (int k = 0; k < 2000; ++k) {
        const Eigen::Vector2d c =
            superellipse_boundary(body.a, body.b, body.n, 2.0 * std::numbers::pi * k / 2000);
        const Vec3 p = body.start + 0.1 * i * (body.end - body.start) +
                       body.rotation.col(0) * c.x() + body.rotation.col(1) * c.y();
        best_sampled = std::max(best_sampled, d.dot(p));
      }
    }
    EXPECT_GE(support_value, best_sampled - 1e-13);
    EXPECT_LT(support_value - best_sampled, 1e-5 * d.norm());
  }
}

TEST(ConvexPrismDistance, CircularPrismsCrossingAtRightAngles) {
  // Axes along x (z = 0) and y (z = h): centre-line distance h, gap h − 2R.
  const double radius = 0.1;
  for (const double h : {0.35, 0.2001, 1.7}) {
    const PrismGeometry a =
        prism(Vec3(-1.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3::UnitZ(), radius, radius, 2.0);
    const PrismGeometry b =
        prism(Vec3(0.2, -1.0, h), Vec3(0.2, 1.0, h), Vec3::UnitZ(), radius, radius, 2.0);
    const ConvexDistanceResult result = convex_prism_distance(a, b);
    ASSERT_TRUE(result.ok);
    EXPECT_TRUE(result.separated);
    EXPECT_NEAR(result.distance, h - 2.0 * radius, 1e-9) << "h = " << h;
    EXPECT_NEAR((result.point_a - Vec3(0.2, 0.0, radius)).norm(), 0.0, 1e-4);
    EXPECT_NEAR((result.point_b - Vec3(0.2, 0.0, h - radius)).norm(), 0.0, 1e-4);
    EXPECT_NEAR((result.point_a - result.point_b).norm(), result.distance, 1e-12);
    EXPECT_LE(result.lower_bound, result.distance + 1e-15);
    EXPECT_NEAR(result.lower_bound, h - 2.0 * radius, 1e-9);

    const ConvexDistanceResult swapped = convex_prism_distance(b, a);
    ASSERT_TRUE(swapped.ok);
    EXPECT_NEAR(swapped.distance, result.distance, 1e-9);
    EXPECT_NEAR((swapped.point_a - result.point_b).norm(), 0.0, 1e-4);
  }
}

TEST(ConvexPrismDistance, EllipticalPrismsOfThePaperCrossing) {
  // Scenes.md cases 1–4: a = 0.2, b = 0.1 vertical, axes 0.3 apart: gap 0.1.
  const PrismGeometry ac =
      prism(Vec3(2.4, 2.5, 0.0), Vec3(2.6, 2.5, 0.0), Vec3::UnitZ(), 0.2, 0.1, 2.0);
  const PrismGeometry bd =
      prism(Vec3(2.5, 2.4, 0.3), Vec3(2.5, 2.6, 0.3), Vec3::UnitZ(), 0.2, 0.1, 2.0);
  const ConvexDistanceResult result = convex_prism_distance(ac, bd);
  ASSERT_TRUE(result.ok);
  EXPECT_NEAR(result.distance, 0.1, 1e-9);
  EXPECT_NEAR(result.lower_bound, 0.1, 1e-9);
  EXPECT_NEAR(result.point_a.z(), 0.1, 1e-9);
  EXPECT_NEAR(result.point_b.z(), 0.2, 1e-9);
}

TEST(ConvexPrismDistance, ParallelAndEndToEndPrisms) {
  // Side by side along x, a horizontal (across the gap): 0.5 − 2·0.2 = 0.1.
  const PrismGeometry a =
      prism(Vec3(0.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3::UnitZ(), 0.2, 0.1, 2.0);
  const PrismGeometry b =
      prism(Vec3(0.5, 0.5, 0.0), Vec3(1.5, 0.5, 0.0), Vec3::UnitZ(), 0.2, 0.1, 2.0);
  const ConvexDistanceResult side = convex_prism_distance(a, b);
  ASSERT_TRUE(side.ok);
  EXPECT_NEAR(side.distance, 0.1, 1e-9);
  EXPECT_NEAR(side.lower_bound, 0.1, 1e-9);
  EXPECT_GE(side.point_a.x(), 0.5 - 1e-9);  // anywhere on the overlap of the two lines
  EXPECT_LE(side.point_a.x(), 1.0 + 1e-9);
  // Stacked, n = 6 flattened faces (b vertical): 0.35 − 2·0.1 = 0.15.
  const PrismGeometry low =
      prism(Vec3(0.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3::UnitZ(), 0.2, 0.1, 6.0);
  const PrismGeometry high =
      prism(Vec3(0.3, 0.0, 0.35), Vec3(1.3, 0.0, 0.35), Vec3::UnitZ(), 0.2, 0.1, 6.0);
  const ConvexDistanceResult stacked = convex_prism_distance(low, high);
  ASSERT_TRUE(stacked.ok);
  EXPECT_NEAR(stacked.distance, 0.15, 1e-9);
  EXPECT_NEAR(stacked.lower_bound, 0.15, 1e-9);
  // Shifted sideways by s = 0.05: both faces drop by δ = b (1 − ((s/2)/a)⁶)^(1/6) − b
  // at the midline, and the gap grows by about 2|δ| ≈ 1.27e-7 (to first order).
  PrismGeometry shifted = high;
  shifted.start.y() = shifted.end.y() = 0.05;
  const ConvexDistanceResult offset = convex_prism_distance(low, shifted);
  ASSERT_TRUE(offset.ok);
  const double drop = 0.1 - 0.1 * std::pow(1.0 - std::pow(0.025 / 0.2, 6.0), 1.0 / 6.0);
  EXPECT_NEAR(offset.distance, 0.15 + 2.0 * drop, 1e-10);
  EXPECT_LT(offset.distance - offset.lower_bound, 1e-9);
  // End to end on the same axis: the flat caps are 0.2 apart.
  const PrismGeometry next =
      prism(Vec3(1.2, 0.0, 0.0), Vec3(2.0, 0.0, 0.0), Vec3::UnitZ(), 0.2, 0.1, 2.0);
  const ConvexDistanceResult caps = convex_prism_distance(a, next);
  ASSERT_TRUE(caps.ok);
  EXPECT_NEAR(caps.distance, 0.2, 1e-9);
  EXPECT_NEAR(caps.point_a.x(), 1.0, 1e-9);
  EXPECT_NEAR(caps.point_b.x(), 1.2, 1e-9);
}

TEST(ConvexPrismDistance, RotatedSuperellipsePrismsAgreeWithDenseSampling) {
  // n = 4 prisms, both rolled about their axes and crossing at 60°.
  const Vec3 axis_b = Vec3(std::cos(std::numbers::pi / 3.0), std::sin(std::numbers::pi / 3.0), 0.1);
  const std::array<std::pair<PrismGeometry, PrismGeometry>, 2> cases{{
      {prism(Vec3(-0.4, 0.0, 0.0), Vec3(0.4, 0.05, 0.0), Vec3(0.0, 0.5, 1.0), 0.2, 0.1, 4.0),
       prism(Vec3(0.0, 0.0, 0.42) - 0.4 * axis_b, Vec3(0.0, 0.0, 0.42) + 0.4 * axis_b,
             Vec3(0.3, -0.2, 1.0), 0.15, 0.08, 4.0)},
      {prism(Vec3(-0.3, 0.1, 0.0), Vec3(0.3, -0.1, 0.05), Vec3(1.0, 1.0, 1.0), 0.12, 0.1, 4.0),
       prism(Vec3(0.1, -0.3, 0.35), Vec3(-0.1, 0.3, 0.3), Vec3(-1.0, 0.2, 0.4), 0.1, 0.05, 4.0)},
  }};
  for (const auto& [a, b] : cases) {
    const ConvexDistanceResult exact = convex_prism_distance(a, b);
    ASSERT_TRUE(exact.ok);
    ASSERT_TRUE(exact.separated);
    EXPECT_LE(exact.distance - exact.lower_bound, 1e-9);
    EXPECT_GE(exact.distance - exact.lower_bound, -1e-12);
    const SampledDistanceResult sampled = dense_sampled_distance(a, b, 96, 4);
    // Samples lie on the bodies: never closer than the exact distance, and the
    // global grid is within the sum of the covering radii of it.
    EXPECT_GE(sampled.coarse_distance, exact.distance - 1e-9);
    EXPECT_LE(sampled.coarse_distance - exact.distance,
              sampled.covering_radius_a + sampled.covering_radius_b);
    EXPECT_GE(sampled.distance, exact.distance - 1e-9);
    EXPECT_LT(sampled.distance - exact.distance, 1e-6);
    EXPECT_LT((sampled.point_a - exact.point_a).norm(), 1e-3);
    EXPECT_LT((sampled.point_b - exact.point_b).norm(), 1e-3);
  }
}

TEST(ConvexPrismDistance, PenetrationDepthOfCrossingPrismsByEpa) {
  // Centre lines 0.15 apart along z, vertical semi-axis b = 0.1: depth 0.05 along z,
  // for circles (R = 0.1) and for n = 4 sections with a = 0.2 horizontal.
  for (const auto& [a_axis, n] : {std::pair{0.1, 2.0}, std::pair{0.2, 4.0}}) {
    const PrismGeometry a =
        prism(Vec3(-1.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3::UnitZ(), a_axis, 0.1, n);
    const PrismGeometry b =
        prism(Vec3(0.0, -1.0, 0.15), Vec3(0.0, 1.0, 0.15), Vec3::UnitZ(), a_axis, 0.1, n);
    const ConvexDistanceResult result = convex_prism_distance(a, b);
    ASSERT_TRUE(result.ok);
    EXPECT_FALSE(result.separated);
    EXPECT_NEAR(result.distance, -0.05, 1e-9) << "n = " << n;
    // A looser tolerance gives a looser but still bounded depth.
    const ConvexDistanceResult loose = convex_prism_distance(a, b, 1e-6);
    ASSERT_TRUE(loose.ok);
    EXPECT_NEAR(loose.distance, -0.05, 1e-5) << "n = " << n;
  }
}

TEST(ConvexPrismDistance, RejectsInvalidSections) {
  const PrismGeometry good = prism(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitZ(), 0.2, 0.1, 2.0);
  PrismGeometry bad = good;
  bad.n = 1.5;
  EXPECT_THROW(convex_prism_distance(good, bad), std::invalid_argument);
  bad = good;
  bad.a = 0.0;
  EXPECT_THROW(convex_prism_distance(bad, good), std::invalid_argument);
  EXPECT_THROW(dense_sampled_distance(good, good, 2), std::invalid_argument);
}

}  // namespace
}  // namespace bc
