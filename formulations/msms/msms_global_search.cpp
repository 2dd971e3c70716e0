#include "formulations/msms/msms_global_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace bc {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kPlaneIterations = 12;     // Newton on y₃(ζ) = 0, (4.23)
constexpr int kBoundarySamples = 16;     // θ samples before the 1-D Newton, (4.23)
constexpr int kBoundaryIterations = 12;  // 1-D Newton on ½|y − c(θ)|²

// Clamped closest points of the segments x_A(s), x_B(t), s, t ∈ [−1, 1] (chords of
// the end nodes). Parallel segments: the middle of the overlap of their projections.
Eigen::Vector2d segment_closest_parameters(const ElementSurfaceNodes& a,
                                           const ElementSurfaceNodes& b) {
  const Vec3 ca = 0.5 * (a.position[0] + a.position[1]);
  const Vec3 cb = 0.5 * (b.position[0] + b.position[1]);
  const Vec3 ha = 0.5 * (a.position[1] - a.position[0]);
  const Vec3 hb = 0.5 * (b.position[1] - b.position[0]);
  const Vec3 w = ca - cb;
  const double aa = ha.squaredNorm(), bb = hb.squaredNorm(), ab = ha.dot(hb);
  const double da = ha.dot(w), db = hb.dot(w);
  const double det = aa * bb - ab * ab;
  double s = 0.0;
  if (det > 1e-12 * aa * bb) {
    s = std::clamp((ab * db - bb * da) / det, -1.0, 1.0);
  } else {
    // B's ends projected on A's parameter: the overlap's middle.
    const double t0 = std::clamp((-da - ab) / aa, -1.0, 1.0);
    const double t1 = std::clamp((-da + ab) / aa, -1.0, 1.0);
    s = 0.5 * (t0 + t1);
  }
  double t = std::clamp((ab * s + db) / bb, -1.0, 1.0);
  s = std::clamp((ab * t - da) / aa, -1.0, 1.0);
  return {s, t};
}

}  // namespace

SurfaceProjection project_on_surface(const BeamSurface& surface, const Vec3& p, double zeta_limit) {
  const Vec3 half = 0.5 * (surface.axis_point(1.0) - surface.axis_point(-1.0));
  const Vec3 middle = surface.axis_point(0.0);
  const Mat3 frame_slope = 0.5 * (surface.rotation(1) - surface.rotation(0));
  double zeta = std::clamp((p - middle).dot(half) / half.squaredNorm(), -zeta_limit, zeta_limit);
  // The section plane through p: y₃(ζ) = 0 with p − x(ζ) = Q(ζ) y, (4.23).
  Vec3 y = Vec3::Zero();
  bool plane_found = false;
  for (int it = 0; it < kPlaneIterations; ++it) {
    const Eigen::PartialPivLU<Mat3> lu(surface.interpolated_frame(zeta));
    y = lu.solve(p - surface.axis_point(zeta));
    const Vec3 dy = -lu.solve(frame_slope * y + surface.axis_tangent(zeta));
    if (std::abs(y[2]) <= 1e-14 * half.norm()) {
      plane_found = true;
      break;
    }
    if (!(std::abs(dy[2]) > 0.0)) break;
    const double next = std::clamp(zeta - y[2] / dy[2], -zeta_limit, zeta_limit);
    if (next == zeta) break;  // clamped at an end: p lies beyond it
    zeta = next;
  }
  if (!plane_found) {
    y = surface.interpolated_frame(zeta).partialPivLu().solve(p - surface.axis_point(zeta));
    plane_found = std::abs(y[2]) <= 1e-9 * half.norm();
  }
  // Closest boundary point of the section: samples, then Newton on ½|y − c(θ)|².
  const SuperellipseSection& section = surface.section();
  const double a = section.a(), b = section.b(), n = section.n();
  const Eigen::Vector3d y_plane(y[0], y[1], 0.0);
  // c(θ) alone (3.2) for the samples and the line search: no derivatives needed.
  const auto distance2 = [&](double theta) {
    const double cos_t = std::cos(theta), sin_t = std::sin(theta);
    const double rho =
        std::pow(std::pow(std::abs(cos_t), n) + std::pow(std::abs(sin_t), n), -1.0 / n);
    return std::pow(y[0] - rho * a * cos_t, 2) + std::pow(y[1] - rho * b * sin_t, 2);
  };
  double theta = wrap_angle(std::atan2(y[1] / b, y[0] / a));
  double best = distance2(theta);
  for (int k = 0; k < kBoundarySamples; ++k) {
    const double candidate = kTwoPi * k / kBoundarySamples;
    const double value = distance2(candidate);
    if (value < best) {
      best = value;
      theta = candidate;
    }
  }
  for (int it = 0; it < kBoundaryIterations; ++it) {
    const SectionPoint c = section.point(theta);
    const Eigen::Vector3d offset = y_plane - c.c;
    const double slope = -offset.dot(c.c1);
    const double curvature = c.c1.squaredNorm() - offset.dot(c.c2);
    double step = curvature > 0.0 ? -slope / curvature : -slope / c.c1.squaredNorm();
    step = std::clamp(step, -0.25, 0.25);
    if (std::abs(step) <= 1e-15) break;
    double next = wrap_angle(theta + step);
    double value = distance2(next);
    for (int halving = 0; halving < 20 && value > best; ++halving) {
      step *= 0.5;
      next = wrap_angle(theta + step);
      value = distance2(next);
    }
    if (value > best) break;
    theta = next;
    best = value;
  }
  SurfaceProjection projection;
  projection.zeta = zeta;
  projection.theta = theta;
  projection.inside =
      plane_found && std::pow(std::abs(y[0] / a), n) + std::pow(std::abs(y[1] / b), n) < 1.0;
  const double distance = (p - surface.position(zeta, theta)).norm();
  projection.signed_distance = projection.inside ? -distance : distance;
  return projection;
}

