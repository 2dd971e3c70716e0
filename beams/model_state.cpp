#include "beams/model_state.hpp"

#include <cmath>
#include <numbers>

namespace bc {
namespace {

template <int NumNodes>
BeamElementState reference_element_state(const Model& model, const Element& element) {
  std::array<Vec3, NumNodes> positions;
  std::array<Mat3, NumNodes> rotations;
  for (int i = 0; i < NumNodes; ++i) {
    positions[i] = model.nodes[element.nodes[i]].reference_position;
    rotations[i] = model.nodes[element.nodes[i]].reference_rotation;
  }
  return initial_beam_element_state<NumNodes>(positions, rotations);
}

template <int NumNodes>
void commit_element(const Element& element, const ModelState& state, BeamElementState& history) {
  std::array<Vec3, NumNodes> alphas;
  for (int i = 0; i < NumNodes; ++i) alphas[i] = state.rodrigues_increment(element.nodes[i]);
  commit_beam_element_state<NumNodes>(history, alphas);
}

// Among the rotation vectors e(φ + 2πk) describing the same rotation, the one
// closest to `previous`: keeps the reported total rotation continuous over turns.
Vec3 unwrap_rotation_vector(const Vec3& principal, const Vec3& previous) {
  const double angle = principal.norm();
  Vec3 axis;
  if (angle > 1e-12) {
    axis = principal / angle;
  } else if (previous.norm() > 1e-12) {
    axis = previous.normalized();
  } else {
    return principal;
  }
  const double along_previous = previous.dot(axis);
  const double turns = std::round((along_previous - angle) / (2.0 * std::numbers::pi));
  return axis * (angle + 2.0 * std::numbers::pi * turns);
}

}  // namespace

ModelState initial_state(const Model& model) {
  ModelState state;
  const std::size_t node_total = model.nodes.size();
  state.position_converged.resize(node_total);
  state.rotation_converged.resize(node_total);
  state.rotation_total.assign(node_total, Vec3::Zero());
  for (std::size_t i = 0; i < node_total; ++i) {
    state.position_converged[i] = model.nodes[i].reference_position;
    state.rotation_converged[i] = model.nodes[i].reference_rotation;
  }
  state.increment = Eigen::VectorXd::Zero(model.dof_count());
  state.elements.reserve(model.elements.size());
  for (const Element& element : model.elements) {
    state.elements.push_back(element.type == ElementType::linear
                                 ? reference_element_state<2>(model, element)
                                 : reference_element_state<3>(model, element));
  }
  return state;
}

void commit_state(const Model& model, ModelState& state) {
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    const Element& element = model.elements[e];
    if (element.type == ElementType::linear) {
      commit_element<2>(element, state, state.elements[e]);
    } else {
      commit_element<3>(element, state, state.elements[e]);
    }
  }
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    const int node = static_cast<int>(i);
    state.position_converged[i] = state.position(node);
    state.rotation_converged[i] = state.rotation(node);
    const Mat3 total = state.rotation_converged[i] * model.nodes[i].reference_rotation.transpose();
    state.rotation_total[i] =
        unwrap_rotation_vector(rotation_vector_from_matrix(total), state.rotation_total[i]);
  }
  state.increment.setZero();
}

Vec3 total_displacement(const Model& model, const ModelState& state, int node) {
  return state.position(node) - model.nodes[node].reference_position;
}

}  // namespace bc
