// Element centerlines for the centerline contact formulations (point-to-point,
// line-to-line; docs/formulation.md §9–§10): the curve x(ξ) = Σ N_i(ξ) x_i through all
// nodes of an element (2 or 3, Lagrange shape functions of beams/shape_functions.hpp),
// its first and second ξ-derivatives, and the closest points of two element chords
// (the start of a closest-point search without history, shared with MS-MS).
// Units: positions in m; ξ is dimensionless.
#pragma once

#include <array>
#include <string_view>
#include <type_traits>

#include <Eigen/Dense>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "beams/rotation.hpp"
#include "beams/shape_functions.hpp"
#include "beams/superellipse_section.hpp"

namespace bc {

/// x, x,ξ and x,ξξ of a centerline at one ξ, with the shape values used.
template <int NumNodes>
struct CenterlinePoint {
  double xi = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 tangent = Vec3::Zero();    ///< x,ξ [m]
  Vec3 curvature = Vec3::Zero();  ///< x,ξξ [m]
  LagrangeShape<NumNodes> shape;
};

/// The centerline of one element in its current configuration.
template <int NumNodes>
struct Centerline {
  std::array<Vec3, NumNodes> nodes;  ///< current node positions, element node order

  CenterlinePoint<NumNodes> evaluate(double xi) const {
    CenterlinePoint<NumNodes> point;
    point.xi = xi;
    point.shape = lagrange_shape<NumNodes>(xi);
    for (int i = 0; i < NumNodes; ++i) {
      point.position += point.shape.value[i] * nodes[i];
      point.tangent += point.shape.derivative[i] * nodes[i];
      point.curvature += point.shape.second_derivative[i] * nodes[i];
    }
    return point;
  }
  Vec3 position(double xi) const {
    const LagrangeShape<NumNodes> shape = lagrange_shape<NumNodes>(xi);
    Vec3 x = Vec3::Zero();
    for (int i = 0; i < NumNodes; ++i) x += shape.value[i] * nodes[i];
    return x;
  }
};

/// Which configuration of an element's nodes a centerline is built from.
enum class Configuration { current, converged, reference };

/// The centerline of a model element through all its nodes, in the current
/// configuration (x⁰ + u), the converged one of the sub-step (x⁰) or the reference (X).
template <int N>
Centerline<N> element_centerline(const Model& model, const ModelState& state, int element,
                                 Configuration configuration = Configuration::current) {
  Centerline<N> curve;
  for (int i = 0; i < N; ++i) {
    const int node = model.elements[element].nodes[i];
    switch (configuration) {
      case Configuration::current: curve.nodes[i] = state.position(node); break;
      case Configuration::converged: curve.nodes[i] = state.position_converged[node]; break;
      case Configuration::reference: curve.nodes[i] = model.nodes[node].reference_position; break;
    }
  }
  return curve;
}

/// Calls f(std::integral_constant<int, NA>, std::integral_constant<int, NB>) with the node
/// counts of two element types, so a kernel templated on them runs with fixed sizes.
template <class F>
decltype(auto) with_node_counts(ElementType a, ElementType b, F&& f) {
  using Two = std::integral_constant<int, 2>;
  using Three = std::integral_constant<int, 3>;
  if (a == ElementType::linear) {
    return b == ElementType::linear ? f(Two{}, Two{}) : f(Two{}, Three{});
  }
  return b == ElementType::linear ? f(Three{}, Two{}) : f(Three{}, Three{});
}

/// How a circular-section formulation sees a superelliptical section (docs/formulation.md
/// (9.11)): the smaller or larger semi-axis, or the radius of the circle of equal area.
enum class EquivalentRadius { min, max, area };

/// "min", "max", "area".
std::string_view to_string(EquivalentRadius rule);
/// The radius [m] of `section` under `rule` (the radius itself for a circle).
double equivalent_radius(const SuperellipseSection& section, EquivalentRadius rule);
/// A circle: a = b and n = 2.
bool is_circular(const SuperellipseSection& section);

/// Closest points of the chords a0 → a1 and b0 → b1, as parameters s, t ∈ [−1, 1]
/// (−1 at the first point, +1 at the second). Parallel chords: the middle of the
/// overlap of B's projection onto A (or the nearer end when they do not overlap).
Eigen::Vector2d chord_closest_parameters(const Vec3& a0, const Vec3& a1, const Vec3& b0,
                                         const Vec3& b1);

}  // namespace bc
