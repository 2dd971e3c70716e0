#include "tests/support/dense_sampling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace bc::test_support {
namespace {

void check_prism(const PrismGeometry& prism, const char* which) {
  if (!(prism.a > 0.0) || !(prism.b > 0.0) || !(prism.n >= 2.0)) {
    throw std::invalid_argument(std::string("sampled prism ") + which +
                                ": need a > 0, b > 0 [m] and n >= 2");
  }
}

// ---- dense sampling -------------------------------------------------------

enum class PatchKind { lateral, start_cap, end_cap };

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

}  // namespace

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

}  // namespace bc::test_support
