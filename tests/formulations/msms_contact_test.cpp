// MS-MS contact in the static solver (docs/formulation.md §4–§7): the analytic force of
// two crossing cantilevers (7.4), sliding across element ends (no contact lost or
// counted twice; (6.5)–(6.8)), commit/rollback of the per-pair history (§6), bad
// input to the factory, and the residual and tangent of one pair through the formulation
// against finite differences. Scenes:
// benchmarks/scenes/validation/crossing_cantilevers_*.toml and
// benchmarks/scenes/stress/sliding_across_elements.toml.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_factory.hpp"
#include "formulations/element_pair_contact.hpp"
#include "formulations/registry.hpp"

#include "tests/support/crossing_closed_form.hpp"
#include "tests/support/formulation_pair.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

using test_support::analytic_force;
using test_support::crossing_geometry;
using test_support::CrossingGeometry;

// Replace the one occurrence of `from` in `text` (fails the test if it is missing).
std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// What one converged sub-step left: its record, the committed contacts, the reactions.
struct SubstepSnapshot {
  SubstepRecord record;
  std::vector<ContactReport> reports;
  std::vector<NodeReaction> reactions;
};

struct ContactRun {
  SolveResult result;
  ModelState state;
  std::vector<SubstepSnapshot> substeps;
  ContactStatistics statistics;
};

ContactRun solve_with_contact(const Scene& scene, const ContactSettings& settings) {
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, settings);
  EXPECT_NE(contact, nullptr);
  ContactRun run{{}, initial_state(scene.model), {}, {}};
  SolveObserver observer;
  observer.on_substep = [&](const SubstepRecord& record, const ModelState&,
                            const std::vector<NodeReaction>& reactions) {
    run.substeps.push_back(SubstepSnapshot{record, contact->reports(), reactions});
  };
  run.result = solve_static(scene.model, run.state, contact.get(), observer);
  run.statistics = contact->statistics();
  return run;
}

ContactRun solve_with_contact(const Scene& scene) {
  return solve_with_contact(scene, scene.contact);
}

Vec3 total_force_on_a(const std::vector<ContactReport>& reports) {
  Vec3 force = Vec3::Zero();
  for (const ContactReport& report : reports) force += report.force_on_a;
  return force;
}

int node_of(const Scene& scene, const std::string& beam_name, bool at_start) {
  for (const Beam& beam : scene.model.beams) {
    if (beam.name == beam_name) return at_start ? beam.nodes.front() : beam.nodes.back();
  }
  ADD_FAILURE() << "no beam " << beam_name;
  return 0;
}

int monitored_node(const Scene& scene, const std::string& name) {
  for (const Monitor& monitor : scene.model.monitors) {
    if (monitor.name == name) return monitor.node;
  }
  ADD_FAILURE() << "no monitor " << name;
  return 0;
}

long status_count(const ContactStatistics& statistics, LocalStatus status) {
  return statistics.status_counts[static_cast<int>(status)];
}

// ---------------------------------------------------------------------------
// 1. Two crossing cantilevers: F = δ₀ / (c_A + c_B + 1/ε) (docs/formulation.md (7.4)).
//
// Beam 0 (A) along x, beam 1 (B) along y above it, both clamped at their start;
// B's clamp moves rigidly by the step's motion (0, 0, −d). The crossing is the
// middle of one element of each beam (see the scene files); L_A, L_B are the
// distances along the axes from each clamp to the crossing.

