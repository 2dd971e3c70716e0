// Element surface of the MS-MS contact (formulations/msms/beam_surface.hpp):
// every derivative against central finite differences on random deformed poses
// for n = 2, 2.5, 3, 6 and several semi-axes, and the outward normal's sign.
#include "formulations/msms/beam_surface.hpp"
#include "tests/support/finite_difference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;

struct SectionCase {
  double a, b, n;
};

const std::vector<SectionCase>& section_cases() {
  static const std::vector<SectionCase> cases = {
      {0.2, 0.1, 2.0},   {0.2, 0.1, 2.5},   {0.2, 0.1, 3.0},   {0.2, 0.1, 6.0}, {0.05, 0.08, 2.0},
      {0.05, 0.08, 2.5}, {0.05, 0.08, 3.0}, {0.05, 0.08, 6.0}, {0.1, 0.1, 3.0}};
  return cases;
}

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

// Random deformed pose of an element about 1 m long: random node positions near a
// random axis, random converged rotations Q⁰ and increments |α| ≤ ~0.5.
ElementSurfaceNodes random_nodes(std::mt19937& rng, const SuperellipseSection& section) {
  ElementSurfaceNodes nodes;
  const Vec3 start = random_vector(rng, 1.0);
  const Mat3 frame = rotation_from_vector(random_vector(rng, kPi));
  nodes.position[0] = start;
  nodes.position[1] = start + frame.col(2) + random_vector(rng, 0.1);
  for (int i = 0; i < 2; ++i) {
    nodes.rotation_converged[i] = rotation_from_vector(random_vector(rng, 0.2)) * frame;
    nodes.alpha[i] = random_vector(rng, 0.3);
  }
  nodes.section = &section;
  return nodes;
}

constexpr double kTolerance = 1e-6;

// Largest relative error seen by expect_close() in the current test (recorded as a
// test property, so the measured accuracy is visible in the XML output).
double worst_error = 0.0;

// max |analytic − fd| relative to max(max |analytic|, floor) is below kTolerance.
void expect_close(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& fd, double floor,
                  const char* what) {
  const test_support::Comparison c = test_support::compare(analytic, fd, floor);
  worst_error = std::max(worst_error, c.error);
  EXPECT_LT(c.error, kTolerance) << what << c.worst;
}

// The element with node-DOF increments δ = [u_1, α_1, u_2, α_2] added.
ElementSurfaceNodes perturbed(const ElementSurfaceNodes& nodes, const Eigen::VectorXd& delta) {
  ElementSurfaceNodes p = nodes;
  for (int node = 0; node < 2; ++node) {
    p.position[node] += delta.segment<3>(6 * node);
    p.alpha[node] += delta.segment<3>(6 * node + 3);
  }
  return p;
}

class BeamSurfaceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sections_ = new std::vector<std::unique_ptr<SuperellipseSection>>();
    for (const SectionCase& s : section_cases()) {
      sections_->push_back(std::make_unique<SuperellipseSection>(s.a, s.b, s.n));
    }
  }
  static void TearDownTestSuite() {
    delete sections_;
    sections_ = nullptr;
  }
  void SetUp() override { worst_error = 0.0; }
  void TearDown() override {
    std::ostringstream text;
    text << std::scientific << worst_error;
    RecordProperty("worst_relative_fd_error", text.str());
  }
  static std::vector<std::unique_ptr<SuperellipseSection>>* sections_;
};

std::vector<std::unique_ptr<SuperellipseSection>>* BeamSurfaceTest::sections_ = nullptr;

constexpr int kPosesPerSection = 6;
constexpr double kStep = 1e-6;  // in ζ, θ, positions [m] and Rodrigues increments
const Eigen::VectorXd kConvectiveSteps = Eigen::VectorXd::Constant(2, kStep);
const Eigen::VectorXd kDofSteps = Eigen::VectorXd::Constant(12, kStep);

