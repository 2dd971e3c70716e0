#include "formulations/search/convex_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <ccd/ccd.h>
#include <ccd/vec3.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk_libccd.h>

namespace bc {
namespace {

void check_prism(const PrismGeometry& prism, const char* which) {
  if (!(prism.a > 0.0) || !(prism.b > 0.0) || !(prism.n >= 2.0) || !std::isfinite(prism.a) ||
      !std::isfinite(prism.b) || !std::isfinite(prism.n)) {
    throw std::invalid_argument(
        std::string("convex prism ") + which +
        ": need a > 0, b > 0 [m] and n >= 2, got a = " + std::to_string(prism.a) +
        ", b = " + std::to_string(prism.b) + ", n = " + std::to_string(prism.n));
  }
}

// libccd support callback: obj is a PrismGeometry.
void prism_support_for_ccd(const void* obj, const ccd_vec3_t* direction, ccd_vec3_t* support) {
  const auto* prism = static_cast<const PrismGeometry*>(obj);
  const Vec3 point = prism_support(*prism, Vec3(direction->v[0], direction->v[1], direction->v[2]));
  ccdVec3Set(support, point.x(), point.y(), point.z());
}

// Separated bodies: the distance is the largest separation
//   f(v) = v·s_B(−v) − v·s_A(v) = −(h_A(v) + h_B(−v))   over unit v,
// whose gradient is w(v) = s_B(−v) − s_A(v) (Danskin). Starting from GJK's
// direction, ascent on the sphere: v ← normalize(v + t (w − (w·v) v)), from the
// fixed-point step t = 1/(w·v) (which gives v ← w/|w|) and halving t until f grows.
// Every support pair gives points of the bodies, hence the upper bound |w|; f is
// the certified lower bound. Stops when the bracket is below 1e-15 relative.
void polish_separation(const PrismGeometry& a, const PrismGeometry& b,
                       ConvexDistanceResult& result) {
  constexpr int kMaxIterations = 200;
  constexpr int kMaxHalvings = 40;
  Vec3 gap = result.point_b - result.point_a;
  if (!(gap.norm() > 0.0)) return;
  Vec3 v = gap.normalized();
  const auto separation = [&](const Vec3& direction, Vec3& on_a, Vec3& on_b) {
    on_a = prism_support(a, direction);
    on_b = prism_support(b, -direction);
    return direction.dot(on_b - on_a);
  };
  Vec3 on_a, on_b;
  double lower = separation(v, on_a, on_b);
  const auto record_upper = [&](const Vec3& pa, const Vec3& pb) {
    const double length = (pb - pa).norm();
    if (length < result.distance) {
      result.distance = length;
      result.point_a = pa;
      result.point_b = pb;
    }
  };
  record_upper(on_a, on_b);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    if (result.distance - lower <= 1e-15 * std::max(1.0, result.distance)) break;
    const Vec3 w = on_b - on_a;
    const double along = w.dot(v);
    if (!(along > 0.0)) break;
    const Vec3 tangential = w - along * v;
    double step = 1.0 / along;
    bool improved = false;
    for (int halving = 0; halving < kMaxHalvings && !improved; ++halving, step *= 0.5) {
      const Vec3 trial = (v + step * tangential).normalized();
      Vec3 trial_a, trial_b;
      const double trial_lower = separation(trial, trial_a, trial_b);
      record_upper(trial_a, trial_b);
      if (trial_lower > lower) {
        v = trial;
        lower = trial_lower;
        on_a = trial_a;
        on_b = trial_b;
        improved = true;
      }
    }
    if (!improved) break;
  }
  result.lower_bound = lower;
}

}  // namespace

Eigen::Vector2d superellipse_support(double a, double b, double n, double dx, double dy) {
  const double g1 = a * dx;
  const double g2 = b * dy;
  const double largest = std::max(std::abs(g1), std::abs(g2));
  if (!(largest > 0.0)) return Eigen::Vector2d::Zero();
  const double p = n / (n - 1.0);    // dual exponent
  const double q = 1.0 / (n - 1.0);  // p − 1
  const double r1 = std::abs(g1) / largest;
  const double r2 = std::abs(g2) / largest;
  const double norm_p = std::pow(std::pow(r1, p) + std::pow(r2, p), 1.0 / p);
  const double scale = std::pow(norm_p, q);
  const double u = std::copysign(std::pow(r1, q) / scale, g1);
  const double v = std::copysign(std::pow(r2, q) / scale, g2);
  return Eigen::Vector2d(a * u, b * v);
}

Eigen::Vector2d superellipse_boundary(double a, double b, double n, double theta) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double rho = std::pow(std::pow(std::abs(c), n) + std::pow(std::abs(s), n), -1.0 / n);
  return Eigen::Vector2d(rho * a * c, rho * b * s);
}

Vec3 prism_support(const PrismGeometry& prism, const Vec3& direction) {
  const Eigen::Vector2d in_plane =
      superellipse_support(prism.a, prism.b, prism.n, prism.rotation.col(0).dot(direction),
                           prism.rotation.col(1).dot(direction));
  const Vec3& centre = direction.dot(prism.end - prism.start) > 0.0 ? prism.end : prism.start;
  return centre + prism.rotation.col(0) * in_plane.x() + prism.rotation.col(1) * in_plane.y();
}

ConvexDistanceResult convex_prism_distance(const PrismGeometry& a, const PrismGeometry& b,
                                           double tolerance) {
  check_prism(a, "A");
  check_prism(b, "B");
  constexpr unsigned int kMaxIterations = 1000;
  // The detail API takes non-const object pointers; hand it copies.
  PrismGeometry body_a = a;
  PrismGeometry body_b = b;
  double distance = 0.0;
  fcl::Vector3d point_a = fcl::Vector3d::Zero();
  fcl::Vector3d point_b = fcl::Vector3d::Zero();
  const bool separated = fcl::detail::GJKSignedDistance<double>(
      &body_a, &prism_support_for_ccd, &body_b, &prism_support_for_ccd, kMaxIterations, tolerance,
      &distance, &point_a, &point_b);

  ConvexDistanceResult result;
  result.separated = separated;
  result.distance = distance;
  result.point_a = point_a;
  result.point_b = point_b;
  // Both GJK (iteration cap) and EPA report failure as exactly −1; a true depth of
  // 1 is recognized by its witness points being 1 apart.
  const bool failure_code =
      distance == -1.0 && std::abs((point_a - point_b).norm() - 1.0) > 1e3 * tolerance;
  result.ok = std::isfinite(distance) && !failure_code;
  if (result.ok && separated) polish_separation(a, b, result);
  return result;
}

}  // namespace bc
