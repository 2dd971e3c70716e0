#include "benchmarks/harness/analytic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace bc {
namespace {

bool clamped_at(const Model& model, int node) {
  for (const Support& support : model.supports) {
    if (support.node != node) continue;
    bool all = true;
    for (const bool held : support.dofs) all = all && held;
    if (all) return true;
  }
  return false;
}

/// Unit tangent of a straight beam; throws if its nodes are not on one line.
Vec3 straight_tangent(const Model& model, const Beam& beam) {
  const Vec3 start = model.nodes[beam.nodes.front()].reference_position;
  const Vec3 end = model.nodes[beam.nodes.back()].reference_position;
  const double length = (end - start).norm();
  const Vec3 tangent = (end - start) / length;
  for (const int node : beam.nodes) {
    const Vec3 offset = model.nodes[node].reference_position - start;
    if ((offset - offset.dot(tangent) * tangent).norm() > 1e-9 * length) {
      throw std::invalid_argument("beam '" + beam.name + "' is not straight");
    }
  }
  return tangent;
}

/// Timoshenko compliance at the load point of a cantilever loaded at u along its
/// section's b axis, u³/(3 E I₁) + u/(k G A) ((7.4), (7.4b)).
double deflection_at_load(const CrossingCantilever& c, double u) {
  return u * u * u / (3.0 * c.bending) + u / c.shear;
}

CrossingCantilever cantilever_in_plan(const Model& model, const Beam& beam, const Vec3& clamp,
                                      const Vec3& tangent) {
  const SuperellipseSection& section = model.sections[beam.section].section;
  const Material& material = model.materials[beam.material];
  CrossingCantilever c;
  c.clamp = clamp.head<2>();
  c.axis = tangent.head<2>().normalized();
  c.a = section.a();
  c.b = section.b();
  c.exponent = section.n();
  c.bending = material.youngs_modulus * section.inertia_1();
  c.shear = section.shear_area() * material.shear_modulus();
  c.torsion = material.shear_modulus() * section.torsion_constant();
  c.length = (model.nodes[beam.nodes.back()].reference_position -
              model.nodes[beam.nodes.front()].reference_position)
                 .norm();
  return c;
}

}  // namespace