// Differences in (ζ, θ) of one field of the evaluated point: columns ∂/∂ζ, ∂/∂θ.
Eigen::MatrixXd convective_differences(const BeamSurface& surface, double zeta, double theta,
                                       Vec3 SurfacePoint::*field) {
  return test_support::jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        return surface.evaluate(zeta + d[0], theta + d[1]).*field;
      },
      kConvectiveSteps);
}

TEST_F(BeamSurfaceTest, ConvectiveDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> zeta_dist(-1.2, 1.2);
  std::uniform_real_distribution<double> theta_dist(0.0, 2.0 * kPi);
  for (const auto& section : *sections_) {
    for (int pose = 0; pose < kPosesPerSection; ++pose) {
      const BeamSurface surface(random_nodes(rng, *section));
      const double zeta = zeta_dist(rng);
      const double theta = theta_dist(rng);
      const SurfacePoint p = surface.evaluate(zeta, theta);
      EXPECT_LT((p.position - surface.position(zeta, theta)).norm(), 1e-15);

      // Differences in (ζ, θ) of Γ, Γ,ζ and Γ,θ: columns ∂/∂ζ, ∂/∂θ.
      const auto along = [&](Vec3 SurfacePoint::*field) {
        return convective_differences(surface, zeta, theta, field);
      };
      const Eigen::MatrixXd position_fd = along(&SurfacePoint::position);
      const Eigen::MatrixXd d_zeta_fd = along(&SurfacePoint::d_zeta);
      const Eigen::MatrixXd d_theta_fd = along(&SurfacePoint::d_theta);
      const double scale = section->a() + section->b();
      expect_close(p.d_zeta, position_fd.col(0), scale, "Γ,ζ ");
      expect_close(p.d_theta, position_fd.col(1), scale, "Γ,θ ");
      expect_close(p.d_zeta_theta, d_zeta_fd.col(1), scale, "Γ,ζθ from Γ,ζ ");
      expect_close(p.d_zeta_theta, d_theta_fd.col(0), scale, "Γ,ζθ from Γ,θ ");
      expect_close(p.d_theta_theta, d_theta_fd.col(1), scale, "Γ,θθ ");
      EXPECT_LT(d_zeta_fd.col(0).norm(), 1e-8);  // Γ,ζζ = 0
    }
  }
}

TEST_F(BeamSurfaceTest, DofJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> zeta_dist(-1.0, 1.0);
  std::uniform_real_distribution<double> theta_dist(0.0, 2.0 * kPi);
  for (const auto& section : *sections_) {
    for (int pose = 0; pose < kPosesPerSection; ++pose) {
      const ElementSurfaceNodes nodes = random_nodes(rng, *section);
      const BeamSurface surface(nodes);
      const double zeta = zeta_dist(rng);
      const double theta = theta_dist(rng);
      const Matrix3x12 analytic = surface.dof_jacobian(surface.evaluate(zeta, theta));
      const Eigen::MatrixXd fd = test_support::jacobian(
          [&](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
            return BeamSurface(perturbed(nodes, delta)).position(zeta, theta);
          },
          kDofSteps);
      expect_close(analytic, fd, 1.0, "∂Γ/∂d ");
      // The α blocks are −N_i skew(R_i c) Ξ(α_i) (docs/formulation.md (3.9), used in (5.4)).
      const SectionPoint c = section->point(theta);
      const double n1 = 0.5 * (1 - zeta);
      const Mat3 expected = -n1 * skew(surface.rotation(0) * c.c) * rodrigues_xi(nodes.alpha[0]);
      EXPECT_LT((analytic.block<3, 3>(0, 3) - expected).norm(), 1e-14);
      const Mat3 from_rotation_hpp =
          n1 * rotated_vector_jacobian(nodes.alpha[0], nodes.rotation_converged[0] * c.c);
      EXPECT_LT((analytic.block<3, 3>(0, 3) - from_rotation_hpp).norm(), 1e-14);
    }
  }
}

