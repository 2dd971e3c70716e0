// All-angle contact (formulations/all_angle/, docs/formulation.md §10 "All-angle"): the
// blend weight ω(φ) (10.11), and the residual and tangent of one element pair evaluated
// through the formulation against finite differences (10.12): the crossing angle and ω
// from the converged configuration, the line-to-line Gauss points and the
// point-to-point point each re-solved from scratch at every perturbed state
// (tests/support/formulation_pair.hpp). Below φ_l (line-to-line only), between φ_l and
// φ_p (both parts, blended) and above φ_p (point-to-point only), for linear and
// quadratic elements.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>

#include "formulations/all_angle/all_angle_contact.hpp"
#include "tests/support/finite_difference.hpp"
#include "tests/support/formulation_pair.hpp"

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
constexpr double kPointPenalty = 1e5;   // ε [N/m]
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

// The crossing pair by all_angle, ε_l = 1e6 N/m².
test_support::CrossingPair all_angle_pair(double angle_deg, const std::string& element_type) {
  test_support::CrossingPair pair;
  pair.formulation = "all_angle";
  pair.angle_deg = angle_deg;
  pair.element_type = element_type;
  pair.penalty = kPointPenalty;
  pair.table = "line_penalty = 1.0e6";
  return pair;
}

struct Regime {
  double angle_deg;
  bool line_part, point_part;
};

void check_pair_derivatives(const std::string& element_type) {
  for (const Regime regime :
       {Regime{5.0, true, false}, Regime{15.0, true, true}, Regime{40.0, false, true}}) {
    SCOPED_TRACE(testing::Message() << element_type << " at " << regime.angle_deg << "°");
    const test_support::PairCheck check =
        test_support::check_formulation_pair(all_angle_pair(regime.angle_deg, element_type));
    int line_points = 0, point_points = 0;
    for (const ContactReport& report : check.reports) {
      (report.point == kLinePoints ? point_points : line_points) += 1;
    }
    EXPECT_EQ(line_points > 0, regime.line_part);
    EXPECT_EQ(point_points, regime.point_part ? 1 : 0);
    EXPECT_GT(check.smallest_gap, 1e-5) << "a point near its kink";
    ASSERT_GT(check.energy, 0.0);
    // The point-to-point point carries ω ε |g| with ω of the converged crossing angle
    // (straight beams at rest: the scene's angle).
    const double weight =
        all_angle_weight(regime.angle_deg * kDegree, 10.0 * kDegree, 20.0 * kDegree);
    for (const ContactReport& report : check.reports) {
      if (report.point != kLinePoints) continue;
      EXPECT_NEAR(report.force_on_a.norm(), weight * kPointPenalty * std::abs(report.gap),
                  1e-9 * kPointPenalty * std::abs(report.gap));
    }
    const test_support::DerivativeErrors& errors = check.errors;
    EXPECT_LT(errors.residual, 1e-6) << errors.worst_residual;
    EXPECT_LT(errors.tangent, 1e-6) << errors.worst;
    EXPECT_LT(errors.asymmetry, 1e-12);
  }
}

TEST(AllAnglePairTest, ResidualAndTangentMatchFiniteDifferencesLinearElements) {
  check_pair_derivatives("linear");
}

TEST(AllAnglePairTest, ResidualAndTangentMatchFiniteDifferencesQuadraticElements) {
  check_pair_derivatives("quadratic");
}

// Guards against a check that cannot fail: were ω (and the segmentation) to follow the
// current configuration within the sub-step, the energy would gain the terms of ω'(φ) and
// the residual would no longer be its gradient.
TEST(AllAnglePairTest, WeightFollowingTheStateBreaksTheResidual) {
  const Scene scene = test_support::crossing_pair_scene(all_angle_pair(15.0, "linear"));
  test_support::FormulationPairEvaluator evaluate(scene, test_support::moved_state(scene.model));
  evaluate.move_converged = true;
  const test_support::DerivativeErrors errors = test_support::check_derivatives(
      std::ref(evaluate), Eigen::VectorXd::Constant(evaluate.dof_count(), 1e-7));
  EXPECT_GT(errors.residual, 1e-4) << errors.worst_residual;
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", errors.residual);
  RecordProperty("residual_error_with_moving_weight", text);
}

}  // namespace
}  // namespace bc
