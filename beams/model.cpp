// Mesh builders of beams/model.hpp: straight and circular-arc beams.
//
// Node order along a beam: end node 0, middle node of element 0 (quadratic
// only), end node 1, middle node of element 1, ..., end node N. Element e holds
// nodes[0] = end e, nodes[1] = end e+1, nodes[2] = its middle node.
// Reference rotation of a node: columns [e1, e2, e3] with e3 the unit tangent of
// the centerline, e2 the section's b semi-axis direction, e1 = e2 × e3
// (docs/formulation.md (2.1), (1.7): Q₀ maps the section plane e1, e2 into the
// reference configuration, the beam axis on e3).
#include "beams/model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bc {
namespace {

/// Section frame [e1, e2, e3] for a unit tangent and a requested b direction.
Mat3 section_frame(const Vec3& tangent, const Vec3& b_axis, const std::string& beam_name) {
  const double b_norm = b_axis.norm();
  if (!(b_norm > 0.0) || !std::isfinite(b_norm)) {
    throw std::invalid_argument("beam '" + beam_name +
                                "': b_axis must be a finite non-zero vector");
  }
  const Vec3 b_unit = b_axis / b_norm;
  const Vec3 projected = b_unit - b_unit.dot(tangent) * tangent;
  // |projected| = sin(angle between b_axis and the beam axis).
  if (projected.norm() < 1e-8) {
    throw std::invalid_argument(
        "beam '" + beam_name +
        "': b_axis is parallel to the beam axis; give a direction across it");
  }
  Mat3 frame;
  frame.col(2) = tangent;
  frame.col(1) = projected.normalized();
  frame.col(0) = frame.col(1).cross(frame.col(2));
  return frame;
}

void check_common_arguments(const Model& model, const std::string& name, int element_count,
                            int section, int material) {
  if (element_count < 1) {
    throw std::invalid_argument("beam '" + name + "': element_count must be ≥ 1, got " +
                                std::to_string(element_count));
  }
  if (section < 0 || section >= static_cast<int>(model.sections.size())) {
    throw std::invalid_argument("beam '" + name + "': section index " + std::to_string(section) +
                                " is not in Model::sections (size " +
                                std::to_string(model.sections.size()) + ")");
  }
  if (material < 0 || material >= static_cast<int>(model.materials.size())) {
    throw std::invalid_argument("beam '" + name + "': material index " + std::to_string(material) +
                                " is not in Model::materials (size " +
                                std::to_string(model.materials.size()) + ")");
  }
}

/// Create the nodes and elements of a beam whose centerline point and section
/// frame at the curve parameter s ∈ [0, 1] are given by `place(s, position, rotation)`.
template <typename Placement>
int add_beam_nodes_and_elements(Model& model, const std::string& name, int element_count,
                                ElementType type, int section, int material,
                                const Placement& place) {
  const int beam_index = static_cast<int>(model.beams.size());
  Beam beam;
  beam.name = name;
  beam.section = section;
  beam.material = material;

  const int nodes_per_element_step = type == ElementType::quadratic ? 2 : 1;
  const int node_count_along = nodes_per_element_step * element_count + 1;
  const int first_node = static_cast<int>(model.nodes.size());
  for (int k = 0; k < node_count_along; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(node_count_along - 1);
    Node node;
    place(s, node.reference_position, node.reference_rotation);
    node.beam = beam_index;
    model.nodes.push_back(node);
    beam.nodes.push_back(first_node + k);
  }

  for (int e = 0; e < element_count; ++e) {
    Element element;
    element.type = type;
    element.beam = beam_index;
    element.index_in_beam = e;
    const int start_along = nodes_per_element_step * e;
    element.nodes[0] = first_node + start_along;
    element.nodes[1] = first_node + start_along + nodes_per_element_step;
    element.nodes[2] = type == ElementType::quadratic ? first_node + start_along + 1 : -1;
    beam.elements.push_back(static_cast<int>(model.elements.size()));
    model.elements.push_back(element);
  }

  model.beams.push_back(std::move(beam));
  return beam_index;
}

}  // namespace

int add_straight_beam(Model& model, const std::string& name, const Vec3& start, const Vec3& end,
                      int element_count, ElementType type, int section, int material,
                      const Vec3& b_axis) {
  check_common_arguments(model, name, element_count, section, material);
  const Vec3 chord = end - start;
  const double length = chord.norm();
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("beam '" + name +
                                "': start and end must be distinct finite points");
  }
  const Mat3 frame = section_frame(chord / length, b_axis, name);
  return add_beam_nodes_and_elements(model, name, element_count, type, section, material,
                                     [&](double s, Vec3& position, Mat3& rotation) {
                                       position = start + s * chord;
                                       rotation = frame;
                                     });
}

int add_arc_beam(Model& model, const std::string& name, const Vec3& center, const Vec3& start,
                 const Vec3& axis, double angle, int element_count, ElementType type, int section,
                 int material, const Vec3& b_axis) {
  check_common_arguments(model, name, element_count, section, material);
  const double axis_norm = axis.norm();
  if (!(axis_norm > 0.0) || !std::isfinite(axis_norm)) {
    throw std::invalid_argument("beam '" + name + "': arc axis must be a finite non-zero vector");
  }
  if (!(angle != 0.0) || !std::isfinite(angle)) {
    throw std::invalid_argument("beam '" + name + "': arc angle must be finite and non-zero");
  }
  const Vec3 unit_axis = axis / axis_norm;
  const Vec3 radius_vector = start - center;
  // Tangent at the start: d/ds [Rot(axis, s·angle) r] at s = 0 = angle · axis × r.
  const Vec3 start_velocity = angle * unit_axis.cross(radius_vector);
  const double speed = start_velocity.norm();
  if (!(speed > 1e-12 * std::abs(angle) * std::max(1.0, radius_vector.norm()))) {
    throw std::invalid_argument("beam '" + name +
                                "': arc start lies on the arc axis (zero radius)");
  }
  const Mat3 start_frame = section_frame(start_velocity / speed, b_axis, name);
  return add_beam_nodes_and_elements(model, name, element_count, type, section, material,
                                     [&](double s, Vec3& position, Mat3& rotation) {
                                       const Mat3 turn = rotation_about_axis(unit_axis, s * angle);
                                       position = center + turn * radius_vector;
                                       rotation = turn * start_frame;
                                     });
}

}  // namespace bc