TEST_F(BeamSurfaceTest, ContractedDofHessianMatchesFiniteDifferences) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> zeta_dist(-1.0, 1.0);
  std::uniform_real_distribution<double> theta_dist(0.0, 2.0 * kPi);
  for (const auto& section : *sections_) {
    for (int pose = 0; pose < kPosesPerSection; ++pose) {
      const ElementSurfaceNodes nodes = random_nodes(rng, *section);
      const BeamSurface surface(nodes);
      const double zeta = zeta_dist(rng);
      const double theta = theta_dist(rng);
      const Vec3 w = random_vector(rng, 1.0);
      const SurfacePoint point = surface.evaluate(zeta, theta);
      const Matrix12 analytic = surface.contracted_dof_hessian(point, w);
      EXPECT_LT((analytic - analytic.transpose()).norm(), 1e-14);
      // The α_i α_i blocks are the only non-zero ones and equal contracted_rotation_hessian.
      Matrix12 blocks = Matrix12::Zero();
      for (int node = 0; node < 2; ++node) {
        blocks.block<3, 3>(6 * node + 3, 6 * node + 3) =
            surface.contracted_rotation_hessian(point, w, node);
      }
      EXPECT_EQ((analytic - blocks).cwiseAbs().maxCoeff(), 0.0);
      // Differences of the gradient (∂Γ/∂d)ᵀ w.
      const Eigen::MatrixXd fd = test_support::jacobian(
          [&](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
            const BeamSurface moved(perturbed(nodes, delta));
            return moved.dof_jacobian(moved.evaluate(zeta, theta)).transpose() * w;
          },
          kDofSteps);
      expect_close(analytic, fd, 0.1, "∂²(w·Γ)/∂d² ");
    }
  }
}

TEST_F(BeamSurfaceTest, ContractedMixedHessianMatchesFiniteDifferences) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> zeta_dist(-1.0, 1.0);
  std::uniform_real_distribution<double> theta_dist(0.0, 2.0 * kPi);
  for (const auto& section : *sections_) {
    for (int pose = 0; pose < kPosesPerSection; ++pose) {
      const BeamSurface surface(random_nodes(rng, *section));
      const double zeta = zeta_dist(rng);
      const double theta = theta_dist(rng);
      const Vec3 w = random_vector(rng, 1.0);
      const Matrix2x12 analytic =
          surface.contracted_mixed_hessian(surface.evaluate(zeta, theta), w);
      // Differences in (ζ, θ) of the gradient (∂Γ/∂d)ᵀ w: rows ∂/∂ζ, ∂/∂θ.
      const auto contracted_gradient = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        const SurfacePoint moved = surface.evaluate(zeta + d[0], theta + d[1]);
        return surface.dof_jacobian(moved).transpose() * w;
      };
      const Eigen::MatrixXd fd =
          test_support::jacobian(contracted_gradient, kConvectiveSteps).transpose();
      expect_close(analytic, fd, 0.1, "∂²(w·Γ)/∂c∂d ");
      // Cross-check row 1 against ∂/∂d of w·Γ,θ (the other order of differentiation).
      const ElementSurfaceNodes& nodes = surface.nodes();
      const Eigen::VectorXd fd_theta = test_support::gradient(
          [&](const Eigen::VectorXd& delta) {
            return w.dot(BeamSurface(perturbed(nodes, delta)).evaluate(zeta, theta).d_theta);
          },
          kDofSteps);
      expect_close(analytic.row(1), fd_theta.transpose(), 1.0, "∂(w·Γ,θ)/∂d ");
    }
  }
}

