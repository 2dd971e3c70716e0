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

Vec3 BeamSurface::axis_point(double zeta) const {
  return shape_1(zeta) * nodes_.position[0] + shape_2(zeta) * nodes_.position[1];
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
  p.axis_point = n1 * nodes_.position[0] + n2 * nodes_.position[1];
  p.position = p.axis_point + n1 * r1c + n2 * r2c;
  p.d_zeta = 0.5 * (nodes_.position[1] - nodes_.position[0]) + 0.5 * (r2c - r1c);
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
  for (int i = 0; i < 2; ++i) {
    // ∂(Q(α_i) v_i)/∂α_i = −skew(Q(α_i) v_i) Ξ(α_i) with Q(α_i) v_i = R_i c.
    jacobian.block<3, 3>(0, 6 * i) = shape[i] * Mat3::Identity();
    jacobian.block<3, 3>(0, 6 * i + 3) = -shape[i] * skew(rotation_[i] * point.section.c) * xi_[i];
  }
  return jacobian;
}

Mat3 BeamSurface::contracted_rotation_hessian(const SurfacePoint& point, const Vec3& w,
                                              int node) const {
  const double shape = node == 0 ? shape_1(point.zeta) : shape_2(point.zeta);
  const Vec3 v = nodes_.rotation_converged[node] * point.section.c;
  return shape * rotated_vector_hessian(nodes_.alpha[node], v, w);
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
  for (int i = 0; i < 2; ++i) {
    // wᵀ ∂(Q(α) v)/∂α = −wᵀ skew(Q v) Ξ = ((Q v) × w)ᵀ Ξ.
    const Vec3 rc = rotation_[i] * point.section.c;
    const Vec3 rc1 = rotation_[i] * point.section.c1;
    mixed.block<1, 3>(0, 6 * i) = shape_derivative[i] * w.transpose();
    mixed.block<1, 3>(0, 6 * i + 3) = shape_derivative[i] * (rc.cross(w).transpose() * xi_[i]);
    mixed.block<1, 3>(1, 6 * i + 3) = shape[i] * (rc1.cross(w).transpose() * xi_[i]);
  }
  return mixed;
}

}  // namespace bc