// The scene's geometry is the one its comment block documents.
TEST(MsmsCrossingCantileversTest, ScenesHaveTheDocumentedGeometry) {
  for (const char* file : {"validation/crossing_cantilevers_circular.toml",
                           "validation/crossing_cantilevers_elliptic.toml"}) {
    const Scene scene = read_scene(scene_path(file));
    const CrossingGeometry g = crossing_geometry(scene);
    EXPECT_NEAR(g.length_a, 0.98, 1e-12) << file;
    EXPECT_NEAR(g.length_b, 0.74, 1e-12) << file;
    EXPECT_NEAR(g.overlap, 1e-3, 1e-12) << file;
    EXPECT_EQ(scene.contact.formulation, "msms");
    EXPECT_DOUBLE_EQ(scene.contact.penalty, 1e8);
  }
  const CrossingGeometry circular =
      crossing_geometry(read_scene(scene_path("validation/crossing_cantilevers_circular.toml")));
  EXPECT_NEAR(circular.compliance_a, 2.470774e-6, 1e-12);
  EXPECT_NEAR(circular.compliance_b, 1.065400e-6, 1e-12);
  EXPECT_NEAR(analytic_force(circular, 1e8), 281.9941, 1e-3);
  const CrossingGeometry elliptic =
      crossing_geometry(read_scene(scene_path("validation/crossing_cantilevers_elliptic.toml")));
  EXPECT_NEAR(elliptic.compliance_a, 6.247106e-6, 1e-12);
  EXPECT_NEAR(elliptic.compliance_b, 2.691478e-6, 1e-12);
  EXPECT_NEAR(analytic_force(elliptic, 1e8), 111.7495, 1e-3);
}

// Solves the crossing scene with `penalty`, checks everything against the
// analytic solution and returns the contact force magnitude.
double check_crossing(const std::string& file, double penalty) {
  SCOPED_TRACE(file + " with penalty " + std::to_string(penalty));
  const Scene scene = read_scene(scene_path(file));
  ContactSettings settings = scene.contact;
  settings.penalty = penalty;
  const ContactRun run = solve_with_contact(scene, settings);
  EXPECT_TRUE(run.result.converged) << run.result.failure;
  if (run.substeps.empty()) return 0.0;
  const CrossingGeometry g = crossing_geometry(scene);
  const double expected = analytic_force(g, penalty);

  const SubstepSnapshot& last = run.substeps.back();
  EXPECT_EQ(last.reports.size(), 1u);
  if (last.reports.size() != 1) return 0.0;
  const ContactReport& report = last.reports.front();
  const double force = report.force_on_a.norm();

  // Force magnitude: the analytic value within 1 % (docs/formulation.md (7.4)); measured
  // 1.5e-4 (circular) and 2.3e-4 (elliptic), the mesh's discretization error, so
  // 2e-3 is asserted.
  EXPECT_NEAR(force, expected, 2e-3 * expected);

  // Which elements and where: the middle of A's element 24 and B's element 18.
  EXPECT_EQ(report.beam_a, 0);
  EXPECT_EQ(report.beam_b, 1);
  EXPECT_EQ(report.element_a, 24);
  EXPECT_EQ(report.element_b, 18);
  EXPECT_NEAR(report.zeta_a, 0.0, 0.01);
  EXPECT_NEAR(report.zeta_b, 0.0, 0.01);

  // Direction: B pushes A down. The normal is perpendicular to both deflected
  // axes, t_A = (1, 0, −φ_A) and t_B = (0, 1, φ_B), with the slopes at the
  // crossing φ = F L²/(2 E I): force on A ∥ −t_A × t_B = (−φ_A, φ_B, −1).
  const double slope_a = force * g.length_a * g.length_a / (2.0 * g.bending_stiffness_a);
  const double slope_b = force * g.length_b * g.length_b / (2.0 * g.bending_stiffness_b);
  const Vec3 direction = report.force_on_a / force;
  EXPECT_LT(direction.z(), 0.0);
  EXPECT_NEAR(direction.x() / -direction.z(), -slope_a, 0.01 * slope_a);
  EXPECT_NEAR(direction.y() / -direction.z(), slope_b, 0.01 * slope_b);

  // Gap: the penalty law and the reported points agree.
  EXPECT_NEAR(report.gap, -force / penalty, 1e-9 * force / penalty);
  EXPECT_NEAR((report.point_a - report.point_b).norm(), -report.gap, 1e-6 * -report.gap);

  // Contact point: on top of A's axis at the crossing, which went down by c_A F,
  // shifted by the tilt of the normal n ∝ (φ_A, −φ_B, 1): an elliptic cylinder
  // with semi-axes a (horizontal, across its axis) and b (vertical) has its
  // outward normal (sin ψ across, cos ψ up) at the offset a² ψ / b across its axis
  // (small ψ). Across A (y) the tilt is −φ_B, across B (−x) it is φ_A; the two
  // points are 1e-6 apart.
  const double deflection_a = g.compliance_a * force;
  const double offset_x = -g.across_b * g.across_b / g.top_of_b * slope_a;
  const double offset_y = -g.across_a * g.across_a / g.top_of_a * slope_b;
  EXPECT_NEAR(report.point_a.x(), g.clamp_a.x() + g.length_a + offset_x, 0.05 * std::abs(offset_x));
  EXPECT_NEAR(report.point_a.y(), g.clamp_a.y() + offset_y, 0.05 * std::abs(offset_y));
  EXPECT_NEAR(report.point_a.z(), g.clamp_a.z() + g.top_of_a - deflection_a, 2e-3 * deflection_a);
  // The middle node of A's element at the crossing went down by the same amount.
  const int crossing_node_a = monitored_node(scene, "A_crossing");
  EXPECT_NEAR(total_displacement(scene.model, run.state, crossing_node_a).z(), -deflection_a,
              2e-3 * deflection_a);

  // Equilibrium: the clamp reactions balance the contact force and its moment.
  const int clamp_a = node_of(scene, "A", true);
  const int clamp_b = node_of(scene, "B", true);
  const NodeReaction& reaction_a = last.reactions[clamp_a];
  const NodeReaction& reaction_b = last.reactions[clamp_b];
  EXPECT_LT((reaction_a.force + report.force_on_a).norm(), 1e-6 * force);
  EXPECT_LT((reaction_b.force - report.force_on_a).norm(), 1e-6 * force);
  const Vec3 clamp_a_position = run.state.position(clamp_a);
  const Vec3 clamp_b_position = run.state.position(clamp_b);
  EXPECT_LT(
      (reaction_a.moment + (report.point_a - clamp_a_position).cross(report.force_on_a)).norm(),
      1e-6 * force * g.length_a);
  EXPECT_LT(
      (reaction_b.moment - (report.point_b - clamp_b_position).cross(report.force_on_a)).norm(),
      1e-6 * force * g.length_b);
  return force;
}

