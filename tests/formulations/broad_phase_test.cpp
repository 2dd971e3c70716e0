// Tests of the FCL broad phase (formulations/search/broad_phase.hpp): candidate
// sets of the paper's crossing cantilevers worked out by hand from the box rule
// (nodes ± (R + margin/2)), exclusion of neighbours and shared nodes, updates
// after motion, the margin/2 motion test, and a seeded random cloud against an
// O(N²) box-overlap reference.
#include "formulations/search/broad_phase.hpp"

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace bc {
namespace {

void displace_beam(const Model& model, int beam, const Vec3& displacement, ModelState& state) {
  for (const int node : model.beams[beam].nodes) {
    state.increment.segment<3>(kDofsPerNode * node) += displacement;
  }
}

Model empty_model(double a, double b, double n) {
  Model model;
  model.materials.push_back(Material{"steel", 2.0e11, 0.3});
  model.sections.push_back(NamedSection{"section", SuperellipseSection(a, b, n)});
  return model;
}

// Scenes.md cases 1–4: AC along x at y = 2.5, z = 0; BD along y at x = 2.5,
// z = bd_height; 15 quadratic elements of 0.2 m each; a = 0.2, b = 0.1 (R = 0.2).
Model crossing_cantilevers(double bd_height) {
  Model model = empty_model(0.2, 0.1, 2.0);
  add_straight_beam(model, "AC", Vec3(0.0, 2.5, 0.0), Vec3(3.0, 2.5, 0.0), 15,
                    ElementType::quadratic, 0, 0, Vec3::UnitZ());
  add_straight_beam(model, "BD", Vec3(2.5, 0.0, bd_height), Vec3(2.5, 3.0, bd_height), 15,
                    ElementType::quadratic, 0, 0, Vec3::UnitZ());
  return model;
}

// All pairs AC element i × BD element j (global 15 + j) for i, j in the ranges.
std::vector<CandidatePair> cross_pairs(int ac_first, int ac_last, int bd_first, int bd_last) {
  std::vector<CandidatePair> pairs;
  for (int i = ac_first; i <= ac_last; ++i) {
    for (int j = bd_first; j <= bd_last; ++j) pairs.push_back(CandidatePair{i, 15 + j});
  }
  return pairs;
}

TEST(BroadPhase, CrossingCantileversOnlyElementsNearTheCrossing) {
  // Element i of AC spans x ∈ [0.2 i, 0.2 i + 0.2]; its enclosure is ±0.2 wider.
  // BD's enclosure spans x ∈ [2.3, 2.7]. Gap of AC element 9 to it: 2.3 − 2.2 = 0.1,
  // element 10 overlaps. Same along y for BD. Along z the enclosures overlap.
  const Model model = crossing_cantilevers(0.3);
  const BroadPhase tight(model, 0.09);
  EXPECT_EQ(tight.candidates(), cross_pairs(10, 14, 10, 14));
  const BroadPhase wider(model, 0.11);
  EXPECT_EQ(wider.candidates(), cross_pairs(9, 14, 9, 14));
}

TEST(BroadPhase, FarApartBeamsHaveNoCandidatesUntilTheMarginBridgesTheGap) {
  // BD at z = 0.5: enclosures z ∈ [−0.2, 0.2] and [0.3, 0.7], 0.1 apart.
  const Model model = crossing_cantilevers(0.5);
  EXPECT_TRUE(BroadPhase(model, 0.0).candidates().empty());
  EXPECT_TRUE(BroadPhase(model, 0.09).candidates().empty());
  EXPECT_EQ(BroadPhase(model, 0.11).candidates(), cross_pairs(9, 14, 9, 14));
  const Model far_model = crossing_cantilevers(10.0);
  EXPECT_TRUE(BroadPhase(far_model, 1.0).candidates().empty());
}

TEST(BroadPhase, NeighboursOnTheSameBeamAreNeverCandidates) {
  // One straight beam, R = 0.2, element length 0.2: enclosures of elements i < j
  // are 0.2 (j − i) − 0.6 apart, so with margin 0.5 pairs with j − i ∈ 2..5 qualify.
  Model model = empty_model(0.2, 0.1, 2.0);
  add_straight_beam(model, "single", Vec3::Zero(), Vec3(3.0, 0.0, 0.0), 15, ElementType::quadratic,
                    0, 0, Vec3::UnitZ());
  EXPECT_TRUE(BroadPhase(model, 0.5).candidates().empty());
  const BroadPhase with_self(model, 0.5, true);
  std::vector<CandidatePair> expected;
  for (int i = 0; i < 15; ++i) {
    for (int j = i + 2; j <= std::min(14, i + 5); ++j) expected.push_back(CandidatePair{i, j});
  }
  EXPECT_EQ(with_self.candidates(), expected);
  EXPECT_EQ(expected.size(), 46u);
  EXPECT_TRUE(with_self.self_contact());
}

TEST(BroadPhase, ElementsSharingANodeAreNotCandidates) {
  // Beam 0: 5 linear elements on x ∈ [0, 1]; beam 1: one element from beam 0's
  // last node (1, 0, 0) up to (1, 0, 0.2), sharing that node. R = 0.05, margin 0.2:
  // element 4 of beam 0 shares the node; element 3 (x ≤ 0.8, enclosure 0.1 away)
  // is a candidate; element 2 (0.3 away) is not.
  Model model = empty_model(0.05, 0.05, 2.0);
  add_straight_beam(model, "base", Vec3::Zero(), Vec3(1.0, 0.0, 0.0), 5, ElementType::linear, 0, 0,
                    Vec3::UnitZ());
  const int shared = model.beams[0].nodes.back();
  Node top;
  top.reference_position = Vec3(1.0, 0.0, 0.2);
  top.beam = 1;
  model.nodes.push_back(top);
  Element post;
  post.type = ElementType::linear;
  post.nodes = {shared, static_cast<int>(model.nodes.size()) - 1, -1};
  post.beam = 1;
  post.index_in_beam = 0;
  model.elements.push_back(post);
  model.beams.push_back(Beam{"post", 0, 0, {shared, post.nodes[1]}, {5}});

  const BroadPhase broad_phase(model, 0.2);
  EXPECT_EQ(broad_phase.candidates(), (std::vector<CandidatePair>{{3, 5}}));
}

TEST(BroadPhase, CandidatesFollowTheMotionOfABeam) {
  const Model model = crossing_cantilevers(0.3);
  BroadPhase broad_phase(model, 0.05);
  ModelState state = initial_state(model);
  ASSERT_EQ(broad_phase.candidates(), cross_pairs(10, 14, 10, 14));

  // BD moved by −1 along x crosses AC at x = 1.5: AC elements 5..9 come within 0.05
  // of BD's enclosure x ∈ [1.3, 1.7].
  displace_beam(model, 1, Vec3(-1.0, 0.0, 0.0), state);
  EXPECT_TRUE(broad_phase.moved_beyond_margin(model, state));
  EXPECT_EQ(broad_phase.candidates(), cross_pairs(10, 14, 10, 14));  // stale until updated
  broad_phase.update(model, state);
  EXPECT_FALSE(broad_phase.moved_beyond_margin(model, state));
  EXPECT_EQ(broad_phase.candidates(), cross_pairs(5, 9, 10, 14));

  // Lifted far away: no candidates.
  displace_beam(model, 1, Vec3(0.0, 0.0, 10.0), state);
  broad_phase.update(model, state);
  EXPECT_TRUE(broad_phase.candidates().empty());
}

TEST(BroadPhase, MovedBeyondMarginComparesNodeMotionWithHalfTheMargin) {
  const Model model = crossing_cantilevers(0.3);
  BroadPhase broad_phase(model, 0.05);
  ModelState state = initial_state(model);
  EXPECT_FALSE(broad_phase.moved_beyond_margin(model, state));

  const int node = model.beams[0].nodes[7];
  state.increment.segment<3>(kDofsPerNode * node) = Vec3(0.0, 0.024, 0.0);
  EXPECT_FALSE(broad_phase.moved_beyond_margin(model, state));
  state.increment.segment<3>(kDofsPerNode * node) = Vec3(0.015, 0.0, 0.015);  // |u| ≈ 0.0212
  EXPECT_FALSE(broad_phase.moved_beyond_margin(model, state));
  state.increment.segment<3>(kDofsPerNode * node) = Vec3(0.0, 0.0, -0.026);
  EXPECT_TRUE(broad_phase.moved_beyond_margin(model, state));

  // Rotations alone do not move the enclosure (it is a ball around the chord).
  state.increment.setZero();
  for (int n = 0; n < static_cast<int>(model.nodes.size()); ++n) {
    state.increment.segment<3>(kDofsPerNode * n + 3) = Vec3(0.3, -0.2, 0.5);
  }
  EXPECT_FALSE(broad_phase.moved_beyond_margin(model, state));

  // Measured from the last update, not from the reference.
  state.increment.setZero();
  displace_beam(model, 1, Vec3(0.0, 0.0, 0.2), state);
  broad_phase.update(model, state);
  EXPECT_FALSE(broad_phase.moved_beyond_margin(model, state));
  displace_beam(model, 1, Vec3(0.0, 0.0, 0.02), state);
  EXPECT_FALSE(broad_phase.moved_beyond_margin(model, state));
  displace_beam(model, 1, Vec3(0.0, 0.0, 0.01), state);
  EXPECT_TRUE(broad_phase.moved_beyond_margin(model, state));

  // With margin 0 any motion counts.
  const BroadPhase zero_margin(model, 0.0);
  ModelState barely = initial_state(model);
  EXPECT_FALSE(zero_margin.moved_beyond_margin(model, barely));
  barely.increment(kDofsPerNode * node) = 1e-12;
  EXPECT_TRUE(zero_margin.moved_beyond_margin(model, barely));
}

TEST(BroadPhase, BoxEnclosesTheMiddleNodeOfQuadraticElements) {
  // A short cross beam hovers at z = 1 over AC's element 0 (middle node x = 0.1).
  // Lifting that middle node to z = 1 (a strongly bent element) makes the pair a
  // candidate although both end nodes stay at z = 0.
  Model model = crossing_cantilevers(0.3);
  add_straight_beam(model, "hover", Vec3(0.1, 2.0, 1.0), Vec3(0.1, 3.0, 1.0), 1,
                    ElementType::linear, 0, 0, Vec3::UnitZ());
  BroadPhase broad_phase(model, 0.05);
  const int hover_element = model.beams[2].elements[0];
  const auto has_pair = [&](int e, int f) {
    const auto& c = broad_phase.candidates();
    return std::find(c.begin(), c.end(), CandidatePair{e, f}) != c.end();
  };
  EXPECT_FALSE(has_pair(0, hover_element));
  ModelState state = initial_state(model);
  const int middle = model.elements[0].nodes[2];
  state.increment.segment<3>(kDofsPerNode * middle) = Vec3(0.0, 0.0, 1.0);
  broad_phase.update(model, state);
  EXPECT_TRUE(has_pair(0, hover_element));
  EXPECT_FALSE(has_pair(1, hover_element));
}

TEST(BroadPhase, RandomCloudMatchesBruteForceBoxOverlap) {
  // 120 random linear elements on 12 beams in a 2 m cube, radius 0.05–0.15 by beam;
  // a seeded random displacement, then the O(N²) reference of the box rule.
  std::mt19937 generator(20240517);
  std::uniform_real_distribution<double> coordinate(0.0, 2.0);
  std::uniform_real_distribution<double> offset(-0.3, 0.3);
  Model model;
  model.materials.push_back(Material{"steel", 2.0e11, 0.3});
  for (int s = 0; s < 3; ++s) {
    model.sections.push_back(
        NamedSection{"s", SuperellipseSection(0.05 + 0.05 * s, 0.04, 2.0 + s)});
  }
  for (int beam = 0; beam < 12; ++beam) {
    const Vec3 start(coordinate(generator), coordinate(generator), coordinate(generator));
    const Vec3 end = start + Vec3(offset(generator), offset(generator), offset(generator)) * 4.0;
    add_straight_beam(model, "b", start, end, 10, ElementType::linear, beam % 3, 0,
                      Vec3(1.0, 2.0, 3.0));
  }
  ModelState state = initial_state(model);
  std::uniform_real_distribution<double> jiggle(-0.05, 0.05);
  for (int k = 0; k < state.increment.size(); ++k) state.increment(k) = jiggle(generator);

  const double margin = 0.04;
  BroadPhase broad_phase(model, margin, true);
  broad_phase.update(model, state);

  const int count = static_cast<int>(model.elements.size());
  std::vector<Eigen::AlignedBox3d> boxes(count);
  for (int e = 0; e < count; ++e) {
    const Element& element = model.elements[e];
    for (int i = 0; i < node_count(element.type); ++i)
      boxes[e].extend(state.position(element.nodes[i]));
    const double grow = model.section_of(element).bounding_radius() + 0.5 * margin;
    boxes[e].min().array() -= grow;
    boxes[e].max().array() += grow;
  }
  std::vector<CandidatePair> expected;
  for (int e = 0; e < count; ++e) {
    for (int f = e + 1; f < count; ++f) {
      const Element& a = model.elements[e];
      const Element& b = model.elements[f];
      if (a.beam == b.beam && std::abs(a.index_in_beam - b.index_in_beam) <= 1) continue;
      if (boxes[e].intersects(boxes[f])) expected.push_back(CandidatePair{e, f});
    }
  }
  ASSERT_GT(expected.size(), 20u);  // the cloud is dense enough to test something
  EXPECT_EQ(broad_phase.candidates(), expected);
}

TEST(BroadPhase, RejectsBadInput) {
  const Model model = crossing_cantilevers(0.3);
  EXPECT_THROW(BroadPhase(model, -0.1), std::invalid_argument);
  EXPECT_THROW(BroadPhase(model, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  BroadPhase broad_phase(model, 0.05);
  const Model other = crossing_cantilevers(0.5);
  Model bigger = other;
  add_straight_beam(bigger, "extra", Vec3::Zero(), Vec3::UnitX(), 2, ElementType::linear, 0, 0,
                    Vec3::UnitZ());
  EXPECT_THROW(broad_phase.update(bigger, initial_state(bigger)), std::invalid_argument);
}

}  // namespace
}  // namespace bc
