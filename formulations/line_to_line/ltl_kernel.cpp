// Line-to-line geometry and Gauss-point kernel (docs/formulation.md §10); see
// ltl_kernel.hpp.
#include "formulations/line_to_line/ltl_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bc {
namespace {

constexpr double kMaxStep = 0.5;  // |Δη| per projection iteration
constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;
constexpr double kIntersection = 1e-12;  // ρ ≤ this × length scale: the point is on the curve
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Break points of the segmentation: ±1 and at most four roots.
struct Breaks {
  std::array<double, 6> values{};
  int count = 0;
  /// Insert keeping the values ascending.
  void add(double xi) {
    int at = count++;
    for (; at > 0 && values[at - 1] > xi; --at) values[at] = values[at - 1];
    values[at] = xi;
  }
};

// Real roots in (−1, 1) of c0 + c1 ξ + c2 ξ² (added to `roots`).
void roots_in_unit_interval(double c0, double c1, double c2, Breaks& roots) {
  const double scale = std::max({std::abs(c0), std::abs(c1), std::abs(c2), 1e-300});
  const auto keep = [&](double xi) {
    if (xi > -1.0 && xi < 1.0) roots.add(xi);
  };
  if (std::abs(c2) <= 1e-14 * scale) {
    if (std::abs(c1) > 1e-14 * scale) keep(-c0 / c1);
    return;
  }
  const double discriminant = c1 * c1 - 4.0 * c2 * c0;
  if (discriminant < 0.0) return;
  // Numerically stable pair of roots.
  const double q = -0.5 * (c1 + std::copysign(std::sqrt(discriminant), c1));
  keep(q / c2);
  if (q != 0.0) keep(c0 / q);
}

}  // namespace

template <int NM>
CenterlineProjection<NM> project_onto_centerline(const Vec3& point, const Centerline<NM>& master,
                                                 double start, double length_scale,
                                                 const ProjectionOptions& options) {
  CenterlineProjection<NM> out;
  const double escape = 1.0 + options.extension;
  double eta = start;
  bool converged = false;
  bool escaped = false;
  int iterations = 0;
  CenterlinePoint<NM> m = master.evaluate(eta);
  for (int it = 0;; ++it) {
    const Vec3 r = point - m.position;
    const double tangent_norm = std::max(m.tangent.norm(), 1e-300);
    const double gradient = -r.dot(m.tangent);  // d/dη of ½|r|²
    const double floor = 64.0 * kEps * (point.norm() + m.position.norm());
    if (!std::isfinite(gradient)) break;
    if (std::abs(gradient) / tangent_norm <= std::max(options.tolerance * length_scale, floor)) {
      converged = true;
      break;
    }
    if (it >= options.max_iterations) break;
    if (std::abs(eta) > escape + kMaxStep) {
      escaped = true;
      break;
    }
    const double hessian = m.tangent.squaredNorm() - r.dot(m.curvature);
    double step = hessian > 1e-8 * m.tangent.squaredNorm() ? -gradient / hessian
                                                           : -gradient / m.tangent.squaredNorm();
    step = std::clamp(step, -kMaxStep, kMaxStep);
    // Round-off of f = ½|r|² evaluated from coordinates of size |x|: |r| ε |x| (a few).
    const double f0 = 0.5 * r.squaredNorm();
    const double f_noise = 8.0 * kEps * (r.norm() * (point.norm() + m.position.norm()) + f0);
    double t = 1.0;
    // Near the minimum the predicted decrease is below the round-off of f and a line
    // search would only follow noise: take the Newton step.
    bool accepted = hessian > 0.0 && -gradient * step <= f_noise;
    for (int k = 0; !accepted && k < kMaxBacktracks; ++k, t *= 0.5) {
      if (0.5 * (point - master.position(eta + t * step)).squaredNorm() <=
          f0 + kArmijo * t * gradient * step + f_noise) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // At the minimum the decrease drowns in round-off: accept the full Newton step
      // if it reduces the gradient.
      const CenterlinePoint<NM> trial = master.evaluate(eta + step);
      if (!(std::abs((point - trial.position).dot(trial.tangent)) < std::abs(gradient))) break;
      t = 1.0;
    }
    eta += t * step;
    m = master.evaluate(eta);
    ++iterations;
  }
  out.eta = eta;
  out.iterations = iterations;
  out.master = m;
  out.r = point - m.position;
  out.distance = out.r.norm();
  if (!std::isfinite(out.distance)) {
    out.status = LocalStatus::not_converged;
  } else if (escaped || std::abs(eta) > escape) {
    out.status = LocalStatus::outside_element;
  } else if (!converged) {
    out.status = LocalStatus::not_converged;
  } else if (out.distance <= kIntersection * length_scale) {
    out.status = LocalStatus::intersection_root;
  } else {
    out.status = LocalStatus::converged;
  }
  return out;
}

