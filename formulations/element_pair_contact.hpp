// Contact management shared by every element-pair formulation (docs/formulation.md §6,
// (6.1)–(6.8); interface: docs/architecture.md "The contact interface today"): the FCL
// broad phase, the per-pair history committed with a converged sub-step and rolled
// back on bisection, assembly of the pair blocks, the reports and the statistics. A
// formulation only supplies evaluate_pair():
// (pair geometry, history) → (status, residual, tangent, contact points).
//
// Broad phase ((6.1)–(6.4)): updated at the start of every sub-step attempt, and again
// inside the Newton iterations only when a node moved more than margin/2 since the
// last update ((6.3); broad_phase.hpp explains why that keeps the candidate list
// complete).
//
// Contacts sliding across element ends: history coordinates follow the layout
// [ζ_A, θ_A, ζ_B, θ_B] (ζ ∈ [−1, 1] inside the element). A formulation may report
// a contact slightly beyond an element end (|ζ| ≤ 1 + tolerance, the paper's
// "possible neighbour", (6.5)). When a pair that was in contact reports its point
// beyond an end (or outside_element), the manager hands the history to the
// neighbouring pair beyond that end (ζ shifted by ∓2, penetrating kept; (6.6)) unless
// that pair has a contact of its own, and evaluates it in the same pass (again, if it
// came earlier in the candidate list), so no Newton iteration sees the contact vanish.
// Then, among neighbouring pairs whose points coincide, exactly one is kept ((6.7),
// (6.8)): one whose point is inside its elements, else the one overshooting least (a
// convex element end); between equals, the pair that carried the contact before
// keeps it (so the choice does not flip between iterations), else the deeper. So a
// contact is neither lost nor counted twice.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Dense>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "formulations/contact_formulation.hpp"
#include "formulations/search/broad_phase.hpp"

namespace bc {

/// Largest pair block: two 3-node elements.
inline constexpr int kMaxPairDofs = 2 * 3 * kDofsPerNode;
using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPairDofs, 1>;
using PairMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPairDofs, kMaxPairDofs>;

/// History a formulation keeps per element pair between Newton iterations and sub-steps.
struct PairHistory {
  Eigen::Vector4d coordinates =
      Eigen::Vector4d::Zero();  ///< last local solution (formulation-defined)
  bool has_coordinates = false;
  bool penetrating = false;  ///< the pair was in contact (negative gap)
  bool carried =
      false;  ///< the manager assembled this pair's contact last time (set by the manager)
};

/// What evaluate_pair() returns for one pair.
struct PairEvaluation {
  int dof_count = 0;
  std::array<int, kMaxPairDofs> dofs{};
  PairVector residual;
  PairMatrix tangent;
  bool contributes = false;  ///< residual/tangent are to be assembled
  bool failed = false;       ///< a local problem that must converge did not: bisect
  LocalStatus status = LocalStatus::converged;  ///< the pair's (worst) local status
  int local_iterations = 0;
  double penetration = 0.0;  ///< ≥ 0 [m], largest over the pair's points
  PairHistory history;       ///< to be kept for the next iteration / sub-step
  std::vector<ContactReport>
      points;  ///< active contact points (beam/element fields filled by the manager)
  void reset();
};

class ElementPairContact : public ContactFormulation {
 public:
  ElementPairContact(const Model& model, const ContactSettings& settings);
  ~ElementPairContact() override;

  void begin_substep(const Model& model, const ModelState& state) override;
  bool assemble(const Model& model, const ModelState& state, SystemAssembly& assembly) override;
  void commit(const Model& model, const ModelState& state) override;
  void rollback() override;
  std::vector<ContactReport> reports() const override { return committed_reports_; }
  ContactStatistics statistics() const override { return statistics_; }

  const BroadPhase& broad_phase() const { return *broad_phase_; }
  const ContactSettings& settings() const { return settings_; }

  /// Global DOF indices of the two end nodes of `element` (12 entries) into `dofs` at `offset`.
  static void end_node_dofs(const Model& model, int element, std::array<int, kMaxPairDofs>& dofs,
                            int offset);

 protected:
  /// Evaluate one candidate pair at the current state. `previous` is the pair's
  /// history (last iteration of this sub-step, or the last converged sub-step), or
  /// null for a new pair.
  virtual void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                             const PairHistory* previous, bool with_tangent,
                             PairEvaluation& out) = 0;

 private:
  static std::uint64_t key(const CandidatePair& pair);
  /// Evaluate one pair; a contributing evaluation is kept in contributions_, the
  /// neighbour its contact was handed to (if any) appended to `handed_to`.
  void evaluate(const Model& model, const ModelState& state, const CandidatePair& pair,
                bool with_tangent, std::vector<CandidatePair>& handed_to);

  struct Contribution {
    CandidatePair pair;
    PairEvaluation evaluation;
    bool carried_before = false;  ///< the pair carried the contact at its previous evaluation
  };
  std::vector<Contribution> contributions_;
  bool evaluation_failed_ = false;
  /// Hand the history of a pair whose contact left it across an element end to the
  /// neighbouring pair; returns the neighbour (element_a < 0 if none or if the
  /// neighbour already carries a contact of its own).
  CandidatePair hand_over(const Model& model, const CandidatePair& pair,
                          const PairHistory& previous, const Eigen::Vector4d& exit_coordinates);
  void update_broad_phase(const Model& model, const ModelState& state);

  ContactSettings settings_;
  std::unique_ptr<BroadPhase> broad_phase_;
  std::unordered_map<std::uint64_t, PairHistory> committed_history_, trial_history_;
  std::vector<ContactReport> committed_reports_, trial_reports_;
  std::array<long, kLocalStatusCount> trial_status_counts_{};
  int trial_local_iterations_max_ = 0;
  double trial_penetration_max_ = 0.0;
  ContactStatistics statistics_;
  PairEvaluation evaluation_;
};

/// Default broad-phase margin of a model: the largest section bounding radius (6.4).
double default_contact_margin(const Model& model);

}  // namespace bc
