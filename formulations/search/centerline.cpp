#include "formulations/search/centerline.hpp"

#include <algorithm>

namespace bc {
namespace {

double clamp_unit(double v) { return std::clamp(v, -1.0, 1.0); }

}  // namespace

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