CrossingCantilevers crossing_cantilevers(const Scene& scene) {
  const Model& model = scene.model;
  if (model.beams.size() != 2) {
    throw std::invalid_argument("needs exactly two beams, the scene has " +
                                std::to_string(model.beams.size()));
  }
  const Beam& a = model.beams[0];
  const Beam& b = model.beams[1];
  const Vec3 tangent_a = straight_tangent(model, a);
  const Vec3 tangent_b = straight_tangent(model, b);
  if (std::abs(tangent_a.z()) > 1e-9 || std::abs(tangent_b.z()) > 1e-9) {
    throw std::invalid_argument("the beams are not horizontal (perpendicular to global z)");
  }
  // sin of the angle between the axes in plan: below 1e-9 the crossing point is not
  // determined to better than round-off (parallel beams touch along a line).
  const double cross = tangent_a.x() * tangent_b.y() - tangent_a.y() * tangent_b.x();
  if (std::abs(cross) < 1e-9) {
    throw std::invalid_argument("the beams are parallel: no crossing point");
  }
  for (const Beam* beam : {&a, &b}) {
    if (!clamped_at(model, beam->nodes.front())) {
      throw std::invalid_argument("beam '" + beam->name + "' is not held in all DOFs at its start");
    }
    for (const int node : {beam->nodes.front(), beam->nodes.back()}) {
      const Vec3 b_axis = model.nodes[node].reference_rotation.col(1);
      if (std::abs(std::abs(b_axis.z()) - 1.0) > 1e-9) {
        throw std::invalid_argument("the b semi-axis of beam '" + beam->name +
                                    "' is not vertical (global z)");
      }
    }
  }
  if (model.steps.size() != 1) {
    throw std::invalid_argument("needs exactly one step (the push), the scene has " +
                                std::to_string(model.steps.size()));
  }
  if (model.steps.front().motions.size() != 1 ||
      model.steps.front().motions.front().node != b.nodes.front()) {
    throw std::invalid_argument("the first step must move the start of beam '" + b.name + "' only");
  }
  const PrescribedMotion& motion = model.steps.front().motions.front();
  const Vec3 push = motion.displacement;
  if (push.head<2>().norm() > 1e-12 * std::abs(push.z()) || !(push.z() < 0.0) ||
      motion.rotation_vector.norm() > 0.0) {
    throw std::invalid_argument("the first step must push the start of beam '" + b.name +
                                "' straight down (displacement (0, 0, −d), no rotation)");
  }

  CrossingCantilevers g;
  const Vec3 clamp_a = model.nodes[a.nodes.front()].reference_position;
  const Vec3 clamp_b = model.nodes[b.nodes.front()].reference_position;
  // The crossing in plan: clamp_a + L_A t_A = clamp_b + L_B t_B in x and y (7.4a).
  const Vec3 offset = clamp_b - clamp_a;
  g.length_a = (offset.x() * tangent_b.y() - offset.y() * tangent_b.x()) / cross;
  g.length_b = (offset.x() * tangent_a.y() - offset.y() * tangent_a.x()) / cross;
  if (!(g.length_a > 0.0) || !(g.length_b > 0.0)) {
    throw std::invalid_argument("the crossing is not beyond both clamps along the beams");
  }
  for (const auto& [beam, length] : {std::pair{&a, g.length_a}, std::pair{&b, g.length_b}}) {
    const double beam_length = (model.nodes[beam->nodes.back()].reference_position -
                                model.nodes[beam->nodes.front()].reference_position)
                                   .norm();
    if (length > beam_length) {
      throw std::invalid_argument("the crossing is beyond the end of beam '" + beam->name + "'");
    }
  }
  const SuperellipseSection& section_a = model.sections[a.section].section;
  const SuperellipseSection& section_b = model.sections[b.section].section;
  g.initial_gap = (clamp_b - clamp_a).z() - section_a.b() - section_b.b();
  if (!(g.initial_gap >= 0.0)) {
    throw std::invalid_argument("beam '" + b.name + "' does not start above beam '" + a.name + "'");
  }
  g.overlap = -push.z() - g.initial_gap;
  if (!(g.overlap > 0.0)) {
    throw std::invalid_argument("the push does not close the gap: no contact");
  }
  g.beam_a = cantilever_in_plan(model, a, clamp_a, tangent_a);
  g.beam_b = cantilever_in_plan(model, b, clamp_b, tangent_b);
  g.compliance_a = deflection_at_load(g.beam_a, g.length_a);
  g.compliance_b = deflection_at_load(g.beam_b, g.length_b);
  return g;
}

double crossing_cantilevers_force(const CrossingCantilevers& geometry, double penalty) {
  if (!(penalty > 0.0)) throw std::invalid_argument("the penalty must be > 0");
  return geometry.overlap / (geometry.compliance_a + geometry.compliance_b + 1.0 / penalty);
}

