// Element surface Γ(ζ, θ) and its derivatives (docs/formulation.md (3.6)–(3.11)); see
// beam_surface.hpp.
#include "formulations/msms/beam_surface.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bc {

namespace {

constexpr double shape_1(double zeta) { return 0.5 * (1.0 - zeta); }
constexpr double shape_2(double zeta) { return 0.5 * (1.0 + zeta); }

// The axis weights of node i at ζ and their first two ζ-derivatives: position weights
// p_i (N_i, or the Hermite values H_i) and director weights t_i (0, or L T_i), (3.13).
struct AxisWeights {
  double p[2], dp[2], ddp[2];
  double t[2], dt[2], ddt[2];
};

AxisWeights axis_weights(double zeta, double hermite_length) {
  AxisWeights w{};
  if (hermite_length <= 0.0) {
    w.p[0] = shape_1(zeta);
    w.p[1] = shape_2(zeta);
    w.dp[0] = -0.5;
    w.dp[1] = 0.5;
    return w;
  }
  // Cubic Hermite on s = (1 + ζ)/2 ∈ [0, 1]; d/dζ = ½ d/ds. The director terms are
  // scaled by L so that dx/ds = L d_i at the ends (dx/dζ = (L/2) d_i).
  const double s = 0.5 * (1.0 + zeta);
  const double l = hermite_length;
  w.p[0] = 2.0 * s * s * s - 3.0 * s * s + 1.0;
  w.p[1] = -2.0 * s * s * s + 3.0 * s * s;
  w.t[0] = l * (s * s * s - 2.0 * s * s + s);
  w.t[1] = l * (s * s * s - s * s);
  w.dp[0] = 0.5 * (6.0 * s * s - 6.0 * s);
  w.dp[1] = -w.dp[0];
  w.dt[0] = 0.5 * l * (3.0 * s * s - 4.0 * s + 1.0);
  w.dt[1] = 0.5 * l * (3.0 * s * s - 2.0 * s);
  w.ddp[0] = 0.25 * (12.0 * s - 6.0);
  w.ddp[1] = -w.ddp[0];
  w.ddt[0] = 0.25 * l * (6.0 * s - 4.0);
  w.ddt[1] = 0.25 * l * (6.0 * s - 2.0);
  return w;
}

const Vec3 kAxisDirection = Vec3::UnitZ();  // e3 in the section frame

}  // namespace

double wrap_angle(double theta) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = theta - two_pi * std::floor(theta / two_pi);
  if (wrapped >= two_pi) wrapped -= two_pi;
  return wrapped;
}

BeamSurface::BeamSurface(const ElementSurfaceNodes& nodes) : nodes_(nodes) {
  if (nodes.section == nullptr) {
    throw std::invalid_argument("BeamSurface: ElementSurfaceNodes::section is null");
  }
  for (int i = 0; i < 2; ++i) {
    rotation_[i] = rodrigues_rotation(nodes.alpha[i]) * nodes.rotation_converged[i];
    xi_[i] = rodrigues_xi(nodes.alpha[i]);
  }
}

Mat3 BeamSurface::interpolated_frame(double zeta) const {
  return shape_1(zeta) * rotation_[0] + shape_2(zeta) * rotation_[1];
}

Vec3 BeamSurface::axis_combination(const double (&position_weights)[2],
                                   const double (&director_weights)[2]) const {
  Vec3 x = Vec3::Zero();
  for (int i = 0; i < 2; ++i) {
    x += position_weights[i] * nodes_.position[i] + director_weights[i] * rotation_[i].col(2);
  }
  return x;
}

Vec3 BeamSurface::axis_point(double zeta) const {
  const AxisWeights w = axis_weights(zeta, nodes_.hermite_length);
  return axis_combination(w.p, w.t);
}

Vec3 BeamSurface::axis_tangent(double zeta) const {
  const AxisWeights w = axis_weights(zeta, nodes_.hermite_length);
  return axis_combination(w.dp, w.dt);
}

Vec3 BeamSurface::position(double zeta, double theta) const {
  const SectionPoint c = nodes_.section->point(theta);
  return axis_point(zeta) + interpolated_frame(zeta) * c.c;
}

SurfacePoint BeamSurface::evaluate(double zeta, double theta) const {
  return evaluate(zeta, theta, nodes_.section->point(theta));
}

