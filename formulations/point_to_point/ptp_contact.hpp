// The point-to-point formulation plugged into the solver (docs/formulation.md §9):
// every candidate element pair is one potential contact point, the closest points of
// the two element centerlines (ptp_local_problem.hpp), enforced by penalty with the
// consistent tangent (ptp_pair_kernel.hpp). A circular-section method: other sections
// are seen through an equivalent radius (9.11), recorded in the settings used.
//
// Pair DOFs: the displacement DOFs of all nodes of both elements (3 per node, so a
// quadratic element's curved centerline is exact). History of the single point:
// values [ξ, η], `active`. Like MS-MS, points up to zeta_tolerance beyond an element
// end still act ("possible neighbours", one per physical contact by the manager) and
// are handed to the neighbouring pair when they leave (ξ shifted by ∓2).
// A pair that was in contact and now fails (not converged, centerlines meeting) or
// turns near-parallel fails the evaluation: the solver bisects, and a run that cannot
// get past it stops with that reason instead of losing the contact.
#pragma once

#include <vector>

#include "formulations/element_pair_contact.hpp"
#include "formulations/point_to_point/ptp_local_problem.hpp"
#include "formulations/registry.hpp"
#include "formulations/search/centerline.hpp"

namespace bc {

/// Settings of [contact.point_to_point].
struct PtpSettings {
  PenaltyChoice penalty;  ///< ε [N/m]
  PtpLocalOptions local;
  EquivalentRadius radius = EquivalentRadius::min;
};

/// Read [contact.point_to_point] (keys: penalty, parallel_angle_deg, equivalent_radius,
/// local_tolerance, local_max_iterations).
PtpSettings read_ptp_settings(const Model& model, const ContactSettings& settings,
                              const SettingsReader& reader);

/// The point-to-point contact point of one pair into `out` at point slot `point`
/// (out.histories sized by the caller, DOFs set): the closest-point solve from
/// `previous` (or the chords), the history, a hand-over when it leaves across an end,
/// and, when it acts, one contribution scaled by `scale` (1, or the all-angle weight).
/// NA, NB: node counts of the two elements.
template <int NA, int NB>
void add_point_to_point_point(const Model& model, const ModelState& state,
                              const CandidatePair& pair, const ContactPointHistory* previous,
                              double radius_a, double radius_b, double penalty,
                              const PtpLocalOptions& options, bool with_tangent, double scale,
                              int point, PairEvaluation& out);

class PointToPointContact final : public ElementPairContact {
 public:
  PointToPointContact(const Model& model, const ContactSettings& settings, PtpSettings ptp,
                      SettingsUsed used);
  std::string_view name() const override { return "point_to_point"; }
  SettingsUsed settings_used() const override { return used_; }

 protected:
  void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                     const std::vector<ContactPointHistory>& previous, bool with_tangent,
                     PairEvaluation& out) override;
  std::optional<ContactPointHistory> transfer_history(const ContactPointHistory& exit, int side_a,
                                                      int side_b, bool swapped) const override;

 private:
  PtpSettings settings_;
  SettingsUsed used_;
  std::vector<double> radius_of_section_;  ///< equivalent radius per model section [m]
};

/// The registry entry of point-to-point (formulations/registry.cpp).
FormulationEntry point_to_point_formulation_entry();

}  // namespace bc
