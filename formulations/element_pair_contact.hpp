// Contact management shared by every element-pair formulation (docs/formulation.md
// §6, docs/architecture.md "The contact layer"): the FCL broad phase (6.1)–(6.4),
// per-point histories committed with a converged sub-step and rolled back on
// bisection, the hand-over of a contact across an element end, the choice of one
// pair per physical contact (6.7)–(6.8), assembly, reports and statistics.
//
// A formulation supplies evaluate_pair(): (pair geometry, state, the pair's point
// histories) → (its DOFs, new point histories, and one contribution — residual,
// tangent, report — per acting contact point). The manager never looks inside a
// history: its layout (ContactPointHistory::values) belongs to the formulation,
// which also transforms it when a contact moves to the neighbouring pair
// (transfer_history()).
//
// Broad phase: updated at the start of every sub-step attempt, and again inside the
// Newton iterations only when a node moved more than margin/2 since the last update.
//
// Contacts sliding across element ends. A formulation may report a point slightly
// beyond an element end (MS-MS: |ζ| ≤ 1.1, the "possible neighbour", (6.5)). When a
// point that acted before leaves its pair across an end (the formulation says so
// with a HandOver: which end of A and/or B), the manager gives the point's history,
// transformed by the formulation, to the neighbouring pair beyond that end — unless
// that pair already has an acting history for the point — and evaluates it in the
// same pass (again, if it came earlier in the candidate list), so no Newton iteration
// sees the contact vanish. Then, among contributions of neighbouring pairs with the
// same `identity` whose points on A coincide (within the larger bounding radius),
// exactly one is kept: the smaller overshoot beyond its elements, then the one that
// was assembled before (so the choice does not flip between iterations), then the
// deeper one (6.8). So a contact is neither lost nor counted twice.
//
// Tunnelling guard (6.9)–(6.11), on unless [contact] tunnelling_guard = false: when a
// state passes the solver's convergence test (accept()), every pair that was a candidate
// at the start of the attempt or is one now is tested for a reversed centerline
// separation since the last converged state (formulations/search/crossing_guard.hpp).
// A crossed pair rejects the state (crossing_detected()), so the solver rolls back and
// bisects the sub-step.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Dense>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "formulations/contact_formulation.hpp"
#include "formulations/contact_settings.hpp"
#include "formulations/search/broad_phase.hpp"
#include "formulations/search/crossing_guard.hpp"

namespace bc {

/// Largest pair block: two 3-node elements with all six DOFs per node.
inline constexpr int kMaxPairDofs = 2 * 3 * kDofsPerNode;
using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPairDofs, 1>;
using PairMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPairDofs, kMaxPairDofs>;

/// History of one contact point of one element pair, kept between Newton iterations
/// and sub-steps. `values` is laid out by the formulation (MS-MS: [ζ_A, θ_A, ζ_B, θ_B]).
struct ContactPointHistory {
  static constexpr int kValues = 6;
  std::array<double, kValues> values{};
  bool valid = false;    ///< values hold a previous local solution
  bool active = false;   ///< the point acted (was in contact) at its last evaluation
  bool carried = false;  ///< set by the manager: its contribution was assembled last time
};

/// One acting contact point of an evaluated pair.
struct ContactPointContribution {
  /// Leaves the residual and tangent storage (up to kMaxPairDofs², 10 KB) unset:
  /// add_contribution() zeroes only the pair's own block, which a value-initialised
  /// aggregate would clear entirely at every contact point.
  ContactPointContribution() {}
  int point = 0;  ///< index within the pair (its history slot)
  /// Points of neighbouring pairs with the same identity whose positions coincide are
  /// one physical contact (MS-MS: 0 for its single point).
  std::uint64_t identity = 0;
  /// False for points that cannot be another pair's contact (line-to-line Gauss points
  /// belong to one master element by the segmentation): never deduplicated.
  bool may_duplicate = true;
  double overshoot = 0.0;    ///< how far its coordinates lie beyond its elements' ends (≥ 0)
  double penetration = 0.0;  ///< ≥ 0 [m]
  ContactReport report;      ///< beam and element fields are filled by the manager
  PairVector residual;       ///< over the pair's DOFs
  PairMatrix tangent;        ///< over the pair's DOFs (only when assembling the tangent)
};

/// A point that acted before and has now left its pair across an element end.
struct HandOver {
  int point = 0;
  int side_a = 0;  ///< end of element A it left through: −1 (ζ = −1), +1, or 0 (not A)
  int side_b = 0;  ///< likewise for element B
  ContactPointHistory exit;  ///< its new history in this pair's layout
};

/// What evaluate_pair() fills for one pair (reset by the manager before each call).
class PairEvaluation {
 public:
  int dof_count = 0;
  std::array<int, kMaxPairDofs> dofs{};
  /// The pair's new point histories, one per point slot (the formulation sizes it).
  std::vector<ContactPointHistory> histories;
  std::vector<HandOver> hand_overs;
  bool failed = false;  ///< a local problem that must converge did not: bisect
  /// Mark the evaluation failed with the reason (the first one of a pass is reported).
  void fail(std::string reason);
  const std::string& failure() const { return failure_; }

