// Projection of a slave point onto a master element surface (docs/formulation.md §11,
// (11.3)–(11.7)); the algorithm is described in nts_projection.hpp.
#include "formulations/node_to_surface/nts_projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bc {
namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

constexpr double kMaxZetaStep = 0.5;
constexpr double kMaxThetaStep = 0.5;     // rad
constexpr double kZetaEscape = 4.0;       // |ζ| beyond this: the point has left the element
constexpr double kOutsideMargin = 0.25;   // |ζ| > 1 + zeta_tolerance + this, moving outwards: left
constexpr double kOutsideSlack = 1e-3;    // |ζ| > 1 + zeta_tolerance + this: an iterate outside
constexpr int kMaxOutsideIterations = 8;  // consecutive iterates outside: stop
constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;
constexpr double kPositiveDefinite = 1e-8;     // smallest accepted Cholesky pivot of D H D
constexpr double kNegativeCurvature = -1e-10;  // λ_min(D H D) below this: not a minimum
constexpr double kSingular = 1e-6;             // λ_min(D H D) at or below: projection not unique
constexpr double kNoDirection = 1e-9;  // |δ| ≤ this × ℓ: the point is on the master axis
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Evaluation {
  SurfacePoint q;
  Vec3 e;         // p − Γ_B
  Vec2 residual;  // r = −G_Bᵀ e
  Mat2 hessian;   // H
  Vec2 scaling;   // D
};

Evaluation evaluate(const BeamSurface& master, const Vec3& point, const Vec2& c) {
  Evaluation ev;
  ev.q = master.evaluate(c[0], c[1]);
  ev.e = point - ev.q.position;
  ev.residual << -ev.e.dot(ev.q.d_zeta), -ev.e.dot(ev.q.d_theta);
  const double cross = ev.q.d_zeta.dot(ev.q.d_theta) - ev.e.dot(ev.q.d_zeta_theta);
  ev.hessian << ev.q.d_zeta.squaredNorm(), cross, cross,
      ev.q.d_theta.squaredNorm() - ev.e.dot(ev.q.d_theta_theta);
  ev.scaling << 1.0 / std::max(ev.q.d_zeta.norm(), 1e-300),
      1.0 / std::max(ev.q.d_theta.norm(), 1e-300);
  return ev;
}

double objective(const BeamSurface& master, const Vec3& point, const Vec2& c) {
  return 0.5 * (point - master.position(c[0], c[1])).squaredNorm();
}

Vec2 wrapped(Vec2 c) {
  c[1] = wrap_angle(c[1]);
  return c;
}

Vec2 bounded_step(const Vec2& step) {
  const double ratio =
      std::max({1.0, std::abs(step[0]) / kMaxZetaStep, std::abs(step[1]) / kMaxThetaStep});
  return step / ratio;
}

Mat2 scaled_hessian(const Evaluation& ev) {
  return ev.scaling.asDiagonal() * ev.hessian * ev.scaling.asDiagonal();
}

// Smaller eigenvalue of a symmetric 2×2 matrix (closed form).
double smallest_eigenvalue(const Mat2& m) {
  const double mean = 0.5 * (m(0, 0) + m(1, 1));
  const double half_difference = 0.5 * (m(0, 0) - m(1, 1));
  return mean - std::hypot(half_difference, m(0, 1));
}

bool finite(const Evaluation& ev) {
  return ev.e.allFinite() && ev.hessian.allFinite() && ev.residual.allFinite();
}

double residual_tolerance(double length_scale, const NtsProjectionOptions& options,
                          const Vec3& point, const Evaluation& ev) {
  return std::max(options.tolerance * length_scale,
                  64.0 * kEps * (point.norm() + ev.q.position.norm()));
}

// θ of the superellipse point whose outward normal is along (dx, dy) (section frame),
// docs/formulation.md (4.16).
double support_angle(const SuperellipseSection& section, double dx, double dy) {
  const double p = 1.0 / (section.n() - 1.0);
  const double x = std::copysign(std::pow(section.a() * std::abs(dx), p), dx);
  const double y = std::copysign(std::pow(section.b() * std::abs(dy), p), dy);
  return wrap_angle(std::atan2(y, x));
}

