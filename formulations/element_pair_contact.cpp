#include "formulations/element_pair_contact.hpp"

#include <algorithm>
#include <chrono>
#include <span>
#include <utility>

namespace bc {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

void PairEvaluation::reset() {
  dof_count = 0;
  contributes = false;
  failed = false;
  status = LocalStatus::converged;
  local_iterations = 0;
  penetration = 0.0;
  history = PairHistory{};
  points.clear();
}

double default_contact_margin(const Model& model) {
  double radius = 0.0;
  for (const NamedSection& section : model.sections) {
    radius = std::max(radius, section.section.bounding_radius());
  }
  return radius;
}

ElementPairContact::ElementPairContact(const Model& model, const ContactSettings& settings)
    : settings_(settings) {
  if (settings_.margin < 0.0) settings_.margin = default_contact_margin(model);
  broad_phase_ = std::make_unique<BroadPhase>(model, settings_.margin);
}

ElementPairContact::~ElementPairContact() = default;

std::uint64_t ElementPairContact::key(const CandidatePair& pair) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(pair.element_a)) << 32) |
         static_cast<std::uint32_t>(pair.element_b);
}

void ElementPairContact::end_node_dofs(const Model& model, int element,
                                       std::array<int, kMaxPairDofs>& dofs, int offset) {
  const Element& e = model.elements[element];
  for (int end = 0; end < 2; ++end) {
    for (int k = 0; k < kDofsPerNode; ++k) {
      dofs[offset + kDofsPerNode * end + k] = kDofsPerNode * e.nodes[end] + k;
    }
  }
}

namespace {

// The element next to `element` on its beam beyond the end ζ = side (±1), or −1.
int neighbour_element(const Model& model, int element, int side) {
  const Element& e = model.elements[element];
  const std::vector<int>& along = model.beams[e.beam].elements;
  const int index = e.index_in_beam + side;
  if (index < 0 || index >= static_cast<int>(along.size())) return -1;
  return along[index];
}

}  // namespace

CandidatePair ElementPairContact::hand_over(const Model& model, const CandidatePair& pair,
                                            const PairHistory& previous,
                                            const Eigen::Vector4d& exit_coordinates) {
  const auto side_of = [](double zeta) { return zeta > 1.0 ? 1 : (zeta < -1.0 ? -1 : 0); };
  const int side_a = side_of(exit_coordinates[0]);
  const int side_b = side_of(exit_coordinates[2]);
  int element_a = pair.element_a, element_b = pair.element_b;
  if (side_a != 0) element_a = neighbour_element(model, element_a, side_a);
  if (side_b != 0) element_b = neighbour_element(model, element_b, side_b);
  if (element_a < 0 || element_b < 0) return CandidatePair{};
  PairHistory moved = previous;
  moved.coordinates = exit_coordinates;
  moved.coordinates[0] -= 2.0 * side_a;
  moved.coordinates[2] -= 2.0 * side_b;
  moved.has_coordinates = true;
  moved.penetrating = true;
  CandidatePair neighbour{element_a, element_b};
  if (element_a > element_b) {
    neighbour = CandidatePair{element_b, element_a};
    std::swap(moved.coordinates[0], moved.coordinates[2]);
    std::swap(moved.coordinates[1], moved.coordinates[3]);
    moved.normal = -moved.normal;
  }
  const auto existing = trial_history_.find(key(neighbour));
  if (existing != trial_history_.end() && existing->second.penetrating) return neighbour;
  trial_history_[key(neighbour)] = moved;
  return neighbour;
}

void ElementPairContact::update_broad_phase(const Model& model, const ModelState& state) {
  const auto start = Clock::now();
  broad_phase_->update(model, state);
  statistics_.broad_phase_time_s += seconds_since(start);
}

void ElementPairContact::begin_substep(const Model& model, const ModelState& state) {
  trial_history_ = committed_history_;
  update_broad_phase(model, state);
}

