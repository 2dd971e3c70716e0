// The stress scenes (benchmarks/scenes/stress/, docs/scenes.md §3) and the round-off
// floor of the Newton test (docs/formulation.md (2.24b), (2.25b)):
//  - the crossing-cantilever closed form (7.4), (7.4a) at any crossing angle: the
//    generated angle sweep has the documented geometry and one force for every θ > 0,
//    and a parallel pair is rejected;
//  - the tangent's round-off floor against a hand-computed value;
//  - the press with ε = 10¹² N/m converges with MS-MS to the closed-form force (its
//    residual stalls above the tolerance (2.24), so only (2.25b) can accept it), while
//    the same press cut short, or with ε = 10¹⁴ N/m (floor above 10⁻⁵ of the forces),
//    does not converge;
//  - parallel cantilevers: the single MS-MS point fails, the multi-point MS-MS converges
//    to line-to-line's force;
//  - alternating contact with half the sub-steps converges with the line search (2.23a)
//    and cycles without it;
//  - where the multi-point blend ends: two beams twisted by half a turn converge with
//    the blend to 15° (and agree with line-to-line) and cycle with the default 5°; flat
//    faces at 10° converge with 5° and fail with 15°;
//  - flat faces near parallel, which cycle with ring points, converge with face points
//    (5.17) to the closed form and to node-to-surface's force;
//  - the generated files are what benchmarks/scenes/stress/generate.py writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/analytic.hpp"
#include "benchmarks/harness/scene.hpp"

#include "tests/support/scene_press.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

using test_support::press;
using test_support::ScenePress;

std::string angle_file(const std::string& shape, const std::string& tag) {
  return scene_path("stress/crossing_angle/" + shape + "_" + tag + ".toml");
}

// The scene `text` (an MS-MS stress scene) with an [contact.msms] table of `keys` before
// its [output] table.
Scene with_msms_table(const std::string& text, const std::string& keys, const std::string& name) {
  EXPECT_NE(text.find("[output]"), std::string::npos);
  return parse_scene(replace_all(text, "[output]", "[contact.msms]\n" + keys + "\n[output]"), name);
}

// The scene `text` with its [contact] formulation MS-MS replaced by `formulation`.
Scene with_formulation(const std::string& text, const std::string& formulation,
                       const std::string& name) {
  const std::string contact = "[contact]\nformulation = \"msms\"\n";
  EXPECT_NE(text.find(contact), std::string::npos);
  return parse_scene(
      replace_all(text, contact, "[contact]\nformulation = \"" + formulation + "\"\n"), name);
}

// (7.4a): the crossing lies at L = 0.98 from both clamps for every angle, so the
// closed-form force is the same for all of them; c = L³/(3 E I₁) + L/(k G A).
TEST(StressScenesTest, CrossingAngleSweepHasOneClosedFormForEveryAngle) {
  const double pi = std::acos(-1.0);
  for (const auto& [shape, a, b] :
       {std::tuple{"circular", 0.03, 0.03}, std::tuple{"elliptic", 0.04, 0.02}}) {
    const double inertia = pi * a * b * b * b / 4.0;
    const double area = pi * a * b;
    const double compliance =
        std::pow(0.98, 3) / (3.0 * 2e11 * inertia) + 0.98 / (0.9 * area * 2e11 / 2.6);
    const double expected = 1e-3 / (2.0 * compliance + 1e-8);
    for (const char* tag : {"90deg", "30deg", "10deg", "3deg", "1deg", "0p3deg", "0p1deg"}) {
      SCOPED_TRACE(std::string(shape) + " " + tag);
      const CrossingCantilevers g = crossing_cantilevers(read_scene(angle_file(shape, tag)));
      EXPECT_NEAR(g.length_a, 0.98, 1e-9);
      EXPECT_NEAR(g.length_b, 0.98, 1e-9);
      EXPECT_NEAR(g.overlap, 1e-3, 1e-12);
      EXPECT_NEAR(g.compliance_a, compliance, 1e-12 * compliance);
      EXPECT_NEAR(crossing_cantilevers_force(g, 1e8), expected, 1e-9 * expected);
    }
    try {
      crossing_cantilevers(read_scene(angle_file(shape, "0deg")));
      ADD_FAILURE() << "a parallel pair has no crossing point";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("parallel"), std::string::npos) << error.what();
    }
  }
  // With B's clamp on A's side at 90° the scene is the validation scene's geometry
  // (L_B = 0.74), whose documented force is 281.9941 N (docs/scenes.md §2).
  EXPECT_NEAR(crossing_cantilevers_force(
                  crossing_cantilevers(read_scene(angle_file("same_side_circular", "90deg"))), 1e8),
              281.9941, 1e-3);
  // The circular 90° value of docs/scenes.md, F = 1e-3 / (2 · 2.470774e-6 + 1e-8) N.
  EXPECT_NEAR(crossing_cantilevers_force(
                  crossing_cantilevers(read_scene(angle_file("circular", "90deg"))), 1e8),
              201.957, 1e-3);
}

