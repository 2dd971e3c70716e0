// Pins the paper cases with MS-MS (benchmarks/scenes/paper/, docs/scenes.md §1):
// sub-steps, Newton iterations and bisections exactly, and the monitored end
// displacements, the reaction at the monitored support and the largest penetration
// to 1e-6 of their scale. A change that moves any of these must say why (and update
// the values here, with the reason in the commit message).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ostream>
#include <string>

#include "beams/model_state.hpp"
#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_factory.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

struct PinnedCase {
  const char* scene;
  int substeps;
  int newton_iterations;
  int bisections;
  const char* displaced_monitor;  ///< peak |total displacement| over the history is pinned
  double peak_displacement;
  const char* reaction_monitor;  ///< peak |reaction force| and |reaction moment| are pinned
  double peak_reaction;
  double peak_reaction_moment;
  double max_penetration;
};

struct Observed {
  SolveResult solve;
  double peak_displacement = 0.0;
  double peak_reaction = 0.0;
  double peak_reaction_moment = 0.0;
  double max_penetration = 0.0;
  long pairs_screened = 0;
  long pairs_evaluated = 0;
};

int monitor_node(const Scene& scene, const std::string& name) {
  for (const Monitor& monitor : scene.model.monitors) {
    if (monitor.name == name) return monitor.node;
  }
  ADD_FAILURE() << scene.name << " has no monitor " << name;
  return 0;
}

Observed run_case(const PinnedCase& pinned, bool screen = true,
                  ConvergenceTest test = ConvergenceTest::strict) {
  Scene scene = read_scene(scene_path(std::string("paper/") + pinned.scene + ".toml"));
  scene.contact.screen = screen;
  scene.model.solver.convergence = test;
  const int displaced = monitor_node(scene, pinned.displaced_monitor);
  const int reacting = monitor_node(scene, pinned.reaction_monitor);
  const auto contact = make_contact_formulation(scene.model, scene.contact);
  Observed observed;
  SolveObserver observer;
  observer.on_substep = [&](const SubstepRecord&, const ModelState& committed,
                            const std::vector<NodeReaction>& reactions) {
    observed.peak_displacement = std::max(
        observed.peak_displacement, total_displacement(scene.model, committed, displaced).norm());
    observed.peak_reaction = std::max(observed.peak_reaction, reactions[reacting].force.norm());
    observed.peak_reaction_moment =
        std::max(observed.peak_reaction_moment, reactions[reacting].moment.norm());
  };
  ModelState state = initial_state(scene.model);
  observed.solve = solve_static(scene.model, state, contact.get(), observer);
  observed.max_penetration = contact->statistics().max_penetration;
  observed.pairs_screened = contact->statistics().pairs_screened;
  observed.pairs_evaluated = contact->statistics().pairs_evaluated;
  return observed;
}

void PrintTo(const PinnedCase& pinned, std::ostream* out) { *out << pinned.scene; }

class PaperRegressionTest : public ::testing::TestWithParam<PinnedCase> {};

TEST_P(PaperRegressionTest, NewtonCountsAndResultsAreUnchanged) {
  const PinnedCase& pinned = GetParam();
  const Observed observed = run_case(pinned);
  ASSERT_TRUE(observed.solve.converged) << observed.solve.failure;
  EXPECT_EQ(observed.solve.substeps, pinned.substeps);
  EXPECT_EQ(observed.solve.newton_iterations, pinned.newton_iterations);
  EXPECT_EQ(observed.solve.bisections, pinned.bisections);
  EXPECT_NEAR(observed.peak_displacement, pinned.peak_displacement,
              1e-6 * std::max(1.0, pinned.peak_displacement));
  EXPECT_NEAR(observed.peak_reaction, pinned.peak_reaction, 1e-6 * pinned.peak_reaction);
  EXPECT_NEAR(observed.peak_reaction_moment, pinned.peak_reaction_moment,
              1e-6 * pinned.peak_reaction_moment);
  EXPECT_NEAR(observed.max_penetration, pinned.max_penetration, 1e-6 * pinned.max_penetration);
  char observed_values[256];
  std::snprintf(observed_values, sizeof observed_values, "%.12g, %.12g, %.12g, %.12g",
                observed.peak_displacement, observed.peak_reaction, observed.peak_reaction_moment,
                observed.max_penetration);
  RecordProperty("observed", observed_values);
  EXPECT_FALSE(::testing::Test::HasFailure()) << "observed " << observed_values;
}

