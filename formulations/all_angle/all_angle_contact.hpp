// The all-angle formulation (after Meier, Popp & Wall's unified approach, 2017;
// docs/formulation.md §10, "All-angle"): line-to-line for pairs crossing at small
// angles, point-to-point at large ones, and a smooth blend in between. Per pair the
// crossing angle φ is the angle between the two centerline tangents at their closest
// points in the sub-step's converged configuration (10.11), and
//   ω(φ) = 0 for φ ≤ φ_l,  1 for φ ≥ φ_p,  ½ (1 − cos(π (φ − φ_l)/(φ_p − φ_l))) between,
//   W = (1 − ω) W_line-to-line + ω W_point-to-point                               (10.12)
// with ω held fixed during the sub-step's Newton iterations: the blended energy is then
// a fixed combination, its residual the exact gradient and its tangent the exact
// symmetric Hessian, and a pair never switches formulation within a sub-step.
//
// Points: the line-to-line Gauss points first (ltl_contact.hpp), the point-to-point
// point last; only the latter can be handed over across element ends. Pair DOFs: the
// displacement DOFs of all nodes of both elements.
#pragma once

#include <vector>

#include "formulations/element_pair_contact.hpp"
#include "formulations/line_to_line/ltl_contact.hpp"
#include "formulations/point_to_point/ptp_contact.hpp"
#include "formulations/registry.hpp"

namespace bc {

struct AllAngleSettings {
  PenaltyChoice penalty;     ///< point penalty ε [N/m] of the point-to-point part
  LtlSettings line;          ///< the line-to-line part (its penalty: line_penalty [N/m²])
  PtpLocalOptions point;     ///< the point-to-point part
  double line_angle = 0.0;   ///< φ_l [rad]: at or below, line-to-line only
  double point_angle = 0.0;  ///< φ_p [rad]: at or above, point-to-point only
};

AllAngleSettings read_all_angle_settings(const Model& model, const ContactSettings& settings,
                                         const SettingsReader& reader);

/// The blend weight ω(φ) of (10.12).
double all_angle_weight(double angle, double line_angle, double point_angle);

/// The all-angle evaluation of one element pair (the weight from the crossing angle in the
/// converged configuration, then the line part and the point part), shared by
/// AllAngleContact and the micro-benchmarks (benchmarks/micro/).
class AllAnglePairEvaluator {
 public:
  AllAnglePairEvaluator(const Model& model, AllAngleSettings all);
  const AllAngleSettings& settings() const { return settings_; }
  /// Points a pair can have: the line part's Gauss points, then the point-to-point point.
  int point_capacity() const { return line_.point_capacity() + 1; }
  /// The largest gap at which its line part acts (the capsule screen, (6.4a)).
  double activation_gap() const { return line_.activation_gap(); }

  /// Evaluate one candidate pair into `out` (its DOFs, histories and contributions), as
  /// ElementPairContact::evaluate_pair.
  void evaluate(const Model& model, const ModelState& state, const CandidatePair& pair,
                const std::vector<ContactPointHistory>& previous, bool with_tangent,
                PairEvaluation& out) const;

 private:
  template <int NA, int NB>
  void evaluate_point_part(const Model& model, const ModelState& state, const CandidatePair& pair,
                           const std::vector<ContactPointHistory>& previous, bool with_tangent,
                           double scale, PairEvaluation& out) const;
  template <int NA, int NB>
  double crossing_angle(const Model& model, const ModelState& state,
                        const CandidatePair& pair) const;

  AllAngleSettings settings_;
  LineToLineIntegrator line_;
  std::vector<double> radius_of_section_;
};

class AllAngleContact final : public ElementPairContact {
 public:
  AllAngleContact(const Model& model, const ContactSettings& settings, AllAngleSettings all,
                  SettingsUsed used);
  std::string_view name() const override { return "all_angle"; }
  SettingsUsed settings_used() const override { return used_; }

 protected:
  void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                     const std::vector<ContactPointHistory>& previous, bool with_tangent,
                     PairEvaluation& out) override;
  std::optional<ContactPointHistory> transfer_history(const ContactPointHistory& exit, int side_a,
                                                      int side_b, bool swapped) const override;
  double activation_gap() const override { return evaluator_.activation_gap(); }

 private:
  AllAnglePairEvaluator evaluator_;
  SettingsUsed used_;
};

/// The registry entry of all_angle (formulations/registry.cpp).
FormulationEntry all_angle_formulation_entry();

}  // namespace bc