// A crossing whose point in plan is beyond a beam's end is not of the closed form.
TEST(StressScenesTest, ClosedFormRejectsACrossingBeyondTheBeams) {
  std::string text = read_text(angle_file("circular", "30deg"));
  const std::string from = "end = [1.2, 0.0, 0.0]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "end = [0.9, 0.0, 0.0]");
  try {
    crossing_cantilevers(parse_scene(text, "short_a.toml"));
    ADD_FAILURE() << "the crossing at x = 0.98 is beyond A's end 0.9";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("beyond the end of beam 'A'"), std::string::npos)
        << error.what();
  }
}

// (2.24b) by hand: rows 0 (translation) and 4 (rotation) free, 7 constrained.
TEST(StressScenesTest, TangentRoundoffFloorIsTheLargestScaledRowSum) {
  SystemAssembly assembly(12);
  assembly.clear(true);
  const std::vector<int> dofs{0, 4, 7};
  Eigen::MatrixXd k(3, 3);
  k << 2.0, -1.0, 5e6, -1.0, 3.0, 0.0, 5e6, 0.0, 1.0;
  assembly.add(dofs, Eigen::Vector3d::Zero(), k);
  assembly.add(std::vector<int>{0}, Eigen::VectorXd::Zero(1),
               Eigen::MatrixXd::Constant(1, 1, -4.0));
  std::vector<char> constrained(12, 0);
  constrained[7] = 1;
  const double size = 10.0;
  // Columns 0 and 7 are translations (DOF mod 6 < 3: × size), column 4 a rotation
  // (× 1 rad). Row 0: |2|·10 + |−4|·10 (the two entries counted separately) + |−1|·1
  // + |5e6|·10; row 4: |−1|·10 + |3|·1.
  const double row0 = 2.0 * size + 4.0 * size + 1.0 * 1.0 + 5e6 * size;
  const double row4 = 1.0 * size + 3.0 * 1.0;
  const double eps = std::numeric_limits<double>::epsilon();
  EXPECT_DOUBLE_EQ(internal::tangent_roundoff_floor(assembly, constrained, size),
                   eps * std::max(row0, row4));
  // Constrained rows are not counted (row 7, 5e6·10 + 1, never is; now row 0 too).
  constrained[0] = 1;
  EXPECT_DOUBLE_EQ(internal::tangent_roundoff_floor(assembly, constrained, size), eps * row4);
  assembly.clear(true);
  EXPECT_EQ(internal::tangent_roundoff_floor(assembly, constrained, size), 0.0);
}

// The element round-off floor τ_ro of (2.24), as beams/static_solver.cpp computes it.
double element_roundoff_floor(const Model& model) {
  double stiffness = 0.0, shortest = 1e300;
  Vec3 lo = model.nodes.front().reference_position, hi = lo;
  for (const Node& node : model.nodes) {
    lo = lo.cwiseMin(node.reference_position);
    hi = hi.cwiseMax(node.reference_position);
  }
  for (const Beam& beam : model.beams) {
    const SuperellipseSection& section = model.sections[beam.section].section;
    const Material& material = model.materials[beam.material];
    stiffness = std::max({stiffness, material.youngs_modulus * section.area(),
                          material.shear_modulus() * section.shear_area()});
  }
  for (const Element& element : model.elements) {
    shortest = std::min(shortest, (model.nodes[element.nodes[1]].reference_position -
                                   model.nodes[element.nodes[0]].reference_position)
                                      .norm());
  }
  const double size = std::max(1.0, (hi - lo).maxCoeff());
  return 16.0 * std::numeric_limits<double>::epsilon() * stiffness * size / shortest;
}

