// Point-to-point closest points of two centerlines (docs/formulation.md §9); the
// algorithm is described in ptp_local_problem.hpp.
#include "formulations/point_to_point/ptp_local_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bc {
namespace {

constexpr double kMaxStep = 0.5;  // |Δξ|, |Δη| per iteration
constexpr double kEscape = 4.0;   // |ξ| beyond this: the point left the element
constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;
constexpr double kPositiveDefinite = 1e-8;  // smallest accepted pivot of D H D
constexpr double kIntersection = 1e-12;     // |r| ≤ this × ℓ: the centerlines meet
constexpr double kEps = std::numeric_limits<double>::epsilon();

template <int NA, int NB>
struct Evaluation {
  CenterlinePoint<NA> a;
  CenterlinePoint<NB> b;
  Vec3 r;
  Eigen::Vector2d gradient;  // P
  Eigen::Matrix2d hessian;   // H
  Eigen::Vector2d scaling;   // D
  double sin_angle = 0.0;
};

template <int NA, int NB>
Evaluation<NA, NB> evaluate(const Centerline<NA>& a, const Centerline<NB>& b,
                            const Eigen::Vector2d& c) {
  Evaluation<NA, NB> ev;
  ev.a = a.evaluate(c[0]);
  ev.b = b.evaluate(c[1]);
  ev.r = ev.a.position - ev.b.position;
  const Vec3& ta = ev.a.tangent;
  const Vec3& tb = ev.b.tangent;
  ev.gradient << ev.r.dot(ta), -ev.r.dot(tb);
  ev.hessian << ta.dot(ta) + ev.r.dot(ev.a.curvature), -ta.dot(tb), -ta.dot(tb),
      tb.dot(tb) - ev.r.dot(ev.b.curvature);
  ev.scaling << 1.0 / std::max(ta.norm(), 1e-300), 1.0 / std::max(tb.norm(), 1e-300);
  ev.sin_angle = ta.cross(tb).norm() * ev.scaling[0] * ev.scaling[1];
  return ev;
}

template <int NA, int NB>
double objective(const Centerline<NA>& a, const Centerline<NB>& b, const Eigen::Vector2d& c) {
  return 0.5 * (a.position(c[0]) - b.position(c[1])).squaredNorm();
}

Eigen::Vector2d bounded(const Eigen::Vector2d& step) {
  const double ratio = std::max(1.0, step.cwiseAbs().maxCoeff() / kMaxStep);
  return step / ratio;
}

}  // namespace