// The Hermite axis (docs/formulation.md (3.13)–(3.15)): every derivative the local
// problem and the pair kernel use, against finite differences, on random deformed poses.
TEST_F(BeamSurfaceTest, HermiteAxisDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> zeta_dist(-1.0, 1.0);
  std::uniform_real_distribution<double> theta_dist(0.0, 2.0 * kPi);
  int checked = 0;
  for (const auto& section : *sections_) {
    for (int pose = 0; pose < kPosesPerSection; ++pose) {
      ElementSurfaceNodes nodes = random_nodes(rng, *section);
      nodes.hermite_length = (nodes.position[1] - nodes.position[0]).norm();
      const BeamSurface surface(nodes);
      const double zeta = zeta_dist(rng);
      const double theta = theta_dist(rng);
      const Vec3 w = random_vector(rng, 1.0);
      const SurfacePoint p = surface.evaluate(zeta, theta);
      EXPECT_LT((p.position - surface.position(zeta, theta)).norm(), 1e-15);
      const auto along = [&](Vec3 SurfacePoint::*field) {
        return convective_differences(surface, zeta, theta, field);
      };
      const Eigen::MatrixXd position_fd = along(&SurfacePoint::position);
      const Eigen::MatrixXd d_zeta_fd = along(&SurfacePoint::d_zeta);
      const Eigen::MatrixXd d_theta_fd = along(&SurfacePoint::d_theta);
      const double scale = section->a() + section->b();
      expect_close(p.d_zeta, position_fd.col(0), scale, "Γ,ζ ");
      expect_close(p.d_theta, position_fd.col(1), scale, "Γ,θ ");
      expect_close(p.d_zeta_zeta, d_zeta_fd.col(0), scale, "Γ,ζζ ");
      expect_close(p.d_zeta_theta, d_theta_fd.col(0), scale, "Γ,ζθ ");
      expect_close(p.d_theta_theta, d_theta_fd.col(1), scale, "Γ,θθ ");
      EXPECT_GT(p.d_zeta_zeta.norm(), 1e-4);  // the axis is curved
      expect_close(
          surface.axis_tangent(zeta),
          test_support::derivative([&](double t) { return surface.axis_point(zeta + t); }, kStep),
          1.0, "dx/dζ ");

      const Eigen::MatrixXd jacobian_fd = test_support::jacobian(
          [&](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
            return BeamSurface(perturbed(nodes, delta)).position(zeta, theta);
          },
          kDofSteps);
      expect_close(surface.dof_jacobian(p), jacobian_fd, 1.0, "∂Γ/∂d ");
      const Eigen::MatrixXd hessian_fd = test_support::jacobian(
          [&](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
            const BeamSurface moved(perturbed(nodes, delta));
            return moved.dof_jacobian(moved.evaluate(zeta, theta)).transpose() * w;
          },
          kDofSteps);
      expect_close(surface.contracted_dof_hessian(p, w), hessian_fd, 0.1, "∂²(w·Γ)/∂d² ");
      const Eigen::MatrixXd mixed_fd =
          test_support::jacobian(
              [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                return surface.dof_jacobian(surface.evaluate(zeta + d[0], theta + d[1]))
                           .transpose() *
                       w;
              },
              kConvectiveSteps)
              .transpose();
      expect_close(surface.contracted_mixed_hessian(p, w), mixed_fd, 0.1, "∂²(w·Γ)/∂c∂d ");
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(sections_->size()) * kPosesPerSection);
}

TEST_F(BeamSurfaceTest, HermiteAxisPassesThroughTheNodesAlongTheirDirectors) {
  std::mt19937 rng(16);
  for (const auto& section : *sections_) {
    ElementSurfaceNodes nodes = random_nodes(rng, *section);
    const double length = (nodes.position[1] - nodes.position[0]).norm();
    nodes.hermite_length = length;
    const BeamSurface surface(nodes);
    for (int i = 0; i < 2; ++i) {
      const double end = i == 0 ? -1.0 : 1.0;
      EXPECT_LT((surface.axis_point(end) - nodes.position[i]).norm(), 1e-15);
      // dx/dζ = (L/2) d_i: two elements sharing a node share the axis direction there.
      EXPECT_LT((surface.axis_tangent(end) - 0.5 * length * surface.rotation(i).col(2)).norm(),
                1e-14);
    }
  }
  // A straight untwisted element whose directors lie along its chord: the chord axis.
  const SuperellipseSection circle(0.05, 0.05, 2.0);
  ElementSurfaceNodes straight;
  straight.position = {Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 2.0)};
  straight.rotation_converged = {Mat3::Identity(), Mat3::Identity()};
  straight.alpha = {Vec3::Zero(), Vec3::Zero()};
  straight.section = &circle;
  ElementSurfaceNodes hermite = straight;
  hermite.hermite_length = 2.0;
  const BeamSurface chord_surface(straight), hermite_surface(hermite);
  for (double zeta : {-0.7, 0.0, 0.4}) {
    EXPECT_LT((hermite_surface.position(zeta, 1.0) - chord_surface.position(zeta, 1.0)).norm(),
              1e-15);
  }
}

