// Hook through which terms other than the beams' own (contact) enter the static
// solver. The solver knows nothing about contact: it calls these at fixed points
// of a sub-step and assembles what they add.
#pragma once

#include <cstdint>
#include <string>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "beams/system_assembly.hpp"

namespace bc {

class ForceContribution {
 public:
  virtual ~ForceContribution() = default;
  /// Once per sub-step attempt, before its first Newton iteration, with the
  /// converged state (u = α = 0 except for prescribed values).
  virtual void begin_substep(const Model& model, const ModelState& state) = 0;
  /// Add residual and (if assembly.with_tangent()) tangent for the current state.
  /// Returns false when an evaluation failed (the solver then bisects).
  virtual bool assemble(const Model& model, const ModelState& state, SystemAssembly& assembly) = 0;
  /// The sub-step converged with `state` (before commit_state is applied).
  virtual void commit(const Model& model, const ModelState& state) = 0;
  /// The sub-step attempt is abandoned; return to the last committed history.
  virtual void rollback() = 0;
  /// Why the last assemble() or accept() returned false (empty if it did not, or no
  /// reason is known).
  virtual std::string failure_reason() const { return {}; }
  /// The attempt passed the convergence test with `state` (assemble() was last called
  /// with it). False rejects the attempt, which the solver then bisects like a failed
  /// one; failure_reason() says why.
  virtual bool accept(const Model&, const ModelState&) { return true; }
  /// Whether the last accept() returned false because two bodies passed through each
  /// other since the last converged state (the tunnelling guard): counted separately.
  virtual bool crossing_detected() const { return false; }
  /// A fingerprint of the set of contact points that acted in the last assemble():
  /// equal for equal sets. The static solver's line search (docs/formulation.md
  /// (2.23a)) runs only on Newton steps that change it.
  virtual std::uint64_t active_set() const { return 0; }
};

}  // namespace bc
