#include "formulations/search/box_global_minimizer.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

namespace bc {
namespace {

struct Objective {
  const std::function<double(std::span<const double>)>* f = nullptr;
  BoxMinimum* best = nullptr;
};

double evaluate(unsigned n, const double* x, double* /*gradient*/, void* data) {
  const Objective& objective = *static_cast<const Objective*>(data);
  const double value = (*objective.f)(std::span<const double>(x, n));
  BoxMinimum& best = *objective.best;
  ++best.evaluations;
  if (!std::isfinite(value)) return std::numeric_limits<double>::max();
  if (!best.found || value < best.value) {
    best.x.assign(x, x + n);
    best.value = value;
    best.found = true;
  }
  return value;
}

// One NLopt stage from x; NLopt's own stop reasons (round-off, caps) are not errors
// here, the best point is tracked by `evaluate`.
void run_stage(nlopt::algorithm algorithm, int evaluations, double step_tolerance,
               std::span<const double> lower, std::span<const double> upper, Objective& objective,
               std::vector<double> x) {
  nlopt::opt stage(algorithm, static_cast<unsigned>(lower.size()));
  stage.set_lower_bounds(std::vector<double>(lower.begin(), lower.end()));
  stage.set_upper_bounds(std::vector<double>(upper.begin(), upper.end()));
  stage.set_min_objective(&evaluate, &objective);
  stage.set_maxeval(evaluations);
  if (step_tolerance > 0.0) stage.set_xtol_abs(step_tolerance);
  double value = 0.0;
  try {
    stage.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const nlopt::forced_stop&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

BoxMinimum minimize_on_box(const std::function<double(std::span<const double>)>& f,
                           std::span<const double> lower, std::span<const double> upper,
                           const BoxMinimizerOptions& options) {
  if (lower.size() != upper.size() || lower.empty()) {
    throw std::invalid_argument("minimize_on_box: lower and upper bounds of different sizes");
  }
  for (std::size_t i = 0; i < lower.size(); ++i) {
    if (!(lower[i] < upper[i])) {
      throw std::invalid_argument("minimize_on_box: empty box (lower >= upper)");
    }
  }
  BoxMinimum best;
  best.value = std::numeric_limits<double>::infinity();
  Objective objective{&f, &best};
  std::vector<double> centre(lower.size());
  for (std::size_t i = 0; i < lower.size(); ++i) centre[i] = 0.5 * (lower[i] + upper[i]);
  run_stage(nlopt::GN_DIRECT_L, options.global_evaluations, 0.0, lower, upper, objective, centre);
  if (best.found && options.local_evaluations > 0) {
    run_stage(nlopt::LN_BOBYQA, options.local_evaluations, options.local_step_tolerance, lower,
              upper, objective, best.x);
  }
  return best;
}

}  // namespace bc
