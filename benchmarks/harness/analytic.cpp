#include "benchmarks/harness/analytic.hpp"

#include <cmath>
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

/// L³/(3 E I₁) + L/(k G A) of a beam for a force along its section's b axis.
double timoshenko_compliance(const Model& model, const Beam& beam, double length) {
  const SuperellipseSection& section = model.sections[beam.section].section;
  const Material& material = model.materials[beam.material];
  return std::pow(length, 3) / (3.0 * material.youngs_modulus * section.inertia_1()) +
         length / (section.shear_area() * material.shear_modulus());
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
  g.compliance_a = timoshenko_compliance(model, a, g.length_a);
  g.compliance_b = timoshenko_compliance(model, b, g.length_b);
  return g;
}

double crossing_cantilevers_force(const CrossingCantilevers& geometry, double penalty) {
  if (!(penalty > 0.0)) throw std::invalid_argument("the penalty must be > 0");
  return geometry.overlap / (geometry.compliance_a + geometry.compliance_b + 1.0 / penalty);
}

}  // namespace bc
