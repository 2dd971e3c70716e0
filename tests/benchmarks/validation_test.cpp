// The beam solver alone against closed-form and published solutions
// (docs/formulation.md (7.2), (7.3); the scenes, in benchmarks/scenes/validation/, and
// their reference values: docs/scenes.md §2).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"

#include "tests/test_support.hpp"

namespace bc {
namespace {

// The scene with its (single) beam meshed by `elements` elements.
Scene with_elements(const std::string& file, int elements) {
  const std::string text =
      with_integer_after(read_text(scene_path("validation/" + file)), "elements = ", elements);
  return parse_scene(text, file);
}

struct Solved {
  SolveResult result;
  ModelState state;
};

Solved solve(const Scene& scene) {
  Solved solved{{}, initial_state(scene.model)};
  solved.result = solve_static(scene.model, solved.state, nullptr, SolveObserver{});
  return solved;
}

int monitored_node(const Scene& scene, const std::string& name) {
  for (const Monitor& monitor : scene.model.monitors) {
    if (monitor.name == name) return monitor.node;
  }
  ADD_FAILURE() << "no monitor " << name;
  return 0;
}

// Timoshenko tip deflection F L³/(3EI) + F L/(kGA) of the tip-load scenes.
double timoshenko_tip_deflection(const Scene& scene) {
  const Model& model = scene.model;
  const Element& element = model.elements.front();
  const SuperellipseSection& section = model.section_of(element);
  const Material& material = model.material_of(element);
  const double length = (model.nodes[model.beams[0].nodes.back()].reference_position -
                         model.nodes[model.beams[0].nodes.front()].reference_position)
                            .norm();
  const double force = model.steps[0].loads[0].force.norm();
  return force * std::pow(length, 3) / (3.0 * material.youngs_modulus * section.inertia_1()) +
         force * length / (section.shear_area() * material.shear_modulus());
}

double relative_tip_error(const std::string& file, int elements) {
  const Scene scene = with_elements(file, elements);
  const Solved solved = solve(scene);
  EXPECT_TRUE(solved.result.converged) << solved.result.failure;
  const int tip = monitored_node(scene, "tip");
  const double deflection = -total_displacement(scene.model, solved.state, tip).z();
  const double exact = timoshenko_tip_deflection(scene);
  return std::abs(deflection - exact) / exact;
}

TEST(ValidationTest, TipLoadQuadraticMatchesTimoshenko) {
  const Scene scene = read_scene(scene_path("validation/cantilever_tip_load.toml"));
  const Solved solved = solve(scene);
  ASSERT_TRUE(solved.result.converged) << solved.result.failure;
  const int tip = monitored_node(scene, "tip");
  const Vec3 u = total_displacement(scene.model, solved.state, tip);
  const double exact = timoshenko_tip_deflection(scene);
  EXPECT_NEAR(-u.z(), exact, 1e-4 * exact);
  EXPECT_NEAR(u.y(), 0.0, 1e-12);
}

TEST(ValidationTest, TipLoadLinearElementsConvergeQuadratically) {
  const double coarse = relative_tip_error("cantilever_tip_load_linear.toml", 5);
  const double fine = relative_tip_error("cantilever_tip_load_linear.toml", 20);
  const double finer = relative_tip_error("cantilever_tip_load_linear.toml", 40);
  EXPECT_LT(finer, 1e-3);
  // One-point (reduced) integration: error ∝ h², so halving h divides it by ~4.
  EXPECT_NEAR(fine / finer, 4.0, 0.4);
  EXPECT_GT(coarse, fine);
}

TEST(ValidationTest, TipLoadQuadraticMeshConvergence) {
  const double two = relative_tip_error("cantilever_tip_load.toml", 2);
  const double ten = relative_tip_error("cantilever_tip_load.toml", 10);
  EXPECT_LE(ten, two + 1e-9);
  EXPECT_LT(ten, 1e-4);
}

double roll_up_gap(const std::string& file, int elements, bool linear) {
  std::string text =
      with_integer_after(read_text(scene_path("validation/" + file)), "elements = ", elements);
  if (linear) text = replace_all(text, "\"quadratic\"", "\"linear\"");
  const Scene scene = parse_scene(text, file);
  Solved solved = solve(scene);
  EXPECT_TRUE(solved.result.converged) << solved.result.failure;
  const int tip = monitored_node(scene, "tip");
  const int clamp = scene.model.beams[0].nodes.front();
  const double length = 10.0;
  return (solved.state.position(tip) - solved.state.position(clamp)).norm() / length;
}

TEST(ValidationTest, RollUpReturnsTipToClamp) {
  const double quadratic = roll_up_gap("roll_up_circle.toml", 20, false);
  EXPECT_LT(quadratic, 1e-6);
  const double linear = roll_up_gap("roll_up_circle.toml", 20, true);
  EXPECT_LT(linear, 1e-2);
}

TEST(ValidationTest, RollUpTipRotationIsOneTurn) {
  const Scene scene = read_scene(scene_path("validation/roll_up_circle.toml"));
  Solved solved = solve(scene);
  ASSERT_TRUE(solved.result.converged) << solved.result.failure;
  const Vec3 rotation = solved.state.rotation_total[monitored_node(scene, "tip")];
  EXPECT_NEAR(rotation.norm(), 2.0 * std::numbers::pi, 1e-6);
}

TEST(ValidationTest, BatheBolourchiTipPosition) {
  const Scene scene = read_scene(scene_path("validation/bathe_bolourchi.toml"));
  Solved solved = solve(scene);
  ASSERT_TRUE(solved.result.converged) << solved.result.failure;
  const Vec3 tip = solved.state.position(monitored_node(scene, "tip"));
  // Simo & Vu-Quoc 1986, F = 600. Published solutions differ among themselves by
  // up to 0.7 % in y (Bathe & Bolourchi give 15.9), so the check is on the
  // position: |tip − published| ≤ 0.5 % |published|.
  const Vec3 published(47.23, 15.79, 53.37);
  EXPECT_LT((tip - published).norm(), 0.005 * published.norm()) << tip.transpose();
  EXPECT_NEAR(tip.z(), published.z(), 0.005 * published.z());
}

}  // namespace
}  // namespace bc
