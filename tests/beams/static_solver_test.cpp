// Behaviour of the static solver (beams/static_solver.hpp, docs/formulation.md
// (2.19)–(2.27)) on small cantilevers built in code: prescribed motions of a driven
// support (2.20), (2.21), sub-step independence in the linear range, reactions in
// equilibrium with the loads (2.27), failure reporting of a non-adaptive step,
// bisection of an adaptive one (2.26), the quadratic convergence of the Newton
// iterations, the stalled-residual clause (2.25c) and the line search on contact-set
// changes (2.23a).
#include "beams/static_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "beams/force_contribution.hpp"
#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "beams/rotation.hpp"
#include "beams/system_assembly.hpp"

namespace bc {
namespace {

constexpr double kLength = 1.0;
constexpr double kRadius = 0.05;
constexpr double kYoungsModulus = 2.0e11;
constexpr double kPoissonRatio = 0.3;

/// A steel rod of circular section (radius 0.05) along global x from the origin,
/// `elements` elements, its start node held in all six DOFs (a clamp, or a driven
/// support). Returns the model; the rod's nodes are model.beams[0].nodes.
Model make_rod(int elements, ElementType type, bool driven_start) {
  Model model;
  model.materials.push_back({"steel", kYoungsModulus, kPoissonRatio});
  model.sections.push_back({"circle", SuperellipseSection(kRadius, kRadius, 2.0)});
  add_straight_beam(model, "rod", Vec3::Zero(), Vec3(kLength, 0.0, 0.0), elements, type, 0, 0,
                    Vec3::UnitZ());
  Support clamp;
  clamp.node = model.beams[0].nodes.front();
  clamp.dofs.fill(true);
  clamp.driven = driven_start;
  model.supports.push_back(clamp);
  return model;
}

int tip_node(const Model& model) { return model.beams[0].nodes.back(); }
int root_node(const Model& model) { return model.beams[0].nodes.front(); }

double bending_stiffness(const Model& model) {
  return kYoungsModulus * model.sections[0].section.inertia_1();
}

LoadStep tip_load_step(const Model& model, const std::string& name, double end_time, int substeps,
                       const Vec3& force, const Vec3& moment) {
  LoadStep step;
  step.name = name;
  step.end_time = end_time;
  step.substeps = substeps;
  step.loads.push_back({tip_node(model), force, moment});
  return step;
}

struct Solved {
  SolveResult result;
  ModelState state;
  std::vector<NodeReaction> reactions;  ///< of the last converged sub-step
  std::vector<NewtonRecord> iterations;
};

Solved solve(const Model& model) {
  Solved solved{{}, initial_state(model), {}, {}};
  SolveObserver observer;
  observer.on_iteration = [&](const NewtonRecord& record) { solved.iterations.push_back(record); };
  observer.on_substep = [&](const SubstepRecord&, const ModelState&,
                            const std::vector<NodeReaction>& reactions) {
    solved.reactions = reactions;
  };
  solved.result = solve_static(model, solved.state, nullptr, observer);
  return solved;
}

TEST(StaticSolverTest, DrivenSupportReachesPrescribedDisplacementAndRotation) {
  Model model = make_rod(4, ElementType::quadratic, true);
  const Vec3 first_displacement(0.01, 0.02, -0.03);
  const Vec3 first_rotation = 0.5 * Vec3(1.0, 1.0, 0.0).normalized();
  const Vec3 second_displacement(-0.05, 0.0, 0.04);
  const Vec3 second_rotation = 0.3 * Vec3::UnitZ();
  LoadStep first;
  first.name = "move";
  first.end_time = 1.0;
  first.substeps = 3;
  first.adaptive = false;
  first.motions.push_back(
      {root_node(model), {true, true, true, true, true, true}, first_displacement, first_rotation});
  LoadStep second = first;
  second.name = "move_again";
  second.end_time = 2.0;
  second.substeps = 2;
  second.motions.front().displacement = second_displacement;
  second.motions.front().rotation_vector = second_rotation;
  model.steps = {first, second};

  const Solved solved = solve(model);
  ASSERT_TRUE(solved.result.converged) << solved.result.failure;
  EXPECT_EQ(solved.result.substeps, 5);
  EXPECT_DOUBLE_EQ(solved.result.final_time, 2.0);

  // Motions are increments added step after step; rotations of fixed global axes compose.
  const int root = root_node(model);
  const Vec3 displacement = first_displacement + second_displacement;
  const Mat3 rotation =
      rotation_from_vector(second_rotation) * rotation_from_vector(first_rotation);
  EXPECT_LT((total_displacement(model, solved.state, root) - displacement).norm(), 1e-14);
  EXPECT_LT(
      (solved.state.rotation_converged[root] - rotation * model.nodes[root].reference_rotation)
          .norm(),
      1e-13);
  EXPECT_LT((solved.state.rotation_total[root] - rotation_vector_from_matrix(rotation)).norm(),
            1e-13);

  // Without loads the rod follows as a rigid body: tip = root + R (X_tip − X_root).
  const int tip = tip_node(model);
  const Vec3 rigid_tip = displacement + rotation * model.nodes[tip].reference_position;
  EXPECT_LT((solved.state.position_converged[tip] - rigid_tip).norm(), 1e-9);
  EXPECT_LT((solved.state.rotation_converged[tip] - rotation * model.nodes[tip].reference_rotation)
                .norm(),
            1e-9);
}

TEST(StaticSolverTest, FourSubstepsGiveTheStateOfOneInTheLinearRange) {
  // A tip force and torque of fixed directions (conservative), tip deflection ~1e-4 L.
  const Vec3 force(0.0, 150.0, -300.0);
  const Vec3 moment(20.0, 0.0, 0.0);
  std::vector<Solved> solutions;
  for (int substeps : {1, 4}) {
    Model model = make_rod(6, ElementType::quadratic, false);
    model.steps.push_back(tip_load_step(model, "load", 1.0, substeps, force, moment));
    model.steps.front().adaptive = false;
    solutions.push_back(solve(model));
    ASSERT_TRUE(solutions.back().result.converged) << solutions.back().result.failure;
    EXPECT_EQ(solutions.back().result.substeps, substeps);
  }
  const Model model = make_rod(6, ElementType::quadratic, false);
  const int tip = tip_node(model);
  const Vec3 tip_one = total_displacement(model, solutions[0].state, tip);
  const Vec3 tip_four = total_displacement(model, solutions[1].state, tip);
  ASSERT_GT(tip_one.norm(), 5e-5);
  EXPECT_LT((tip_one - tip_four).norm(), 1e-9 * tip_one.norm());
  for (std::size_t node = 0; node < model.nodes.size(); ++node) {
    EXPECT_LT(
        (solutions[0].state.position_converged[node] - solutions[1].state.position_converged[node])
            .norm(),
        1e-9 * tip_one.norm())
        << "node " << node;
    EXPECT_LT(
        (solutions[0].state.rotation_total[node] - solutions[1].state.rotation_total[node]).norm(),
        1e-9 * solutions[0].state.rotation_total[tip].norm())
        << "node " << node;
  }
}

TEST(StaticSolverTest, ClampReactionsBalanceTheTipLoadInTheDeformedConfiguration) {
  // Large deflection (tip deflection about 0.1 L), so the moment arm is the deformed one.
  Model model = make_rod(8, ElementType::quadratic, false);
  model.solver.convergence = ConvergenceTest::strict;  // balance to 1e-8 is the subject
  const double scale = bending_stiffness(model) / (kLength * kLength);
  const Vec3 force = scale * Vec3(0.0, 0.15, -0.3);
  const Vec3 moment = scale * kLength * Vec3(0.05, 0.0, 0.1);
  model.steps.push_back(tip_load_step(model, "load", 1.0, 4, force, moment));

  const Solved solved = solve(model);
  ASSERT_TRUE(solved.result.converged) << solved.result.failure;
  const int root = root_node(model);
  const int tip = tip_node(model);
  const Vec3 arm = solved.state.position_converged[tip] - solved.state.position_converged[root];
  ASSERT_GT(std::abs(arm.z()), 0.05 * kLength);
  const NodeReaction& reaction = solved.reactions[root];
  // Force and moment (about the clamp) of support plus loads vanish.
  EXPECT_LT((reaction.force + force).norm(), 1e-8 * force.norm());
  EXPECT_LT((reaction.moment + arm.cross(force) + moment).norm(), 1e-8 * force.norm() * kLength);
  // Free nodes carry no reaction.
  for (std::size_t node = 0; node < model.nodes.size(); ++node) {
    if (static_cast<int>(node) == root) continue;
    EXPECT_EQ(solved.reactions[node].force.norm(), 0.0) << "node " << node;
    EXPECT_EQ(solved.reactions[node].moment.norm(), 0.0) << "node " << node;
  }
}

TEST(StaticSolverTest, NonAdaptiveStepThatCannotConvergeReportsWhereItStopped) {
  // Step 1 converges; step 2 asks the driven support to turn by 0.95 π in one sub-step.
  Model model = make_rod(4, ElementType::quadratic, true);
  LoadStep lift;
  lift.name = "lift";
  lift.end_time = 1.0;
  lift.substeps = 2;
  lift.adaptive = false;
  lift.motions.push_back({root_node(model),
                          {true, true, true, false, false, false},
                          Vec3(0.0, 0.0, 0.1),
                          Vec3::Zero()});
  LoadStep twist;
  twist.name = "twist";
  twist.end_time = 3.0;
  twist.substeps = 1;
  twist.adaptive = false;
  twist.motions.push_back({root_node(model),
                           {true, true, true, true, true, true},
                           Vec3::Zero(),
                           0.95 * std::numbers::pi * Vec3::UnitY()});
  model.steps = {lift};
  const Solved lifted = solve(model);
  ASSERT_TRUE(lifted.result.converged) << lifted.result.failure;

  model.steps = {lift, twist};
  const Solved solved = solve(model);
  EXPECT_FALSE(solved.result.converged);
  EXPECT_EQ(solved.result.substeps, 2);
  EXPECT_EQ(solved.result.bisections, 0);
  EXPECT_DOUBLE_EQ(solved.result.final_time, 1.0);
  EXPECT_NE(solved.result.failure.find("'twist'"), std::string::npos) << solved.result.failure;
  EXPECT_NE(solved.result.failure.find("t = 1 to t = 3"), std::string::npos)
      << solved.result.failure;
  EXPECT_NE(solved.result.failure.find("not adaptive"), std::string::npos) << solved.result.failure;
  // The state is the last converged one (end of "lift"), with no increment left.
  EXPECT_EQ(solved.state.increment.lpNorm<Eigen::Infinity>(), 0.0);
  for (std::size_t node = 0; node < model.nodes.size(); ++node) {
    EXPECT_EQ(solved.state.position_converged[node], lifted.state.position_converged[node]);
    EXPECT_EQ(solved.state.rotation_converged[node], lifted.state.rotation_converged[node]);
  }
}

TEST(StaticSolverTest, IterationCapOnANonlinearLoadFailsAndKeepsTheConvergedState) {
  // Three iterations suffice for a small moment, not for a bend of 0.3 π in one go.
  Model model = make_rod(6, ElementType::quadratic, false);
  const double moment = 0.3 * std::numbers::pi * bending_stiffness(model) / kLength;
  model.steps.push_back(
      tip_load_step(model, "small", 1.0, 1, Vec3::Zero(), 1e-3 * moment * Vec3::UnitY()));
  model.steps.push_back(tip_load_step(model, "bend", 2.0, 1, Vec3::Zero(), moment * Vec3::UnitY()));
  model.steps.back().adaptive = false;
  model.solver.max_iterations = 3;

  ModelState after_small = initial_state(model);
  {
    Model first_only = model;
    first_only.steps.pop_back();
    const SolveResult result = solve_static(first_only, after_small, nullptr, SolveObserver{});
    ASSERT_TRUE(result.converged) << result.failure;
  }
  const Solved solved = solve(model);
  EXPECT_FALSE(solved.result.converged);
  EXPECT_EQ(solved.result.substeps, 1);
  EXPECT_DOUBLE_EQ(solved.result.final_time, 1.0);
  EXPECT_NE(solved.result.failure.find("'bend'"), std::string::npos) << solved.result.failure;
  EXPECT_NE(solved.result.failure.find("t = 1 to t = 2"), std::string::npos)
      << solved.result.failure;
  EXPECT_NE(solved.result.failure.find("no convergence in 3 iterations"), std::string::npos)
      << solved.result.failure;
  EXPECT_EQ(solved.state.increment.lpNorm<Eigen::Infinity>(), 0.0);
  for (std::size_t node = 0; node < model.nodes.size(); ++node) {
    EXPECT_EQ(solved.state.position_converged[node], after_small.position_converged[node]);
    EXPECT_EQ(solved.state.rotation_converged[node], after_small.rotation_converged[node]);
  }
}

TEST(StaticSolverTest, AdaptiveStepBisectsAndReachesTheSemicircle) {
  // Tip moment π E I / L bends the rod into a half circle of radius L/π: the tip
  // turns by π (more than one sub-step may), ending at (0, 0, 2 L/π) facing −x.
  Model model = make_rod(16, ElementType::quadratic, false);
  const double moment = std::numbers::pi * bending_stiffness(model) / kLength;
  model.steps.push_back(
      tip_load_step(model, "roll", 1.0, 1, Vec3::Zero(), -moment * Vec3::UnitY()));
  model.solver.max_iterations = 8;

  const Solved solved = solve(model);
  ASSERT_TRUE(solved.result.converged) << solved.result.failure;
  EXPECT_GT(solved.result.bisections, 0);
  EXPECT_GT(solved.result.substeps, 1);
  EXPECT_DOUBLE_EQ(solved.result.final_time, 1.0);
  const int tip = tip_node(model);
  const Vec3 exact_tip(0.0, 0.0, 2.0 * kLength / std::numbers::pi);
  EXPECT_LT((solved.state.position_converged[tip] - exact_tip).norm(), 2e-3 * kLength);
  EXPECT_NEAR(solved.state.rotation_total[tip].y(), -std::numbers::pi, 2e-3);
}

TEST(StaticSolverTest, NewtonIterationsConvergeQuadratically) {
  // A large plane bend (tip rotation 0.3 π) in one sub-step; the moment load
  // stiffness is exact for a plane rotation about the moment's axis, so the
  // iterations are exact Newton and converge quadratically once close.
  Model model = make_rod(8, ElementType::quadratic, false);
  const double moment = 0.3 * std::numbers::pi * bending_stiffness(model) / kLength;
  model.steps.push_back(tip_load_step(model, "bend", 1.0, 1, Vec3::Zero(), moment * Vec3::UnitY()));
  model.steps.back().adaptive = false;
  model.solver.convergence = ConvergenceTest::strict;  // iterate down to round-off
  model.solver.residual_tolerance = 1e-9;

  const Solved solved = solve(model);
  ASSERT_TRUE(solved.result.converged) << solved.result.failure;
  // Dimensionless errors of order 1 at the start: the L-error relative to the load
  // (the L-error before the first iteration), the D-error in m and rad of a 1 m rod.
  // Kept while above round-off: 1e-13 E A for forces, 1e-13 for increments.
  const double force_roundoff = 1e-13 * kYoungsModulus * model.sections[0].section.area();
  std::vector<double> l_errors, d_errors;
  for (const NewtonRecord& record : solved.iterations) {
    if (record.l_error > force_roundoff) l_errors.push_back(record.l_error / moment);
    if (record.d_error > 1e-13) d_errors.push_back(record.d_error);
  }
  ASSERT_GE(l_errors.size(), 4u);
  ASSERT_GE(d_errors.size(), 4u);
  // Quadratic: log e_{k+1} / log e_k ≈ 2 at the last pair above round-off (a linear
  // rate of 1e-2, as an inexact tangent gives, would show about 1.3 there).
  for (const std::vector<double>* errors : {&l_errors, &d_errors}) {
    const std::size_t last = errors->size() - 1;
    const double previous = (*errors)[last - 1];
    const double final = (*errors)[last];
    ASSERT_LT(previous, 1e-3);
    const double order = std::log(final) / std::log(previous);
    EXPECT_GT(order, 1.6) << previous << " -> " << final;
    EXPECT_LT(order, 2.4) << previous << " -> " << final;
    // Faster than linear: the reduction factor shrinks over the last three iterations.
    EXPECT_LT(final / previous, (*errors)[last - 1] / (*errors)[last - 2]);
  }
}

// Adds to one DOF a force of fixed size whose sign alternates from one evaluation to
// the next, with no tangent: a residual floor that no Newton iteration can remove,
// like the round-off of a large model's element and contact forces.
class AlternatingNoise : public ForceContribution {
 public:
  AlternatingNoise(int dof, double size) : dof_(dof), size_(size) {}
  void begin_substep(const Model&, const ModelState&) override {}
  bool assemble(const Model&, const ModelState&, SystemAssembly& assembly) override {
    sign_ = -sign_;
    const int dofs[] = {dof_};
    assembly.add_residual(dofs, Eigen::VectorXd::Constant(1, sign_ * size_));
    return true;
  }
  void commit(const Model&, const ModelState&) override {}
  void rollback() override {}