enum class Outcome { converged, escaped, failed };

}  // namespace

Eigen::Vector2d nts_initial_guess(const BeamSurface& master, const Vec3& point,
                                  const Vec3& fallback_direction) {
  const Vec3& x1 = master.nodes().position[0];
  const Vec3& x2 = master.nodes().position[1];
  const Vec3 half = 0.5 * (x2 - x1);
  const double half_squared = half.squaredNorm();
  const double zeta =
      half_squared > 0.0 ? std::clamp((point - 0.5 * (x1 + x2)).dot(half) / half_squared, -1.0, 1.0)
                         : 0.0;
  const Mat3 frame = master.interpolated_frame(zeta);
  const SuperellipseSection& section = master.section();
  const double size = std::max(section.a(), section.b());
  Vec3 direction = point - master.axis_point(zeta);
  if (std::hypot(frame.col(0).dot(direction), frame.col(1).dot(direction)) <= kNoDirection * size) {
    direction = fallback_direction;
  }
  const double d1 = frame.col(0).dot(direction);
  const double d2 = frame.col(1).dot(direction);
  // The support angle (4.16) is exact far from the surface; next to a flat face (n > 2)
  // it points at a corner, while the section point on the ray towards p lies next to the
  // foot. The one nearer to p is the start.
  const Vec2 support(zeta, support_angle(section, d1, d2));
  const Vec2 radial(zeta, wrap_angle(std::atan2(d2 / section.b(), d1 / section.a())));
  return objective(master, point, radial) < objective(master, point, support) ? radial : support;
}

