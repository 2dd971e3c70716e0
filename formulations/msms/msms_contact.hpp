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
//
// Multi-point (off unless [contact.msms] multi_point = K > 0; msms_multi_point.hpp,
// (5.11)–(5.16)): a pair whose chords are within multi_point_off_angle of parallel also
// carries K ring points on A (point slots 1 … K, identities 1 … K, never deduplicated:
// each belongs to the pair whose B it projects onto), blended with the single point
// (slot 0) by λ; at and below multi_point_full_angle the single point is not evaluated.
// With face_points = M on a pair of two flat sections (n ≥ face_points_min_exponent), ring k
// is carried by M face points instead (slots 1 + k M + j, (5.17)), blended with the single
// point over face_points_full_angle and face_points_off_angle.
#pragma once

#include "formulations/element_pair_contact.hpp"
#include "formulations/msms/beam_surface.hpp"
#include "formulations/msms/msms_local_problem.hpp"
#include "formulations/msms/msms_multi_point.hpp"
#include "formulations/registry.hpp"

namespace bc {

/// The element surface: the paper's chord axis (3.6), or the Hermite axis (3.13).
enum class MsmsSurface { chord, hermite };

/// The two end nodes of a model element as the contact surface sees them; for the Hermite
/// axis with L = the reference length of the element's chord.
ElementSurfaceNodes element_surface_nodes(const Model& model, const ModelState& state, int element,
                                          MsmsSurface surface = MsmsSurface::chord);

/// How far beyond an element end (in ζ) a contact point is still reported (ζ_pn of (6.5)).
inline constexpr double kPossibleNeighbourZeta = 0.1;

/// Settings of [contact.msms].
struct MsmsSettings {
  PenaltyChoice penalty;  ///< ε [N/m]: [contact.msms] penalty, else [contact] penalty
  MsmsLocalOptions local;
  MsmsMultiPointOptions multi_point;
  MsmsSurface surface = MsmsSurface::chord;  ///< [contact.msms] surface
};

/// Read [contact.msms] (keys: penalty, local_tolerance, local_max_iterations,
/// global_fallback, global_evaluations, multi_point, multi_point_full_angle,
/// multi_point_off_angle, face_points, face_points_min_exponent, face_points_full_angle,
/// face_points_off_angle, surface); a scene whose rings on flat sections lie farther apart
/// than the narrowest flat section is wide is rejected (5.17).
MsmsSettings read_msms_settings(const Model& model, const ContactSettings& settings,
                                const SettingsReader& reader);

class MsmsContact final : public ElementPairContact {
 public:
  MsmsContact(const Model& model, const ContactSettings& settings, MsmsSettings msms,
              SettingsUsed used);
  std::string_view name() const override { return "msms"; }
  SettingsUsed settings_used() const override { return used_; }
  /// The manager's counters and the global fallbacks of the local problems.
  ContactStatistics statistics() const override;

 protected:
  void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                     const std::vector<ContactPointHistory>& previous, bool with_tangent,
                     PairEvaluation& out) override;
  /// ζ shifted by ∓2 across the end it left through, A and B swapped with the pair (6.6).
  std::optional<ContactPointHistory> transfer_history(const ContactPointHistory& exit, int side_a,
                                                      int side_b, bool swapped) const override;
  /// Its surfaces are spanned by the end-node chords (3.6): the guard (6.9) uses them.
  bool contact_on_chords() const override { return true; }

 private:
  /// The single point (slot 0), its contribution scaled by 1 − λ (5.16).
  void evaluate_single_point(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                             const std::vector<ContactPointHistory>& previous,
                             const MsmsBlend& blend, bool with_tangent, PairEvaluation& out);
  /// The ring points (slots 1 … K), each scaled by λ w_k (5.16).
  void evaluate_ring_points(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                            const std::vector<ContactPointHistory>& previous,
                            const MsmsBlend& blend, bool with_tangent, PairEvaluation& out);

  /// The face points of every ring (slots 1 + k M + j), each scaled by λ w_k ω_j (5.17).
  void evaluate_face_points(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                            const std::vector<ContactPointHistory>& previous,
                            const MsmsBlend& blend, bool with_tangent, PairEvaluation& out);

  MsmsSettings settings_;
  SettingsUsed used_;
  long global_searches_ = 0;
  long global_search_recoveries_ = 0;
};

/// The surface a scene's MS-MS contact uses ([contact.msms] surface; chord if absent).
MsmsSurface msms_surface_of(const ContactSettings& settings);

/// The registry entry of MS-MS (formulations/registry.cpp).
FormulationEntry msms_formulation_entry();

}  // namespace bc