TEST(MsmsCrossingCantileversTest, CircularForceMatchesTimoshenkoForEachPenalty) {
  const std::string file = "validation/crossing_cantilevers_circular.toml";
  const CrossingGeometry g = crossing_geometry(read_scene(scene_path(file)));
  const double force_1e7 = check_crossing(file, 1e7);
  const double force_1e8 = check_crossing(file, 1e8);
  const double force_1e9 = check_crossing(file, 1e9);
  ASSERT_GT(force_1e7, 0.0);
  ASSERT_GT(force_1e9, 0.0);
  // The stiffer the penalty, the larger the force, towards δ₀/(c_A + c_B).
  EXPECT_LT(force_1e7, force_1e8);
  EXPECT_LT(force_1e8, force_1e9);
  EXPECT_LT(force_1e9, g.overlap / (g.compliance_a + g.compliance_b));
  // The 1/ε term alone: δ₀/F(ε₁) − δ₀/F(ε₂) = 1/ε₁ − 1/ε₂, independent of the
  // beams' (discretized) compliance.
  const double penalty_term = g.overlap / force_1e7 - g.overlap / force_1e9;
  EXPECT_NEAR(penalty_term, 1.0 / 1e7 - 1.0 / 1e9, 0.01 * (1.0 / 1e7 - 1.0 / 1e9));
}

TEST(MsmsCrossingCantileversTest, EllipticForceMatchesTimoshenko) {
  const double force = check_crossing("validation/crossing_cantilevers_elliptic.toml", 1e8);
  EXPECT_GT(force, 0.0);
}