template <int NS, int NM>
SlaveSegmentation segment_slave(const Centerline<NS>& slave, const Centerline<NM>& master) {
  // F(ξ) = (x_s(ξ) − c)·t is a polynomial in ξ: its coefficients from the slave nodes.
  const CenterlinePoint<NM> start = master.evaluate(-1.0);
  const CenterlinePoint<NM> end = master.evaluate(1.0);
  const auto coefficients = [&](const Vec3& c, const Vec3& t) {
    // x_s(ξ) = a0 + a1 ξ + a2 ξ²
    Vec3 a0, a1, a2;
    if constexpr (NS == 2) {
      a0 = 0.5 * (slave.nodes[0] + slave.nodes[1]);
      a1 = 0.5 * (slave.nodes[1] - slave.nodes[0]);
      a2 = Vec3::Zero();
    } else {
      a0 = slave.nodes[2];
      a1 = 0.5 * (slave.nodes[1] - slave.nodes[0]);
      a2 = 0.5 * (slave.nodes[0] + slave.nodes[1]) - slave.nodes[2];
    }
    return std::array<double, 3>{(a0 - c).dot(t), a1.dot(t), a2.dot(t)};
  };
  const std::array<double, 3> f_start = coefficients(start.position, start.tangent);
  const std::array<double, 3> f_end = coefficients(end.position, end.tangent);
  Breaks breaks;
  breaks.add(-1.0);
  breaks.add(1.0);
  roots_in_unit_interval(f_start[0], f_start[1], f_start[2], breaks);
  roots_in_unit_interval(f_end[0], f_end[1], f_end[2], breaks);
  const auto inside = [&](double xi) {
    const double fs = f_start[0] + xi * (f_start[1] + xi * f_start[2]);
    const double fe = f_end[0] + xi * (f_end[1] + xi * f_end[2]);
    return fs >= 0.0 && fe <= 0.0;
  };
  SlaveSegmentation segmentation;
  for (int k = 0; k + 1 < breaks.count; ++k) {
    const double lo = breaks.values[k], hi = breaks.values[k + 1];
    if (!(hi > lo) || !inside(0.5 * (lo + hi))) continue;
    if (segmentation.count > 0 && segmentation.hi[segmentation.count - 1] == lo) {
      segmentation.hi[segmentation.count - 1] = hi;  // contiguous: merge
    } else if (segmentation.count < 3) {
      segmentation.lo[segmentation.count] = lo;
      segmentation.hi[segmentation.count] = hi;
      ++segmentation.count;
    }
  }
  return segmentation;
}