 private:
  int dof_;
  double size_;
  double sign_ = 1.0;
};

TEST(StaticSolverTest, AResidualStalledAtItsFloorWithinTheToleranceConverges) {
  // (2.25c): a soft rod (E = 1e3 Pa: tip stiffness 3 E I / L^3 = 0.015 N/m) under a
  // small tip load, with a residual floor of 0.4 of the 1e-6 N tolerance. Each
  // Newton step then moves the tip by about 2 * 0.4e-6 / 0.015 = 5e-5 m, far above
  // the increment bound 1e-10 X, so (2.25) alone never accepts; the stalled residual
  // within the tolerance does, at the second iteration whose L is at the floor.
  Model model = make_rod(4, ElementType::quadratic, false);
  model.materials[0].youngs_modulus = 1e3;
  const double tip_stiffness =
      3.0 * 1e3 * model.sections[0].section.inertia_1() / (kLength * kLength * kLength);
  const double load = 1e-5;  // N: a tip deflection of about 0.7 mm
  model.steps.push_back(tip_load_step(model, "load", 1.0, 1, Vec3(0.0, 0.0, load), Vec3::Zero()));
  model.steps.back().adaptive = false;
  const double floor = 0.4 * model.solver.residual_tolerance;
  AlternatingNoise noise(kDofsPerNode * tip_node(model) + 1, floor);

  ModelState state = initial_state(model);
  std::vector<NewtonRecord> iterations;
  SolveObserver observer;
  observer.on_iteration = [&](const NewtonRecord& record) { iterations.push_back(record); };
  const SolveResult result = solve_static(model, state, &noise, observer);
  ASSERT_TRUE(result.converged) << result.failure;
  ASSERT_GE(iterations.size(), 3u);
  const NewtonRecord& last = iterations.back();
  const NewtonRecord& before = iterations[iterations.size() - 2];
  // Accepted on the stall: both L within the tolerance, at the floor, and an
  // increment far above what (2.25) asks for.
  EXPECT_LE(last.l_error, model.solver.residual_tolerance);
  EXPECT_LE(before.l_error, model.solver.residual_tolerance);
  EXPECT_GE(last.l_error, 0.9 * floor);
  EXPECT_GT(last.d_error, 1e3 * model.solver.increment_tolerance);
  EXPECT_LE(result.newton_iterations, 5);
  // The state is the loaded rod's within what the floor allows: the tip deflection of
  // the load alone (linear range, 0.07 % of the length) to the floor's share.
  const double deflection = total_displacement(model, state, tip_node(model)).z();
  EXPECT_NEAR(deflection, load / tip_stiffness,
              1e-3 * load / tip_stiffness + floor / tip_stiffness);
}

// A penalty wall under the rod's tip: for uz < −gap the tip penetrates by
// p = −gap − uz, with energy ½ ε p² (residual −ε p on uz, tangent ε). Its acting
// set is {the tip} or {}, reported through active_set() unless `hide_active_set`.
class TipWall : public ForceContribution {
 public:
  TipWall(int node, double gap, double penalty, bool hide_active_set)
      : node_(node), gap_(gap), penalty_(penalty), hide_(hide_active_set) {}
  void begin_substep(const Model&, const ModelState&) override {}
  bool assemble(const Model& model, const ModelState& state, SystemAssembly& assembly) override {
    const double penetration = -gap_ - total_displacement(model, state, node_).z();
    touching_ = penetration > 0.0;
    if (touching_) {
      const int dofs[] = {kDofsPerNode * node_ + 2};
      assembly.add(dofs, Eigen::VectorXd::Constant(1, -penalty_ * penetration),
                   Eigen::MatrixXd::Constant(1, 1, penalty_));
    }
    return true;
  }
  void commit(const Model&, const ModelState&) override {}
  void rollback() override {}
  std::uint64_t active_set() const override { return touching_ && !hide_ ? 1 : 0; }

