// Finite rotations by Rodrigues parameters (docs/formulation.md §1, (1.1)–(1.7)).
//
// The Rodrigues vector α = 2 tan(φ/2) e describes a rotation of angle φ about the
// unit axis e. With h(α) = 4 / (4 + α·α) (1.1):
//   Q(α) = I + h (skew(α) + ½ skew(α)²)        rotation tensor, no trigonometry (1.2)
//   Ξ(α) = h (I + ½ skew(α))                    spatial spin ω = Ξ(α) α̇        (1.3)
// and δ(Q(α) v) = −skew(Q(α) v) Ξ(α) δα (1.4). Useful identity: Q(α)ᵀ Ξ(α) = Ξ(α)ᵀ
// (1.3). Second derivative of w·Q(α)v: (1.5); inverse maps α(R), φ e(R): (1.6).
// The updated-Lagrangian update of a node is Q = Q(α) Q⁰ (1.7).
//
// All functions are inline, allocation-free, fixed-size Eigen. Angles in radians.
#pragma once

#include <Eigen/Dense>

#include <cmath>

namespace bc {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// skew(v) w = v × w.
inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// Axial vector of the skew-symmetric part of W: axial(skew(v)) = v.
inline Vec3 axial(const Mat3& w) {
  return 0.5 * Vec3(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1));
}

/// h(α) = 4 / (4 + α·α).
inline double rodrigues_h(const Vec3& alpha) { return 4.0 / (4.0 + alpha.squaredNorm()); }

/// Q(α) = I + h (skew α + ½ skew(α)²).
inline Mat3 rodrigues_rotation(const Vec3& alpha) {
  const Mat3 a = skew(alpha);
  return Mat3::Identity() + rodrigues_h(alpha) * (a + 0.5 * a * a);
}

/// Ξ(α) = h (I + ½ skew α).
inline Mat3 rodrigues_xi(const Vec3& alpha) {
  return rodrigues_h(alpha) * (Mat3::Identity() + 0.5 * skew(alpha));
}

/// ∂(Q(α) v)/∂α = −skew(Q(α) v) Ξ(α)   (3×3).
inline Mat3 rotated_vector_jacobian(const Vec3& alpha, const Vec3& v) {
  return -skew(rodrigues_rotation(alpha) * v) * rodrigues_xi(alpha);
}

/// ∂²(w · Q(α) v)/∂α²  (symmetric 3×3), for fixed vectors v and w.
///
/// Derivation: Q(α)v = v + h p with p = α×v + ½ α (α·v) − ½ v |α|², so
///   ∇(w·p)  = v×w + ½(α·v) w + ½(α·w) v − (v·w) α
///   ∇²(w·p) = ½ (w vᵀ + v wᵀ) − (v·w) I
///   ∇h = −½ h² α,   ∇²h = −½ h² I + ½ h³ α αᵀ
/// and the product rule gives h ∇²(w·p) + ∇h ∇(w·p)ᵀ + ∇(w·p) ∇hᵀ + (w·p) ∇²h.
inline Mat3 rotated_vector_hessian(const Vec3& alpha, const Vec3& v, const Vec3& w) {
  const double h = rodrigues_h(alpha);
  const double av = alpha.dot(v);
  const double aw = alpha.dot(w);
  const double vw = v.dot(w);
  const double a2 = alpha.squaredNorm();
  const double wp = w.dot(alpha.cross(v)) + 0.5 * aw * av - 0.5 * vw * a2;
  const Vec3 grad_wp = v.cross(w) + 0.5 * av * w + 0.5 * aw * v - vw * alpha;
  const Vec3 grad_h = -0.5 * h * h * alpha;
  Mat3 hess_wp = 0.5 * (w * v.transpose() + v * w.transpose());
  hess_wp.diagonal().array() -= vw;
  Mat3 hess_h = 0.5 * h * h * h * alpha * alpha.transpose();
  hess_h.diagonal().array() -= 0.5 * h * h;
  return h * hess_wp + grad_h * grad_wp.transpose() + grad_wp * grad_h.transpose() + wp * hess_h;
}

/// Rotation of angle `angle` about the unit vector `axis` (Euler–Rodrigues formula).
inline Mat3 rotation_about_axis(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// Rotation from a rotation vector φ e (|φ e| = angle in radians).
inline Mat3 rotation_from_vector(const Vec3& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

/// Rotation vector φ e of R with φ ∈ [0, π] (via a unit quaternion, stable everywhere).
inline Vec3 rotation_vector_from_matrix(const Mat3& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  const double s = q.vec().norm();
  if (s < 1e-300) return Vec3::Zero();
  const double angle = 2.0 * std::atan2(s, q.w());
  return angle / s * q.vec();
}

/// Rodrigues vector α = 2 tan(φ/2) e of R; requires φ < π (the rotation of one
/// updated-Lagrangian step). Uses α = 2 q_vec / q_w of the unit quaternion.
inline Vec3 rodrigues_from_matrix(const Mat3& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return 2.0 / q.w() * q.vec();
}

}  // namespace bc
