// The node-to-surface formulation plugged into the solver (docs/formulation.md §11):
// every candidate element pair carries n_ζ × n_θ slave points on its slave element's
// surface, projected onto the master element's surface (nts_projection.hpp) and
// enforced by a pressure penalty with tributary areas and the consistent tangent
// (nts_pair_kernel.hpp).
//
// Slave and master (11.16): the pair's element_a (the lower global element index; the
// elements are numbered beam by beam, so for two beams the slave is the one listed first
// in the scene) is the slave, element_b the master. `symmetric = true` evaluates both
// passes, A's points on B and B's points on A, each with half the penalty (two-pass);
// settings_used() records which. Pair DOFs: the 12 end-node DOFs of each element, A then
// B (as MS-MS). Point index within the pair: i·n_θ + j for the first pass, n_A + i·n_θ + j
// for the second (n_A = A's point count).
//
// One ContactPointContribution per active slave point; `identity` is the slave point's
// (slave element, i, j), so that the manager keeps one copy of a slave point that projects
// validly onto two neighbouring master elements (possible neighbours up to |ζ| ≤ 1.1,
// (6.5)), choosing by overshoot max(0, |ζ_B| − 1) (6.7)–(6.8).
// History per point: values [ζ, θ] of its projection on the master, valid, active. A pair
// whose points all lie outside the master's enclosure and have no projection keeps no
// history. A point that was active and whose projection now fails (not_converged,
// near_parallel) fails the evaluation: the solver bisects.
// Hand-over (11.17): a point that acted and now leaves the master across an end is given
// to the neighbouring pair beyond that end with ζ ∓ 2, when that pair lists the slave
// element first as well (not `swapped`). When it is swapped the slave element is that
// pair's master, and the point is not one of its first-pass slave points: nothing is
// handed over, and the neighbour pair projects its own points from scratch.
#pragma once

#include <cstdint>
#include <vector>

#include "formulations/element_pair_contact.hpp"
#include "formulations/node_to_surface/nts_pair_kernel.hpp"
#include "formulations/node_to_surface/nts_projection.hpp"
#include "formulations/registry.hpp"

namespace bc {

/// Settings of [contact.node_to_surface].
struct NtsSettings {
  PenaltyChoice penalty;  ///< ε_p [N/m³]: own key, else [contact] penalty / ℓ² (11.15)
  int points_zeta = 8;    ///< n_ζ per element
  int points_theta = 16;  ///< n_θ per element
  ZetaRule zeta_rule = ZetaRule::gauss;
  bool symmetric = false;  ///< two-pass: both elements' points, half the penalty each
  NtsProjectionOptions local;
};

/// ℓ of the default pressure penalty (11.15): the largest semi-axis over the model's
/// sections [m] (0 for a model without sections).
double nts_penalty_length(const Model& model);

/// Read [contact.node_to_surface] (keys: penalty, points_zeta, points_theta, zeta_rule,
/// symmetric, local_tolerance, local_max_iterations).
NtsSettings read_nts_settings(const Model& model, const ContactSettings& settings,
                              const SettingsReader& reader);

/// A model element as the kernel sees it: end nodes now and at the last converged state.
NtsElement nts_element(const Model& model, const ModelState& state, int element);

/// Identity of slave point `point` (= i·n_θ + j) of `slave_element`, unique in the model.
inline std::uint64_t nts_point_identity(int slave_element, int point) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(slave_element)) << 32) |
         static_cast<std::uint32_t>(point);
}

class NodeToSurfaceContact final : public ElementPairContact {
 public:
  NodeToSurfaceContact(const Model& model, const ContactSettings& settings, NtsSettings nts,
                       SettingsUsed used);
  std::string_view name() const override { return "node_to_surface"; }
  SettingsUsed settings_used() const override { return used_; }

 protected:
  void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                     const std::vector<ContactPointHistory>& previous, bool with_tangent,
                     PairEvaluation& out) override;
  /// ζ of the projection shifted by ∓2 across the master end it left through; nothing
  /// when the neighbour pair is swapped (header comment).
  std::optional<ContactPointHistory> transfer_history(const ContactPointHistory& exit, int side_a,
                                                      int side_b, bool swapped) const override;
  /// Its surfaces are those of MS-MS, on the end-node chords: the guard (6.9) uses them.
  bool contact_on_chords() const override { return true; }

 private:
  /// One pass: the slave points of `slave` (global `slave_element`) on `master`, point
  /// indices from `offset`; `slave_is_a`: the slave is the pair's element A.
  void evaluate_pass(const NtsElement& slave, int slave_element, const NtsSlaveGrid& grid,
                     const NtsElement& master, int offset, int total_points, bool slave_is_a,
                     const std::vector<ContactPointHistory>& previous, bool with_tangent,
                     PairEvaluation& out);
  const NtsSlaveGrid& grid_of(const Model& model, int element) const;

  NtsSettings settings_;
  SettingsUsed used_;
  std::vector<NtsSlaveGrid> grid_of_section_;  ///< by model section index
  NtsPairResult result_;                       ///< scratch, reused (allocation-free hot path)
  std::vector<NtsPointHistory> previous_;      ///< scratch
};

/// The registry entry of node-to-surface (formulations/registry.cpp).
FormulationEntry node_to_surface_formulation_entry();

}  // namespace bc