// Pairs away from the crossing are evaluated at every iteration; their local
// problems must converge (to a separated point or outside their element).
TEST(MsmsCrossingCantileversTest, LocalProblemsAwayFromContactConverge) {
  const Scene scene = read_scene(scene_path("validation/crossing_cantilevers_circular.toml"));
  const ContactRun run = solve_with_contact(scene);
  ASSERT_TRUE(run.result.converged) << run.result.failure;
  const ContactStatistics& s = run.statistics;
  EXPECT_EQ(status_count(s, LocalStatus::not_converged), 0)
      << "converged " << status_count(s, LocalStatus::converged) << ", outside_element "
      << status_count(s, LocalStatus::outside_element) << ", intersection_root "
      << status_count(s, LocalStatus::intersection_root) << ", near_parallel "
      << status_count(s, LocalStatus::near_parallel) << ", normals_not_opposed "
      << status_count(s, LocalStatus::normals_not_opposed);
  EXPECT_EQ(s.active_contacts_max, 1);
}

// ---------------------------------------------------------------------------
// 2. Sliding across element ends (stress/sliding_across_elements.toml).

Scene sliding_scene_at_60_degrees() {
  const std::string file = scene_path("stress/sliding_across_elements.toml");
  std::string text = read_text(file);
  // B along (cos 60°, sin 60°, 0) through (0.6, 0, 0.042), 0.5 m long.
  text = replace_once(text, "start = [0.6, -0.25, 0.042]",
                      "start = [0.475, -0.21650635094610965, 0.042]");
  text =
      replace_once(text, "end = [0.6, 0.25, 0.042]", "end = [0.725, 0.21650635094610965, 0.042]");
  // Dragged by 0.35 sin 60° along (sin 60°, −cos 60°, 0), the in-plane normal of B:
  // the crossing moves by 0.35 along A and by 0.35 cos 60° = 0.175 along B.
  for (int end = 0; end < 2; ++end) {
    text = replace_once(text, "displacement = [0.35, 0.0, 0.0]",
                        "displacement = [0.2625, -0.15155444566227676, 0.0]");
  }
  return parse_scene(text, file);
}

struct SlidingMeasurements {
  int first_contact_substep = -1;        // index into run.substeps
  int wrong_count_substeps = 0;          // sub-steps after first contact with ≠ 1 contact
  std::string wrong_counts;              // time: count (elements) for each of them
  double largest_relative_jump = 0.0;    // of |total force| between drag sub-steps
  std::set<int> elements_a, elements_b;  // visited by the contact point
};

SlidingMeasurements measure_sliding(const ContactRun& run) {
  SlidingMeasurements m;
  double previous_force = 0.0;
  for (std::size_t k = 0; k < run.substeps.size(); ++k) {
    const SubstepSnapshot& snapshot = run.substeps[k];
    if (m.first_contact_substep < 0 && snapshot.reports.empty()) continue;
    if (m.first_contact_substep < 0) m.first_contact_substep = static_cast<int>(k);
    if (snapshot.reports.size() != 1) {
      ++m.wrong_count_substeps;
      std::ostringstream line;
      line << "\n  t = " << snapshot.record.time << ": " << snapshot.reports.size() << " contacts";
      for (const ContactReport& r : snapshot.reports) {
        line << " [A element " << r.element_a << " zeta " << r.zeta_a << ", B element "
             << r.element_b << " zeta " << r.zeta_b << ", |F| " << r.force_on_a.norm() << "]";
      }
      m.wrong_counts += line.str();
    }
    for (const ContactReport& r : snapshot.reports) {
      m.elements_a.insert(r.element_a);
      m.elements_b.insert(r.element_b);
    }
    const double force = total_force_on_a(snapshot.reports).norm();
    // Only the drag step (t > 1): during the press the force grows from zero.
    if (snapshot.record.time > 1.0 + 1e-9 && previous_force > 0.0) {
      m.largest_relative_jump =
          std::max(m.largest_relative_jump, std::abs(force - previous_force) / previous_force);
    }
    previous_force = force;
  }
  return m;
}

