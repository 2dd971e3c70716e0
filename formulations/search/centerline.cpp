#include "formulations/search/centerline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bc {
namespace {

double clamp_unit(double v) { return std::clamp(v, -1.0, 1.0); }

}  // namespace

std::string_view to_string(EquivalentRadius rule) {
  switch (rule) {
    case EquivalentRadius::min: return "min";
    case EquivalentRadius::max: return "max";
    case EquivalentRadius::area: return "area";
  }
  return "min";
}

double equivalent_radius(const SuperellipseSection& section, EquivalentRadius rule) {
  switch (rule) {
    case EquivalentRadius::min: return std::min(section.a(), section.b());
    case EquivalentRadius::max: return std::max(section.a(), section.b());
    case EquivalentRadius::area: {
      // Geometric area of the superellipse (not an overridden stiffness constant):
      // A = 4 a b Γ(1 + 1/n)² / Γ(1 + 2/n)   ((2.15)).
      const double n = section.n();
      const double area = 4.0 * section.a() * section.b() *
                          std::pow(std::tgamma(1.0 + 1.0 / n), 2) / std::tgamma(1.0 + 2.0 / n);
      return std::sqrt(area / std::numbers::pi);
    }
  }
  return std::min(section.a(), section.b());
}

bool is_circular(const SuperellipseSection& section) {
  return section.a() == section.b() && section.n() == 2.0;
}

Eigen::Vector2d chord_closest_parameters(const Vec3& a0, const Vec3& a1, const Vec3& b0,
                                         const Vec3& b1) {
  const Vec3 mid_a = 0.5 * (a0 + a1);
  const Vec3 half_a = 0.5 * (a1 - a0);
  const Vec3 mid_b = 0.5 * (b0 + b1);
  const Vec3 half_b = 0.5 * (b1 - b0);
  // Minimize |w0 + s h_A − t h_B|² over s, t ∈ [−1, 1].
  const Vec3 w0 = mid_a - mid_b;
  const double aa = half_a.squaredNorm();
  const double ab = half_a.dot(half_b);
  const double bb = half_b.squaredNorm();
  const double da = half_a.dot(w0);
  const double db = half_b.dot(w0);
  const double denominator = aa * bb - ab * ab;
  double s = 0.0;
  double t = 0.0;
  if (denominator > 1e-12 * aa * bb) {
    s = clamp_unit((ab * db - bb * da) / denominator);
    t = (ab * s + db) / bb;
    if (t < -1.0 || t > 1.0) {
      t = clamp_unit(t);
      s = clamp_unit((ab * t - da) / aa);
    }
  } else {
    // Parallel chords: middle of the overlap of B's projection onto A.
    const double s1 = (-da - ab) / aa;
    const double s2 = (-da + ab) / aa;
    const double lo = std::max(-1.0, std::min(s1, s2));
    const double hi = std::min(1.0, std::max(s1, s2));
    s = lo <= hi ? 0.5 * (lo + hi) : (std::max(s1, s2) < -1.0 ? -1.0 : 1.0);
    t = clamp_unit((ab * s + db) / bb);
  }
  return Eigen::Vector2d(s, t);
}

}  // namespace bc