bool ElementPairContact::evaluate_and_assemble(const Model& model, const ModelState& state,
                                               const CandidatePair& pair, SystemAssembly& assembly,
                                               CandidatePair& handed_to) {
  const std::uint64_t pair_key = key(pair);
  const auto found = trial_history_.find(pair_key);
  const PairHistory* previous = found == trial_history_.end() ? nullptr : &found->second;
  evaluation_.reset();
  evaluate_pair(model, state, pair, previous, assembly.with_tangent(), evaluation_);
  ++trial_status_counts_[static_cast<int>(evaluation_.status)];
  trial_local_iterations_max_ = std::max(trial_local_iterations_max_, evaluation_.local_iterations);
  const bool left_across_end = previous != nullptr && previous->penetrating &&
                               evaluation_.status == LocalStatus::outside_element;
  const PairHistory left_from = left_across_end ? *previous : PairHistory{};
  trial_history_[pair_key] = evaluation_.history;
  handed_to = left_across_end ? hand_over(model, pair, left_from, evaluation_.history.coordinates)
                              : CandidatePair{};
  if (!evaluation_.contributes) return !evaluation_.failed;
  trial_penetration_max_ = std::max(trial_penetration_max_, evaluation_.penetration);
  const std::span<const int> dofs(evaluation_.dofs.data(), evaluation_.dof_count);
  if (assembly.with_tangent()) {
    assembly.add(dofs, evaluation_.residual, evaluation_.tangent);
  } else {
    assembly.add_residual(dofs, evaluation_.residual);
  }
  const Element& element_a = model.elements[pair.element_a];
  const Element& element_b = model.elements[pair.element_b];
  for (ContactReport report : evaluation_.points) {
    report.beam_a = element_a.beam;
    report.element_a = element_a.index_in_beam;
    report.beam_b = element_b.beam;
    report.element_b = element_b.index_in_beam;
    trial_reports_.push_back(report);
  }
  return !evaluation_.failed;
}

bool ElementPairContact::assemble(const Model& model, const ModelState& state,
                                  SystemAssembly& assembly) {
  const auto start = Clock::now();
  if (broad_phase_->moved_beyond_margin(model, state)) update_broad_phase(model, state);
  trial_reports_.clear();
  trial_status_counts_.fill(0);
  trial_local_iterations_max_ = 0;
  trial_penetration_max_ = 0.0;
  const std::vector<CandidatePair>& candidates = broad_phase_->candidates();
  bool ok = true;
  // Pairs that received a contact from a neighbour after their own evaluation in
  // this pass are evaluated again at once, so that no Newton iteration sees the
  // contact vanish while it moves across an element end.
  std::vector<CandidatePair> revisit;
  for (const CandidatePair& pair : candidates) {
    CandidatePair handed_to;
    ok = evaluate_and_assemble(model, state, pair, assembly, handed_to) && ok;
    if (handed_to.element_a >= 0 && handed_to < pair) revisit.push_back(handed_to);
  }
  for (std::size_t k = 0; k < revisit.size() && k < 4 * candidates.size(); ++k) {
    const CandidatePair pair = revisit[k];
    if (!std::binary_search(candidates.begin(), candidates.end(), pair)) continue;
    CandidatePair handed_to;
    ok = evaluate_and_assemble(model, state, pair, assembly, handed_to) && ok;
    if (handed_to.element_a >= 0) revisit.push_back(handed_to);
  }
  statistics_.contact_time_s += seconds_since(start);
  return ok;
}

void ElementPairContact::commit(const Model&, const ModelState&) {
  committed_history_.clear();
  for (const CandidatePair& pair : broad_phase_->candidates()) {
    const auto found = trial_history_.find(key(pair));
    if (found != trial_history_.end()) committed_history_.insert(*found);
  }
  trial_history_ = committed_history_;
  committed_reports_ = trial_reports_;
  for (int s = 0; s < kLocalStatusCount; ++s) statistics_.status_counts[s] += trial_status_counts_[s];
  statistics_.active_contacts_max =
      std::max(statistics_.active_contacts_max, static_cast<int>(committed_reports_.size()));
  statistics_.local_iterations_max =
      std::max(statistics_.local_iterations_max, trial_local_iterations_max_);
  statistics_.max_penetration = std::max(statistics_.max_penetration, trial_penetration_max_);
}

void ElementPairContact::rollback() { trial_history_ = committed_history_; }

}  // namespace bc
