// Broad phase of the contact search (docs/architecture.md "The data's way through a
// run": "broad phase (FCL AABB tree) → candidate element pairs"; docs/formulation.md
// (6.1)–(6.3), default margin (6.4)): which element pairs can possibly touch.
//
// Bounding volume of element e (docs/formulation.md (3.12)): the element's contact
// surface Γ(ζ, θ) = x(ζ) + Q(ζ) c(θ) lies within R_e of the chord between its end
// nodes, because |Q(ζ) c| ≤ N1 |Q_A c| + N2 |Q_B c| = |c| ≤ R_e (R_e: the section's
// bounding radius (3.5); Q_A, Q_B orthogonal). Each element therefore gets the
// axis-aligned box (6.1)
//   box_e = AABB(all nodes of e, the middle node of quadratic elements included)
//           grown by R_e + margin/2 on every side,
// registered in FCL's dynamic AABB tree (fcl::DynamicAABBTreeCollisionManagerd).
//
// Candidate pair (e, f), (6.2): the boxes overlap, i.e. the un-inflated enclosures
// (nodes ± R) come within `margin` of each other along every axis, and
//   * e ≠ f and e, f share no node,
//   * if e and f lie on the same beam: only with `self_contact`, and only when
//     their index_in_beam differ by more than 1 (neighbours are never candidates).
// Default self_contact = false: a beam whose element length is below ~2 R would
// otherwise make every (i, i+2) pair a candidate of a straight, untouched beam,
// and none of the scenes asks for self-contact.
//
// Validity of a stale list (6.3): the surface moves with the nodes (rotations keep it
// within R of the chord), so if no node moved more than margin/2 since the last
// update, no pair outside the list can have come into contact: two elements
// moving towards each other close at most the margin between their enclosures.
// moved_beyond_margin() tells the caller when to update.
//
// Units: lengths in metres.
#pragma once

#include <memory>
#include <vector>

#include "beams/model.hpp"
#include "beams/model_state.hpp"

namespace bc {

/// A pair of elements that may be in contact; global element indices, element_a < element_b.
struct CandidatePair {
  int element_a = -1;
  int element_b = -1;
  friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
  friend auto operator<=>(const CandidatePair&, const CandidatePair&) = default;
};

class BroadPhase {
 public:
  /// @param model         elements, nodes and sections; the reference positions
  ///                      build the first candidate list
  /// @param margin        gap between element enclosures below which a pair is a
  ///                      candidate [m], ≥ 0 (each box is grown by margin/2)
  /// @param self_contact  whether non-neighbouring elements of the same beam can be
  ///                      candidates
  /// Throws std::invalid_argument on a negative or non-finite margin or an element
  /// referring to a node or beam that does not exist.
  BroadPhase(const Model& model, double margin, bool self_contact = false);
  ~BroadPhase();
  BroadPhase(BroadPhase&&) noexcept;
  BroadPhase& operator=(BroadPhase&&) noexcept;
  BroadPhase(const BroadPhase&) = delete;
  BroadPhase& operator=(const BroadPhase&) = delete;

  /// Rebuild all boxes from the current node positions of `state`, refit the FCL
  /// tree and recompute the candidate list; remembers the node positions used.
  /// Throws std::invalid_argument if `model` has another element or node count
  /// than at construction.
  void update(const Model& model, const ModelState& state);

  /// True if any element node moved more than margin/2 from where it was at the
  /// last update (or construction): the candidate list may be incomplete.
  bool moved_beyond_margin(const Model& model, const ModelState& state) const;

  /// Candidate pairs of the last update, sorted and unique.
  const std::vector<CandidatePair>& candidates() const;

  double margin() const;
  bool self_contact() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bc
