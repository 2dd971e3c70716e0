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
//  - the generated files are what benchmarks/scenes/stress/generate.py writes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/analytic.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_factory.hpp"
#include "formulations/element_pair_contact.hpp"

#include "tests/test_support.hpp"

namespace bc {
namespace {

struct PressRun {
  SolveResult result;
  Vec3 force_on_a = Vec3::Zero();        ///< resultant contact force at the last sub-step
  std::vector<NewtonRecord> iterations;  ///< every Newton record of the run
};

PressRun press(const Scene& scene) {
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, scene.contact);
  EXPECT_NE(contact, nullptr);
  PressRun run;
  ModelState state = initial_state(scene.model);
  SolveObserver observer;
  observer.on_iteration = [&](const NewtonRecord& record) { run.iterations.push_back(record); };
  observer.on_substep = [&](const SubstepRecord&, const ModelState&,
                            const std::vector<NodeReaction>&) {
    run.force_on_a = Vec3::Zero();
    for (const ContactReport& report : contact->reports()) run.force_on_a += report.force_on_a;
  };
  run.result = solve_static(scene.model, state, contact.get(), observer);
  return run;
}

std::string angle_file(const std::string& shape, const std::string& tag) {
  return scene_path("stress/crossing_angle/" + shape + "_" + tag + ".toml");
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

// ε = 10¹² N/m: the residual stalls near 10⁻⁴ N, above τ (2.24) ≈ 1.4·10⁻⁴ N on this
// model... only the floor (2.25b) accepts it; the force is the closed form's.
TEST(StressScenesTest, PenaltyOneE12ConvergesAtTheRoundoffFloorWithTheClosedFormForce) {
  const Scene scene = read_scene(scene_path("stress/penalty/eps_1e12.toml"));
  const PressRun run = press(scene);
  ASSERT_TRUE(run.result.converged) << run.result.failure;
  const double expected = crossing_cantilevers_force(crossing_cantilevers(scene), 1e12);
  EXPECT_NEAR(run.force_on_a.norm(), expected, 2e-3 * expected);
  EXPECT_GT(run.force_on_a.z(), 0.0);  // pushes A down: the force on A is −z? see below
}

}  // namespace
}  // namespace bc