// The crossing starts on A's element end x = 0.6 (elements 5 and 6) and ends at
// x = 0.95 on element 9.
void check_sliding(const Scene& scene, const std::set<int>& expected_elements_b) {
  const ContactRun run = solve_with_contact(scene);
  ASSERT_TRUE(run.result.converged) << run.result.failure;
  ASSERT_EQ(run.result.bisections, 0);
  ASSERT_EQ(run.substeps.size(), 75u);
  const SlidingMeasurements m = measure_sliding(run);
  // Contact starts at t = 2/3 of the press: sub-step 4 of 5 (index 3).
  EXPECT_EQ(m.first_contact_substep, 3);
  EXPECT_EQ(m.wrong_count_substeps, 0)
      << "sub-steps without exactly one contact:" << m.wrong_counts;
  EXPECT_THAT(m.elements_a, ::testing::IsSupersetOf({6, 7, 8, 9}));
  EXPECT_THAT(m.elements_a, ::testing::IsSubsetOf({5, 6, 7, 8, 9}));
  EXPECT_EQ(m.elements_b, expected_elements_b);
  // One drag sub-step moves the point by 1/20 of A's element. The force follows
  // the compliance of A at the point (smallest force at A's middle, x = 0.8) and
  // its slope changes at element ends (C⁰ surface, loads shared by the end
  // nodes): measured up to 0.9 % per sub-step. A lost contact jumps by 100 %, a
  // contact counted twice by up to 100 % in the force sum; 2 % separates them.
  EXPECT_LT(m.largest_relative_jump, 0.02);
  const std::vector<ContactReport>& last = run.substeps.back().reports;
  ASSERT_FALSE(last.empty());
  EXPECT_EQ(last.front().element_a, 9);
  EXPECT_NEAR(last.front().point_a.x(), 0.95, 2e-3);
  // Local problems of the candidate pairs (the neighbours of the contact pair
  // included) must converge or be classified; none may hit the iteration cap.
  EXPECT_EQ(status_count(run.statistics, LocalStatus::not_converged), 0)
      << "converged " << status_count(run.statistics, LocalStatus::converged)
      << ", outside_element " << status_count(run.statistics, LocalStatus::outside_element);
}

TEST(MsmsSlidingTest, PerpendicularBeamKeepsOneContactAcrossElementEndsOfA) {
  check_sliding(read_scene(scene_path("stress/sliding_across_elements.toml")), {2});
}

TEST(MsmsSlidingTest, BeamAt60DegreesKeepsOneContactAcrossElementEndsOfBoth) {
  check_sliding(sliding_scene_at_60_degrees(), {2, 3, 4});
}

