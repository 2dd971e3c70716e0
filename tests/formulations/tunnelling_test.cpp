// The tunnelling guard (docs/formulation.md (6.9)–(6.11)): the detector of a reversed
// centerline separation (formulations/search/crossing_guard.hpp) on straight, parallel,
// near-parallel and curved centerlines and at beam ends; the contact manager rejecting
// a state in which a pair passed through, for every registered formulation; and the
// thin-beam press of benchmarks/scenes/stress/thin_beams_pass_through.toml, which
// without the guard ends "converged" with the contact lost, and with it keeps the
// contact on the right side with the force of a run in small sub-steps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_factory.hpp"
#include "formulations/element_pair_contact.hpp"
#include "formulations/registry.hpp"
#include "formulations/search/crossing_guard.hpp"

#include "tests/test_support.hpp"

namespace bc {
namespace {

constexpr double kRadius = 5e-4;
constexpr double kReach = 2.0 * kRadius;

Centerline<2> straight(const Vec3& start, const Vec3& end) {
  Centerline<2> curve;
  curve.nodes = {start, end};
  return curve;
}

Centerline<3> curved(const Vec3& start, const Vec3& end, const Vec3& middle) {
  Centerline<3> curve;
  curve.nodes = {start, end, middle};
  return curve;
}

// A along x through the origin; B along (cos φ, sin φ, 0) through (0.3, 0, z).
CrossingTest crossing_straight(double angle, double z_before, double z_now) {
  const Centerline<2> a = straight(Vec3(-0.5, 0.0, 0.0), Vec3(1.0, 0.0, 0.0));
  const Vec3 along(std::cos(angle), std::sin(angle), 0.0);
  const auto b = [&](double z) {
    const Vec3 centre(0.3, 0.0, z);
    return straight(centre - 0.2 * along, centre + 0.2 * along);
  };
  const CenterlineSeparation before = centerline_separation(a, b(z_before));
  const CenterlineSeparation now = centerline_separation(a, b(z_now));
  return centerline_crossing(before.vector, now.vector, kReach);
}

TEST(CrossingDetector, SeparationOfStraightCrossingCentrelinesIsTheirCommonNormal) {
  const CenterlineSeparation d =
      centerline_separation(straight(Vec3(0.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0)),
                            straight(Vec3(0.25, -0.5, 0.003), Vec3(0.25, 0.5, 0.003)));
  EXPECT_NEAR(d.s, -0.5, 1e-15);
  EXPECT_NEAR(d.t, 0.0, 1e-15);
  EXPECT_NEAR((d.vector - Vec3(0.0, 0.0, -0.003)).norm(), 0.0, 1e-15);
}

TEST(CrossingDetector, CrossedPairIsDetectedAtEveryAngle) {
  // B from 1.2 R above A to 1.2 R below (or far below): the centerlines passed through.
  for (const double angle : {0.5 * M_PI, M_PI / 3.0, 0.1, 1e-3}) {
    SCOPED_TRACE(angle);
    const CrossingTest near = crossing_straight(angle, 1.2 * kRadius, -1.2 * kRadius);
    EXPECT_TRUE(near.crossed);
    EXPECT_NEAR(near.closest, 0.0, 1e-12);
    EXPECT_TRUE(crossing_straight(angle, 1.2 * kRadius, -48.0 * kRadius).crossed);
  }
}

TEST(CrossingDetector, SameSideIsNotACrossingEvenInDeepPenetration) {
  for (const double angle : {0.5 * M_PI, 0.1, 1e-3}) {
    SCOPED_TRACE(angle);
    // Penetration down to 0.2 R of centerline distance: still the same side.
    const CrossingTest deep = crossing_straight(angle, 2.5 * kRadius, 0.2 * kRadius);
    EXPECT_FALSE(deep.crossed);
    EXPECT_NEAR(deep.closest, 0.2 * kRadius, 1e-12);
    EXPECT_FALSE(crossing_straight(angle, 2.5 * kRadius, 30.0 * kRadius).crossed);
  }
}

TEST(CrossingDetector, ParallelAndNearParallelCentrelines) {
  // Exactly parallel: the chord solution (middle of the overlap) gives a separation
  // normal to both lines, so the side is well defined.
  for (const double angle : {0.0, 1e-9, 1e-6}) {
    SCOPED_TRACE(angle);
    EXPECT_TRUE(crossing_straight(angle, 1.5 * kRadius, -1.5 * kRadius).crossed);
    EXPECT_FALSE(crossing_straight(angle, 1.5 * kRadius, 0.5 * kRadius).crossed);
    const Centerline<2> a = straight(Vec3(-0.5, 0.0, 0.0), Vec3(1.0, 0.0, 0.0));
    const Vec3 along(std::cos(angle), std::sin(angle), 0.0);
    const CenterlineSeparation d = centerline_separation(
        a, straight(Vec3(0.3, 0.0, kRadius) - 0.2 * along, Vec3(0.3, 0.0, kRadius) + 0.2 * along));
    EXPECT_TRUE(d.vector.allFinite());
    EXPECT_NEAR(d.vector.z(), -kRadius, 1e-9);
  }
}

TEST(CrossingDetector, ReversalFarAwayOrAroundIsNotATunnel) {
  // The separation reverses but the straight path between the states keeps the
  // centerlines farther apart than the contact distance: passing around, not through.
  const Vec3 before(10.0 * kRadius, 0.0, 3.0 * kRadius);
  const Vec3 now(-10.0 * kRadius, 0.0, 3.0 * kRadius);
  const CrossingTest around = centerline_crossing(before, now, kReach);
  EXPECT_FALSE(around.crossed);
  EXPECT_NEAR(around.closest, 3.0 * kRadius, 1e-15);
  // No side at the converged state (centerlines through each other): nothing to compare.
  EXPECT_FALSE(centerline_crossing(Vec3::Zero(), now, kReach).crossed);
  // Centerlines that intersect to round-off (the fibres of the paper's case 5 start so):
  // the sign of a 1e-17 m separation is noise, not a side.
  EXPECT_FALSE(
      centerline_crossing(Vec3(0.0, 0.0, 2.8e-17), Vec3(0.0, 0.0, -2.8e-17), kReach).crossed);
  EXPECT_TRUE(centerline_crossing(Vec3(0.0, 0.0, 1e-9), Vec3(0.0, 0.0, -1e-9), kReach).crossed);
  // Unchanged state.
  EXPECT_FALSE(centerline_crossing(before, before, kReach).crossed);
}

TEST(CrossingDetector, CurvedCentrelineUsesTheCurveNotTheChord) {
  // B is a 3-node arc over A whose ends stay 4 R below A: its chord never moves, so a
  // chord test sees nothing; its middle goes from 1.5 R above A to 1.5 R below.
  const Centerline<3> a = curved(Vec3(-0.5, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3(0.25, 0.0, 0.0));
  const auto b = [](double z_middle) {
    return curved(Vec3(0.3, -0.2, -4.0 * kRadius), Vec3(0.3, 0.2, -4.0 * kRadius),
                  Vec3(0.3, 0.0, z_middle));
  };
  const CenterlineSeparation above = centerline_separation(a, b(1.5 * kRadius));
  const CenterlineSeparation below = centerline_separation(a, b(-1.5 * kRadius));
  const CenterlineSeparation closer = centerline_separation(a, b(0.5 * kRadius));
  EXPECT_NEAR(above.t, 0.0, 1e-9);
  EXPECT_NEAR(above.vector.z(), -1.5 * kRadius, 1e-12);
  EXPECT_NEAR(below.vector.z(), 1.5 * kRadius, 1e-12);
  EXPECT_TRUE(centerline_crossing(above.vector, below.vector, kReach).crossed);
  EXPECT_FALSE(centerline_crossing(above.vector, closer.vector, kReach).crossed);
  // The chords alone would not have seen it.
  const CenterlineSeparation chord_above =
      centerline_separation(straight(a.nodes[0], a.nodes[1]),
                            straight(b(1.5 * kRadius).nodes[0], b(1.5 * kRadius).nodes[1]));
  EXPECT_GT(chord_above.vector.z(), 0.0);
}

// Two one-element beams of 0.2 m crossing at right angles, wire sections r = 0.5 mm.
Model two_wires() {
  Model model;
  model.materials.push_back(Material{"steel", 2.0e11, 0.3});
  model.sections.push_back(NamedSection{"wire", SuperellipseSection(kRadius, kRadius, 2.0)});
  add_straight_beam(model, "A", Vec3(0.0, 0.0, 0.0), Vec3(0.2, 0.0, 0.0), 1, ElementType::quadratic,
                    0, 0, Vec3::UnitZ());
  add_straight_beam(model, "B", Vec3(0.1, -0.1, 2.0 * kRadius + 1e-4),
                    Vec3(0.1, 0.1, 2.0 * kRadius + 1e-4), 1, ElementType::quadratic, 0, 0,
                    Vec3::UnitZ());
  return model;
}

void translate_beam(const Model& model, ModelState& state, int beam, const Vec3& displacement) {
  for (const int node : model.beams[beam].nodes) {
    state.increment.segment<3>(kDofsPerNode * node) = displacement;
  }
}

TEST(CrossingDetector, BeamEndsAreNotTunnels) {
  Model model = two_wires();
  EXPECT_TRUE(at_beam_end(model, 0, -1.0));
  EXPECT_TRUE(at_beam_end(model, 0, 1.0));
  EXPECT_FALSE(at_beam_end(model, 0, 0.999));
  Model long_beam;
  long_beam.materials = model.materials;
  long_beam.sections = model.sections;
  add_straight_beam(long_beam, "A", Vec3::Zero(), Vec3(0.3, 0.0, 0.0), 3, ElementType::linear, 0, 0,
                    Vec3::UnitZ());
  EXPECT_TRUE(at_beam_end(long_beam, 0, -1.0));
  EXPECT_FALSE(at_beam_end(long_beam, 0, 1.0));  // element 1 continues the beam
  EXPECT_FALSE(at_beam_end(long_beam, 1, -1.0));
  EXPECT_FALSE(at_beam_end(long_beam, 1, 1.0));
  EXPECT_TRUE(at_beam_end(long_beam, 2, 1.0));
}

// Two beams of three 1 m elements in the plane z = 0: A along x from (−1, 0) to (2, 0),
// B along y at x = 1.1 from y = −0.8 to 1.9, so B's middle element B[1] runs from
// (1.1, 0.1) to (1.1, 1.0), diagonally off the end of A's middle element A[1].
Model diagonal_beams() {
  Model model;
  model.materials.push_back(Material{"steel", 2.0e11, 0.3});
  model.sections.push_back(NamedSection{"rod", SuperellipseSection(0.05, 0.05, 2.0)});
  add_straight_beam(model, "A", Vec3(-1.0, 0.0, 0.0), Vec3(2.0, 0.0, 0.0), 3, ElementType::linear,
                    0, 0, Vec3::UnitZ());
  add_straight_beam(model, "B", Vec3(1.1, -0.8, 0.0), Vec3(1.1, 1.9, 0.0), 3, ElementType::linear,
                    0, 0, Vec3::UnitZ());
  return model;
}

TEST(CrossingDetector, EndPointSeparationsInBothStatesHaveNoSide) {
  const Model model = diagonal_beams();
  ModelState state = initial_state(model);
  // B moved by (−1.2, −1.1): B[1] now runs from (−0.1, −1.0) to (−0.1, −0.1), diagonally
  // off A[1]'s other end. The corner-to-corner separation reversed, and its straight
  // path runs through zero, but the elements went around each other, not through.
  translate_beam(model, state, 1, Vec3(-1.2, -1.1, 0.0));
  const int a1 = 1, b1 = 4;
  const CenterlineSeparation before =
      element_separation(model, state, a1, b1, Configuration::converged, false);
  const CenterlineSeparation now =
      element_separation(model, state, a1, b1, Configuration::current, false);
  EXPECT_NEAR((before.vector - Vec3(-0.1, -0.1, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((now.vector - Vec3(0.1, 0.1, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(centerline_crossing(before.vector, now.vector, 0.1).crossed);
  EXPECT_FALSE(crossing_testable(model, a1, b1, before, now));
  // A state in which the closest points are inside both elements is tested: B[1] over
  // the middle of A[1] (an end of B[1] is a joint with B[0] and B[2], not a beam end).
  CenterlineSeparation inside = now;
  inside.s = 0.2;
  inside.t = -0.5;
  EXPECT_TRUE(crossing_testable(model, a1, b1, before, inside));
  EXPECT_TRUE(crossing_testable(model, a1, b1, inside, now));
  // A closest point at a beam end (A's start, ξ = −1 on A[0]) is never tested.
  inside.s = -1.0;
  EXPECT_FALSE(crossing_testable(model, 0, b1, inside, inside));
  EXPECT_TRUE(
      crossing_testable(model, 1, b1, inside, CenterlineSeparation{Vec3::Zero(), 0.0, 0.0}));
}

TEST(CrossingDetector, ElementSeparationInConvergedAndCurrentConfiguration) {
  const Model model = two_wires();
  ModelState state = initial_state(model);
  translate_beam(model, state, 1, Vec3(0.0, 0.0, -0.004));
  const CenterlineSeparation converged =
      element_separation(model, state, 0, 1, Configuration::converged, false);
  const CenterlineSeparation current =
      element_separation(model, state, 0, 1, Configuration::current, true);
  const double height = 2.0 * kRadius + 1e-4;
  EXPECT_NEAR(converged.vector.z(), -height, 1e-15);
  EXPECT_NEAR(current.vector.z(), 0.004 - height, 1e-15);
  EXPECT_NEAR(converged.s, 0.0, 1e-12);
  EXPECT_NEAR(converged.t, 0.0, 1e-12);
  EXPECT_TRUE(centerline_crossing(converged.vector, current.vector, kReach).crossed);
}

// The manager, for every registered formulation: a state in which B passed through A
// since the converged state is rejected as a crossing when it passes the convergence
// test (accept()), a state in penetration on the same side is not, and with the guard
// off nothing is detected. The guard does not fail the evaluation itself.
TEST(TunnellingGuard, EveryFormulationRejectsAPassThrough) {
  const Model model = two_wires();
  for (const FormulationEntry& entry : formulation_registry()) {
    SCOPED_TRACE(entry.name);
    ContactSettings settings;
    settings.formulation = entry.name;
    settings.penalty = 1e3;
    for (const bool guard : {true, false}) {
      SCOPED_TRACE(guard ? "guard on" : "guard off");
      settings.tunnelling_guard = guard;
      const std::unique_ptr<ContactFormulation> contact = make_contact_formulation(model, settings);
      ASSERT_NE(contact, nullptr);
      ModelState state = initial_state(model);
      contact->begin_substep(model, state);
      SystemAssembly assembly(model.dof_count());
      const auto evaluate_at = [&](double dz) {
        translate_beam(model, state, 1, Vec3(0.0, 0.0, dz));
        assembly.clear(true);
        EXPECT_TRUE(contact->assemble(model, state, assembly)) << contact->failure_reason();
        return contact->accept(model, state);
      };
      // Same side, penetrating by 0.2 R.
      EXPECT_TRUE(evaluate_at(-1e-4 - 0.2 * kRadius));
      EXPECT_FALSE(contact->crossing_detected());
      // Through: B's centerline 3 R below A's.
      EXPECT_EQ(evaluate_at(-1e-4 - 5.0 * kRadius), !guard);
      EXPECT_EQ(contact->crossing_detected(), guard);
      if (guard) {
        EXPECT_NE(contact->failure_reason().find("tunnelling guard: pair A[0] / B[0]"),
                  std::string::npos)
            << contact->failure_reason();
      }
      // Back on the right side: accepted again.
      EXPECT_TRUE(evaluate_at(-1e-4));
      EXPECT_FALSE(contact->crossing_detected());
    }
  }
}

// ---------------------------------------------------------------------------
// The thin-beam press (benchmarks/scenes/stress/thin_beams_pass_through.toml).

struct PressRun {
  SolveResult result;
  std::vector<ContactReport> reports;  ///< of the last converged sub-step
  Vec3 tip_a = Vec3::Zero(), tip_b = Vec3::Zero(), clamp_b = Vec3::Zero();  ///< displacements
  bool lost = false;  ///< a sub-step with contact was followed by one without
};

PressRun press(const std::string& formulation, bool guard, int substeps = 4) {
  Scene scene = read_scene(scene_path("stress/thin_beams_pass_through.toml"));
  scene.contact.formulation = formulation;
  scene.contact.tunnelling_guard = guard;
  scene.model.steps.front().substeps = substeps;
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, scene.contact);
  PressRun run;
  ModelState state = initial_state(scene.model);
  bool touched = false;
  SolveObserver observer;
  observer.on_substep = [&](const SubstepRecord&, const ModelState&,
                            const std::vector<NodeReaction>&) {
    run.reports = contact->reports();
    if (!run.reports.empty()) touched = true;
    if (touched && run.reports.empty()) run.lost = true;
  };
  run.result = solve_static(scene.model, state, contact.get(), observer);
  const auto displacement = [&](int beam, bool end) {
    const std::vector<int>& nodes = scene.model.beams[beam].nodes;
    return total_displacement(scene.model, state, end ? nodes.back() : nodes.front());
  };
  run.tip_a = displacement(0, true);
  run.tip_b = displacement(1, true);
  run.clamp_b = displacement(1, false);
  return run;
}

// The defect the guard exists for: without it, the Newton iterates of the press carry
// B through A, the run ends "converged" and the contact is gone: B's tip moves with its
// clamp as a rigid body and A's tip stays where it was (measured: 4.6e-8 m). (If this stops
// happening the scene no longer exercises the guard.)
TEST(ThinBeamsPassThrough, WithoutTheGuardTheContactIsLostAndTheRunConverges) {
  for (const char* formulation : {"msms", "point_to_point"}) {
    SCOPED_TRACE(formulation);
    const PressRun run = press(formulation, false);
    EXPECT_TRUE(run.result.converged) << run.result.failure;
    // MS-MS holds the contact for two sub-steps and loses it in the third; with
    // point-to-point B is through A within the first sub-step's iterations.
    EXPECT_EQ(run.lost, std::string(formulation) == "msms");
    EXPECT_TRUE(run.reports.empty());
    EXPECT_EQ(run.result.tunnelling_detected, 0);
    EXPECT_NEAR(run.clamp_b.z(), -0.012, 1e-15);
    EXPECT_NEAR((run.tip_b - run.clamp_b).norm(), 0.0, 1e-6);
    EXPECT_LT(run.tip_a.norm(), 1e-6);
  }
}

// (7.4) for this discretization. MS-MS acts on the end-node chords (3.6), so the force
// F at the middle of each one-element beam goes half to its clamp and half to its tip,
// and the chord's middle moves by half the tip's deflection: each beam's compliance at
// the crossing is c = ¼ (L³/(3 E I) + L/(k G A)) with L = 0.2, the element length.
// `press_depth`: how far B's clamp moves down (the gap is 0.001).
double closed_form_force(double press_depth) {
  const double radius = kRadius, length = 0.2, young = 2e11, shear = young / 2.6;
  const double inertia = M_PI * std::pow(radius, 4) / 4.0, area = M_PI * radius * radius;
  const double tip = std::pow(length, 3) / (3.0 * young * inertia) + length / (0.9 * shear * area);
  const double overlap = press_depth - (0.002 - 2.0 * radius);
  return overlap / (0.25 * tip + 0.25 * tip + 1.0 / 1e3);
}

// The closed form itself, in the linear range: B's clamp moved 1.05 mm (δ₀ = 50 µm) in
// 16 sub-steps. Measured 2.3e-6 relative.
TEST(ThinBeamsPassThrough, ClosedFormHoldsInTheLinearRange) {
  Scene scene = read_scene(scene_path("stress/thin_beams_pass_through.toml"));
  scene.model.steps.front().substeps = 16;
  scene.model.steps.front().motions.front().displacement = Vec3(0.0, 0.0, -0.00105);
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, scene.contact);
  ModelState state = initial_state(scene.model);
  const SolveResult result = solve_static(scene.model, state, contact.get(), SolveObserver{});
  ASSERT_TRUE(result.converged) << result.failure;
  EXPECT_EQ(result.tunnelling_detected, 0);
  ASSERT_EQ(contact->reports().size(), 1u);
  const double expected = closed_form_force(0.00105);
  EXPECT_NEAR(expected, 3.6546e-4, 1e-8);
  EXPECT_NEAR(contact->reports().front().force_on_a.norm(), expected, 2e-5 * expected);
}

// With the guard: the attempts in which B passed through A are rejected and bisected, the
// contact is kept to the end on the right side (B pushes A down), its force is that of a
// run in 256 sub-steps (in which nothing crosses) and the closed form above.
TEST(ThinBeamsPassThrough, TheGuardKeepsTheContactOnTheRightSide) {
  const double closed_form = closed_form_force(0.012);
  EXPECT_NEAR(closed_form, 0.08040, 1e-5);
  for (const char* formulation : {"msms", "point_to_point"}) {
    SCOPED_TRACE(formulation);
    const PressRun run = press(formulation, true);
    ASSERT_TRUE(run.result.converged) << run.result.failure;
    EXPECT_FALSE(run.lost);
    EXPECT_GE(run.result.tunnelling_detected, 1);
    EXPECT_EQ(run.result.tunnelling_bisections, run.result.tunnelling_detected);
    ASSERT_EQ(run.reports.size(), 1u);
    const ContactReport& contact = run.reports.front();
    EXPECT_EQ(contact.beam_a, 0);
    EXPECT_EQ(contact.beam_b, 1);
    // B pushes A down; A's tip goes down, B's tip is held above its clamp's rigid path.
    EXPECT_LT(contact.force_on_a.z(), 0.0);
    EXPECT_GT(std::abs(contact.force_on_a.z()), 0.99 * contact.force_on_a.norm());
    EXPECT_LT(run.tip_a.z(), -0.005);
    EXPECT_GT(run.tip_b.z() - run.clamp_b.z(), 0.005);
    // The penalty law: gap = −F/ε.
    EXPECT_NEAR(contact.gap, -contact.force_on_a.norm() / 1e3, 1e-3 * std::abs(contact.gap));
    // Path independence: the run in small sub-steps, which never triggers the guard.
    const PressRun reference = press(formulation, true, 256);
    ASSERT_TRUE(reference.result.converged) << reference.result.failure;
    EXPECT_EQ(reference.result.tunnelling_detected, 0);
    ASSERT_EQ(reference.reports.size(), 1u);
    const double force = contact.force_on_a.norm();
    EXPECT_NEAR(force, reference.reports.front().force_on_a.norm(), 1e-4 * force);
    if (std::string(formulation) == "msms") {
      // Measured −0.93 % (geometric nonlinearity: the tips deflect by 5 % of L).
      EXPECT_NEAR(force, closed_form, 1.5e-2 * closed_form);
    }
  }
}

// Formulations that do not see this contact at all (line-to-line acts on near-parallel
// beams, node-to-surface's slave points straddle the crossing) now stop with the
// guard's reason instead of converging with B through A.
TEST(ThinBeamsPassThrough, FormulationsThatMissTheContactStopWithTheReason) {
  for (const char* formulation : {"line_to_line", "node_to_surface"}) {
    SCOPED_TRACE(formulation);
    EXPECT_TRUE(press(formulation, false).result.converged);
    const PressRun run = press(formulation, true);
    EXPECT_FALSE(run.result.converged);
    EXPECT_NE(run.result.failure.find("tunnelling guard: pair A[0] / B[0] passed through"),
              std::string::npos)
        << run.result.failure;
    EXPECT_EQ(run.result.tunnelling_detected, run.result.tunnelling_bisections + 1);
  }
}

// summary.json counts the rejections: the thin press with MS-MS (one rejected attempt,
// bisected) and with the guard off (none, guard false); the failure of a formulation
// that cannot keep the contact names the guard.
TEST(ThinBeamsPassThrough, SummaryCountsTheRejections) {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / "tunnelling_test_summary";
  std::filesystem::remove_all(root);
  const auto summary_of = [&](const std::string& name, const std::string& formulation, bool guard) {
    Scene scene = read_scene(scene_path("stress/thin_beams_pass_through.toml"));
    scene.contact.tunnelling_guard = guard;
    RunOptions options;
    options.output_dir = root / name;
    options.formulation = formulation;
    options.progress = false;
    run_scene(scene, options);
    return nlohmann::json::parse(read_text(options.output_dir / "summary.json"));
  };
  const nlohmann::json on = summary_of("on", "msms", true);
  EXPECT_TRUE(on.at("converged").get<bool>());
  EXPECT_TRUE(on.at("tunnelling").at("guard").get<bool>());
  EXPECT_EQ(on.at("tunnelling").at("detected").get<int>(), 1);
  EXPECT_EQ(on.at("tunnelling").at("bisections").get<int>(), 1);
  EXPECT_EQ(on.at("bisections").get<int>(), 1);
  const nlohmann::json off = summary_of("off", "msms", false);
  EXPECT_TRUE(off.at("converged").get<bool>());
  EXPECT_FALSE(off.at("tunnelling").at("guard").get<bool>());
  EXPECT_EQ(off.at("tunnelling").at("detected").get<int>(), 0);
  const nlohmann::json stopped = summary_of("nts", "node_to_surface", true);
  EXPECT_FALSE(stopped.at("converged").get<bool>());
  EXPECT_EQ(stopped.at("tunnelling").at("detected").get<int>(),
            stopped.at("tunnelling").at("bisections").get<int>() + 1);
  EXPECT_NE(stopped.at("failure").get<std::string>().find("tunnelling guard"), std::string::npos);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace bc