NtsProjection project_onto_surface(const BeamSurface& master, const Vec3& point,
                                   const Eigen::Vector2d& start,
                                   const NtsProjectionOptions& options) {
  const SuperellipseSection& section = master.section();
  const double length_scale = std::max(section.a(), section.b());
  const double inside_limit = 1.0 + options.zeta_tolerance;
  Vec2 c = wrapped(start);
  Evaluation ev;
  Outcome outcome = Outcome::failed;
  bool converged_here = false;
  int iterations = 0;
  int outside_iterations = 0;
  for (int it = 0;; ++it) {
    ev = evaluate(master, point, c);
    if (!finite(ev)) break;
    const Mat2 hs = scaled_hessian(ev);
    const Vec2 rs = ev.scaling.cwiseProduct(ev.residual);
    // Cholesky of the 2×2 D H D: pivots √h11 and √(h22 − h12²/h11).
    const bool positive_definite =
        hs(0, 0) > kPositiveDefinite * kPositiveDefinite &&
        hs(1, 1) - hs(0, 1) * hs(0, 1) / hs(0, 0) > kPositiveDefinite * kPositiveDefinite;
    converged_here =
        rs.cwiseAbs().maxCoeff() <= residual_tolerance(length_scale, options, point, ev);
    if (converged_here) {
      outcome = Outcome::converged;
      if (positive_definite || it >= options.max_iterations) break;
      // A stationary point that is not a minimum: leave it along the eigenvector of
      // the most negative curvature (both signs, halving from a step of about ℓ/2).
      Eigen::SelfAdjointEigenSolver<Mat2> eig;
      eig.computeDirect(hs);
      if (eig.eigenvalues()[0] >= kNegativeCurvature) break;
      const Vec2 direction = ev.scaling.cwiseProduct(Vec2(eig.eigenvectors().col(0)));
      const Vec2 step = bounded_step(0.5 * length_scale * direction);
      const double f0 = 0.5 * ev.e.squaredNorm();
      bool left = false;
      for (double t = 1.0; t > 1e-6 && !left; t *= 0.5) {
        for (const double sign : {1.0, -1.0}) {
          const Vec2 trial = c + sign * t * step;
          if (objective(master, point, trial) < f0) {
            c = wrapped(trial);
            left = true;
            break;
          }
        }
      }
      if (!left) break;
      outcome = Outcome::failed;
      ++iterations;
      continue;
    }
    if (it >= options.max_iterations) break;
    if (std::abs(c[0]) > kZetaEscape) {
      outcome = Outcome::escaped;
      break;
    }
    Vec2 step_scaled;
    if (positive_definite) {
      step_scaled = -hs.llt().solve(rs);
    } else {
      Eigen::SelfAdjointEigenSolver<Mat2> eig;
      eig.computeDirect(hs);
      const Vec2 lambda = eig.eigenvalues();
      const double shift = std::max(0.0, -lambda[0]) + 1e-3 * std::max(std::abs(lambda[1]), 1e-12);
      const Vec2 projected = eig.eigenvectors().transpose() * rs;
      step_scaled = -eig.eigenvectors() * (projected.array() / (lambda.array() + shift)).matrix();
      if (lambda[0] < kNegativeCurvature) {
        // Along a direction of negative curvature f decreases even where the gradient
        // has no component (e.g. from the far side of a section, a maximum along θ):
        // add a move of about ℓ/2 along it, downhill.
        const double sign = projected[0] > 0.0 ? -1.0 : 1.0;
        step_scaled += sign * 0.5 * length_scale * Vec2(eig.eigenvectors().col(0));
      }
    }
    const Vec2 step = bounded_step(ev.scaling.cwiseProduct(step_scaled));
    const double f0 = 0.5 * ev.e.squaredNorm();
    const double slope = ev.residual.dot(step);
    // Round-off of f = ½|e|²: e = p − Γ carries ~ε (|p| + |Γ|) (coordinates of the order
    // of the model, gaps far smaller), so f carries ~ε (|p| + |Γ|) |e|. Below it the
    // Armijo test cannot judge a step.
    const double noise = 8.0 * kEps * (f0 + (point.norm() + ev.q.position.norm()) * ev.e.norm());
    double t = 1.0;
    bool accepted = false;
    for (int k = 0; k < kMaxBacktracks; ++k, t *= 0.5) {
      if (objective(master, point, c + t * step) <= f0 + kArmijo * t * slope + noise) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // Next to the minimum the decrease of f drowns in round-off: take the full Newton
      // step when H is positive definite and it reduces the scaled residual.
      if (!positive_definite) break;
      const Evaluation trial = evaluate(master, point, c + step);
      if (!(trial.scaling.cwiseProduct(trial.residual).cwiseAbs().maxCoeff() <
            rs.cwiseAbs().maxCoeff())) {
        break;
      }
      t = 1.0;
    }
    const Vec2 next = wrapped(c + t * step);
    const bool leaving =
        std::abs(next[0]) > inside_limit + kOutsideMargin && std::abs(next[0]) > std::abs(c[0]);
    outside_iterations =
        std::abs(next[0]) > inside_limit + kOutsideSlack ? outside_iterations + 1 : 0;
    c = next;
    ++iterations;
    if (leaving || outside_iterations >= kMaxOutsideIterations) {
      ev = evaluate(master, point, c);
      outcome = Outcome::escaped;
      break;
    }
  }

  NtsProjection out;
  out.c = c;
  out.iterations = iterations;
  out.master = ev.q;
  out.hessian = ev.hessian;
  out.scaling = ev.scaling;
  out.normal = BeamSurface::outward_normal(ev.q);
  out.gap = ev.e.dot(out.normal);
  out.distance = ev.e.norm();
  const bool all_finite = finite(ev) && out.normal.allFinite();
  out.residual_converged = all_finite && outcome == Outcome::converged && converged_here;
  if (!all_finite) {
    out.status = LocalStatus::not_converged;
  } else if (outcome == Outcome::escaped || std::abs(c[0]) > inside_limit) {
    out.status = LocalStatus::outside_element;
  } else if (!out.residual_converged) {
    out.status = LocalStatus::not_converged;
  } else if (smallest_eigenvalue(scaled_hessian(ev)) <= kSingular) {
    out.status = LocalStatus::near_parallel;
  } else {
    out.status = LocalStatus::converged;
  }
  return out;
}

}  // namespace bc