// A convex kink: the element chords of a curved beam meet at an angle (here
// 5°) on the outside of the curve, and a beam sliding over the outside crosses
// it. Beam A: arc of radius 1 about (0, 0, −1) in the x-z plane, 40°, 8
// elements of 5°, clamped at both ends, its top node at (0, 0, 0) between
// elements 3 and 4. Its contact surface is the cylinder r = 0.02 around the
// chords (docs/formulation.md (3.6)). Beam B as in sliding_across_elements.toml (along
// y, r = 0.02, both ends driven), initially above the middle of the chord of A's
// element 3 (x = −sin 2.5° cos 2.5°, chord surface at cos² 2.5° − 1 + r/cos 2.5°),
// 0.002 above it; pressed by 0.003 (δ₀ = 1e-3), then dragged over the top node
// to the middle of element 4 in 160 sub-steps of 0.545 mm. Along each straight
// chord the overlap changes by tan 2.5° · 0.545 mm = 2.4e-5 per sub-step
// (1e-3 at the middles, 2.9e-3 at the top node): the force changes by at most
// 2.4 % per sub-step. Contact must never be lost.
TEST(MsmsSlidingTest, BeamSlidingOverAConvexElementEndKeepsContact) {
  const std::string text = R"(
[[material]]
name = "steel"
E = 2.0e11
nu = 0.3
[[section]]
name = "circle_r0.02"
a = 0.02
b = 0.02
n = 2
shear_factor = 0.9
[[beam]]
name = "A"
start = [-0.3420201433256687, 0.0, -0.06030737921409157]
arc_center = [0.0, 0.0, -1.0]
arc_axis = [0.0, 1.0, 0.0]
arc_angle_deg = 40.0
elements = 8
section = "circle_r0.02"
material = "steel"
b_axis = [0.0, 1.0, 0.0]
[[beam]]
name = "B"
start = [-0.04357787137382909, -0.25, 0.040116402749139281]
end = [-0.04357787137382909, 0.25, 0.040116402749139281]
elements = 5
section = "circle_r0.02"
material = "steel"
b_axis = [0.0, 0.0, 1.0]
[[support]]
node = "A.start"
[[support]]
node = "A.end"
[[support]]
node = "B.start"
driven = true
[[support]]
node = "B.end"
driven = true
[[step]]
name = "press"
end_time = 1.0
substeps = 5
  [[step.motion]]
  node = "B.start"
  displacement = [0.0, 0.0, -0.003]
  [[step.motion]]
  node = "B.end"
  displacement = [0.0, 0.0, -0.003]
[[step]]
name = "drag"
end_time = 2.0
substeps = 160
  [[step.motion]]
  node = "B.start"
  displacement = [0.08715574274765818, 0.0, 0.0]
  [[step.motion]]
  node = "B.end"
  displacement = [0.08715574274765818, 0.0, 0.0]
[contact]
formulation = "msms"
penalty = 1.0e8
)";
  const Scene scene = parse_scene(text, "convex_element_end");
  const ContactRun run = solve_with_contact(scene);
  ASSERT_TRUE(run.result.converged) << run.result.failure;
  ASSERT_EQ(run.substeps.size(), 165u);
  const SlidingMeasurements m = measure_sliding(run);
  EXPECT_EQ(m.first_contact_substep, 3);
  EXPECT_EQ(m.wrong_count_substeps, 0)
      << "sub-steps without exactly one contact:" << m.wrong_counts;
  EXPECT_EQ(m.elements_a, (std::set<int>{3, 4}));
  EXPECT_LT(m.largest_relative_jump, 0.05);
}

// ---------------------------------------------------------------------------
// 3. Commit / rollback of the per-pair history.

// A formulation that adds nothing and counts, in its history, how many times the
// pair was evaluated since the history started; it records what it was handed.
class CountingContact final : public ElementPairContact {
 public:
  CountingContact(const Model& model, const ContactSettings& settings)
      : ElementPairContact(model, settings) {}
  std::string_view name() const override { return "counting"; }

  std::vector<double> seen;  // previous count per evaluation, −1 for a new pair
  bool fail = false;

  SettingsUsed settings_used() const override { return {}; }

 protected:
  void evaluate_pair(const Model&, const ModelState&, const CandidatePair&,
                     const std::vector<ContactPointHistory>& previous, bool,
                     PairEvaluation& out) override {
    seen.push_back(!previous.empty() ? previous.front().values[0] : -1.0);
    out.histories.assign(1, previous.empty() ? ContactPointHistory{} : previous.front());
    out.histories.front().values[0] += 1.0;
    out.histories.front().valid = true;
    out.count_local_problem(LocalStatus::converged, 0);
    out.failed = fail;
  }
};

