// The tunnelling guard's detector (docs/formulation.md (6.9)–(6.11)): has one beam
// element passed through another between the last converged state of a sub-step and
// the current state (a Newton iterate, or the converged state of the attempt)?
//
// The side indicator is the centerline separation d = x_A(s*) − x_B(t*) at the closest
// points of the two element centerlines ((s*, t*) ∈ [−1, 1]², (6.9)): the curves the
// formulation's contact geometry is built on, i.e. through all nodes (curved for 3-node
// elements; the chord solution refined by projected Newton) or the end-node chords. The pair
// has crossed when the separation reversed, d⁰ · d < 0, while the straight path from d⁰
// to d passes within the contact distance R_A + R_B of zero (6.10); closest points at a
// beam end (no neighbouring element beyond it) do not count, since a beam may pass
// around its end (6.11). The detector is geometric only, so it serves every
// element-pair formulation alike. Units: m.
#pragma once

#include <Eigen/Dense>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "formulations/search/centerline.hpp"

namespace bc {

/// The separation of two element centerlines at their closest points (6.9).
struct CenterlineSeparation {
  Vec3 vector = Vec3::Zero();  ///< d = x_A(s) − x_B(t) [m]
  double s = 0.0, t = 0.0;     ///< closest-point parameters on A and B, in [−1, 1]
};

/// Closest points of two centerlines (2 or 3 nodes each): the chord closest points
/// (chord_closest_parameters) refined by at most 8 projected Newton steps on
/// ½|x_A(s) − x_B(t)|² over [−1, 1]². Parallel or near-degenerate curves (singular
/// reduced Hessian) keep the last iterate, which for straight elements is the chord
/// solution.
template <int NA, int NB>
CenterlineSeparation centerline_separation(const Centerline<NA>& a, const Centerline<NB>& b);

/// The separation of two model elements in the current or the converged configuration,
/// on their centerlines through all nodes or (`chords`) on their end-node chords.
CenterlineSeparation element_separation(const Model& model, const ModelState& state, int element_a,
                                        int element_b, Configuration configuration, bool chords);

/// The verdict of (6.10) for the separations d⁰ (last converged state) and d (now).
struct CrossingTest {
  bool crossed = false;
  /// min over τ ∈ [0, 1] of |(1 − τ) d⁰ + τ d| [m]: how close the centerlines came on
  /// the straight path between the two states.
  double closest = 0.0;
};

/// (6.10): crossed ⇔ |d⁰| > 10⁻⁹ reach, d⁰ · d < 0 and closest < reach (reach = R_A + R_B).
CrossingTest centerline_crossing(const Vec3& before, const Vec3& now, double reach);

/// (6.11): the closest point with parameter `xi` on `element` lies at an end of its beam
/// (ξ = −1 on the beam's first element or ξ = +1 on its last), where no element
/// continues the beam.
bool at_beam_end(const Model& model, int element, double xi);

/// (6.11): whether the pair (element_a, element_b) is tested with these separations: no
/// closest point at a beam end in either state, and inside both elements (|s|, |t| < 1)
/// in at least one state (otherwise d joins element end points and has no side).
bool crossing_testable(const Model& model, int element_a, int element_b,
                       const CenterlineSeparation& before, const CenterlineSeparation& now);

}  // namespace bc