SurfacePoint BeamSurface::evaluate(double zeta, double theta, const SectionPoint& section) const {
  SurfacePoint p;
  p.zeta = zeta;
  p.theta = theta;
  p.section = section;
  const double n1 = shape_1(zeta);
  const double n2 = shape_2(zeta);
  const Vec3 r1c = rotation_[0] * p.section.c;
  const Vec3 r2c = rotation_[1] * p.section.c;
  const Vec3 r1c1 = rotation_[0] * p.section.c1;
  const Vec3 r2c1 = rotation_[1] * p.section.c1;
  const AxisWeights w = axis_weights(zeta, nodes_.hermite_length);
  p.axis_point = axis_combination(w.p, w.t);
  p.d_zeta_zeta = axis_combination(w.ddp, w.ddt);
  p.position = p.axis_point + n1 * r1c + n2 * r2c;
  p.d_zeta = axis_combination(w.dp, w.dt) + 0.5 * (r2c - r1c);
  p.d_theta = n1 * r1c1 + n2 * r2c1;
  p.d_zeta_theta = 0.5 * (r2c1 - r1c1);
  p.d_theta_theta = (n1 * rotation_[0] + n2 * rotation_[1]) * p.section.c2;
  return p;
}

Vec3 BeamSurface::outward_normal(const SurfacePoint& point) {
  return point.d_theta.cross(point.d_zeta).normalized();
}

Matrix3x12 BeamSurface::dof_jacobian(const SurfacePoint& point) const {
  Matrix3x12 jacobian;
  const double shape[2] = {shape_1(point.zeta), shape_2(point.zeta)};
  const AxisWeights w = axis_weights(point.zeta, nodes_.hermite_length);
  for (int i = 0; i < 2; ++i) {
    // ∂(Q(α_i) v_i)/∂α_i = −skew(Q(α_i) v_i) Ξ(α_i) with Q(α_i) v_i = R_i (N_i c + t_i e3).
    const Vec3 rotated = shape[i] * (rotation_[i] * point.section.c) + w.t[i] * rotation_[i].col(2);
    jacobian.block<3, 3>(0, 6 * i) = w.p[i] * Mat3::Identity();
    jacobian.block<3, 3>(0, 6 * i + 3) = -skew(rotated) * xi_[i];
  }
  return jacobian;
}

Mat3 BeamSurface::contracted_rotation_hessian(const SurfacePoint& point, const Vec3& w,
                                              int node) const {
  const double shape = node == 0 ? shape_1(point.zeta) : shape_2(point.zeta);
  const AxisWeights weights = axis_weights(point.zeta, nodes_.hermite_length);
  const Vec3 v = nodes_.rotation_converged[node] *
                 (shape * point.section.c + weights.t[node] * kAxisDirection);
  return rotated_vector_hessian(nodes_.alpha[node], v, w);
}

Matrix12 BeamSurface::contracted_dof_hessian(const SurfacePoint& point, const Vec3& w) const {
  Matrix12 hessian = Matrix12::Zero();
  for (int i = 0; i < 2; ++i) {
    hessian.block<3, 3>(6 * i + 3, 6 * i + 3) = contracted_rotation_hessian(point, w, i);
  }
  return hessian;
}

Matrix2x12 BeamSurface::contracted_mixed_hessian(const SurfacePoint& point, const Vec3& w) const {
  Matrix2x12 mixed = Matrix2x12::Zero();
  const double shape[2] = {shape_1(point.zeta), shape_2(point.zeta)};
  const double shape_derivative[2] = {-0.5, 0.5};
  const AxisWeights weights = axis_weights(point.zeta, nodes_.hermite_length);
  for (int i = 0; i < 2; ++i) {
    // wᵀ ∂(Q(α) v)/∂α = −wᵀ skew(Q v) Ξ = ((Q v) × w)ᵀ Ξ; row ζ with ∂v_i/∂ζ.
    const Vec3 rc_zeta = shape_derivative[i] * (rotation_[i] * point.section.c) +
                         weights.dt[i] * rotation_[i].col(2);
    const Vec3 rc1 = rotation_[i] * point.section.c1;
    mixed.block<1, 3>(0, 6 * i) = weights.dp[i] * w.transpose();
    mixed.block<1, 3>(0, 6 * i + 3) = rc_zeta.cross(w).transpose() * xi_[i];
    mixed.block<1, 3>(1, 6 * i + 3) = shape[i] * (rc1.cross(w).transpose() * xi_[i]);
  }
  return mixed;
}

}  // namespace bc