TEST(ElementPairContactHistoryTest, RollbackReturnsToTheCommittedHistory) {
  Scene scene = read_scene(scene_path("validation/crossing_cantilevers_circular.toml"));
  scene.contact.screen = false;  // every candidate is evaluated: the history is the subject
  const Model& model = scene.model;
  CountingContact contact(model, scene.contact);
  const ModelState state = initial_state(model);
  SystemAssembly assembly(model.dof_count());
  assembly.clear(true);
  const std::size_t pairs = contact.broad_phase().candidates().size();
  ASSERT_GT(pairs, 0u);

  contact.begin_substep(model, state);
  for (int iteration = 0; iteration < 3; ++iteration)
    ASSERT_TRUE(contact.assemble(model, state, assembly));
  EXPECT_THAT(std::vector<double>(contact.seen.begin(), contact.seen.begin() + pairs),
              ::testing::Each(-1.0));
  EXPECT_THAT(std::vector<double>(contact.seen.end() - pairs, contact.seen.end()),
              ::testing::Each(2.0));
  contact.commit(model, state);  // committed count: 3

  // A failed attempt of two iterations, then rolled back.
  contact.begin_substep(model, state);
  contact.fail = true;
  EXPECT_FALSE(contact.assemble(model, state, assembly));
  EXPECT_FALSE(contact.assemble(model, state, assembly));
  EXPECT_THAT(std::vector<double>(contact.seen.end() - pairs, contact.seen.end()),
              ::testing::Each(4.0));
  contact.rollback();
  contact.fail = false;

  // Straight after the rollback (and after the next begin_substep) every pair is
  // handed the committed history again.
  contact.seen.clear();
  ASSERT_TRUE(contact.assemble(model, state, assembly));
  EXPECT_THAT(contact.seen, ::testing::Each(3.0));
  EXPECT_EQ(contact.seen.size(), pairs);
  contact.rollback();
  contact.seen.clear();
  contact.begin_substep(model, state);
  ASSERT_TRUE(contact.assemble(model, state, assembly));
  EXPECT_THAT(contact.seen, ::testing::Each(3.0));
  // Statistics count the last evaluation of each committed sub-step only, not the
  // failed attempt's.
  EXPECT_EQ(status_count(contact.statistics(), LocalStatus::converged), static_cast<long>(pairs));
}

// A pair that leaves the candidate list loses its history with the next commit.
TEST(ElementPairContactHistoryTest, PairsLeavingTheCandidatesForgetTheirHistory) {
  Scene scene = read_scene(scene_path("validation/crossing_cantilevers_circular.toml"));
  const Model& model = scene.model;
  CountingContact contact(model, scene.contact);
  ModelState state = initial_state(model);
  SystemAssembly assembly(model.dof_count());
  assembly.clear(true);
  contact.begin_substep(model, state);
  ASSERT_TRUE(contact.assemble(model, state, assembly));
  contact.commit(model, state);

  // B lifted by 1 m: no candidate pairs.
  ModelState lifted = state;
  for (int node : model.beams[1].nodes) lifted.increment[kDofsPerNode * node + 2] = 1.0;
  contact.begin_substep(model, lifted);
  EXPECT_TRUE(contact.broad_phase().candidates().empty());
  ASSERT_TRUE(contact.assemble(model, lifted, assembly));
  contact.commit(model, lifted);

  contact.seen.clear();
  contact.begin_substep(model, state);
  ASSERT_TRUE(contact.assemble(model, state, assembly));
  ASSERT_FALSE(contact.seen.empty());
  EXPECT_THAT(contact.seen, ::testing::Each(-1.0));
}