TEST_F(BeamSurfaceTest, OutwardNormalPointsAwayFromTheAxis) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> zeta_dist(-1.0, 1.0);
  for (const auto& section : *sections_) {
    for (int pose = 0; pose < kPosesPerSection; ++pose) {
      const ElementSurfaceNodes nodes = random_nodes(rng, *section);
      const BeamSurface surface(nodes);
      for (int k = 0; k < 16; ++k) {
        const double theta = 2.0 * kPi * (k + 0.3) / 16.0;
        const SurfacePoint p = surface.evaluate(zeta_dist(rng), theta);
        const Vec3 normal = BeamSurface::outward_normal(p);
        EXPECT_NEAR(normal.norm(), 1.0, 1e-14);
        EXPECT_GT(normal.dot(p.position - p.axis_point), 0.0);
        EXPECT_NEAR(normal.dot(p.d_theta), 0.0, 1e-13);
        EXPECT_NEAR(normal.dot(p.d_zeta), 0.0, 1e-13);
      }
    }
  }
}

TEST(BeamSurfaceExactTest, UndeformedEllipticBeamHasAnalyticPointAndNormal) {
  // Beam along global y; Q⁰ has columns (z, x, y): section e1 (semi-axis a) = global z,
  // e2 (semi-axis b) = global x, axis e3 = global y.
  const SuperellipseSection section(0.2, 0.1, 2.0);
  Mat3 frame;
  frame.col(0) = Vec3::UnitZ();
  frame.col(1) = Vec3::UnitX();
  frame.col(2) = Vec3::UnitY();
  ASSERT_NEAR(frame.determinant(), 1.0, 1e-15);
  ElementSurfaceNodes nodes;
  nodes.position = {Vec3(0.0, -1.0, 0.0), Vec3(0.0, 1.0, 0.0)};
  nodes.rotation_converged = {frame, frame};
  nodes.alpha = {Vec3::Zero(), Vec3::Zero()};
  nodes.section = &section;
  const BeamSurface surface(nodes);
  const double theta = 0.7;
  const SurfacePoint p = surface.evaluate(0.25, theta);
  // Ellipse x_l = a cos θ, y_l = b sin θ (ρ = 1 for n = 2) → global (y_l, 0.25, x_l).
  EXPECT_NEAR((p.position - Vec3(0.1 * std::sin(theta), 0.25, 0.2 * std::cos(theta))).norm(), 0.0,
              1e-15);
  // Outward normal of the ellipse ∝ (x_l/a², y_l/b²).
  const Vec3 expected = Vec3(std::sin(theta) / 0.1, 0.0, std::cos(theta) / 0.2).normalized();
  EXPECT_NEAR((BeamSurface::outward_normal(p) - expected).norm(), 0.0, 1e-14);
}

TEST(BeamSurfaceExactTest, WrapAngle) {
  EXPECT_NEAR(wrap_angle(-0.5), 2 * kPi - 0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - 2 * kPi, 1e-15);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_LT(wrap_angle(-1e-18), 2 * kPi);
  EXPECT_GE(wrap_angle(-1e-18), 0.0);
}

}  // namespace
}  // namespace bc
