// Bounded global minimization of a cheap scalar function on a box, for the local
// problems' global fallback (docs/formulation.md (4.22)): NLopt's DIRECT-L
// (deterministic, Lipschitz-free space partitioning) over the whole box, then a
// derivative-free local polish (BOBYQA) from its best point. The best point seen by
// either stage is returned, so an NLopt stop on round-off or on the evaluation cap
// still yields the lowest value found. Non-finite values count as +∞.
#pragma once

#include <functional>
#include <span>
#include <vector>

namespace bc {

struct BoxMinimizerOptions {
  int global_evaluations = 400;         ///< DIRECT-L evaluation cap
  int local_evaluations = 200;          ///< BOBYQA evaluation cap
  double local_step_tolerance = 1e-10;  ///< BOBYQA: stop when every coordinate step is below this
};

struct BoxMinimum {
  std::vector<double> x;  ///< best point found (inside the box)
  double value = 0.0;     ///< f(x); +∞ if no finite value was seen
  int evaluations = 0;    ///< of both stages
  bool found = false;     ///< a finite value was seen
};

/// Minimize f over the box [lower, upper] (same sizes, lower < upper component-wise).
BoxMinimum minimize_on_box(const std::function<double(std::span<const double>)>& f,
                           std::span<const double> lower, std::span<const double> upper,
                           const BoxMinimizerOptions& options = {});

}  // namespace bc
