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
  }
  const auto existing = trial_history_.find(key(neighbour));
  if (existing != trial_history_.end() && existing->second.penetrating) return CandidatePair{};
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

namespace {

// How far the pair's contact point lies beyond its elements' ends (0: inside).
double overshoot(const PairHistory& history) {
  return std::max(
      {0.0, std::abs(history.coordinates[0]) - 1.0, std::abs(history.coordinates[2]) - 1.0});
}

// Two elements on the same beam, next to each other.
bool adjacent(const Model& model, int e, int f) {
  const Element& x = model.elements[e];
  const Element& y = model.elements[f];
  return x.beam == y.beam && std::abs(x.index_in_beam - y.index_in_beam) == 1;
}

// Pairs that can carry the same physical contact across an element end.
bool neighbouring_pairs(const Model& model, const CandidatePair& p, const CandidatePair& q) {
  const auto same_or_adjacent = [&](int e, int f) { return e == f || adjacent(model, e, f); };
  const bool direct =
      same_or_adjacent(p.element_a, q.element_a) && same_or_adjacent(p.element_b, q.element_b);
  const bool crossed =
      same_or_adjacent(p.element_a, q.element_b) && same_or_adjacent(p.element_b, q.element_a);
  return !(p == q) && (direct || crossed);
}

}  // namespace

void ElementPairContact::evaluate(const Model& model, const ModelState& state,
                                  const CandidatePair& pair, bool with_tangent,
                                  std::vector<CandidatePair>& handed_to) {
  const std::uint64_t pair_key = key(pair);
  const auto found = trial_history_.find(pair_key);
  const PairHistory* previous = found == trial_history_.end() ? nullptr : &found->second;
  const bool was_penetrating = previous != nullptr && previous->penetrating;
  const bool carried_before = previous != nullptr && previous->carried;
  const PairHistory before = was_penetrating ? *previous : PairHistory{};
  evaluation_.reset();
  evaluate_pair(model, state, pair, previous, with_tangent, evaluation_);
  ++trial_status_counts_[static_cast<int>(evaluation_.status)];
  trial_local_iterations_max_ = std::max(trial_local_iterations_max_, evaluation_.local_iterations);
  if (evaluation_.failed) evaluation_failed_ = true;
  trial_history_[pair_key] = evaluation_.history;
  // A contact that left the elements (or is about to: a point slightly beyond an
  // end) is offered to the neighbouring pair beyond that end.
  const bool left = evaluation_.status == LocalStatus::outside_element ||
                    (evaluation_.contributes && overshoot(evaluation_.history) > 0.0);
  if (was_penetrating && left) {
    const CandidatePair neighbour = hand_over(model, pair, before, evaluation_.history.coordinates);
    if (neighbour.element_a >= 0) handed_to.push_back(neighbour);
  }
  if (evaluation_.contributes)
    contributions_.push_back(Contribution{pair, evaluation_, carried_before});
}

