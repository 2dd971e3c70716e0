// One finite-difference checker for every residual and tangent in the tests
// (docs/formulation.md (7.8)): central differences of the energy give the residual,
// central differences of the residual give the tangent, each compared entry by entry
// relative to the largest entry of the analytic quantity. The same differences serve
// the derivatives that are not an energy's (Jacobians of vector functions, scalar and
// matrix derivatives along one parameter): every difference quotient of the tests is
// taken here.
//
// The function under test is evaluated at a perturbation δ of its DOFs (the caller
// applies δ: positions add, incremental Rodrigues vectors add, a local problem is
// re-solved at every perturbed state), so the same checker serves element kernels,
// pair kernels with their local solves, and whole contact formulations.
//
// Step size. A central difference with step h has a truncation error ~ h² |f'''| / 6
// and a rounding error ~ ε_mach |f| / h (ε_mach ≈ 2.2e-16): the sum is smallest near
// h ≈ (3 ε_mach)^(1/3) ≈ 1e-5 times the length over which f varies, and the relative
// error there is ~ 1e-10. The tests use h = 1e-6 for positions [m] of elements about
// 1 m long and for incremental Rodrigues vectors |α| ≲ 1 (h = 1e-7 where the gaps are
// a few mm, so that no step crosses a change of the active set); near |α| → ∞ (angles
// near π) the step scales with |α|. Two further limits: a step must not cross a kink
// (a penalty law switching at g = 0, a contact point leaving its element), so h ≪ |g|;
// and a local problem re-solved to an absolute tolerance τ adds an error ~ τ / h to
// the differences of the residual (the energy is stationary in the local unknowns,
// the residual is not), so τ must stay well below h times the accepted error. The
// five-point stencil (truncation ~ h⁴ |f⁽⁵⁾| / 30) is best near h ≈ ε_mach^(1/5) ≈
// 1e-3 and reaches ~ 1e-13: it is used where a derivative is checked to 1e-9 or
// better (rotations, section shapes).
#pragma once

#include <functional>
#include <string>
#include <type_traits>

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
  double fd_asymmetry = 0.0;    ///< max |K_FD − K_FDᵀ| / max |K|
  double residual_scale = 0.0;  ///< max |r|
  double tangent_scale = 0.0;   ///< max |K|
  std::string worst;            ///< where the worst tangent entry is, for messages
  std::string worst_residual;   ///< where the worst residual entry is, for messages
};

/// Central differences with step `steps[k]` for DOF k (same size as the residual).
/// `check_residual`: also compare the residual with the energy's differences (off for
/// residuals that are not a gradient, e.g. with fixed-axis moment loads).
DerivativeErrors check_derivatives(const Evaluator& evaluate, const Eigen::VectorXd& steps,
                                   bool check_residual = true);

/// The same check along one direction v: r·v against d/dt W(t v) and K v against
/// d/dt r(t v), central differences with step `step`, for kernels whose full tangent
/// is not comparable (a point that is not unique in some directions).
struct DirectionalErrors {
  double residual = 0.0;  ///< |r·v − dW/dt| / (max |r| ‖v‖₁)
  double tangent = 0.0;   ///< max |K v − dr/dt| / (max |K| ‖v‖₁)
  std::string worst;      ///< where the worst entry of K v is, for messages
};
DirectionalErrors check_directional_derivatives(const Evaluator& evaluate,
                                                const Eigen::VectorXd& direction, double step);

enum class Stencil {
  central,     ///< (f(h) − f(−h)) / 2h
  five_point,  ///< (f(−2h) − f(2h) + 8 (f(h) − f(−h))) / 12h
};

/// df/dt at t = 0 of a scalar-, vector- or matrix-valued f(t) (f returns a plain value:
/// a double or an Eigen matrix, not an expression over temporaries).
template <class F>
auto derivative(const F& f, double step, Stencil stencil = Stencil::central) {
  using Value = std::decay_t<decltype(f(0.0))>;
  if (stencil == Stencil::five_point) {
    return Value(((f(-2.0 * step) - f(2.0 * step)) + 8.0 * (f(step) - f(-step))) / (12.0 * step));
  }
  return Value((f(step) - f(-step)) / (2.0 * step));
}

/// The Jacobian ∂f/∂δ at δ = 0 of f: ℝⁿ → ℝᵐ, column k the derivative along δ_k with
/// step `steps[k]` (n = steps.size()).
Eigen::MatrixXd jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                         const Eigen::VectorXd& steps, Stencil stencil = Stencil::central);

/// The gradient ∂f/∂δ at δ = 0 of a scalar f, as a column.
Eigen::VectorXd gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                         const Eigen::VectorXd& steps, Stencil stencil = Stencil::central);

/// Entry-by-entry comparison of an analytic derivative with its differences.
struct Comparison {
  double error = 0.0;  ///< max |analytic − numeric| / max(max |analytic|, floor)
  double scale = 0.0;  ///< max |analytic|
  std::string worst;   ///< the worst entry: "(row, col) = analytic, FD numeric, difference"
};
Comparison compare(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric,
                   double floor = 0.0);

}  // namespace bc::test_support
