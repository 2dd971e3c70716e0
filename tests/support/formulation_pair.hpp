// One element pair evaluated through a whole contact formulation (registry, broad phase,
// histories, assembly), as the function under test of the finite-difference checker
// (finite_difference.hpp): two crossing one-element beams, every DOF [u, α] of their nodes
// perturbed, a new formulation at every perturbed state so that every local problem is
// re-solved from scratch. Used by the FD test of each formulation's pair evaluation.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "beams/model_state.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_formulation.hpp"
#include "tests/support/finite_difference.hpp"

namespace bc::test_support {

/// Two one-element beams of length 2 with the same section: A along x from (−1, 0, 0) to
/// (1, 0, 0), B horizontal at `angle_deg` to A, crossing above A's ξ = 0.1 (B's own
/// ξ = −0.1) with the axes 2 b − overlap apart (b vertical on both); contact by
/// `formulation` with [contact] penalty and `table` as the lines of
/// [contact.<formulation>].
struct CrossingPair {
  std::string formulation;
  double angle_deg = 90.0;
  std::string element_type = "linear";
  double a = 0.05, b = 0.05, n = 2.0;  ///< section semi-axes [m] and exponent
  double overlap = 0.005;              ///< [m]
  double penalty = 1e5;                ///< [contact] penalty (the formulation's unit)
  std::string table;
};
Scene crossing_pair_scene(const CrossingPair& pair);

/// evaluate(δ, with_tangent) of the checker over all DOFs of the model (6 per node): the
/// formulation's residual and tangent at the current configuration `base` + δ, with the
/// sub-step begun at `base`'s converged configuration. The energy is summed over the
/// reported contact points as ½ |f| |g|, exact for penalty laws with W = ½ k g² and
/// |f| = k |g| (every formulation's default; not the regularized line-to-line law).
/// `move_converged`: δ moves the converged configuration as well (what a formulation
/// holds fixed within a sub-step then follows the perturbation).
class FormulationPairEvaluator {
 public:
  FormulationPairEvaluator(const Scene& scene, ModelState base);
  Evaluated operator()(const Eigen::VectorXd& delta, bool with_tangent);

  bool move_converged = false;
  /// The reports of the last evaluation.
  const std::vector<ContactReport>& reports() const { return reports_; }
  int dof_count() const { return scene_.model.dof_count(); }

 private:
  const Scene& scene_;
  ModelState base_;
  std::vector<ContactReport> reports_;
};

/// check_derivatives of `pair` through its formulation at moved_state(), step `step` on
/// every DOF, and what the base state reported (the errors are also recorded as the test
/// property fd_errors_<formulation>_<element type>_<angle>).
struct PairCheck {
  DerivativeErrors errors;
  double energy = 0.0;                 ///< at the base state [J]
  std::vector<ContactReport> reports;  ///< at the base state
  double smallest_gap = 0.0;           ///< min |g| over the reported points [m]
};
PairCheck check_formulation_pair(const CrossingPair& pair, double step = 1e-7);

/// The assertions every pair check makes: residual and tangent within 1e-6 of the
/// finite differences (worst entries in the message), a symmetric tangent.
inline void expect_matches_finite_differences(const PairCheck& check) {
  EXPECT_LT(check.errors.residual, 1e-6) << check.errors.worst_residual;
  EXPECT_LT(check.errors.tangent, 1e-6) << check.errors.worst;
  EXPECT_LT(check.errors.asymmetry, 1e-12);
}

/// The initial state of `model` with every node's increment [u, α] set to a fixed pattern
/// of size ~1e-4 (m, rad): the current configuration away from the converged one.
ModelState moved_state(const Model& model);

}  // namespace bc::test_support
