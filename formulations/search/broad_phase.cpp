#include "formulations/search/broad_phase.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>

namespace bc {
namespace {

struct ElementBounds {
  std::array<int, 3> nodes{-1, -1, -1};
  int node_count = 0;
  int beam = -1;
  int index_in_beam = 0;
  double bounding_radius = 0.0;
};

bool share_a_node(const ElementBounds& e, const ElementBounds& f) {
  for (int i = 0; i < e.node_count; ++i) {
    for (int j = 0; j < f.node_count; ++j) {
      if (e.nodes[i] == f.nodes[j]) return true;
    }
  }
  return false;
}

}  // namespace

struct BroadPhase::Impl {
  double margin = 0.0;
  bool self_contact = false;
  int node_total = 0;
  std::vector<ElementBounds> elements;
  std::vector<int> element_ids;      // user data of the FCL objects: the element index
  std::vector<int> element_nodes;    // every node used by some element, once
  std::vector<Vec3> node_positions;  // positions at the last update, per node
  std::vector<std::shared_ptr<fcl::Boxd>> boxes;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::vector<CandidatePair> candidates;

  bool is_candidate(int e, int f) const {
    if (e == f) return false;
    const ElementBounds& a = elements[e];
    const ElementBounds& b = elements[f];
    if (a.beam == b.beam) {
      if (!self_contact) return false;
      if (std::abs(a.index_in_beam - b.index_in_beam) <= 1) return false;
    }
    return !share_a_node(a, b);
  }

  // Box of element e from node_positions: AABB of its nodes grown by R + margin/2.
  void place_box(int e) {
    const ElementBounds& element = elements[e];
    Vec3 low = node_positions[element.nodes[0]];
    Vec3 high = low;
    for (int i = 1; i < element.node_count; ++i) {
      low = low.cwiseMin(node_positions[element.nodes[i]]);
      high = high.cwiseMax(node_positions[element.nodes[i]]);
    }
    const double grow = element.bounding_radius + 0.5 * margin;
    low.array() -= grow;
    high.array() += grow;
    boxes[e]->side = high - low;
    boxes[e]->computeLocalAABB();
    objects[e]->setTranslation(0.5 * (low + high));
    objects[e]->computeAABB();
  }

  static bool collect_pair(fcl::CollisionObjectd* first, fcl::CollisionObjectd* second,
                           void* data) {
    auto* self = static_cast<Impl*>(data);
    const int e = *static_cast<const int*>(first->getUserData());
    const int f = *static_cast<const int*>(second->getUserData());
    if (self->is_candidate(e, f)) {
      self->candidates.push_back(CandidatePair{std::min(e, f), std::max(e, f)});
    }
    return false;  // keep going: every overlapping pair is wanted
  }

  void collect_candidates() {
    candidates.clear();
    manager.collide(this, &Impl::collect_pair);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  }

  void check_sizes(const Model& model) const {
    if (static_cast<int>(model.elements.size()) != static_cast<int>(elements.size()) ||
        static_cast<int>(model.nodes.size()) != node_total) {
      throw std::invalid_argument(
          "BroadPhase::update: the model has " + std::to_string(model.elements.size()) +
          " elements and " + std::to_string(model.nodes.size()) +
          " nodes, but the broad phase was built for " + std::to_string(elements.size()) +
          " elements and " + std::to_string(node_total) + " nodes");
    }
  }
};

BroadPhase::BroadPhase(const Model& model, double margin, bool self_contact)
    : impl_(std::make_unique<Impl>()) {
  if (!std::isfinite(margin) || margin < 0.0) {
    throw std::invalid_argument("BroadPhase: margin must be finite and >= 0 [m], got " +
                                std::to_string(margin));
  }
  Impl& impl = *impl_;
  impl.margin = margin;
  impl.self_contact = self_contact;
  impl.node_total = static_cast<int>(model.nodes.size());
  const int element_total = static_cast<int>(model.elements.size());
  impl.elements.resize(element_total);
  impl.element_ids.resize(element_total);
  std::vector<bool> node_used(model.nodes.size(), false);
  for (int e = 0; e < element_total; ++e) {
    const Element& element = model.elements[e];
    if (element.beam < 0 || element.beam >= static_cast<int>(model.beams.size())) {
      throw std::invalid_argument("BroadPhase: element " + std::to_string(e) + " refers to beam " +
                                  std::to_string(element.beam) + ", which does not exist");
    }
    ElementBounds& bounds = impl.elements[e];
    bounds.node_count = node_count(element.type);
    bounds.beam = element.beam;
    bounds.index_in_beam = element.index_in_beam;
    bounds.bounding_radius = model.section_of(element).bounding_radius();
    for (int i = 0; i < bounds.node_count; ++i) {
      const int node = element.nodes[i];
      if (node < 0 || node >= impl.node_total) {
        throw std::invalid_argument("BroadPhase: element " + std::to_string(e) +
                                    " refers to node " + std::to_string(node) +
                                    ", which does not exist");
      }
      bounds.nodes[i] = node;
      node_used[node] = true;
    }
    impl.element_ids[e] = e;
  }
  for (int node = 0; node < impl.node_total; ++node) {
    if (node_used[node]) impl.element_nodes.push_back(node);
  }
  impl.node_positions.resize(model.nodes.size());
  for (int node = 0; node < impl.node_total; ++node) {
    impl.node_positions[node] = model.nodes[node].reference_position;
  }

  impl.boxes.reserve(element_total);
  impl.objects.reserve(element_total);
  std::vector<fcl::CollisionObjectd*> registered;
  registered.reserve(element_total);
  for (int e = 0; e < element_total; ++e) {
    impl.boxes.push_back(std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0));
    impl.objects.push_back(std::make_unique<fcl::CollisionObjectd>(impl.boxes.back()));
    impl.objects.back()->setUserData(&impl.element_ids[e]);
    impl.place_box(e);
    registered.push_back(impl.objects.back().get());
  }
  impl.manager.registerObjects(registered);
  impl.manager.setup();
  impl.collect_candidates();
}

BroadPhase::~BroadPhase() = default;
BroadPhase::BroadPhase(BroadPhase&&) noexcept = default;
BroadPhase& BroadPhase::operator=(BroadPhase&&) noexcept = default;

void BroadPhase::update(const Model& model, const ModelState& state) {
  Impl& impl = *impl_;
  impl.check_sizes(model);
  for (const int node : impl.element_nodes) impl.node_positions[node] = state.position(node);
  for (int e = 0; e < static_cast<int>(impl.elements.size()); ++e) impl.place_box(e);
  impl.manager.update();
  impl.collect_candidates();
}

bool BroadPhase::moved_beyond_margin(const Model& model, const ModelState& state) const {
  const Impl& impl = *impl_;
  impl.check_sizes(model);
  const double allowed = 0.5 * impl.margin;
  for (const int node : impl.element_nodes) {
    if ((state.position(node) - impl.node_positions[node]).squaredNorm() > allowed * allowed) {
      return true;
    }
  }
  return false;
}

const std::vector<CandidatePair>& BroadPhase::candidates() const { return impl_->candidates; }

double BroadPhase::margin() const { return impl_->margin; }

bool BroadPhase::self_contact() const { return impl_->self_contact; }

}  // namespace bc