// Bisection in the solver rolls the MS-MS history back. With ε = 1e9 and without
// the line search (2.23a), the crossing cantilevers' press in 4 adaptive sub-steps
// fails where contact starts (Newton alternates between contact and no contact) and
// is bisected; started with 64 sub-steps it is not. With the line search the 4
// sub-steps need no bisection. Frictionless and elastic: all three must end in the
// same state.
TEST(MsmsBisectionTest, BisectedPressEndsWhereSmallSubstepsEnd) {
  const std::string file = scene_path("validation/crossing_cantilevers_circular.toml");
  Scene coarse = read_scene(file);
  const Scene fine =
      parse_scene(replace_once(read_text(file), "substeps = 4", "substeps = 64"), file);
  ContactSettings settings = coarse.contact;
  settings.penalty = 1e9;
  const ContactRun searched_run = solve_with_contact(coarse, settings);
  coarse.model.solver.line_search = false;
  const ContactRun coarse_run = solve_with_contact(coarse, settings);
  const ContactRun fine_run = solve_with_contact(fine, settings);
  ASSERT_TRUE(searched_run.result.converged) << searched_run.result.failure;
  ASSERT_TRUE(coarse_run.result.converged) << coarse_run.result.failure;
  ASSERT_TRUE(fine_run.result.converged) << fine_run.result.failure;
  EXPECT_EQ(searched_run.result.bisections, 0);
  EXPECT_GE(searched_run.result.line_search_shortened, 1);
  EXPECT_GT(coarse_run.result.bisections, 0);
  EXPECT_EQ(fine_run.result.bisections, 0);
  ASSERT_EQ(fine_run.substeps.back().reports.size(), 1u);
  const ContactReport& f = fine_run.substeps.back().reports.front();
  for (const ContactRun* run : {&coarse_run, &searched_run}) {
    ASSERT_EQ(run->substeps.back().reports.size(), 1u);
    const ContactReport& c = run->substeps.back().reports.front();
    EXPECT_EQ(c.element_a, f.element_a);
    EXPECT_EQ(c.element_b, f.element_b);
    EXPECT_LT((c.force_on_a - f.force_on_a).norm(), 1e-6 * f.force_on_a.norm());
    EXPECT_LT((c.point_a - f.point_a).norm(), 1e-9);
  }
}

// ---------------------------------------------------------------------------
// 4. Bad input to the factory.

TEST(ContactFactoryTest, RejectsNonPositivePenaltyAndUnknownFormulation) {
  const Scene scene = read_scene(scene_path("validation/crossing_cantilevers_circular.toml"));
  const auto message_of = [&](const ContactSettings& settings) -> std::string {
    try {
      make_contact_formulation(scene.model, settings);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "no exception";
  };
  for (double penalty : {0.0, -1e8, std::numeric_limits<double>::quiet_NaN()}) {
    ContactSettings settings = scene.contact;
    settings.penalty = penalty;
    EXPECT_THAT(message_of(settings), ::testing::AllOf(::testing::HasSubstr("penalty must be > 0"),
                                                       ::testing::HasSubstr("msms")))
        << "penalty " << penalty;
  }
  ContactSettings unknown = scene.contact;
  unknown.formulation = "mortar";
  EXPECT_THAT(message_of(unknown),
              ::testing::AllOf(::testing::HasSubstr("unknown contact formulation 'mortar'"),
                               ::testing::HasSubstr("msms")));
  // "none" needs no penalty and gives no formulation; msms with a penalty works.
  ContactSettings none = scene.contact;
  none.formulation = "none";
  none.penalty = 0.0;
  EXPECT_EQ(make_contact_formulation(scene.model, none), nullptr);
  const std::unique_ptr<ContactFormulation> msms =
      make_contact_formulation(scene.model, scene.contact);
  ASSERT_NE(msms, nullptr);
  EXPECT_EQ(msms->name(), "msms");
}

// ---------------------------------------------------------------------------
// 5. The pair through the formulation (tests/support/formulation_pair.hpp): every DOF
// [u, α] of the two elements perturbed, c* re-solved from the chords at each perturbed
// state, a superelliptic section (n = 2.5), against finite differences of ½ ε s².
TEST(MsmsContactTest, PairThroughTheFormulationMatchesFiniteDifferences) {
  for (const double angle : {40.0, 90.0}) {
    SCOPED_TRACE(testing::Message() << angle << "°");
    test_support::CrossingPair pair;
    pair.formulation = "msms";
    pair.angle_deg = angle;
    pair.a = 0.06;
    pair.n = 2.5;
    const test_support::PairCheck check = test_support::check_formulation_pair(pair);
    EXPECT_EQ(check.reports.size(), 1u);
    EXPECT_LT(check.errors.residual, 1e-6) << check.errors.worst_residual;
    EXPECT_LT(check.errors.tangent, 1e-6) << check.errors.worst;
    EXPECT_LT(check.errors.asymmetry, 1e-10);
  }
}

}  // namespace
}  // namespace bc
