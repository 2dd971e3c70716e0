// All-angle contact (formulations/all_angle/, docs/formulation.md §10 "All-angle"): the
// blend weight ω(φ) (10.11), and the residual and tangent of one element pair evaluated
// through the formulation against finite differences (10.12): the crossing angle and ω
// from the converged configuration, the line-to-line Gauss points and the
// point-to-point point each re-solved from scratch at every perturbed state. Below φ_l
// (line-to-line only), between φ_l and φ_p (both parts, blended) and above φ_p
// (point-to-point only), for linear and quadratic elements; and the same check of the
// two parts on their own, through the line_to_line and point_to_point formulations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "beams/model_state.hpp"
#include "beams/system_assembly.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/all_angle/all_angle_contact.hpp"
#include "formulations/contact_factory.hpp"
#include "tests/support/finite_difference.hpp"

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
constexpr double kRadius = 0.05;
constexpr double kPointPenalty = 1e5;   // ε [N/m]
constexpr double kLinePenalty = 1e6;    // ε_l [N/m²]
constexpr int kLinePoints = 3 * 4 * 5;  // parts × segments × Gauss points: the point part's index

TEST(AllAngleWeightTest, BlendsSmoothlyBetweenTheTwoAngles) {
  const double lo = 10.0 * kDegree, hi = 20.0 * kDegree;
  EXPECT_EQ(all_angle_weight(0.0, lo, hi), 0.0);
  EXPECT_EQ(all_angle_weight(lo, lo, hi), 0.0);
  EXPECT_EQ(all_angle_weight(hi, lo, hi), 1.0);
  EXPECT_EQ(all_angle_weight(0.5 * kPi, lo, hi), 1.0);
  EXPECT_NEAR(all_angle_weight(15.0 * kDegree, lo, hi), 0.5, 1e-15);
  EXPECT_NEAR(all_angle_weight(12.5 * kDegree, lo, hi), 0.5 * (1.0 - std::cos(0.25 * kPi)), 1e-15);
  // ω' = π/(2 (φ_p − φ_l)) sin(π (φ − φ_l)/(φ_p − φ_l)) between, 0 outside: C¹ at both ends.
  const double peak = 0.5 * kPi / (hi - lo);
  const auto slope = [&](double angle) {
    return test_support::derivative([&](double t) { return all_angle_weight(angle + t, lo, hi); },
                                    1e-7);
  };
  for (const double angle : {lo - 1e-3, lo + 1e-3, 12.5 * kDegree, 15.0 * kDegree, 19.0 * kDegree,
                             hi - 1e-3, hi + 1e-3}) {
    const double expected =
        angle <= lo || angle >= hi ? 0.0 : peak * std::sin(kPi * (angle - lo) / (hi - lo));
    EXPECT_NEAR(slope(angle), expected, 1e-7 * peak) << angle;
  }
}

// Two one-element beams of length 2 and radius 0.05: A along x, B at `angle_deg` to A in
// the plane z = 0.095 (overlap 5 mm where the axes cross), crossing above A's ξ = 0.1;
// contact by `formulation`.
Scene crossing_scene(double angle_deg, const std::string& element_type,
                     const std::string& formulation) {
  const double angle = angle_deg * kDegree;
  const Vec3 top(0.1, 0.0, 2.0 * kRadius - 0.005);
  const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
  const Vec3 start = top - 0.9 * tb, end = top + 1.1 * tb;
  std::ostringstream text;
  text.precision(17);
  text << "[[material]]\nname = \"steel\"\nE = 2.0e11\nnu = 0.3\n"
       << "[[section]]\nname = \"round\"\na = " << kRadius << "\nb = " << kRadius << "\nn = 2\n";
  const auto beam = [&](const char* name, const Vec3& p, const Vec3& q) {
    text << "[[beam]]\nname = \"" << name << "\"\nstart = [" << p.x() << ", " << p.y() << ", "
         << p.z() << "]\nend = [" << q.x() << ", " << q.y() << ", " << q.z()
         << "]\nelements = 1\nelement_type = \"" << element_type
         << "\"\nsection = \"round\"\nmaterial = \"steel\"\n";
  };
  beam("A", Vec3(-1.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0));
  beam("B", start, end);
  text << "[[step]]\nname = \"hold\"\nend_time = 1.0\nsubsteps = 1\n"
       << "[contact]\nformulation = \"" << formulation << "\"\npenalty = " << kPointPenalty
       << "\n[contact.all_angle]\nline_penalty = " << kLinePenalty << "\n";
  return parse_scene(text.str(), "all_angle_crossing.toml");
}