// Values recorded from the MS-MS implementation of commit 6868108 (Release, GCC 12.2).
// Changes since, each with results unchanged to 1e-6:
// * case 3: the local problem reports `converged` only with (4.7) at the returned
//   point (docs/formulation.md §4, Classification): before, some of its local solves
//   were accepted as contacts at points that were not solutions (245 sub-steps, 1817
//   iterations, 35 bisections before);
// * the capsule screen (6.4a) leaves pairs farther apart than the margin with the
//   separated history of their last evaluation; cases 1, 2 and the fibres are
//   identical with and without it (PaperScreen below);
// * the line search on steps that change the contact set (docs/formulation.md
//   (2.23a)): case 2 takes 1446 Newton iterations instead of 1466, with the same
//   results; case 3 runs its 200 nominal sub-steps without a bisection (201 sub-steps,
//   1041 iterations, against 236, 1985 and 32 bisections). Case 3's reactions agree
//   to 3.5e-9 of the peak at the times both runs share, but the bisected run's
//   sub-steps ended half a nominal step off the grid after its first bisection, so
//   the peaks over the sampled times moved: reaction force 21568921.1704 →
//   21683484.88, moment 22818163.3391 → 22701551.022, penetration 0.0215689211704 →
//   0.02168348488.
const PinnedCase kPinned[] = {PinnedCase{"cantilever_case1", 60, 242, 0, "C", 1.52262422447, "B",
                                         10021543.2017, 9446180.79513, 0.0100215432017},
                              PinnedCase{"cantilever_case2", 401, 1446, 0, "C", 0.0516722708777,
                                         "B", 240328.944395, 599979.424492, 0.000240328944395},
                              PinnedCase{"cantilever_case3", 201, 1041, 0, "C", 1.5, "B",
                                         21683484.88, 22701551.022, 0.02168348488},
                              PinnedCase{"cantilever_case4", 220, 880, 0, "C", 0.254957872604, "B",
                                         762069.21218, 1074043.81909, 0.000762069212179},
                              PinnedCase{"fibres_twisting", 102, 418, 0, "C", 0.0, "C",
                                         579.676538563, 198.568881534, 0.00335788919428}};

INSTANTIATE_TEST_SUITE_P(PaperCases, PaperRegressionTest, ::testing::ValuesIn(kPinned),
                         [](const ::testing::TestParamInfo<PinnedCase>& case_info) {
                           return std::string(case_info.param.scene);
                         });

// The capsule screen (docs/formulation.md (6.4a)) only skips pairs that cannot act:
// with it off, the same pins hold exactly, and on case 2 (the inclined beam's boxes
// overlap the other beam's) it skips pairs.
TEST(PaperScreen, ResultsAreTheSameWithoutTheCapsuleScreen) {
  for (const PinnedCase& pinned : {kPinned[0], kPinned[1], kPinned[4]}) {
    SCOPED_TRACE(pinned.scene);
    const Observed on = run_case(pinned, true);
    const Observed off = run_case(pinned, false);
    ASSERT_TRUE(off.solve.converged) << off.solve.failure;
    EXPECT_EQ(off.solve.newton_iterations, pinned.newton_iterations);
    EXPECT_EQ(off.solve.substeps, pinned.substeps);
    EXPECT_EQ(off.pairs_screened, 0);
    EXPECT_NEAR(off.peak_reaction, on.peak_reaction, 1e-9 * on.peak_reaction);
    EXPECT_NEAR(off.max_penetration, on.max_penetration, 1e-9 * on.max_penetration);
    EXPECT_EQ(off.pairs_evaluated, on.pairs_evaluated + on.pairs_screened);
  }
  EXPECT_GT(run_case(kPinned[1], true).pairs_screened, 0);
}

// convergence = "paper" (docs/formulation.md (2.25a)): no more Newton iterations than
// the paper's own code needed on the same input (case 1: 215, fibres: 361), with
// results within 1e-5 of the strict test's.
TEST(PaperConvergence, NeedsNoMoreIterationsThanThePapersCode) {
  const std::pair<PinnedCase, int> cases[] = {{kPinned[0], 215}, {kPinned[4], 361}};
  for (const auto& [pinned, papers_code] : cases) {
    SCOPED_TRACE(pinned.scene);
    const Observed paper = run_case(pinned, true, ConvergenceTest::paper);
    ASSERT_TRUE(paper.solve.converged) << paper.solve.failure;
    EXPECT_LE(paper.solve.newton_iterations, papers_code);
    EXPECT_EQ(paper.solve.substeps, pinned.substeps);
    EXPECT_NEAR(paper.peak_reaction, pinned.peak_reaction, 1e-5 * pinned.peak_reaction);
    EXPECT_NEAR(paper.max_penetration, pinned.max_penetration, 1e-5 * pinned.max_penetration);
    RecordProperty(std::string(pinned.scene) + "_paper_iterations", paper.solve.newton_iterations);
  }
}

}  // namespace
}  // namespace bc
