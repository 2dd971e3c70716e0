#include "formulations/element_pair_contact.hpp"

#include <algorithm>
#include <chrono>
#include <span>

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

void ElementPairContact::update_broad_phase(const Model& model, const ModelState& state) {
  const auto start = Clock::now();
  broad_phase_->update(model, state);
  statistics_.broad_phase_time_s += seconds_since(start);
}

void ElementPairContact::begin_substep(const Model& model, const ModelState& state) {
  trial_history_ = committed_history_;
  update_broad_phase(model, state);
}

bool ElementPairContact::assemble(const Model& model, const ModelState& state,
                                  SystemAssembly& assembly) {
  const auto start = Clock::now();
  if (broad_phase_->moved_beyond_margin(model, state)) update_broad_phase(model, state);
  trial_reports_.clear();
  trial_status_counts_.fill(0);
  trial_local_iterations_max_ = 0;
  trial_penetration_max_ = 0.0;
  bool ok = true;
  for (const CandidatePair& pair : broad_phase_->candidates()) {
    const std::uint64_t pair_key = key(pair);
    const auto found = trial_history_.find(pair_key);
    const PairHistory* previous = found == trial_history_.end() ? nullptr : &found->second;
    evaluation_.reset();
    evaluate_pair(model, state, pair, previous, assembly.with_tangent(), evaluation_);
    ++trial_status_counts_[static_cast<int>(evaluation_.status)];
    trial_local_iterations_max_ = std::max(trial_local_iterations_max_, evaluation_.local_iterations);
    if (evaluation_.failed) ok = false;
    trial_history_[pair_key] = evaluation_.history;
    if (!evaluation_.contributes) continue;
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