 private:
  int node_;
  double gap_, penalty_;
  bool hide_;
  bool touching_ = false;
};

struct WallRun {
  SolveResult result;
  double tip_deflection = 0.0;
  std::vector<NewtonRecord> iterations;
};

// The rod loaded down by five times the force that closes a 2 cm gap to a stiff
// wall (ε = 10¹⁰ N/m, 3400 times the rod's tip stiffness): the first Newton step,
// which does not know the wall, ends 8 cm inside it.
WallRun press_on_wall(bool line_search, bool hide_active_set) {
  Model model = make_rod(8, ElementType::quadratic, false);
  const double tip_stiffness = 3.0 * bending_stiffness(model) / (kLength * kLength * kLength);
  const double gap = 0.02;
  model.steps.push_back(tip_load_step(model, "press", 1.0, 1,
                                      Vec3(0.0, 0.0, -5.0 * gap * tip_stiffness), Vec3::Zero()));
  model.steps.back().adaptive = false;
  model.solver.line_search = line_search;
  TipWall wall(tip_node(model), gap, 1e10, hide_active_set);
  WallRun run;
  ModelState state = initial_state(model);
  SolveObserver observer;
  observer.on_iteration = [&](const NewtonRecord& record) { run.iterations.push_back(record); };
  run.result = solve_static(model, state, &wall, observer);
  run.tip_deflection = total_displacement(model, state, tip_node(model)).z();
  return run;
}

TEST(StaticSolverTest, LineSearchShortensTheStepIntoAContactAndKeepsTheSolution) {
  // (2.23a): the step that makes the tip touch the wall changes the acting set and
  // overshoots, so it is shortened; both runs end at the same equilibrium, the wall
  // carrying 4/5 of the 2.9e5 N load about 2.4e-5 m inside it.
  const WallRun searched = press_on_wall(true, false);
  const WallRun full = press_on_wall(false, false);
  ASSERT_TRUE(searched.result.converged) << searched.result.failure;
  ASSERT_TRUE(full.result.converged) << full.result.failure;
  EXPECT_GE(searched.result.line_search_shortened, 1);
  EXPECT_EQ(full.result.line_search_shortened, 0);
  EXPECT_EQ(full.result.line_search_residuals, 0);
  EXPECT_LT(searched.tip_deflection, -0.02);
  EXPECT_GT(searched.tip_deflection, -0.0203);
  EXPECT_NEAR(searched.tip_deflection, full.tip_deflection, 1e-12);
}

TEST(StaticSolverTest, LineSearchLeavesStepsThatKeepTheContactSetAlone) {
  // The same press, but the wall reports one acting set throughout: the line search
  // must not act, and the iterates are full Newton's, record for record.
  const WallRun hidden = press_on_wall(true, true);
  const WallRun full = press_on_wall(false, true);
  ASSERT_TRUE(hidden.result.converged) << hidden.result.failure;
  EXPECT_EQ(hidden.result.line_search_shortened, 0);
  EXPECT_EQ(hidden.result.line_search_residuals, 0);
  ASSERT_EQ(hidden.iterations.size(), full.iterations.size());
  for (std::size_t k = 0; k < full.iterations.size(); ++k) {
    EXPECT_EQ(hidden.iterations[k].l_error, full.iterations[k].l_error) << k;
    EXPECT_EQ(hidden.iterations[k].d_error, full.iterations[k].d_error) << k;
  }
}

}  // namespace
}  // namespace bc