// ε = 10¹² N/m: a sub-step ends on an iterate that (2.25) does not accept (its
// increment is not small and its residual is not 10⁻³ τ), which only the floor
// (2.25b) accepts; the force is the closed form's.
TEST(StressScenesTest, PenaltyOneE12ConvergesAtTheRoundoffFloorWithTheClosedFormForce) {
  const Scene scene = read_scene(scene_path("stress/penalty/eps_1e12.toml"));
  const ScenePress run = press(scene);
  ASSERT_TRUE(run.result.converged) << run.result.failure;
  const double expected = crossing_cantilevers_force(crossing_cantilevers(scene), 1e12);
  EXPECT_NEAR(run.force_on_a.norm(), expected, 2e-3 * expected);
  EXPECT_LT(run.force_on_a.z(), -0.999 * run.force_on_a.norm());  // B pushes A down

  // The accepted iterate of every sub-step; the reaction scale is ~F L ≈ 200 N m, so
  // τ of (2.24) is τ_ro here.
  const double tau = std::max(1e-6, element_roundoff_floor(scene.model));
  const double size = 1.2;  // the scene's bounding box: A spans x ∈ [0, 1.2], B y ∈ [−0.98, 0.22]
  int accepted_by_floor = 0;
  for (std::size_t k = 0; k < run.iterations.size(); ++k) {
    // The last record of a sub-step number is its converged attempt's last iterate
    // (a failed attempt is followed by the retry's iteration 0 of the same number).
    const bool last = k + 1 == run.iterations.size() ||
                      run.iterations[k + 1].substep != run.iterations[k].substep;
    if (!last) continue;
    const NewtonRecord& r = run.iterations[k];
    EXPECT_LE(r.l_error, 1e-5 * expected) << "sub-step " << r.substep;  // never above the cap
    const bool strict = r.l_error <= tau &&
                        (r.iteration == 0 || r.d_error <= 1e-10 * size || r.l_error <= 1e-3 * tau);
    if (!strict) ++accepted_by_floor;
  }
  EXPECT_GE(accepted_by_floor, 1);
}

// The same press cut short (at most 3 Newton iterations, no bisection): the
// iterates it stops on are far above the floor and are not accepted.
TEST(StressScenesTest, PenaltyOneE12CutShortDoesNotConverge) {
  std::string text = read_text(scene_path("stress/penalty/eps_1e12.toml"));
  text = replace_all(text, "max_iterations = 20", "max_iterations = 3");
  ASSERT_NE(text.find("max_bisections = 10"), std::string::npos);
  text = replace_all(text, "max_bisections = 10", "max_bisections = 0");
  const ScenePress run = press(parse_scene(text, "eps_1e12_cut_short.toml"));
  EXPECT_FALSE(run.result.converged);
  EXPECT_NE(run.result.failure.find("no convergence in 3 iterations"), std::string::npos)
      << run.result.failure;
  ASSERT_FALSE(run.iterations.empty());
  EXPECT_GT(run.iterations.back().l_error, 1e-2);
}

// ε = 10¹⁴ N/m: the floor would exceed 10⁻⁵ of the forces, so (2.25b) does not
// apply and the press fails instead of converging on a force the arithmetic cannot
// resolve.
TEST(StressScenesTest, PenaltyBeyondDoublePrecisionFails) {
  std::string text = read_text(scene_path("stress/penalty/eps_1e12.toml"));
  text = replace_all(text, "penalty = 1000000000000.0", "penalty = 1e14");
  const ScenePress run = press(parse_scene(text, "eps_1e14.toml"));
  EXPECT_FALSE(run.result.converged);
  EXPECT_NE(run.result.failure.find("no convergence"), std::string::npos) << run.result.failure;
}

// Parallel cantilevers pressed together (0°): the single MS-MS point fails there (the
// stress suite), the four ring points per pair of the multi-point MS-MS (5.11)–(5.16)
// converge, and their resultant agrees with line-to-line's, an independent formulation
// (circles: no equivalent-radius approximation). Measured: 202.3 N for both; the
// elliptic section gives 80.02 N against line-to-line's 80.03 N.
TEST(StressScenesTest, ParallelCantileversWithRingPointsCarryTheLineToLineForce) {
  const std::string text = read_text(angle_file("circular", "0deg"));
  const ScenePress single = press(parse_scene(text, "circular_0deg.toml"));
  EXPECT_FALSE(single.result.converged);
  const ScenePress rings =
      press(with_msms_table(text, "multi_point = 4\n", "circular_0deg_rings.toml"));
  ASSERT_TRUE(rings.result.converged) << rings.result.failure;
  const ScenePress line = press(with_formulation(text, "line_to_line", "circular_0deg_ltl.toml"));
  ASSERT_TRUE(line.result.converged) << line.result.failure;
  EXPECT_GT(rings.force_on_a.norm(), 100.0);
  EXPECT_NEAR(rings.force_on_a.norm(), line.force_on_a.norm(), 2e-3 * line.force_on_a.norm());
  EXPECT_LT(rings.force_on_a.z(), -0.999 * rings.force_on_a.norm());  // B pushes A down
}