// One evaluation of the whole formulation at the base state with the displacement
// increments of every node (3 per node) moved by δ: a new formulation each time (no
// history: every local problem starts from the chords), its residual and tangent over
// those DOFs, and the energy from its reports. The laws are linear (½ ε g² per point,
// force ε |g|, both times the point's weight and the blend weight), so each acting
// point's energy is ½ |f| |g|. `move_converged`: δ moves the converged configuration
// too, so that ω and the segmentation follow the perturbation (not the formulation).
struct PairEvaluator {
  const Scene& scene;
  ModelState base;
  bool move_converged = false;
  std::vector<ContactReport> reports;  ///< of the last evaluation

  test_support::Evaluated operator()(const Eigen::VectorXd& delta, bool with_tangent) {
    const Model& model = scene.model;
    const std::unique_ptr<ContactFormulation> contact =
        make_contact_formulation(model, scene.contact);
    ModelState state = base;
    const int nodes = static_cast<int>(model.nodes.size());
    for (int node = 0; node < nodes; ++node) {
      if (move_converged) {
        state.position_converged[node] += delta.segment<3>(3 * node);
      } else {
        state.increment.segment<3>(kDofsPerNode * node) += delta.segment<3>(3 * node);
      }
    }
    ModelState converged = state;
    converged.increment.setZero();
    contact->begin_substep(model, converged);
    SystemAssembly assembly(model.dof_count());
    assembly.clear(with_tangent);
    EXPECT_TRUE(contact->assemble(model, state, assembly)) << contact->failure_reason();
    contact->commit(model, state);
    reports = contact->reports();
    test_support::Evaluated out;
    out.residual.resize(3 * nodes);
    for (int node = 0; node < nodes; ++node) {
      out.residual.segment<3>(3 * node) = assembly.residual().segment<3>(kDofsPerNode * node);
    }
    for (const ContactReport& report : reports) {
      out.energy += 0.5 * report.force_on_a.norm() * std::abs(report.gap);
    }
    if (with_tangent) {
      const Eigen::MatrixXd tangent(assembly.tangent());
      out.tangent.resize(3 * nodes, 3 * nodes);
      for (int i = 0; i < nodes; ++i) {
        for (int j = 0; j < nodes; ++j) {
          out.tangent.block<3, 3>(3 * i, 3 * j) =
              tangent.block<3, 3>(kDofsPerNode * i, kDofsPerNode * j);
        }
      }
    }
    return out;
  }
};

struct Regime {
  double angle_deg;
  bool line_part, point_part;
};

// The base state: the current configuration away from the converged one (which fixes ω
// and the segmentation), every node moved by a few 0.1 mm.
PairEvaluator base_evaluator(const Scene& scene) {
  PairEvaluator evaluate{scene, initial_state(scene.model), false, {}};
  const int nodes = static_cast<int>(scene.model.nodes.size());
  for (int node = 0; node < nodes; ++node) {
    evaluate.base.increment.segment<3>(kDofsPerNode * node) =
        1e-4 * Vec3(std::sin(1.0 + node), std::cos(2.0 * node), 0.5 * std::sin(3.0 * node));
  }
  return evaluate;
}

