// State of a static solve in updated-Lagrangian form (docs/formulation.md (1.7)):
// converged node positions x⁰ and rotations Q⁰, the unknowns of the current
// sub-step (displacement increment u and incremental Rodrigues vector α per
// node, stacked 6 per node as in model.hpp), the unwrapped total rotation of
// each node (1.9), and the element histories. Commit of a converged sub-step:
// (1.7) for the nodes, (2.14) for the Gauss points.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "beams/beam_element.hpp"
#include "beams/model.hpp"

namespace bc {

struct ModelState {
  std::vector<Vec3> position_converged;  ///< x⁰ per node [m]
  std::vector<Mat3> rotation_converged;  ///< Q⁰ per node
  std::vector<Vec3> rotation_total;  ///< unwrapped total rotation vector per node, at x⁰ [rad]
  Eigen::VectorXd increment;         ///< [u, α] per node of the current sub-step
  std::vector<BeamElementState> elements;  ///< Gauss-point histories

  Vec3 displacement_increment(int node) const { return increment.segment<3>(kDofsPerNode * node); }
  Vec3 rodrigues_increment(int node) const { return increment.segment<3>(kDofsPerNode * node + 3); }
  /// Current position x⁰ + u [m].
  Vec3 position(int node) const { return position_converged[node] + displacement_increment(node); }
  /// Current rotation Q(α) Q⁰.
  Mat3 rotation(int node) const {
    return rodrigues_rotation(rodrigues_increment(node)) * rotation_converged[node];
  }
};

/// The reference (initial) state of a model: x⁰ = X, Q⁰ = reference rotation, u = α = 0.
ModelState initial_state(const Model& model);

/// Commit the current sub-step: x⁰ ← x, Q⁰ ← Q(α)Q⁰, element histories updated,
/// total rotation vectors unwrapped continuously, then u = α = 0.
void commit_state(const Model& model, ModelState& state);

/// Total displacement x − X of a node [m].
Vec3 total_displacement(const Model& model, const ModelState& state, int node);

}  // namespace bc