  /// A new contribution (residual and tangent sized to dof_count, zeroed).
  ContactPointContribution& add_contribution(int point);
  /// Count one local problem solved for this pair.
  void count_local_problem(LocalStatus status, int iterations);

  /// For the manager.
  void reset(std::vector<ContactPointContribution>* sink, bool with_tangent);
  const std::array<long, kLocalStatusCount>& status_counts() const { return status_counts_; }
  int local_iterations_max() const { return local_iterations_max_; }

 private:
  std::vector<ContactPointContribution>* sink_ = nullptr;
  std::string failure_;
  bool with_tangent_ = true;
  std::array<long, kLocalStatusCount> status_counts_{};
  int local_iterations_max_ = 0;
};

class ElementPairContact : public ContactFormulation {
 public:
  ElementPairContact(const Model& model, const ContactSettings& settings);
  ~ElementPairContact() override;

  void begin_substep(const Model& model, const ModelState& state) override;
  bool assemble(const Model& model, const ModelState& state, SystemAssembly& assembly) override;
  /// The tunnelling guard (6.9)–(6.11) at the state that passed the convergence test.
  bool accept(const Model& model, const ModelState& state) override;
  void commit(const Model& model, const ModelState& state) override;
  void rollback() override;
  std::vector<ContactReport> reports() const override { return committed_reports_; }
  std::string failure_reason() const override { return failure_reason_; }
  bool crossing_detected() const override { return crossing_detected_; }
  std::uint64_t active_set() const override { return active_set_; }
  ContactStatistics statistics() const override { return statistics_; }

  const BroadPhase& broad_phase() const { return *broad_phase_; }
  const ContactSettings& contact_settings() const { return settings_; }

  /// Global DOF indices of the two end nodes of `element` (12) into `dofs` at `offset`.
  static void end_node_dofs(const Model& model, int element, std::array<int, kMaxPairDofs>& dofs,
                            int offset);
  /// Global indices of the displacement DOFs (3 per node) of every node of `element`
  /// (ends first, then the middle node) into `dofs` at `offset`; returns the count.
  static int displacement_dofs(const Model& model, int element, std::array<int, kMaxPairDofs>& dofs,
                               int offset);

 protected:
  /// Evaluate one candidate pair at the current state.
  /// @param previous  the pair's point histories (last iteration of this sub-step, or
  ///                  the last converged sub-step); empty for a new pair
  virtual void evaluate_pair(const Model& model, const ModelState& state, const CandidatePair& pair,
                             const std::vector<ContactPointHistory>& previous, bool with_tangent,
                             PairEvaluation& out) = 0;

  /// The history `exit` of a point that left a pair through the ends `side_a`,
  /// `side_b` (±1, or 0), re-expressed for the neighbouring pair beyond those ends;
  /// `swapped`: the neighbour pair lists the two elements the other way round. The
  /// default hands nothing over (formulations whose points cannot cross ends).
  virtual std::optional<ContactPointHistory> transfer_history(const ContactPointHistory& exit,
                                                              int side_a, int side_b,
                                                              bool swapped) const;

