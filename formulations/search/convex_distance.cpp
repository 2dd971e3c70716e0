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

// ---- dense sampling -------------------------------------------------------

enum class PatchKind { lateral, start_cap, end_cap };
constexpr std::array<PatchKind, 3> kPatchKinds{PatchKind::lateral, PatchKind::start_cap,
                                               PatchKind::end_cap};

// Surface point of a patch: u ∈ [0, 1] is the axial parameter t (lateral) or the
// radial scale s (caps), v = θ.
Vec3 patch_point(const PrismGeometry& prism, PatchKind kind, double u, double v) {
  const Eigen::Vector2d c = superellipse_boundary(prism.a, prism.b, prism.n, v);
  const Vec3 in_plane = prism.rotation.col(0) * c.x() + prism.rotation.col(1) * c.y();
  switch (kind) {
    case PatchKind::lateral: return prism.start + u * (prism.end - prism.start) + in_plane;
    case PatchKind::start_cap: return prism.start + u * in_plane;
    case PatchKind::end_cap: return prism.end + u * in_plane;
  }
  return prism.start;
}

struct Window {
  PatchKind kind = PatchKind::lateral;
  double u0 = 0.0, u1 = 1.0;  // closed range, u_count points
  double v0 = 0.0, v1 = 2.0 * std::numbers::pi;
  int u_count = 2;
  int v_count = 2;
  bool v_periodic = true;  // v1 excluded (same point as v0)
  double u_at(int i) const { return u_count == 1 ? u0 : u0 + (u1 - u0) * i / (u_count - 1); }
  double v_at(int j) const {
    const int intervals = v_periodic ? v_count : v_count - 1;
    return v0 + (v1 - v0) * j / intervals;
  }
  double u_step() const { return u_count == 1 ? 0.0 : (u1 - u0) / (u_count - 1); }
  double v_step() const { return (v1 - v0) / (v_periodic ? v_count : v_count - 1); }
};

struct Sample {
  Vec3 point;
  PatchKind kind;
  double u, v;
  double u_step, v_step;
};

void append_samples(const PrismGeometry& prism, const Window& window, std::vector<Sample>& out) {
  for (int i = 0; i < window.u_count; ++i) {
    const double u = window.u_at(i);
    for (int j = 0; j < window.v_count; ++j) {
      const double v = window.v_at(j);
      out.push_back(Sample{patch_point(prism, window.kind, u, v), window.kind, u, v,
                           window.u_step(), window.v_step()});
    }
  }
}

// Arc length of the section boundary between consecutive global θ samples (the
// largest), by 32 chords per interval and a 1 % allowance for the chords' deficit.
double largest_boundary_arc(const PrismGeometry& prism, int samples) {
  constexpr int kChords = 32;
  double largest = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double theta0 = 2.0 * std::numbers::pi * k / samples;
    const double dtheta = 2.0 * std::numbers::pi / samples / kChords;
    double arc = 0.0;
    Eigen::Vector2d previous = superellipse_boundary(prism.a, prism.b, prism.n, theta0);
    for (int s = 1; s <= kChords; ++s) {
      const Eigen::Vector2d next =
          superellipse_boundary(prism.a, prism.b, prism.n, theta0 + s * dtheta);
      arc += (next - previous).norm();
      previous = next;
    }
    largest = std::max(largest, arc);
  }
  return 1.01 * largest;
}

struct GlobalGrid {
  std::vector<Sample> samples;
  double covering_radius = 0.0;
};

GlobalGrid global_grid(const PrismGeometry& prism, int samples) {
  const double arc = largest_boundary_arc(prism, samples);
  double largest_radius = 0.0;
  for (int k = 0; k < samples; ++k) {
    largest_radius = std::max(
        largest_radius,
        superellipse_boundary(prism.a, prism.b, prism.n, 2.0 * std::numbers::pi * k / samples)
            .norm());
  }
  largest_radius += arc;  // the boundary between samples is within one arc of a sample
  const double length = (prism.end - prism.start).norm();
  const int axial_intervals = std::max(1, static_cast<int>(std::ceil(length / arc)));
  const int radial_intervals = std::max(1, static_cast<int>(std::ceil(largest_radius / arc)));

  GlobalGrid grid;
  Window lateral{PatchKind::lateral,  0.0,     1.0, 0.0, 2.0 * std::numbers::pi,
                 axial_intervals + 1, samples, true};
  append_samples(prism, lateral, grid.samples);
  for (const PatchKind cap : {PatchKind::start_cap, PatchKind::end_cap}) {
    Window window{cap, 0.0, 1.0, 0.0, 2.0 * std::numbers::pi, radial_intervals + 1, samples, true};
    append_samples(prism, window, grid.samples);
  }
  // A point of a cell reaches a corner along the u direction (≤ half a step) then
  // along the v direction (≤ half an arc: the caps' inner rings are shorter).
  const double axial_step = length / axial_intervals;
  const double radial_step = largest_radius / radial_intervals;
  grid.covering_radius = 0.5 * std::max(axial_step, radial_step) + 0.5 * arc;
  return grid;
}

struct ClosestSamples {
  double distance = std::numeric_limits<double>::infinity();
  Sample a{}, b{};
};

ClosestSamples closest_samples(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  ClosestSamples best;
  double best_squared = std::numeric_limits<double>::infinity();
  for (const Sample& sa : a) {
    for (const Sample& sb : b) {
      const double squared = (sa.point - sb.point).squaredNorm();
      if (squared < best_squared) {
        best_squared = squared;
        best.a = sa;
        best.b = sb;
      }
    }
  }
  best.distance = std::sqrt(best_squared);
  return best;
}

// A 21 × 21 grid over ±2 cells around a sample, u clamped to [0, 1].
Window zoom_window(const Sample& sample) {
  constexpr int kPoints = 21;
  Window window;
  window.kind = sample.kind;
  window.u0 = std::max(0.0, sample.u - 2.0 * sample.u_step);
  window.u1 = std::min(1.0, sample.u + 2.0 * sample.u_step);
  window.v0 = sample.v - 2.0 * sample.v_step;
  window.v1 = sample.v + 2.0 * sample.v_step;
  window.u_count = window.u1 > window.u0 ? kPoints : 1;
  window.v_count = kPoints;
  window.v_periodic = false;
  return window;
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

SampledDistanceResult dense_sampled_distance(const PrismGeometry& a, const PrismGeometry& b,
                                             int samples, int refinements) {
  check_prism(a, "A");
  check_prism(b, "B");
  if (samples < 4) {
    throw std::invalid_argument(
        "dense_sampled_distance: need at least 4 samples around the section, got " +
        std::to_string(samples));
  }
  const GlobalGrid grid_a = global_grid(a, samples);
  const GlobalGrid grid_b = global_grid(b, samples);
  ClosestSamples best = closest_samples(grid_a.samples, grid_b.samples);

  SampledDistanceResult result;
  result.coarse_distance = best.distance;
  result.covering_radius_a = grid_a.covering_radius;
  result.covering_radius_b = grid_b.covering_radius;
  std::vector<Sample> local_a, local_b;
  for (int level = 0; level < refinements; ++level) {
    local_a.clear();
    local_b.clear();
    append_samples(a, zoom_window(best.a), local_a);
    append_samples(b, zoom_window(best.b), local_b);
    const ClosestSamples refined = closest_samples(local_a, local_b);
    if (refined.distance <= best.distance) best = refined;
  }
  result.distance = best.distance;
  result.point_a = best.a.point;
  result.point_b = best.b.point;
  return result;
}

}  // namespace bc