template <int NS, int NM>
void ltl_point_kernel(const Centerline<NS>& slave, const Centerline<NM>& master, double xi,
                      double weight, double radius_slave, double radius_master,
                      const LinePenalty& law, double eta_start, const ProjectionOptions& options,
                      bool with_tangent, LtlPointResult<NS, NM>& out) {
  constexpr int kDofs = LtlPointResult<NS, NM>::kDofs;
  const CenterlinePoint<NS> s = slave.evaluate(xi);
  const double length_scale = std::max(radius_slave, radius_master);
  out.projection = project_onto_centerline(s.position, master, eta_start, length_scale, options);
  out.residual.setZero();
  out.tangent.setZero();
  out.energy = 0.0;
  out.force_on_slave.setZero();
  const CenterlineProjection<NM>& p = out.projection;
  const double rho = p.distance;
  out.normal = rho > 0.0 ? Vec3(p.r / rho) : Vec3::Zero();
  out.gap = rho - radius_slave - radius_master;
  out.acts = p.status == LocalStatus::converged && law.acts(out.gap);
  if (!out.acts) return;

  double phi = 0.0, d_phi = 0.0, dd_phi = 0.0;
  law.evaluate(out.gap, phi, d_phi, dd_phi);
  const Vec3& n = out.normal;
  Eigen::Matrix<double, 3, kDofs> jr = Eigen::Matrix<double, 3, kDofs>::Zero();
  for (int i = 0; i < NS; ++i) {
    jr.template block<3, 3>(0, 3 * i).diagonal().setConstant(s.shape.value[i]);
  }
  for (int j = 0; j < NM; ++j) {
    jr.template block<3, 3>(0, 3 * (NS + j)).diagonal().setConstant(-p.master.shape.value[j]);
  }
  const Eigen::Matrix<double, kDofs, 1> g_d = jr.transpose() * n;
  out.energy = weight * phi;
  out.residual = weight * d_phi * g_d;
  out.force_on_slave = -weight * d_phi * n;
  if (!with_tangent) return;

  // (I − n nᵀ)/ρ formed once and h_ηd/h_ηη divided once: dividing every entry of the
  // 12×12 products below would cost more than the products. Coefficient-based products:
  // at these fixed sizes Eigen's default (blocked GEMM with packing) costs more than the
  // arithmetic.
  const Mat3 projector = (Mat3::Identity() - n * n.transpose()) / rho;
  const Eigen::Matrix<double, 3, kDofs> projected_jr = projector * jr;
  const Vec3& tm = p.master.tangent;
  Eigen::Matrix<double, 1, kDofs> h_ed = -tm.transpose() * projected_jr;
  for (int j = 0; j < NM; ++j) {
    h_ed.template segment<3>(3 * (NS + j)) -= p.master.shape.derivative[j] * n.transpose();
  }
  const double h_ee = tm.dot(projector * tm) - n.dot(p.master.curvature);
  // h_ηη > 0 at a converged projection (a minimum of the distance); zero only for a
  // point at the master's centre of curvature, which the gap test excludes (ρ < R_m).
  const Eigen::Matrix<double, 1, kDofs> h_ed_over_h_ee = h_ed / h_ee;
  const Eigen::Matrix<double, kDofs, kDofs> h_dd = jr.transpose().lazyProduct(projected_jr);
  out.tangent = weight * (dd_phi * g_d * g_d.transpose() +
                          d_phi * (h_dd - h_ed.transpose() * h_ed_over_h_ee));
  out.tangent = 0.5 * (out.tangent + out.tangent.transpose()).eval();
}

// The element pairs that occur: linear and quadratic elements on either side.
template CenterlineProjection<2> project_onto_centerline<2>(const Vec3&, const Centerline<2>&,
                                                            double, double,
                                                            const ProjectionOptions&);
template CenterlineProjection<3> project_onto_centerline<3>(const Vec3&, const Centerline<3>&,
                                                            double, double,
                                                            const ProjectionOptions&);
template SlaveSegmentation segment_slave<2, 2>(const Centerline<2>&, const Centerline<2>&);
template SlaveSegmentation segment_slave<2, 3>(const Centerline<2>&, const Centerline<3>&);
template SlaveSegmentation segment_slave<3, 2>(const Centerline<3>&, const Centerline<2>&);
template SlaveSegmentation segment_slave<3, 3>(const Centerline<3>&, const Centerline<3>&);
template void ltl_point_kernel<2, 2>(const Centerline<2>&, const Centerline<2>&, double, double,
                                     double, double, const LinePenalty&, double,
                                     const ProjectionOptions&, bool, LtlPointResult<2, 2>&);
template void ltl_point_kernel<2, 3>(const Centerline<2>&, const Centerline<3>&, double, double,
                                     double, double, const LinePenalty&, double,
                                     const ProjectionOptions&, bool, LtlPointResult<2, 3>&);
template void ltl_point_kernel<3, 2>(const Centerline<3>&, const Centerline<2>&, double, double,
                                     double, double, const LinePenalty&, double,
                                     const ProjectionOptions&, bool, LtlPointResult<3, 2>&);
template void ltl_point_kernel<3, 3>(const Centerline<3>&, const Centerline<3>&, double, double,
                                     double, double, const LinePenalty&, double,
                                     const ProjectionOptions&, bool, LtlPointResult<3, 3>&);

}  // namespace bc