namespace {

Eigen::Vector2d lateral_of(const Eigen::Vector2d& axis) { return {-axis.y(), axis.x()}; }

/// Drop of the section's top (or bottom) below its ridge at lateral offset y (7.4c),
/// and its derivative.
double section_drop(const CrossingCantilever& c, double y) {
  const double q = std::min(std::abs(y) / c.a, 1.0);
  return c.b * (1.0 - std::pow(1.0 - std::pow(q, c.exponent), 1.0 / c.exponent));
}
double section_drop_slope(const CrossingCantilever& c, double y) {
  const double q = std::abs(y) / c.a;
  if (q == 0.0) return 0.0;
  if (q >= 1.0) return std::copysign(std::numeric_limits<double>::infinity(), y);
  const double n = c.exponent;
  return std::copysign(
      c.b / c.a * std::pow(q, n - 1.0) * std::pow(1.0 - std::pow(q, n), 1.0 / n - 1.0), y);
}

/// The lateral offset y at which the section's slope plus the twist term balances the
/// tilt: drop'(y) + twist y = tilt (increasing in y, so one root in (−a, a)).
double balancing_offset(const CrossingCantilever& c, double twist, double tilt) {
  double low = -c.a, high = c.a;
  for (int i = 0; i < 200 && high - low > 0.0; ++i) {
    const double mid = 0.5 * (low + high);
    if (mid == low || mid == high) break;
    (section_drop_slope(c, mid) + twist * mid - tilt > 0.0 ? high : low) = mid;
  }
  return 0.5 * (low + high);
}

/// One pass of the fixed-point form of (7.4d): from the load points u_A, u_B along
/// the axes and the force F, the point where the deformed surfaces are closest and
/// the penalty force there.
struct ContactIterate {
  Eigen::Vector3d next;  // (u_A, u_B, F)
  Eigen::Vector2d point;
  double lateral_a = 0.0, lateral_b = 0.0;
};

ContactIterate contact_map(const CrossingCantilevers& g, double penalty, const Eigen::Vector3d& z) {
  const CrossingCantilever& A = g.beam_a;
  const CrossingCantilever& B = g.beam_b;
  const double u_a = z[0], u_b = z[1], force = z[2];
  const Eigen::Vector2d n_a = lateral_of(A.axis), n_b = lateral_of(B.axis);
  Eigen::Matrix2d laterals;
  laterals << n_a, n_b;
  double y = 0.0, r = 0.0;
  // The axial slope of each deformed surface at the load point, (7.4c); the twist
  // part y²/(2 G J) depends on the offset itself, hence the few passes.
  for (int pass = 0; pass < 4; ++pass) {
    const double slope_a = u_a * u_a / (2.0 * A.bending) + 0.5 / A.shear + 0.5 * y * y / A.torsion;
    const double slope_b = u_b * u_b / (2.0 * B.bending) + 0.5 / B.shear + 0.5 * r * r / B.torsion;
    const Eigen::Vector2d tilt = -force * (slope_a * A.axis + slope_b * B.axis);
    const Eigen::Vector2d split = laterals.partialPivLu().solve(tilt);
    y = balancing_offset(A, force * u_a / A.torsion, split[0]);
    r = balancing_offset(B, force * u_b / B.torsion, split[1]);
  }
  // The point with these offsets from both axes.
  const Eigen::Vector2d rhs(y + n_a.dot(A.clamp), r + n_b.dot(B.clamp));
  ContactIterate out;
  out.point = laterals.transpose().partialPivLu().solve(rhs);
  out.lateral_a = y;
  out.lateral_b = r;
  const double next_u_a = A.axis.dot(out.point - A.clamp);
  const double next_u_b = B.axis.dot(out.point - B.clamp);
  const double compliance = deflection_at_load(A, next_u_a) + y * y * next_u_a / A.torsion +
                            deflection_at_load(B, next_u_b) + r * r * next_u_b / B.torsion;
  const double overlap = g.overlap - section_drop(A, y) - section_drop(B, r);
  out.next = Eigen::Vector3d(next_u_a, next_u_b, overlap / (compliance + 1.0 / penalty));
  return out;
}

}  // namespace

