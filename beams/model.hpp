// The finite-element model of a set of beams: nodes, elements, sections,
// materials, supports, load steps and monitored nodes, and the state of a solve
// in the updated-Lagrangian form of docs/formulation.md (1.7).
//
// Degrees of freedom (docs/formulation.md (2.2)): 6 per node, global index 6·node + k with
//   k = 0,1,2: displacement increment u of the step (global x, y, z) [m]
//   k = 3,4,5: incremental Rodrigues vector α of the step (global components).
// Current configuration: x = x⁰ + u, Q = Q(α) Q⁰ (x⁰, Q⁰: last converged; (1.7)).
// Load steps: increments applied linearly over their step, (2.20); prescribed
// rotations about a fixed global axis, (2.21); fixed-axis moments, (2.22).
//
// Element node order: nodes[0] and nodes[1] are the two end nodes, nodes[2] the
// middle node of a quadratic element. Node rotations map the section frame
// (local e1 = a semi-axis, e2 = b semi-axis, e3 = beam axis) to global.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "beams/linear_solver.hpp"
#include "beams/rotation.hpp"
#include "beams/superellipse_section.hpp"

namespace bc {

inline constexpr int kDofsPerNode = 6;

enum class ElementType { linear, quadratic };

/// Number of nodes of an element type.
constexpr int node_count(ElementType type) { return type == ElementType::linear ? 2 : 3; }

struct Material {
  std::string name;
  double youngs_modulus = 0.0;  ///< E [Pa]
  double poisson_ratio = 0.0;   ///< ν
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

struct NamedSection {
  std::string name;
  SuperellipseSection section;
};

struct Node {
  Vec3 reference_position = Vec3::Zero();
  Mat3 reference_rotation = Mat3::Identity();  ///< section frame → global
  int beam = -1;
};

struct Element {
  ElementType type = ElementType::quadratic;
  std::array<int, 3> nodes{-1, -1, -1};  ///< ends first, then the middle node
  int beam = -1;
  int index_in_beam = 0;
};

struct Beam {
  std::string name;
  int section = -1;           ///< index into Model::sections
  int material = -1;          ///< index into Model::materials
  std::vector<int> nodes;     ///< in order along the beam
  std::vector<int> elements;  ///< in order along the beam
};

/// A support holds DOFs of a node for the whole run. `driven` supports may be
/// moved by the prescribed motions of the load steps; plain (clamped) ones may not.
struct Support {
  int node = -1;
  std::array<bool, 6> dofs{};  ///< ux, uy, uz, rx, ry, rz
  bool driven = false;
};

/// Motion of a node prescribed during one load step, applied linearly in time
/// over the step and added to what earlier steps did. Only DOFs flagged in
/// `dofs` are constrained by it; a rotation constrains all three rotation DOFs.
struct PrescribedMotion {
  int node = -1;
  std::array<bool, 6> dofs{};
  Vec3 displacement = Vec3::Zero();     ///< increment over the step [m]
  Vec3 rotation_vector = Vec3::Zero();  ///< rotation over the step, fixed global axis × angle [rad]
};

/// A nodal load added linearly over one load step and held afterwards.
/// Forces keep their global direction; moments are of fixed global axis.
struct NodalLoad {
  int node = -1;
  Vec3 force = Vec3::Zero();   ///< increment over the step [N]
  Vec3 moment = Vec3::Zero();  ///< increment over the step [N m]
};

struct LoadStep {
  std::string name;
  double end_time = 1.0;
  int substeps = 1;
  bool adaptive = true;     ///< bisection on failure and growth after easy sub-steps
  int max_bisections = 10;  ///< smallest sub-step = initial sub-step / 2^max_bisections
  std::vector<PrescribedMotion> motions;
  std::vector<NodalLoad> loads;
};

/// Which test ends the Newton iterations of a sub-step (docs/formulation.md (2.25),
/// (2.25a)): the strict default, or the criteria of the paper's own code.
enum class ConvergenceTest { strict, paper };

struct SolverSettings {
  ConvergenceTest convergence = ConvergenceTest::strict;
  double paper_tolerance = 1e-4;       ///< factor of both criteria of the paper test (2.25a)
  double residual_tolerance = 1e-6;    ///< L-error bound [N], absolute floor
  double relative_tolerance = 1e-10;   ///< L-error bound relative to the max-norm of the
                                       ///< current iteration's residual over all DOFs,
                                       ///< reactions included (docs/formulation.md (2.24))
  double increment_tolerance = 1e-10;  ///< D-error bound [m or rad]
  int max_iterations = 25;
  int easy_iterations = 4;  ///< a sub-step converged in ≤ this many lets the next grow ×2
  /// Line search on Newton steps that change the set of acting contact points
  /// (docs/formulation.md (2.23a)).
  bool line_search = true;
  /// Ordering and factorization of the reduced tangent (beams/linear_solver.hpp).
  LinearSolverSettings linear;
};

struct Monitor {
  std::string name;
  int node = -1;
};

struct Model {
  std::vector<Material> materials;
  std::vector<NamedSection> sections;
  std::vector<Beam> beams;
  std::vector<Node> nodes;
  std::vector<Element> elements;
  std::vector<Support> supports;
  std::vector<LoadStep> steps;
  std::vector<Monitor> monitors;
  SolverSettings solver;

  int dof_count() const { return kDofsPerNode * static_cast<int>(nodes.size()); }
  const SuperellipseSection& section_of(const Element& e) const {
    return sections[beams[e.beam].section].section;
  }
  const Material& material_of(const Element& e) const { return materials[beams[e.beam].material]; }
};

/// Build the nodes and elements of a straight beam from `start` to `end`.
/// `b_axis` gives the direction of the section's b semi-axis (local e2); it is
/// projected orthogonally to the beam axis. Returns the beam's index.
int add_straight_beam(Model& model, const std::string& name, const Vec3& start, const Vec3& end,
                      int element_count, ElementType type, int section, int material,
                      const Vec3& b_axis);

/// Build a circular-arc beam: the centerline starts at `start`, turns about the
/// unit `axis` through `center` by `angle` [rad]. `b_axis` as for straight beams
/// (given at the start, carried along by the arc's rotation).
int add_arc_beam(Model& model, const std::string& name, const Vec3& center, const Vec3& start,
                 const Vec3& axis, double angle, int element_count, ElementType type, int section,
                 int material, const Vec3& b_axis);

}  // namespace bc
