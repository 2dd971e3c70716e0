#include "formulations/element_pair_contact.hpp"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <span>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "formulations/search/centerline.hpp"

namespace bc {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Re-evaluations of neighbours per pass, at most this many times the candidate count
// (a hand-over chain cannot be longer than the elements it crosses).
constexpr std::size_t kMaxRevisitsPerCandidate = 4;

}  // namespace

ContactPointContribution& PairEvaluation::add_contribution(int point) {
  ContactPointContribution& contribution = sink_->emplace_back();
  contribution.point = point;
  contribution.report.point = point;
  contribution.residual.setZero(dof_count);
  if (with_tangent_) contribution.tangent.setZero(dof_count, dof_count);
  return contribution;
}

void PairEvaluation::fail(std::string reason) {
  if (!failed) failure_ = std::move(reason);
  failed = true;
}

void PairEvaluation::count_local_problem(LocalStatus status, int iterations) {
  ++status_counts_[static_cast<int>(status)];
  local_iterations_max_ = std::max(local_iterations_max_, iterations);
}

void PairEvaluation::reset(std::vector<ContactPointContribution>* sink, bool with_tangent) {
  dof_count = 0;
  histories.clear();
  hand_overs.clear();
  failed = false;
  failure_.clear();
  sink_ = sink;
  with_tangent_ = with_tangent;
  status_counts_.fill(0);
  local_iterations_max_ = 0;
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

namespace {

// SplitMix64's finalizer of a pair key and a point index: well spread 64-bit values,
// so that a sum of them tells sets of points apart.
std::uint64_t mixed_hash(std::uint64_t pair_key, int point) {
  std::uint64_t z = pair_key * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(point) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

void ElementPairContact::end_node_dofs(const Model& model, int element,
                                       std::array<int, kMaxPairDofs>& dofs, int offset) {
  const Element& e = model.elements[element];
  for (int end = 0; end < 2; ++end) {
    for (int k = 0; k < kDofsPerNode; ++k) {
      dofs[offset + kDofsPerNode * end + k] = kDofsPerNode * e.nodes[end] + k;
    }
  }
}

int ElementPairContact::displacement_dofs(const Model& model, int element,
                                          std::array<int, kMaxPairDofs>& dofs, int offset) {
  const Element& e = model.elements[element];
  const int nodes = node_count(e.type);
  for (int i = 0; i < nodes; ++i) {
    for (int k = 0; k < 3; ++k) dofs[offset + 3 * i + k] = kDofsPerNode * e.nodes[i] + k;
  }
  return 3 * nodes;
}

std::optional<ContactPointHistory> ElementPairContact::transfer_history(const ContactPointHistory&,
                                                                        int, int, bool) const {
  return std::nullopt;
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
                                            const ContactPointHistory& previous,
                                            const HandOver& request) {
  int element_a = pair.element_a, element_b = pair.element_b;
  if (request.side_a != 0) element_a = neighbour_element(model, element_a, request.side_a);
  if (request.side_b != 0) element_b = neighbour_element(model, element_b, request.side_b);
  if (element_a < 0 || element_b < 0) return CandidatePair{};
  const bool swapped = element_a > element_b;
  const CandidatePair neighbour =
      swapped ? CandidatePair{element_b, element_a} : CandidatePair{element_a, element_b};
  std::optional<ContactPointHistory> moved =
      transfer_history(request.exit, request.side_a, request.side_b, swapped);
  if (!moved) return CandidatePair{};
  moved->valid = true;
  moved->active = true;
  moved->carried = previous.carried;
  PairHistories& histories = trial_history_[key(neighbour)];
  if (static_cast<int>(histories.size()) > request.point && histories[request.point].active) {
    return CandidatePair{};
  }
  if (static_cast<int>(histories.size()) <= request.point) histories.resize(request.point + 1);
  histories[request.point] = *moved;
  return neighbour;
}

void ElementPairContact::update_broad_phase(const Model& model, const ModelState& state) {
  const auto start = Clock::now();
  broad_phase_->update(model, state);
  statistics_.broad_phase_time_s += seconds_since(start);
}

void ElementPairContact::begin_substep(const Model& model, const ModelState& state) {
  trial_history_ = committed_history_;
  attempt_status_counts_.fill(0);
  update_broad_phase(model, state);
  start_candidates_ = broad_phase_->candidates();
  converged_separation_.clear();
}

namespace {

std::string short_number(double value) {
  std::ostringstream text;
  text << std::setprecision(4) << value;
  return text.str();
}

std::string pair_name(const Model& model, const CandidatePair& pair) {
  const Element& a = model.elements[pair.element_a];
  const Element& b = model.elements[pair.element_b];
  return model.beams[a.beam].name + "[" + std::to_string(a.index_in_beam) + "] / " +
         model.beams[b.beam].name + "[" + std::to_string(b.index_in_beam) + "]";
}

}  // namespace

bool ElementPairContact::pair_crossed(const Model& model, const ModelState& state,
                                      const CandidatePair& pair) {
  const std::uint64_t pair_key = key(pair);
  auto found = converged_separation_.find(pair_key);
  if (found == converged_separation_.end()) {
    found =
        converged_separation_
            .emplace(pair_key, element_separation(model, state, pair.element_a, pair.element_b,
                                                  Configuration::converged, contact_on_chords()))
            .first;
  }
  const CenterlineSeparation& before = found->second;
  const CenterlineSeparation now = element_separation(model, state, pair.element_a, pair.element_b,
                                                      Configuration::current, contact_on_chords());
  // (6.11): around a beam end is a way past, not through; and where the closest points
  // lie at element ends in both states, d joins two end points, whose direction is no side.
  if (!crossing_testable(model, pair.element_a, pair.element_b, before, now)) return false;
  const double reach = model.section_of(model.elements[pair.element_a]).bounding_radius() +
                       model.section_of(model.elements[pair.element_b]).bounding_radius();
  const CrossingTest test = centerline_crossing(before.vector, now.vector, reach);
  if (!test.crossed) return false;
  const double side = before.vector.norm();
  failure_reason_ = "tunnelling guard: pair " + pair_name(model, pair) +
                    " passed through each other (signed centerline separation " +
                    short_number(side) + " m at the last converged state, " +
                    short_number(now.vector.dot(before.vector) / side) +
                    " m now; the centerlines came within " + short_number(test.closest) +
                    " m, contact distance " + short_number(reach) + " m)";
  return true;
}

bool ElementPairContact::no_pair_crossed(const Model& model, const ModelState& state) {
  for (const CandidatePair& pair : start_candidates_) {
    if (pair_crossed(model, state, pair)) return false;
  }
  for (const CandidatePair& pair : broad_phase_->candidates()) {
    if (std::binary_search(start_candidates_.begin(), start_candidates_.end(), pair)) continue;
    if (pair_crossed(model, state, pair)) return false;
  }
  return true;
}

namespace {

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

bool ElementPairContact::capsules_apart(const Model& model, const ModelState& state,
                                        const CandidatePair& pair) const {
  const auto chord = [&](int index, Vec3& start, Vec3& end) {
    const Element& element = model.elements[index];
    start = state.position(element.nodes[0]);
    end = state.position(element.nodes[1]);
    double reach = model.section_of(element).bounding_radius();
    if (element.type == ElementType::quadratic) {
      reach += (state.position(element.nodes[2]) - 0.5 * (start + end)).norm();
    }
    return reach;
  };
  Vec3 a0, a1, b0, b1;
  const double reach = chord(pair.element_a, a0, a1) + chord(pair.element_b, b0, b1);
  const Eigen::Vector2d st = chord_closest_parameters(a0, a1, b0, b1);
  const Vec3 on_a = 0.5 * (1.0 - st[0]) * a0 + 0.5 * (1.0 + st[0]) * a1;
  const Vec3 on_b = 0.5 * (1.0 - st[1]) * b0 + 0.5 * (1.0 + st[1]) * b1;
  // The broad-phase margin is kept: a pair that comes within it of touching is still
  // evaluated and acquires a separated history before it touches, as without the
  // screen. A relative allowance keeps the test conservative against round-off.
  const double kept = reach + broad_phase_->margin() + activation_gap();
  return (on_a - on_b).norm() > kept * (1.0 + 1e-9);
}

void ElementPairContact::evaluate(const Model& model, const ModelState& state,
                                  const CandidatePair& pair, bool with_tangent,
                                  std::vector<CandidatePair>& handed_to) {
  const std::uint64_t pair_key = key(pair);
  const auto found = trial_history_.find(pair_key);
  const bool acted = found != trial_history_.end() &&
                     std::any_of(found->second.begin(), found->second.end(),
                                 [](const ContactPointHistory& h) { return h.active; });
  if (settings_.screen && !acted && capsules_apart(model, state, pair)) {
    ++statistics_.pairs_screened;  // its histories stay as they were
    return;
  }
  ++statistics_.pairs_evaluated;
  PairHistories before;
  if (found != trial_history_.end()) before = found->second;
  const std::size_t first = contributions_.size();
  evaluation_.reset(&contributions_, with_tangent);
  const auto evaluation_start = Clock::now();
  evaluate_pair(model, state, pair, before, with_tangent, evaluation_);
  statistics_.pair_evaluation_time_s += seconds_since(evaluation_start);
  for (int s = 0; s < kLocalStatusCount; ++s) {
    trial_status_counts_[s] += evaluation_.status_counts()[s];
  }
  trial_local_iterations_max_ =
      std::max(trial_local_iterations_max_, evaluation_.local_iterations_max());
  if (evaluation_.failed && !evaluation_failed_) {
    evaluation_failed_ = true;
    failure_reason_ = std::string(name()) + ", pair " + pair_name(model, pair) +
                      (evaluation_.failure().empty() ? "" : ": " + evaluation_.failure());
  }
  trial_history_[pair_key] = evaluation_.histories;

  PairRecord record;
  record.pair = pair;
  record.dof_count = evaluation_.dof_count;
  record.dofs = evaluation_.dofs;
  record.first = first;
  record.count = contributions_.size() - first;
  records_.push_back(record);
  for (std::size_t i = first; i < contributions_.size(); ++i) {
    const int point = contributions_[i].point;
    carried_before_.push_back(point < static_cast<int>(before.size()) && before[point].carried);
  }
  // A contact that left the pair across an end goes to the neighbouring pair there.
  for (const HandOver& request : evaluation_.hand_overs) {
    const ContactPointHistory previous = request.point < static_cast<int>(before.size())
                                             ? before[request.point]
                                             : ContactPointHistory{};
    if (!previous.active) continue;
    const CandidatePair neighbour = hand_over(model, pair, previous, request);
    if (neighbour.element_a >= 0) handed_to.push_back(neighbour);
  }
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
  crossing_detected_ = false;
  failure_reason_.clear();
  contributions_.clear();
  records_.clear();
  carried_before_.clear();
  const std::vector<CandidatePair>& candidates = broad_phase_->candidates();
  statistics_.pairs_offered += static_cast<long>(candidates.size());

  // 1. Evaluate every candidate. A pair that received a contact from a neighbour
  //    after its own evaluation in this pass is evaluated again at once (its earlier
  //    contributions superseded), so that no Newton iteration sees a contact vanish
  //    while it crosses an element end.
  std::vector<CandidatePair> handed_to;
  std::vector<CandidatePair> revisit;
  for (const CandidatePair& pair : candidates) {
    handed_to.clear();
    evaluate(model, state, pair, assembly.with_tangent(), handed_to);
    for (const CandidatePair& neighbour : handed_to) {
      if (neighbour < pair) revisit.push_back(neighbour);
    }
  }
  const std::size_t max_revisits = kMaxRevisitsPerCandidate * candidates.size();
  // The records of each pair, by key, so that superseding them does not scan all
  // records once per revisit (that scan was quadratic in the number of pairs: half
  // of the run time of a 32 x 32 weave).
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> records_of;
  std::size_t indexed = 0;
  const auto index_records = [&] {
    for (; indexed < records_.size(); ++indexed) {
      records_of[key(records_[indexed].pair)].push_back(indexed);
    }
  };
  if (!revisit.empty()) index_records();
  for (std::size_t k = 0; k < revisit.size() && k < max_revisits; ++k) {
    const CandidatePair pair = revisit[k];
    if (!std::binary_search(candidates.begin(), candidates.end(), pair)) continue;
    if (const auto found = records_of.find(key(pair)); found != records_of.end()) {
      for (const std::size_t r : found->second) records_[r].count = 0;  // superseded
    }
    handed_to.clear();
    evaluate(model, state, pair, assembly.with_tangent(), handed_to);
    index_records();
    revisit.insert(revisit.end(), handed_to.begin(), handed_to.end());
  }

  // 2. One physical contact, one pair.
  std::vector<char> kept(contributions_.size(), 0);
  for (const PairRecord& record : records_) {
    std::fill_n(kept.begin() + static_cast<std::ptrdiff_t>(record.first), record.count, 1);
  }
  keep_one_per_contact(model, kept);

  // 3. Assemble what is kept, one block per pair.
  assemble_kept(model, kept, assembly);
  for (int s = 0; s < kLocalStatusCount; ++s) attempt_status_counts_[s] += trial_status_counts_[s];
  statistics_.contact_time_s += seconds_since(start);
  return !evaluation_failed_;
}

bool ElementPairContact::accept(const Model& model, const ModelState& state) {
  if (!settings_.tunnelling_guard) return true;
  const auto start = Clock::now();
  crossing_detected_ = !no_pair_crossed(model, state);
  statistics_.contact_time_s += seconds_since(start);
  return !crossing_detected_;
}

void ElementPairContact::keep_one_per_contact(const Model& model, std::vector<char>& kept) const {
  // Pair of each contribution (records own contiguous ranges).
  std::vector<const PairRecord*> owner(contributions_.size(), nullptr);
  for (const PairRecord& record : records_) {
    for (std::size_t i = record.first; i < record.first + record.count; ++i) owner[i] = &record;
  }
  // Only contributions touching an element of p or one next to it can be its
  // neighbours, so they are looked up by element instead of comparing all pairs.
  std::unordered_map<int, std::vector<std::size_t>> by_element;
  for (std::size_t i = 0; i < contributions_.size(); ++i) {
    if (!kept[i] || !contributions_[i].may_duplicate) continue;
    by_element[owner[i]->pair.element_a].push_back(i);
    by_element[owner[i]->pair.element_b].push_back(i);
  }
  std::vector<std::size_t> nearby;
  for (std::size_t i = 0; i < contributions_.size(); ++i) {
    if (!kept[i] || !contributions_[i].may_duplicate) continue;
    nearby.clear();
    const int element = owner[i]->pair.element_a;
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
      const ContactPointContribution& p = contributions_[i];
      const ContactPointContribution& q = contributions_[j];
      const CandidatePair& pair_p = owner[i]->pair;
      if (!p.may_duplicate || !q.may_duplicate || p.identity != q.identity ||
          !neighbouring_pairs(model, pair_p, owner[j]->pair)) {
        continue;
      }
      const double size =
          std::max(model.section_of(model.elements[pair_p.element_a]).bounding_radius(),
                   model.section_of(model.elements[pair_p.element_b]).bounding_radius());
      if ((p.report.point_a - q.report.point_a).norm() > size) continue;
      bool keep_p;
      if (p.overshoot != q.overshoot) {
        keep_p = p.overshoot < q.overshoot;
      } else if (carried_before_[i] != carried_before_[j]) {
        keep_p = carried_before_[i] != 0;
      } else {
        keep_p = p.penetration >= q.penetration;
      }
      kept[keep_p ? j : i] = 0;
    }
  }
}

void ElementPairContact::assemble_kept(const Model& model, const std::vector<char>& kept,
                                       SystemAssembly& assembly) {
  active_set_ = 0;
  for (const PairRecord& record : records_) {
    const std::uint64_t pair_key = key(record.pair);
    PairHistories& histories = trial_history_[pair_key];
    bool any = false;
    for (std::size_t i = record.first; i < record.first + record.count; ++i) {
      const ContactPointContribution& c = contributions_[i];
      if (c.point < static_cast<int>(histories.size())) histories[c.point].carried = kept[i] != 0;
      if (!kept[i]) continue;
      active_set_ += mixed_hash(pair_key, c.point);  // a sum: order-independent
      if (!any) {
        pair_residual_.setZero(record.dof_count);
        if (assembly.with_tangent()) pair_tangent_.setZero(record.dof_count, record.dof_count);
        any = true;
      }
      pair_residual_ += c.residual;
      if (assembly.with_tangent()) pair_tangent_ += c.tangent;
      trial_penetration_max_ = std::max(trial_penetration_max_, c.penetration);
      const Element& element_a = model.elements[record.pair.element_a];
      const Element& element_b = model.elements[record.pair.element_b];
      ContactReport report = c.report;
      report.beam_a = element_a.beam;
      report.element_a = element_a.index_in_beam;
      report.beam_b = element_b.beam;
      report.element_b = element_b.index_in_beam;
      trial_reports_.push_back(report);
    }
    if (!any) continue;
    const std::span<const int> dofs(record.dofs.data(), record.dof_count);
    if (assembly.with_tangent()) {
      assembly.add(dofs, pair_residual_, pair_tangent_);
    } else {
      assembly.add_residual(dofs, pair_residual_);
    }
  }
}

void ElementPairContact::commit(const Model&, const ModelState&) {
  committed_history_.clear();
  for (const CandidatePair& pair : broad_phase_->candidates()) {
    const auto found = trial_history_.find(key(pair));
    if (found != trial_history_.end()) committed_history_.insert(*found);
  }
  trial_history_ = committed_history_;
  committed_reports_ = trial_reports_;
  for (int s = 0; s < kLocalStatusCount; ++s) {
    statistics_.status_counts[s] += trial_status_counts_[s];
  }
  statistics_.active_contacts_max =
      std::max(statistics_.active_contacts_max, static_cast<int>(committed_reports_.size()));
  statistics_.local_iterations_max =
      std::max(statistics_.local_iterations_max, trial_local_iterations_max_);
  statistics_.max_penetration = std::max(statistics_.max_penetration, trial_penetration_max_);
}

void ElementPairContact::rollback() {
  trial_history_ = committed_history_;
  for (int s = 0; s < kLocalStatusCount; ++s) {
    statistics_.rejected_status_counts[s] += attempt_status_counts_[s];
  }
  attempt_status_counts_.fill(0);
}

}  // namespace bc