CrossingContact crossing_cantilevers_contact(const CrossingCantilevers& geometry, double penalty) {
  const double leading = crossing_cantilevers_force(geometry, penalty);
  // The force for given load points: F = map_F(u, F) is a contraction (F enters the
  // point's position only through the tilt's offsets), iterated to round-off.
  auto settle = [&](const Eigen::Vector2d& u, double force) {
    ContactIterate at = contact_map(geometry, penalty, Eigen::Vector3d(u[0], u[1], force));
    for (int pass = 0; pass < 100 && std::abs(at.next[2] - force) > 1e-15 * std::abs(force);
         ++pass) {
      force = at.next[2];
      at = contact_map(geometry, penalty, Eigen::Vector3d(u[0], u[1], force));
    }
    return at;
  };
  // Newton on the load points, u − map_u(u, F(u)) = 0, scaled by the lengths, with a
  // forward-difference Jacobian and backtracking, from the crossing.
  const Eigen::Vector2d scale(geometry.length_a, geometry.length_b);
  Eigen::Vector2d u = scale;
  double force = leading;
  auto residual = [&](const Eigen::Vector2d& at_u, double& settled_force) {
    const ContactIterate at = settle(at_u, settled_force);
    settled_force = at.next[2];
    return Eigen::Vector2d((at.next.head<2>() - at_u).cwiseQuotient(scale));
  };
  auto require_on_beams = [&](const Eigen::Vector2d& at_u) {
    if (!(at_u[0] > 0.0 && at_u[0] < geometry.beam_a.length && at_u[1] > 0.0 &&
          at_u[1] < geometry.beam_b.length)) {
      throw std::invalid_argument(
          "the contact point off the crossing (7.4d) lies beyond a beam's clamp or end");
    }
  };
  Eigen::Vector2d r = residual(u, force);
  auto solution = [&](int iterations) {
    const ContactIterate at = settle(u, force);
    require_on_beams(u);
    if (!(at.next[2] > 0.0)) {
      throw std::invalid_argument(
          "the contact point off the crossing (7.4d) has no overlap left (the sections' "
          "drop there exceeds δ₀)");
    }
    CrossingContact contact;
    contact.force = at.next[2];
    contact.point = at.point;
    contact.axial_a = at.next[0];
    contact.axial_b = at.next[1];
    contact.lateral_a = at.lateral_a;
    contact.lateral_b = at.lateral_b;
    contact.iterations = iterations;
    return contact;
  };
  constexpr int kMaxIterations = 50;
  for (int iteration = 0; iteration <= kMaxIterations && r.allFinite(); ++iteration) {
    if (r.lpNorm<Eigen::Infinity>() <= 1e-13) return solution(iteration);
    Eigen::Matrix2d jacobian;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d shifted = u;
      shifted[j] += 1e-7 * scale[j];
      double shifted_force = force;
      jacobian.col(j) = (residual(shifted, shifted_force) - r) / 1e-7;
    }
    const Eigen::Vector2d scaled_step = jacobian.partialPivLu().solve(-r);
    // A full Newton step below round-off: converged (at small angles the residual's
    // floor is the point's round-off times 1/sin θ, above 10⁻¹³).
    if (scaled_step.lpNorm<Eigen::Infinity>() <= 1e-14) return solution(iteration);
    const Eigen::Vector2d step = scaled_step.cwiseProduct(scale);
    // Backtracking: halve the step until the scaled residual decreases; if no step
    // down to 2⁻²⁰ of Newton's does, there is no solution this iteration finds.
    double length = 1.0, trial_force = force;
    Eigen::Vector2d trial = u + step, trial_r = residual(trial, trial_force);
    while (!(trial_r.norm() < r.norm())) {
      length *= 0.5;
      if (length < 1e-6) {
        throw std::invalid_argument(
            "the contact point off the crossing (7.4d) was not found (no Newton step "
            "reduces its residual)");
      }
      trial = u + length * step;
      trial_force = force;
      trial_r = residual(trial, trial_force);
    }
    u = trial;
    r = trial_r;
    force = trial_force;
    require_on_beams(u);
    if (!(force > 0.0)) break;
  }
  throw std::invalid_argument(
      "the contact point off the crossing (7.4d) was not found (no Newton convergence)");
}

}  // namespace bc
