// The line-to-line formulation plugged into the solver (Meier, Popp & Wall 2016;
// docs/formulation.md §10): per candidate pair, the slave element (the pair's first
// element) is segmented at the master's end normal planes in the current configuration
// (10.1); each part gets `segments` equal integration segments of
// `gauss_points` Gauss points; every Gauss point is projected onto the master and
// carries the line penalty (10.5)–(10.6) with the consistent tangent
// (ltl_kernel.hpp). A circular-section method: other sections are seen through an
// equivalent radius (9.11), recorded in the settings used.
//
// Points: one per Gauss point, index (part · segments + segment) · gauss_points + k;
// history [η] for the continuation of its projection. Points are owned by one pair
// through the segmentation, so they are never handed over or deduplicated. A point
// that acted and can no longer be projected fails the evaluation (bisection).
#pragma once

#include <vector>

#include "beams/gauss_legendre.hpp"
#include "formulations/element_pair_contact.hpp"
#include "formulations/line_to_line/line_penalty_law.hpp"
#include "formulations/line_to_line/ltl_kernel.hpp"
#include "formulations/registry.hpp"
#include "formulations/search/centerline.hpp"

namespace bc {

/// Settings of [contact.line_to_line] (and of the line part of all_angle).
struct LtlSettings {
  PenaltyChoice penalty;  ///< ε_l [N/m²]
  LinePenaltyLaw law = LinePenaltyLaw::linear;
  double regularization_gap = 0.0;  ///< g₀ [m] of the quadratic law
  int segments = 4;                 ///< integration segments per slave part
  int gauss_points = 5;             ///< per segment
  EquivalentRadius radius = EquivalentRadius::min;
  ProjectionOptions projection;
};

/// The largest equivalent radius over the model's sections, ℓ of the default line
/// penalty ε/ℓ [m].
double largest_equivalent_radius(const Model& model, EquivalentRadius rule);

/// Read the line-to-line keys (penalty, penalty_law, regularization_gap, segments,
/// gauss_points, equivalent_radius, local_tolerance, local_max_iterations) of `reader`;
/// `formulation` names the table in messages and the penalty origin.
LtlSettings read_ltl_settings_from(const Model& model, const ContactSettings& settings,
                                   const SettingsReader& reader, std::string_view formulation,
                                   std::string_view penalty_key);
LtlSettings read_ltl_settings(const Model& model, const ContactSettings& settings,
                              const SettingsReader& reader);

/// The line-to-line integration of one element pair, shared by line_to_line and
/// all_angle: adds one contribution per acting Gauss point, each scaled by `scale`
/// (the all-angle blend weight; 1 for pure line-to-line).
class LineToLineIntegrator {
 public:
  LineToLineIntegrator(const Model& model, LtlSettings settings);
  const LtlSettings& settings() const { return settings_; }

  /// Evaluate the pair's Gauss points; point indices start at `first_point`, and the
  /// pair's histories from `previous` / into `out.histories` at the same indices.
  void evaluate(const Model& model, const ModelState& state, const CandidatePair& pair,
                const std::vector<ContactPointHistory>& previous, bool with_tangent, double scale,
                int first_point, PairEvaluation& out) const;
  /// Points a pair can have: 3 parts × segments × gauss_points.
  int point_capacity() const { return 3 * settings_.segments * settings_.gauss_points; }
  /// The largest gap at which the law acts: g₀ of the quadratic law, else 0.
  double activation_gap() const {
    return law_.law == LinePenaltyLaw::quadratic ? law_.regularization_gap : 0.0;
  }

 private:
  template <int NS, int NM>
  void evaluate_of(const Model& model, const ModelState& state, const CandidatePair& pair,
                   const std::vector<ContactPointHistory>& previous, bool with_tangent,
                   double scale, int first_point, PairEvaluation& out) const;

  LtlSettings settings_;
  GaussRule rule_;
  LinePenalty law_;
  std::vector<double> radius_of_section_;
};

class LineToLineContact final : public ElementPairContact {
 public:
  LineToLineContact(const Model& model, const ContactSettings& settings, LtlSettings ltl,
                    SettingsUsed used);
  std::string_view name() const override { return "line_to_line"; }
  SettingsUsed settings_used() const override { return used_; }

 protected:
  void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                     const std::vector<ContactPointHistory>& previous, bool with_tangent,
                     PairEvaluation& out) override;
  double activation_gap() const override { return integrator_.activation_gap(); }

 private:
  LineToLineIntegrator integrator_;
  SettingsUsed used_;
};

/// The registry entry of line-to-line (formulations/registry.cpp).
FormulationEntry line_to_line_formulation_entry();

}  // namespace bc
