// Penalty laws of the line-to-line formulation (docs/formulation.md (10.5)–(10.6)):
// the contact line load f(g) [N/m] as a function of the gap g [m] at a Gauss point,
// and its energy density φ(g) [N] with φ' = −f, so that W = ∫ φ(g) ds.
//
//   linear:     f = ε_l ⟨−g⟩,                          φ = ½ ε_l ⟨−g⟩²
//   quadratic:  (regularized, C¹ at g = 0 and at g = g₀; the law 4C offers for beam
//               contact so that results compare with theirs)
//               g ≥ g₀:      f = 0,                     φ = 0
//               0 ≤ g < g₀:  f = ε_l (g₀ − g)² / (2 g₀), φ = ε_l (g₀ − g)³ / (6 g₀)
//               g < 0:       f = ε_l (g₀/2 − g),         φ = ε_l (g₀²/6 − g g₀/2 + g²/2)
// The quadratic law acts from g = g₀ > 0 on (before the surfaces touch), so Newton does
// not switch between "in contact" and "apart" with a jump in the tangent.
#pragma once

namespace bc {

enum class LinePenaltyLaw { linear, quadratic };

struct LinePenalty {
  LinePenaltyLaw law = LinePenaltyLaw::linear;
  double penalty = 0.0;             ///< ε_l [N/m²]
  double regularization_gap = 0.0;  ///< g₀ [m] (quadratic law only), > 0

  /// Whether a point with gap g carries load.
  bool acts(double g) const {
    return law == LinePenaltyLaw::linear ? g < 0.0 : g < regularization_gap;
  }
  /// φ(g) [N], φ'(g) = −f(g) [N/m], φ''(g) [N/m²].
  void evaluate(double g, double& phi, double& d_phi, double& dd_phi) const {
    if (law == LinePenaltyLaw::linear) {
      const double p = g < 0.0 ? -g : 0.0;
      phi = 0.5 * penalty * p * p;
      d_phi = -penalty * p;
      dd_phi = g < 0.0 ? penalty : 0.0;
      return;
    }
    const double g0 = regularization_gap;
    if (g >= g0) {
      phi = d_phi = dd_phi = 0.0;
    } else if (g >= 0.0) {
      const double q = g0 - g;
      phi = penalty * q * q * q / (6.0 * g0);
      d_phi = -penalty * q * q / (2.0 * g0);
      dd_phi = penalty * q / g0;
    } else {
      phi = penalty * (g0 * g0 / 6.0 - 0.5 * g * g0 + 0.5 * g * g);
      d_phi = -penalty * (0.5 * g0 - g);
      dd_phi = penalty;
    }
  }
};

}  // namespace bc