// Where the multi-point blend ends (docs/formulation.md, "Where the blend ends"), the two
// sides measured. Two beams twisted around each other by half a turn
// (stress/twisted_pair/twist_180deg) touch along the helix while their chords cross at up
// to about 7°. With the blend ending at 5° (the default), single points carry that line
// beyond 5°: the pairs next to an element end find extra points at the possible-neighbour
// limit |ζ| = 1.1 (6.5), which appear and vanish from one iteration to the next, and
// Newton cycles (stops at t = 12.47). With the blend to 15° the ring points carry it to the
// end, and the resultant is within 3 % of line-to-line's (measured 142 779 N against
// 139 019 N).
TEST(StressScenesTest, TwistedPairToHalfATurnNeedsRingPointsUpToItsHelixAngle) {
  const std::string text = read_text(scene_path("stress/twisted_pair/twist_180deg.toml"));
  const ScenePress narrow =
      press(with_msms_table(text, "multi_point = 4\n", "twist_180deg_rings.toml"));
  EXPECT_FALSE(narrow.result.converged);
  EXPECT_NE(narrow.result.failure.find("no convergence"), std::string::npos)
      << narrow.result.failure;
  const ScenePress wide = press(with_msms_table(
      text, "multi_point = 4\nmulti_point_off_angle = 15.0\n", "twist_180deg_wide_blend.toml"));
  ASSERT_TRUE(wide.result.converged) << wide.result.failure;
  EXPECT_EQ(wide.result.bisections, 0);
  const ScenePress line = press(with_formulation(text, "line_to_line", "twist_ltl.toml"));
  ASSERT_TRUE(line.result.converged) << line.result.failure;
  EXPECT_GT(line.force_on_a.norm(), 1e5);
  EXPECT_NEAR(wide.force_on_a.norm(), line.force_on_a.norm(), 0.03 * line.force_on_a.norm());
}

// The other side: flat faces (n = 10) crossing at 10° converge with the blend to 5° (one
// point only there), at the closed-form force (7.4), and fail with the blend to 15°, where
// the blend's single point no longer solves its local problem on the flat faces tilted by
// the ring points ("not_converged for a pair in contact").
TEST(StressScenesTest, FlatFacesAtTenDegreesNeedTheBlendToEndBelowTen) {
  const std::string path = scene_path("stress/flat_faces/n10_10deg.toml");
  const std::string text = read_text(path);
  const ScenePress narrow =
      press(with_msms_table(text, "multi_point = 4\n", "n10_10deg_rings.toml"));
  ASSERT_TRUE(narrow.result.converged) << narrow.result.failure;
  const double closed_form =
      crossing_cantilevers_force(crossing_cantilevers(read_scene(path)), 1e8);
  // Measured 330.02 N against 329.30 N: the point sits off the faces' middle, which
  // moves the load on the cantilevers (at 90° the difference is 3.9 %).
  EXPECT_NEAR(narrow.force_on_a.norm(), closed_form, 5e-3 * closed_form);
  const ScenePress wide = press(with_msms_table(
      text, "multi_point = 4\nmulti_point_off_angle = 15.0\n", "n10_10deg_wide_blend.toml"));
  EXPECT_FALSE(wide.result.converged);
  EXPECT_NE(wide.result.failure.find("not_converged for a pair in contact"), std::string::npos)
      << wide.result.failure;
}

