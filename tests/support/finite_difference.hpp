// One finite-difference checker for every residual and tangent in the tests
// (docs/formulation.md (7.8)): central differences of the energy give the residual,
// central differences of the residual give the tangent, each compared entry by entry
// relative to the largest entry of the analytic quantity.
//
// The function under test is evaluated at a perturbation δ of its DOFs (the caller
// applies δ: positions add, incremental Rodrigues vectors add, a local problem is
// re-solved at every perturbed state), so the same checker serves element kernels,
// pair kernels with their local solves, and whole contact formulations.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Dense>

namespace bc::test_support {

/// Values of the function under test at one perturbation.
struct Evaluated {
  double energy = 0.0;
  Eigen::VectorXd residual;
  Eigen::MatrixXd tangent;  ///< only when asked for
};

/// evaluate(δ, with_tangent) → Evaluated at DOFs + δ.
using Evaluator = std::function<Evaluated(const Eigen::VectorXd& delta, bool with_tangent)>;

struct DerivativeErrors {
  double residual = 0.0;        ///< max |r − r_FD| / max |r|
  double tangent = 0.0;         ///< max |K − K_FD| / max |K|
  double asymmetry = 0.0;       ///< max |K − Kᵀ| / max |K|
  double residual_scale = 0.0;  ///< max |r|
  double tangent_scale = 0.0;   ///< max |K|
  std::string worst;            ///< where the worst tangent entry is, for messages
};

/// Central differences with step `steps[k]` for DOF k (same size as the residual).
/// `check_residual`: also compare the residual with the energy's differences (off for
/// residuals that are not a gradient, e.g. with fixed-axis moment loads).
DerivativeErrors check_derivatives(const Evaluator& evaluate, const Eigen::VectorXd& steps,
                                   bool check_residual = true);

}  // namespace bc::test_support