bool ElementPairContact::assemble(const Model& model, const ModelState& state,
                                  SystemAssembly& assembly) {
  const auto start = Clock::now();
  if (broad_phase_->moved_beyond_margin(model, state)) update_broad_phase(model, state);
  trial_reports_.clear();
  trial_status_counts_.fill(0);
  trial_local_iterations_max_ = 0;
  trial_penetration_max_ = 0.0;
  evaluation_failed_ = false;
  contributions_.clear();
  const std::vector<CandidatePair>& candidates = broad_phase_->candidates();

  // 1. Evaluate every candidate. A pair that received a contact from a neighbour
  //    after its own evaluation in this pass is evaluated again at once, so that
  //    no Newton iteration sees a contact vanish while it crosses an element end.
  std::vector<CandidatePair> handed_to;
  std::vector<CandidatePair> revisit;
  for (const CandidatePair& pair : candidates) {
    handed_to.clear();
    evaluate(model, state, pair, assembly.with_tangent(), handed_to);
    for (const CandidatePair& neighbour : handed_to) {
      if (neighbour < pair) revisit.push_back(neighbour);
    }
  }
  for (std::size_t k = 0; k < revisit.size() && k < 4 * candidates.size(); ++k) {
    const CandidatePair pair = revisit[k];
    if (!std::binary_search(candidates.begin(), candidates.end(), pair)) continue;
    contributions_.erase(std::remove_if(contributions_.begin(), contributions_.end(),
                                        [&](const Contribution& c) { return c.pair == pair; }),
                         contributions_.end());
    handed_to.clear();
    evaluate(model, state, pair, assembly.with_tangent(), handed_to);
    revisit.insert(revisit.end(), handed_to.begin(), handed_to.end());
  }

  // 2. One physical contact, one pair: among neighbouring pairs whose contact
  //    points coincide (within the section size), keep the pair whose point lies
  //    inside its elements (deepest if several), else the one overshooting least
  //    (a convex element end, where the true point is the shared node).
  //    Only contributions touching an element of p or one next to it can be its
  //    neighbours, so they are looked up by element instead of comparing all pairs.
  std::vector<char> kept(contributions_.size(), 1);
  std::unordered_map<int, std::vector<std::size_t>> by_element;
  for (std::size_t i = 0; i < contributions_.size(); ++i) {
    by_element[contributions_[i].pair.element_a].push_back(i);
    by_element[contributions_[i].pair.element_b].push_back(i);
  }
  std::vector<std::size_t> nearby;
  for (std::size_t i = 0; i < contributions_.size(); ++i) {
    nearby.clear();
    const int element = contributions_[i].pair.element_a;
    for (const int side : {0, -1, 1}) {
      const int around = side == 0 ? element : neighbour_element(model, element, side);
      const auto found = by_element.find(around);
      if (found == by_element.end()) continue;
      for (const std::size_t j : found->second) {
        if (j > i) nearby.push_back(j);
      }
    }
    std::sort(nearby.begin(), nearby.end());
    nearby.erase(std::unique(nearby.begin(), nearby.end()), nearby.end());
    for (const std::size_t j : nearby) {
      if (!kept[i] || !kept[j]) continue;
      const Contribution& p = contributions_[i];
      const Contribution& q = contributions_[j];
      if (!neighbouring_pairs(model, p.pair, q.pair)) continue;
      const double size =
          std::max(model.section_of(model.elements[p.pair.element_a]).bounding_radius(),
                   model.section_of(model.elements[p.pair.element_b]).bounding_radius());
      if (p.evaluation.points.empty() || q.evaluation.points.empty() ||
          (p.evaluation.points.front().point_a - q.evaluation.points.front().point_a).norm() >
              size) {
        continue;
      }
      const double over_p = overshoot(p.evaluation.history),
                   over_q = overshoot(q.evaluation.history);
      bool keep_p;
      if (over_p != over_q) {
        keep_p = over_p < over_q;
      } else if (p.carried_before != q.carried_before) {
        keep_p = p.carried_before;
      } else {
        keep_p = p.evaluation.penetration >= q.evaluation.penetration;
      }
      kept[keep_p ? j : i] = 0;
    }
  }

  // 3. Assemble the kept contributions.
  for (std::size_t i = 0; i < contributions_.size(); ++i) {
    trial_history_[key(contributions_[i].pair)].carried = kept[i] != 0;
    if (!kept[i]) continue;
    const Contribution& c = contributions_[i];
    const PairEvaluation& e = c.evaluation;
    trial_penetration_max_ = std::max(trial_penetration_max_, e.penetration);
    const std::span<const int> dofs(e.dofs.data(), e.dof_count);
    if (assembly.with_tangent()) {
      assembly.add(dofs, e.residual, e.tangent);
    } else {
      assembly.add_residual(dofs, e.residual);
    }
    const Element& element_a = model.elements[c.pair.element_a];
    const Element& element_b = model.elements[c.pair.element_b];
    for (ContactReport report : e.points) {
      report.beam_a = element_a.beam;
      report.element_a = element_a.index_in_beam;
      report.beam_b = element_b.beam;
      report.element_b = element_b.index_in_beam;
      trial_reports_.push_back(report);
    }
  }
  statistics_.contact_time_s += seconds_since(start);
  return !evaluation_failed_;
}

void ElementPairContact::commit(const Model&, const ModelState&) {
  committed_history_.clear();
  for (const CandidatePair& pair : broad_phase_->candidates()) {
    const auto found = trial_history_.find(key(pair));
    if (found != trial_history_.end()) committed_history_.insert(*found);
  }
  trial_history_ = committed_history_;
  committed_reports_ = trial_reports_;
  for (int s = 0; s < kLocalStatusCount; ++s)
    statistics_.status_counts[s] += trial_status_counts_[s];
  statistics_.active_contacts_max =
      std::max(statistics_.active_contacts_max, static_cast<int>(committed_reports_.size()));
  statistics_.local_iterations_max =
      std::max(statistics_.local_iterations_max, trial_local_iterations_max_);
  statistics_.max_penetration = std::max(statistics_.max_penetration, trial_penetration_max_);
}

void ElementPairContact::rollback() { trial_history_ = committed_history_; }

}  // namespace bc
