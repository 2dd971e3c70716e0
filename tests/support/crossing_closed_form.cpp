#include "tests/support/crossing_closed_form.hpp"

#include <cmath>

#include "benchmarks/harness/analytic.hpp"

namespace bc::test_support {

CrossingGeometry crossing_geometry(const Scene& scene) {
  // Lengths, overlap and compliances: the harness's one implementation of (7.4).
  const CrossingCantilevers closed_form = crossing_cantilevers(scene);
  const Model& model = scene.model;
  CrossingGeometry g;
  g.length_a = closed_form.length_a;
  g.length_b = closed_form.length_b;
  g.overlap = closed_form.overlap;
  g.compliance_a = closed_form.compliance_a;
  g.compliance_b = closed_form.compliance_b;
  const Beam& a = model.beams[0];
  const Beam& b = model.beams[1];
  g.clamp_a = model.nodes[a.nodes.front()].reference_position;
  g.clamp_b = model.nodes[b.nodes.front()].reference_position;
  const SuperellipseSection& section_a = model.sections[a.section].section;
  const SuperellipseSection& section_b = model.sections[b.section].section;
  g.top_of_a = section_a.b();
  g.top_of_b = section_b.b();
  g.across_a = section_a.a();
  g.across_b = section_b.a();
  g.bending_stiffness_a = model.materials[a.material].youngs_modulus * section_a.inertia_1();
  g.bending_stiffness_b = model.materials[b.material].youngs_modulus * section_b.inertia_1();
  return g;
}

double analytic_force(const CrossingGeometry& g, double penalty) {
  CrossingCantilevers closed_form;
  closed_form.overlap = g.overlap;
  closed_form.compliance_a = g.compliance_a;
  closed_form.compliance_b = g.compliance_b;
  return std::isinf(penalty) ? g.overlap / (g.compliance_a + g.compliance_b)
                             : crossing_cantilevers_force(closed_form, penalty);
}

}  // namespace bc::test_support
