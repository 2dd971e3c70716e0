// The MS-MS formulation plugged into the solver (docs/formulation.md §4–§5): every
// candidate element pair from the broad phase is one potential contact point,
// found by the 4-unknown local problem (msms_local_problem.hpp, §4) and enforced by
// penalty with the consistent tangent (msms_pair_kernel.hpp, §5).
// Points up to kPossibleNeighbourZeta beyond an element end are still reported as
// contacts (6.5); element_pair_contact.hpp keeps exactly one pair per physical contact
// (docs/formulation.md §6).
//
// Pair history (docs/formulation.md §6, "Pair history, commit and rollback"): the last
// local solution c (continuation start for the next Newton iteration and the next
// sub-step) and whether the pair was penetrating (which selects the saddle search). A
// pair whose closest point leaves the element (|ζ| > 1 + kPossibleNeighbourZeta) is
// inactive: a neighbouring pair owns it. A local problem that fails on a pair that was
// in contact fails the evaluation, so the solver bisects the sub-step.
#pragma once

#include "formulations/element_pair_contact.hpp"
#include "formulations/msms/beam_surface.hpp"
#include "formulations/msms/msms_local_problem.hpp"

namespace bc {

/// The two end nodes of a model element as the contact surface sees them.
ElementSurfaceNodes element_surface_nodes(const Model& model, const ModelState& state, int element);

/// How far beyond an element end (in ζ) a contact point is still reported (ζ_pn of (6.5)).
inline constexpr double kPossibleNeighbourZeta = 0.1;

class MsmsContact final : public ElementPairContact {
 public:
  MsmsContact(const Model& model, const ContactSettings& settings);
  std::string_view name() const override { return "msms"; }

 protected:
  void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                     const PairHistory* previous, bool with_tangent, PairEvaluation& out) override;

 private:
  MsmsLocalOptions options_;
};

}  // namespace bc