template <int NA, int NB>
PtpLocalSolution<NA, NB> solve_ptp_local_problem(const Centerline<NA>& a, const Centerline<NB>& b,
                                                 const Eigen::Vector2d& start, double length_scale,
                                                 const PtpLocalOptions& options) {
  enum class Outcome { converged, parallel, escaped, failed };
  const double sin_parallel = std::sin(options.parallel_angle);
  Eigen::Vector2d c = start;
  Outcome outcome = Outcome::failed;
  int iterations = 0;
  Evaluation<NA, NB> ev;
  for (int it = 0;; ++it) {
    ev = evaluate(a, b, c);
    if (!ev.r.allFinite() || !ev.hessian.allFinite()) break;
    const Eigen::Vector2d scaled = ev.scaling.cwiseProduct(ev.gradient);
    const double floor = 64.0 * kEps * (ev.a.position.norm() + ev.b.position.norm());
    if (scaled.cwiseAbs().maxCoeff() <= std::max(options.tolerance * length_scale, floor)) {
      outcome = ev.sin_angle < sin_parallel ? Outcome::parallel : Outcome::converged;
      break;
    }
    if (ev.sin_angle < sin_parallel) {
      outcome = Outcome::parallel;
      break;
    }
    if (it >= options.max_iterations) break;
    if (std::abs(c[0]) > kEscape || std::abs(c[1]) > kEscape) {
      outcome = Outcome::escaped;
      break;
    }
    // Newton step on the scaled system, shifted if D H D is not positive definite.
    const Eigen::Matrix2d hs = ev.scaling.asDiagonal() * ev.hessian * ev.scaling.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(hs);
    const Eigen::Vector2d lambda = eig.eigenvalues();
    const double shift = lambda[0] > kPositiveDefinite
                             ? 0.0
                             : -lambda[0] + 1e-3 * std::max(std::abs(lambda[1]), 1e-12);
    const Eigen::Vector2d projected = eig.eigenvectors().transpose() * scaled;
    const Eigen::Vector2d step_scaled =
        -eig.eigenvectors() * (projected.array() / (lambda.array() + shift)).matrix();
    const Eigen::Vector2d step = bounded(ev.scaling.cwiseProduct(step_scaled));
    // Round-off of f = ½|r|² from coordinates of size |x|: about |r| ε |x|.
    const double f0 = 0.5 * ev.r.squaredNorm();
    const double f_noise =
        8.0 * kEps * (ev.r.norm() * (ev.a.position.norm() + ev.b.position.norm()) + f0);
    const double slope = ev.gradient.dot(step);
    double t = 1.0;
    // Near the minimum the predicted decrease is below the round-off of f and a line
    // search would only follow noise: take the Newton step.
    bool accepted = shift == 0.0 && -slope <= f_noise;
    for (int k = 0; !accepted && k < kMaxBacktracks; ++k, t *= 0.5) {
      if (objective(a, b, Eigen::Vector2d(c + t * step)) <= f0 + kArmijo * t * slope + f_noise) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // Next to the minimum the decrease of f drowns in round-off: take the full
      // step when H is positive definite and it reduces the scaled gradient.
      const Evaluation<NA, NB> trial = evaluate(a, b, Eigen::Vector2d(c + step));
      if (shift > 0.0 || !(trial.scaling.cwiseProduct(trial.gradient).cwiseAbs().maxCoeff() <
                           scaled.cwiseAbs().maxCoeff())) {
        break;
      }
      t = 1.0;
    }
    c += t * step;
    ++iterations;
  }

  PtpLocalSolution<NA, NB> out;
  out.c = c;
  out.iterations = iterations;
  out.a = ev.a;
  out.b = ev.b;
  out.r = ev.r;
  out.distance = ev.r.norm();
  out.sin_angle = ev.sin_angle;
  const bool finite = ev.r.allFinite() && ev.hessian.allFinite() && std::isfinite(ev.sin_angle);
  const double limit = 1.0 + options.zeta_tolerance;
  const bool inside = std::abs(c[0]) <= limit && std::abs(c[1]) <= limit;
  out.residual_converged = finite && outcome == Outcome::converged;
  if (!finite) {
    out.status = LocalStatus::not_converged;
  } else if (outcome == Outcome::escaped || !inside) {
    out.status = LocalStatus::outside_element;
  } else if (outcome == Outcome::parallel) {
    out.status = LocalStatus::near_parallel;
  } else if (out.distance <= kIntersection * length_scale) {
    out.status = LocalStatus::intersection_root;
  } else if (outcome != Outcome::converged) {
    out.status = LocalStatus::not_converged;
  } else {
    out.status = LocalStatus::converged;
  }
  return out;
}

// The element pairs that occur: linear and quadratic elements on either side.
template PtpLocalSolution<2, 2> solve_ptp_local_problem<2, 2>(const Centerline<2>&,
                                                              const Centerline<2>&,
                                                              const Eigen::Vector2d&, double,
                                                              const PtpLocalOptions&);
template PtpLocalSolution<2, 3> solve_ptp_local_problem<2, 3>(const Centerline<2>&,
                                                              const Centerline<3>&,
                                                              const Eigen::Vector2d&, double,
                                                              const PtpLocalOptions&);
template PtpLocalSolution<3, 2> solve_ptp_local_problem<3, 2>(const Centerline<3>&,
                                                              const Centerline<2>&,
                                                              const Eigen::Vector2d&, double,
                                                              const PtpLocalOptions&);
template PtpLocalSolution<3, 3> solve_ptp_local_problem<3, 3>(const Centerline<3>&,
                                                              const Centerline<3>&,
                                                              const Eigen::Vector2d&, double,
                                                              const PtpLocalOptions&);

}  // namespace bc
