#include "tests/support/finite_difference.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bc::test_support {
namespace {

constexpr double kTiny = 1e-300;

double max_abs(const Eigen::MatrixXd& m) { return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff(); }

// "name(row, col) = analytic, FD numeric, difference d" (one index for a column vector).
std::string entry(const char* name, const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric,
                  Eigen::Index row, Eigen::Index col) {
  std::ostringstream where;
  where.precision(12);
  where << name << "(" << row;
  if (analytic.cols() > 1) where << ", " << col;
  where << ") = " << analytic(row, col) << ", FD " << numeric(row, col);
  where.precision(2);
  where << ", difference " << std::scientific << analytic(row, col) - numeric(row, col);
  return where.str();
}

// Largest |analytic − numeric| and where it is.
double worst_difference(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric,
                        Eigen::Index& row, Eigen::Index& col) {
  row = col = 0;
  if (analytic.size() == 0) return 0.0;
  return (analytic - numeric).cwiseAbs().maxCoeff(&row, &col);
}

}  // namespace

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
  errors.residual_scale = max_abs(base.residual);
  errors.tangent_scale = max_abs(base.tangent);
  const double residual_scale = std::max(errors.residual_scale, kTiny);
  const double tangent_scale = std::max(errors.tangent_scale, kTiny);
  Eigen::Index row = 0, col = 0;
  if (check_residual) {
    errors.residual = worst_difference(base.residual, fd_residual, row, col) / residual_scale;
    errors.worst_residual = entry("r", base.residual, fd_residual, row, col);
  }
  errors.tangent = worst_difference(base.tangent, fd_tangent, row, col) / tangent_scale;
  errors.worst = entry("K", base.tangent, fd_tangent, row, col);
  errors.asymmetry = max_abs(base.tangent - base.tangent.transpose()) / tangent_scale;
  errors.fd_asymmetry = max_abs(fd_tangent - fd_tangent.transpose()) / tangent_scale;
  return errors;
}

DirectionalErrors check_directional_derivatives(const Evaluator& evaluate,
                                                const Eigen::VectorXd& direction, double step) {
  const Evaluated base = evaluate(Eigen::VectorXd::Zero(direction.size()), true);
  const Evaluated plus = evaluate(step * direction, false);
  const Evaluated minus = evaluate(-step * direction, false);
  const double fd_energy = (plus.energy - minus.energy) / (2.0 * step);
  const Eigen::VectorXd fd_residual = (plus.residual - minus.residual) / (2.0 * step);
  const Eigen::VectorXd tangent_along = base.tangent * direction;
  const double length = std::max(direction.cwiseAbs().sum(), kTiny);
  DirectionalErrors errors;
  errors.residual = std::abs(base.residual.dot(direction) - fd_energy) /
                    (std::max(max_abs(base.residual), kTiny) * length);
  Eigen::Index row = 0, col = 0;
  errors.tangent = worst_difference(tangent_along, fd_residual, row, col) /
                   (std::max(max_abs(base.tangent), kTiny) * length);
  errors.worst = entry("Kv", tangent_along, fd_residual, row, col);
  return errors;
}

Eigen::MatrixXd jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                         const Eigen::VectorXd& steps, Stencil stencil) {
  const Eigen::Index n = steps.size();
  Eigen::MatrixXd result;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::VectorXd unit = Eigen::VectorXd::Unit(n, k);
    const Eigen::VectorXd column =
        derivative([&](double t) -> Eigen::VectorXd { return f(t * unit); }, steps[k], stencil);
    if (k == 0) result.resize(column.size(), n);
    result.col(k) = column;
  }
  return result;
}

Eigen::VectorXd gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                         const Eigen::VectorXd& steps, Stencil stencil) {
  return jacobian(
             [&](const Eigen::VectorXd& delta) { return Eigen::VectorXd::Constant(1, f(delta)); },
             steps, stencil)
      .transpose();
}

Comparison compare(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric, double floor) {
  Comparison comparison;
  comparison.scale = max_abs(analytic);
  Eigen::Index row = 0, col = 0;
  comparison.error =
      worst_difference(analytic, numeric, row, col) / std::max({comparison.scale, floor, kTiny});
  comparison.worst = analytic.size() == 0 ? std::string() : entry("", analytic, numeric, row, col);
  return comparison;
}

}  // namespace bc::test_support
