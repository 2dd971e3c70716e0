#include "tests/support/finite_difference.hpp"

#include <algorithm>
#include <sstream>

namespace bc::test_support {

DerivativeErrors check_derivatives(const Evaluator& evaluate, const Eigen::VectorXd& steps,
                                   bool check_residual) {
  const Evaluated base = evaluate(Eigen::VectorXd::Zero(steps.size()), true);
  const Eigen::Index n = base.residual.size();
  Eigen::VectorXd fd_residual(n);
  Eigen::MatrixXd fd_tangent(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(n);
    delta[k] = steps[k];
    const Evaluated plus = evaluate(delta, false);
    const Evaluated minus = evaluate(-delta, false);
    fd_residual[k] = (plus.energy - minus.energy) / (2.0 * steps[k]);
    fd_tangent.col(k) = (plus.residual - minus.residual) / (2.0 * steps[k]);
  }
  DerivativeErrors errors;
  errors.residual_scale = base.residual.cwiseAbs().maxCoeff();
  errors.tangent_scale = base.tangent.cwiseAbs().maxCoeff();
  const double residual_scale = std::max(errors.residual_scale, 1e-300);
  const double tangent_scale = std::max(errors.tangent_scale, 1e-300);
  if (check_residual) {
    errors.residual = (base.residual - fd_residual).cwiseAbs().maxCoeff() / residual_scale;
  }
  Eigen::Index row = 0, col = 0;
  errors.tangent = (base.tangent - fd_tangent).cwiseAbs().maxCoeff(&row, &col) / tangent_scale;
  errors.asymmetry =
      (base.tangent - base.tangent.transpose()).cwiseAbs().maxCoeff() / tangent_scale;
  std::ostringstream where;
  where << "K(" << row << ", " << col << ") = " << base.tangent(row, col) << ", FD "
        << fd_tangent(row, col);
  errors.worst = where.str();
  return errors;
}

}  // namespace bc::test_support
