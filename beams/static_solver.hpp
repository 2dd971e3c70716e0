// Static, geometrically nonlinear solve of a model (docs/formulation.md (2.19)–(2.27)):
// load steps split into sub-steps (2.20)–(2.22), Newton–Raphson on the free DOFs
// (2.19) with full steps except where a step changes the set of acting contact points
// (ForceContribution::active_set()): those are shortened by the line search (2.23a)
// (SolverSettings::line_search, on by default), automatic bisection of a failed
// sub-step down to a minimum size and growth after easy ones (2.26), reactions at the
// supports (2.27).
//
// Convergence per iteration, as in the paper's appendix (2.23):
//   L-error = max-norm of the residual on the free DOFs [N, N m]
//   D-error = max-norm of the DOF increment of the iteration [m, rad]
// A sub-step converges (test (2.25)) when L-error ≤ tol and D-error ≤
// increment_tolerance · model size, or when L-error ≤ 1e-3 tol, where the tolerance
// (2.24) is tol = max(residual_tolerance, relative_tolerance · largest residual entry
// of the current iteration including reactions, 16 ε E A X / h: the round-off level
// of the element forces, with E A the largest section stiffness, X the model size and
// h the shortest element). Where the round-off floor of the assembled tangent (2.24b)
// lies above that tolerance (stiff penalties) and is at most 1e-5 of the largest
// residual entry, an iterate at or below that floor converges too (2.25b). A sub-step fails on
// NaN/Inf, on the iteration cap, on a failed force contribution, on a singular tangent or on a
// rotation step above 0.9π (1.8). NaN/Inf is looked for in the residual, the tangent and the Newton
// increment (the state it would produce) of every iteration; such an attempt is bisected like any
// failed one, counted in SolveResult::nonfinite_attempts and named in the failure.
// A state that passes the convergence test is accepted only if the contact accepts it
// (ForceContribution::accept(): the tunnelling guard of docs/formulation.md
// (6.9)–(6.11)); a rejected one is bisected like a failed attempt and, when the reason
// is a crossing, counted in tunnelling_detected / tunnelling_bisections.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "beams/force_contribution.hpp"
#include "beams/model.hpp"
#include "beams/model_state.hpp"

namespace bc {

struct NewtonRecord {
  int substep = 0;  ///< 1-based index of the sub-step being attempted
  double time = 0.0;
  int iteration = 0;  ///< 1-based
  double l_error = 0.0;
  double d_error = 0.0;
};

struct SubstepRecord {
  int substep = 0;  ///< 1-based, counts converged sub-steps
  double time = 0.0;
  int iterations = 0;
  bool converged = false;
  int bisections = 0;  ///< bisections needed before this sub-step converged
};

/// Reaction force and moment per node (zero where free), global frame.
struct NodeReaction {
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
};

struct SolveResult {
  bool converged = false;
  int substeps = 0;            ///< converged sub-steps
  int bisections = 0;          ///< total
  int newton_iterations = 0;   ///< total over all attempts
  int nonfinite_attempts = 0;  ///< attempts abandoned on a NaN/Inf residual, tangent or state
  /// Attempts rejected by the contact's tunnelling guard (two bodies passed through each
  /// other since the last converged state), and how many of them were bisected (the
  /// others ended the run).
  int tunnelling_detected = 0;
  int tunnelling_bisections = 0;
  /// Line search (2.23a): Newton steps it shortened, and the residual evaluations it
  /// made that no Newton iteration reused.
  int line_search_shortened = 0;
  int line_search_residuals = 0;
  double final_time = 0.0;  ///< time of the last converged sub-step
  std::string failure;      ///< empty when converged
  double linear_solve_time_s = 0.0;
  double assembly_time_s = 0.0;
  double contact_time_s = 0.0;
  LinearSolverStatistics linear_solver;  ///< factorizations, analyses, fallbacks, last ordering
};

/// Callbacks of a solve; all optional.
struct SolveObserver {
  std::function<void(const NewtonRecord&)> on_iteration;
  /// After each converged sub-step, with the committed state and the reactions.
  std::function<void(const SubstepRecord&, const ModelState&, const std::vector<NodeReaction>&)>
      on_substep;
  /// Before each attempt: (converged sub-steps so far, time being attempted, step name).
  std::function<void(int, double, const std::string&)> on_attempt;
};

/// Run all load steps of the model from `state` (normally initial_state(model)).
/// `contact` may be null.
SolveResult solve_static(const Model& model, ModelState& state, ForceContribution* contact,
                         const SolveObserver& observer);

namespace internal {

/// Beam internal forces (and the tangent if assembly.with_tangent()) of every element
/// for the current state, added into `assembly` ((2.11), (2.12)). Not part of the API:
/// the solver's first assembly phase, exposed for the micro-benchmarks and tests.
void assemble_beams(const Model& model, const ModelState& state, SystemAssembly& assembly);

/// Round-off floor of the residual read off the assembled tangent (docs/formulation.md
/// (2.24b)): ε_mach · max over the free rows i of Σ_j |K_ij| s_j, the sum over every
/// tangent entry added (duplicates counted separately), s_j = `size` [m] for a
/// translation DOF and 1 rad for a rotation DOF. It is the change of the residual
/// when every DOF moves by its own rounding unit: a residual below it cannot be told
/// from zero. 0 without tangent entries. `constrained` has one entry per global DOF.
double tangent_roundoff_floor(const SystemAssembly& assembly, const std::vector<char>& constrained,
                              double size);

}  // namespace internal

}  // namespace bc