MsmsGlobalStart msms_global_start(const BeamSurface& a, const BeamSurface& b, double zeta_limit,
                                  const BoxMinimizerOptions& options) {
  const auto phi = [&](std::span<const double> x) {
    return project_on_surface(b, a.position(x[0], x[1]), zeta_limit).signed_distance;
  };
  const std::array<double, 2> lower{-zeta_limit, 0.0};
  const std::array<double, 2> upper{zeta_limit, kTwoPi};
  const BoxMinimum minimum = minimize_on_box(phi, lower, upper, options);
  MsmsGlobalStart start;
  start.evaluations = minimum.evaluations;
  start.found = minimum.found;
  if (!minimum.found) return start;
  const SurfaceProjection projection =
      project_on_surface(b, a.position(minimum.x[0], minimum.x[1]), zeta_limit);
  start.c =
      Eigen::Vector4d(minimum.x[0], wrap_angle(minimum.x[1]), projection.zeta, projection.theta);
  start.signed_distance = projection.signed_distance;
  return start;
}

bool needs_msms_global_search(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                              const MsmsLocalSolution& solution) {
  bool distrusted = false;
  switch (solution.status) {
    case LocalStatus::not_converged:
    case LocalStatus::intersection_root: distrusted = true; break;
    case LocalStatus::near_parallel:
      distrusted =
          !solution.residual_converged || !(solution.normal_a.dot(solution.normal_b) < 0.0);
      break;
    default: return false;
  }
  // The MS-MS surfaces lie inside the capsules of radius R around the chords: if those
  // do not overlap, the pair cannot penetrate and no solution can make it act.
  const Eigen::Vector2d st = segment_closest_parameters(a, b);
  const Vec3 xa = 0.5 * (1.0 - st[0]) * a.position[0] + 0.5 * (1.0 + st[0]) * a.position[1];
  const Vec3 xb = 0.5 * (1.0 - st[1]) * b.position[0] + 0.5 * (1.0 + st[1]) * b.position[1];
  return distrusted &&
         (xa - xb).norm() < a.section->bounding_radius() + b.section->bounding_radius();
}

}  // namespace bc
