// Lagrange shape functions of the beam elements in the parent coordinate ξ ∈ [−1, 1]
// (docs/formulation.md (2.3)), element node order: the two end nodes (ξ = −1, +1),
// then the middle node (ξ = 0) of a quadratic element:
//   2 nodes: N = [(1 − ξ)/2, (1 + ξ)/2]
//   3 nodes: N = [ξ(ξ − 1)/2, ξ(ξ + 1)/2, 1 − ξ²]
// with their first and second derivatives with respect to ξ. Used by the beam
// element and by the centerline contact formulations.
#pragma once

#include <array>

namespace bc {

template <int NumNodes>
struct LagrangeShape {
  static_assert(NumNodes == 2 || NumNodes == 3, "beam elements have 2 or 3 nodes");
  std::array<double, NumNodes> value{};
  std::array<double, NumNodes> derivative{};         ///< dN_i/dξ
  std::array<double, NumNodes> second_derivative{};  ///< d²N_i/dξ²
};

template <int NumNodes>
constexpr LagrangeShape<NumNodes> lagrange_shape(double xi) {
  LagrangeShape<NumNodes> shape;
  if constexpr (NumNodes == 2) {
    shape.value = {0.5 * (1.0 - xi), 0.5 * (1.0 + xi)};
    shape.derivative = {-0.5, 0.5};
    shape.second_derivative = {0.0, 0.0};
  } else {
    shape.value = {0.5 * xi * (xi - 1.0), 0.5 * xi * (xi + 1.0), 1.0 - xi * xi};
    shape.derivative = {xi - 0.5, xi + 0.5, -2.0 * xi};
    shape.second_derivative = {1.0, 1.0, -2.0};
  }
  return shape;
}

}  // namespace bc