  /// The largest positive gap at which the formulation's law still acts [m] (0 for a
  /// penalty acting only on penetration). The capsule screen (6.4a) keeps every pair
  /// whose enclosures come closer than this.
  virtual double activation_gap() const { return 0.0; }

  /// Whether the formulation's contact geometry is spanned by the end-node chords of
  /// the elements (MS-MS, node-to-surface) rather than the centerlines through all
  /// nodes (point-to-point, line-to-line): the tunnelling guard's side indicator (6.9)
  /// is taken on the same curves.
  virtual bool contact_on_chords() const { return false; }

 private:
  static std::uint64_t key(const CandidatePair& pair);
  /// (6.4a): the capsules around the two element chords, radius R + sagitta, are more
  /// than the margin plus activation_gap() apart, so no point of the pair can act.
  bool capsules_apart(const Model& model, const ModelState& state, const CandidatePair& pair) const;
  /// Evaluate one pair; its contributions are appended to contributions_, the
  /// neighbours its contacts were handed to (if any) to `handed_to`.
  void evaluate(const Model& model, const ModelState& state, const CandidatePair& pair,
                bool with_tangent, std::vector<CandidatePair>& handed_to);
  /// Give the history of a point that left `pair` to the neighbouring pair; returns the
  /// neighbour (element_a < 0 if there is none or it has an acting history of its own).
  CandidatePair hand_over(const Model& model, const CandidatePair& pair,
                          const ContactPointHistory& previous, const HandOver& request);
  /// Among contributions of neighbouring pairs that are one physical contact, keep one.
  void keep_one_per_contact(const Model& model, std::vector<char>& kept) const;
  void assemble_kept(const Model& model, const std::vector<char>& kept, SystemAssembly& assembly);
  void update_broad_phase(const Model& model, const ModelState& state);
  /// The tunnelling guard (6.9)–(6.11) over the pairs that were candidates at the start
  /// of the attempt and those that are now: false (with failure_reason_) if one crossed.
  bool no_pair_crossed(const Model& model, const ModelState& state);
  /// (6.10) for one pair; sets failure_reason_ when it crossed.
  bool pair_crossed(const Model& model, const ModelState& state, const CandidatePair& pair);

  /// Contributions of the current pass, and per pair its DOFs and where its
  /// contributions start in `contributions_`.
  struct PairRecord {
    CandidatePair pair;
    int dof_count = 0;
    std::array<int, kMaxPairDofs> dofs{};
    std::size_t first = 0, count = 0;
  };
  std::vector<ContactPointContribution> contributions_;
  std::vector<PairRecord> records_;
  std::vector<char> carried_before_;  ///< per contribution
  bool evaluation_failed_ = false;
  bool crossing_detected_ = false;
  std::uint64_t active_set_ = 0;  ///< of the last assemble(): see active_set()
  std::string failure_reason_;
  /// Tunnelling guard: the candidates at the start of the attempt, and the centerline
  /// separations (6.9) of the pairs in the converged configuration of the sub-step.
  std::vector<CandidatePair> start_candidates_;
  std::unordered_map<std::uint64_t, CenterlineSeparation> converged_separation_;

  ContactSettings settings_;
  std::unique_ptr<BroadPhase> broad_phase_;
  using PairHistories = std::vector<ContactPointHistory>;
  std::unordered_map<std::uint64_t, PairHistories> committed_history_, trial_history_;
  std::vector<ContactReport> committed_reports_, trial_reports_;
  std::array<long, kLocalStatusCount> trial_status_counts_{};
  std::array<long, kLocalStatusCount> attempt_status_counts_{};  ///< all iterations of the attempt
  int trial_local_iterations_max_ = 0;
  double trial_penetration_max_ = 0.0;
  ContactStatistics statistics_;
  PairEvaluation evaluation_;
  PairVector pair_residual_;
  PairMatrix pair_tangent_;
};

/// Default broad-phase margin of a model (6.4): the largest section bounding radius.
double default_contact_margin(const Model& model);

}  // namespace bc