// Residual and tangent of the pair through `formulation` against finite differences, at
// the crossing angle of each regime (which says which parts must act).
void check_pair_derivatives(const std::string& formulation, const std::string& element_type,
                            std::initializer_list<Regime> regimes) {
  // Index of the point-to-point point within the pair; line_to_line has none.
  const int point_index = formulation == "point_to_point" ? 0 : kLinePoints;
  const bool has_point = formulation != "line_to_line";
  for (const Regime regime : regimes) {
    SCOPED_TRACE(testing::Message()
                 << formulation << ", " << element_type << " at " << regime.angle_deg << "°");
    const Scene scene = crossing_scene(regime.angle_deg, element_type, formulation);
    PairEvaluator evaluate = base_evaluator(scene);
    const int nodes = static_cast<int>(scene.model.nodes.size());
    const test_support::Evaluated at_base = evaluate(Eigen::VectorXd::Zero(3 * nodes), false);
    int line_points = 0, point_points = 0;
    for (const ContactReport& report : evaluate.reports) {
      (has_point && report.point == point_index ? point_points : line_points) += 1;
      EXPECT_GT(std::abs(report.gap), 1e-5) << "point " << report.point << " near its kink";
    }
    EXPECT_EQ(line_points > 0, regime.line_part);
    EXPECT_EQ(point_points, regime.point_part ? 1 : 0);
    ASSERT_GT(at_base.energy, 0.0);
    // The point-to-point point carries ω ε |g| with ω of the converged crossing angle
    // (straight beams at rest: the scene's angle); ω = 1 for point_to_point itself.
    const double weight =
        formulation == "all_angle"
            ? all_angle_weight(regime.angle_deg * kDegree, 10.0 * kDegree, 20.0 * kDegree)
            : 1.0;
    for (const ContactReport& report : evaluate.reports) {
      if (!has_point || report.point != point_index) continue;
      EXPECT_NEAR(report.force_on_a.norm(), weight * kPointPenalty * std::abs(report.gap),
                  1e-9 * kPointPenalty * std::abs(report.gap));
    }

    const test_support::DerivativeErrors errors = test_support::check_derivatives(
        std::ref(evaluate), Eigen::VectorXd::Constant(3 * nodes, 1e-7));
    EXPECT_LT(errors.residual, 1e-6) << errors.worst_residual;
    EXPECT_LT(errors.tangent, 1e-6) << errors.worst;
    EXPECT_LT(errors.asymmetry, 1e-12);
    char text[96];
    std::snprintf(text, sizeof text, "residual %.2e tangent %.2e, %d line points, %d point",
                  errors.residual, errors.tangent, line_points, point_points);
    ::testing::Test::RecordProperty("fd_errors_" + formulation + "_" + element_type + "_" +
                                        std::to_string(static_cast<int>(regime.angle_deg)),
                                    text);
  }
}

const std::initializer_list<Regime> kAllAngleRegimes = {
    {5.0, true, false}, {15.0, true, true}, {40.0, false, true}};

TEST(AllAnglePairTest, ResidualAndTangentMatchFiniteDifferencesLinearElements) {
  check_pair_derivatives("all_angle", "linear", kAllAngleRegimes);
}

TEST(AllAnglePairTest, ResidualAndTangentMatchFiniteDifferencesQuadraticElements) {
  check_pair_derivatives("all_angle", "quadratic", kAllAngleRegimes);
}

// The two parts on their own: the line-to-line pair (segmentation, Gauss points, the
// slave's reference length measure) and the point-to-point pair through their formulations.
TEST(AllAnglePairTest, LineToLineAndPointToPointPairsMatchFiniteDifferences) {
  for (const std::string element_type : {"linear", "quadratic"}) {
    check_pair_derivatives("line_to_line", element_type, {{5.0, true, false}, {15.0, true, false}});
    check_pair_derivatives("point_to_point", element_type,
                           {{15.0, false, true}, {40.0, false, true}});
  }
}

// Guards against a check that cannot fail: were ω (and the segmentation) to follow the
// current configuration within the sub-step, the energy would gain the terms of ω'(φ) and
// the residual would no longer be its gradient.
TEST(AllAnglePairTest, WeightFollowingTheStateBreaksTheResidual) {
  const Scene scene = crossing_scene(15.0, "linear", "all_angle");
  PairEvaluator evaluate = base_evaluator(scene);
  evaluate.move_converged = true;
  const test_support::DerivativeErrors errors =
      test_support::check_derivatives(std::ref(evaluate), Eigen::VectorXd::Constant(3 * 4, 1e-7));
  EXPECT_GT(errors.residual, 1e-4) << errors.worst_residual;
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", errors.residual);
  RecordProperty("residual_error_with_moving_weight", text);
}

}  // namespace
}  // namespace bc