// Flat faces near parallel (docs/formulation.md (5.17)). A ring's deepest point on a flat
// face jumps across it as the faces' relative tilt changes sign: with ring points alone
// (n = 10 at 1°) Newton settles into a 2-cycle. With face points on the flat sections and
// the ring blend from 11° to 20° (the stress suite's "every guard" MS-MS), n = 10 at 1° and
// n = 20 at 1°, 5° and 10°, which fail with every other MS-MS variant, converge without
// bisection. The contact there is a patch carried by many face points; the resultant
// agrees with (7.4d), the one-point closed form, to 2.3e-3 (measured: 1.8e-3, 2.3e-3,
// 1.7e-3 and 4.2e-5), and with node-to-surface, another distributed formulation, to
// 2e-3 (measured 7.8e-4, 3.7e-4, 7.4e-4, and 1.6e-3 at 10°, where node-to-surface is
// 1.6e-3 above (7.4d)).
TEST(StressScenesTest, FlatFacesNearParallelConvergeWithFacePoints) {
  const std::string every_guard =
      "multi_point = 4\nface_points = 32\nmulti_point_full_angle = 11.0\n"
      "multi_point_off_angle = 20.0\nglobal_fallback = true\n";
  {
    const std::string text = read_text(scene_path("stress/flat_faces/n10_1deg.toml"));
    const ScenePress rings =
        press(with_msms_table(text, "multi_point = 4\n", "n10_1deg_rings.toml"));
    EXPECT_FALSE(rings.result.converged);
    EXPECT_NE(rings.result.failure.find("no convergence"), std::string::npos)
        << rings.result.failure;
  }
  for (const char* tag : {"n10_1deg", "n20_1deg", "n20_5deg", "n20_10deg"}) {
    const std::string path = scene_path(std::string("stress/flat_faces/") + tag + ".toml");
    const std::string text = read_text(path);
    const ScenePress faces =
        press(with_msms_table(text, every_guard, std::string(tag) + "_faces.toml"));
    ASSERT_TRUE(faces.result.converged) << tag << ": " << faces.result.failure;
    EXPECT_EQ(faces.result.bisections, 0) << tag;
    const double closed_form =
        crossing_cantilevers_contact(crossing_cantilevers(read_scene(path)), 1e8).force;
    EXPECT_NEAR(faces.force_on_a.norm(), closed_form, 3e-3 * closed_form) << tag;
    EXPECT_LT(faces.force_on_a.z(), -0.999 * faces.force_on_a.norm()) << tag;
    const ScenePress surface =
        press(with_formulation(text, "node_to_surface", std::string(tag) + "_nts.toml"));
    ASSERT_TRUE(surface.result.converged) << tag << ": " << surface.result.failure;
    EXPECT_NEAR(faces.force_on_a.norm(), surface.force_on_a.norm(),
                2e-3 * surface.force_on_a.norm())
        << tag;
  }
}

// Alternating contact, the paper's case 2 with half its sub-steps (3.6° of twist per
// sub-step, not adaptive as in the paper): without the line search (2.23a), MS-MS
// falls into a 2-cycle where the contact starts (L-error alternating between about
// 1e7 and 3e5 N) and stops at t = 1.06; with it, the run converges, shortening some
// of the steps that start or end the contact.
TEST(StressScenesTest, AlternatingContactWithHalfTheSubstepsNeedsTheLineSearch) {
  Scene scene = read_scene(scene_path("stress/alternating/case2_substeps_half.toml"));
  ASSERT_EQ(scene.contact.formulation, "msms");
  ASSERT_TRUE(scene.model.solver.line_search);
  const ScenePress searched = press(scene);
  ASSERT_TRUE(searched.result.converged) << searched.result.failure;
  EXPECT_EQ(searched.result.bisections, 0);
  EXPECT_GE(searched.result.line_search_shortened, 1);
  scene.model.solver.line_search = false;
  const ScenePress full = press(scene);
  EXPECT_FALSE(full.result.converged);
  EXPECT_NEAR(full.result.final_time, 1.06, 1e-9);
  EXPECT_NE(full.result.failure.find("no convergence"), std::string::npos) << full.result.failure;
}

// benchmarks/scenes/stress/generate.py --check: the committed scenes and suite are
// what the script writes.
TEST(StressScenesTest, GeneratedFilesAreCurrent) {
  const std::string python = BEAMCONTACT_TEST_PYTHON;
  if (python.empty()) GTEST_SKIP() << "no Python found at configure time";
  const std::string command = python + " " + std::string(BEAMCONTACT_SOURCE_DIR) +
                              "/benchmarks/scenes/stress/generate.py --check > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

}  // namespace
}  // namespace bc
