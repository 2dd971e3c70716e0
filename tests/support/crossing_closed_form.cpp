#include "tests/support/crossing_closed_form.hpp"

#include <cmath>

namespace bc::test_support {

// Timoshenko compliance of a cantilever at distance L from the clamp for a
// vertical force, with the section's b semi-axis vertical: L³/(3 E I₁) + L/(k G A).
double timoshenko_compliance(const Scene& scene, int beam, double length) {
  const Model& model = scene.model;
  const SuperellipseSection& section = model.sections[model.beams[beam].section].section;
  const Material& material = model.materials[model.beams[beam].material];
  return std::pow(length, 3) / (3.0 * material.youngs_modulus * section.inertia_1()) +
         length / (section.shear_area() * material.shear_modulus());
}

CrossingGeometry crossing_geometry(const Scene& scene) {
  const Model& model = scene.model;
  CrossingGeometry g;
  const Beam& a = model.beams[0];
  const Beam& b = model.beams[1];
  g.clamp_a = model.nodes[a.nodes.front()].reference_position;
  g.clamp_b = model.nodes[b.nodes.front()].reference_position;
  const Vec3 tangent_a = (model.nodes[a.nodes.back()].reference_position - g.clamp_a).normalized();
  const Vec3 tangent_b = (model.nodes[b.nodes.back()].reference_position - g.clamp_b).normalized();
  g.length_a = (g.clamp_b - g.clamp_a).dot(tangent_a);
  g.length_b = (g.clamp_a - g.clamp_b).dot(tangent_b);
  const SuperellipseSection& section_a = model.sections[a.section].section;
  const SuperellipseSection& section_b = model.sections[b.section].section;
  g.top_of_a = section_a.b();
  g.top_of_b = section_b.b();
  g.across_a = section_a.a();
  g.across_b = section_b.a();
  const double initial_gap = (g.clamp_b - g.clamp_a).z() - section_a.b() - section_b.b();
  const double push = -model.steps.front().motions.front().displacement.z();
  g.overlap = push - initial_gap;
  g.compliance_a = timoshenko_compliance(scene, 0, g.length_a);
  g.compliance_b = timoshenko_compliance(scene, 1, g.length_b);
  g.bending_stiffness_a = model.materials[a.material].youngs_modulus * section_a.inertia_1();
  g.bending_stiffness_b = model.materials[b.material].youngs_modulus * section_b.inertia_1();
  return g;
}

double analytic_force(const CrossingGeometry& g, double penalty) {
  return g.overlap / (g.compliance_a + g.compliance_b + 1.0 / penalty);
}

}  // namespace bc::test_support
