// MS-MS local problem (docs/formulation.md §4, (4.1)–(4.18)); the algorithm is
// described in msms_local_problem.hpp.
#include "formulations/msms/msms_local_problem.hpp"
#include "formulations/msms/msms_global_search.hpp"

#include "formulations/msms/msms_local_problem_internal.hpp"
#include "formulations/search/centerline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace bc {

using internal::evaluate_msms_local;
using internal::msms_column_scaling;
using internal::msms_normal_alignment_system;
using internal::msms_section_size;
using internal::MsmsLocalEvaluation;

namespace {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

constexpr double kMaxZetaStep = 0.5;
constexpr double kMaxThetaStep = 0.5;     // rad
constexpr double kZetaEscape = 4.0;       // |ζ| beyond this: the point has left the element
constexpr double kOutsideMargin = 0.25;   // |ζ| > 1 + zeta_tolerance + this, moving outwards: left
constexpr double kOutsideSlack = 1e-3;    // |ζ| > 1 + zeta_tolerance + this: an iterate outside
constexpr int kMaxOutsideIterations = 8;  // consecutive minimization iterates outside: stop
constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;
constexpr double kSingularStep = 1e-10;   // σ/σ_max below this: a singular direction (4.9')
constexpr double kCrossingChords = 1e-6;  // |ĥ_A × ĥ_B| above this: chords cross (4.15')
constexpr double kEps = std::numeric_limits<double>::epsilon();

enum class PhaseOutcome { converged, intersection, escaped, failed };

struct Context {
  const BeamSurface& a;
  const BeamSurface& b;
  const MsmsLocalOptions& options;
  double section_size;  // ℓ
};

double section_size(const BeamSurface& a, const BeamSurface& b) { return msms_section_size(a, b); }

Vec4 wrapped(Vec4 c) {
  c[1] = wrap_angle(c[1]);
  c[3] = wrap_angle(c[3]);
  return c;
}

Vec4 column_scaling(const MsmsLocalEvaluation& ev) { return msms_column_scaling(ev); }

// A point with |g| ≤ τ_int ℓ is a tangential touch only if its normals are
// anti-parallel to the local tolerance, 1 + ν_A·ν_B ≤ max(τ, 4ε) (4.17a): on the
// intersection curve of a shallow overlap of depth δ the normals differ by an angle
// ψ ≈ √(2δκ), so a looser test would accept a point of that curve as the contact
// and lose the penetration δ ≈ ψ²/(2κ).
bool touch_normals_anti_parallel(const Context& ctx, const Vec3& normal_a, const Vec3& normal_b) {
  return 1.0 + normal_a.dot(normal_b) <= std::max(ctx.options.tolerance, 4.0 * kEps);
}

double residual_tolerance(const Context& ctx, const MsmsLocalEvaluation& ev) {
  return std::max(ctx.options.tolerance * ctx.section_size,
                  64.0 * kEps * (ev.a.position.norm() + ev.b.position.norm()));
}

bool residual_converged(const Context& ctx, const MsmsLocalEvaluation& ev) {
  const Vec4 scaled = column_scaling(ev).cwiseProduct(ev.residual);
  return scaled.cwiseAbs().maxCoeff() <= residual_tolerance(ctx, ev);
}

bool finite(const MsmsLocalEvaluation& ev) {
  return ev.g.allFinite() && ev.jacobian.allFinite() && ev.hessian.allFinite();
}

bool escaped(const Vec4& c) { return std::abs(c[0]) > kZetaEscape || std::abs(c[2]) > kZetaEscape; }

// The step from `previous` to `next` runs out of an element: some |ζ| beyond
// 1 + kOutsideMargin and growing (header comment, "Leaving the element").
bool leaving_element(const MsmsLocalOptions& options, const Vec4& previous, const Vec4& next) {
  const double limit = 1.0 + options.zeta_tolerance + kOutsideMargin;
  for (int k : {0, 2}) {
    if (std::abs(next[k]) > limit && std::abs(next[k]) > std::abs(previous[k])) return true;
  }
  return false;
}

bool beyond(const Vec4& c, double limit) {
  return std::abs(c[0]) > limit || std::abs(c[2]) > limit;
}

// Minimum-norm solution of M x = y, dropping the singular directions of M with
// σ ≤ 10⁻¹⁰ σ_max (4.9'): for parallel axes the axial shift (and, in (4.12), the first
// row) is exactly singular, and a plain LU solve turns its round-off into a step.
Vec4 minimum_norm_solve(const Mat4& m, const Vec4& y) {
  Eigen::JacobiSVD<Mat4> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(kSingularStep);
  return svd.solve(y);
}

// Scale a step so that |Δζ| ≤ 0.5 and |Δθ| ≤ 0.5 rad (direction kept).
Vec4 bounded_step(const Vec4& step) {
  const double zeta_ratio = std::max(std::abs(step[0]), std::abs(step[2])) / kMaxZetaStep;
  const double theta_ratio = std::max(std::abs(step[1]), std::abs(step[3])) / kMaxThetaStep;
  const double ratio = std::max({1.0, zeta_ratio, theta_ratio});
  return step / ratio;
}

double objective(const Context& ctx, const Vec4& c) {
  return 0.5 * (ctx.a.position(c[0], c[1]) - ctx.b.position(c[2], c[3])).squaredNorm();
}

// Round-off level of f = ½|g|² (and of its decrease along a step): 8 ε (|g| (|Γ_A| +
// |Γ_B|) + f), the noise floor of the line search (4.10).
double objective_noise(const MsmsLocalEvaluation& ev) {
  return 8.0 * kEps *
         (ev.g.norm() * (ev.a.position.norm() + ev.b.position.norm()) + 0.5 * ev.g.squaredNorm());
}

bool intersecting(const Context& ctx, const MsmsLocalEvaluation& ev) {
  return ev.g.norm() <= ctx.options.intersection_tolerance * ctx.section_size;
}

// Penetration plausibility: is `point` inside the section of `surface` cut at ζ? The
// local coordinates l = Q(ζ)⁻¹ (point − x(ζ)) must satisfy |l1/a|ⁿ + |l2/b|ⁿ < 1.
// A critical point with s < 0 is a penetration only if Γ_B is inside A or Γ_A inside B
// there (4.11); the far-side critical points (A's back against B's back, also with
// s < 0 and anti-parallel normals) fail both. One point suffices: where B goes through
// A (elongated sections), B's deepest point lies beyond A's far side.
bool inside_section(const BeamSurface& surface, double zeta, const Vec3& point) {
  const Vec3 local =
      surface.interpolated_frame(zeta).partialPivLu().solve(point - surface.axis_point(zeta));
  const SuperellipseSection& section = surface.section();
  return std::pow(std::abs(local[0] / section.a()), section.n()) +
             std::pow(std::abs(local[1] / section.b()), section.n()) <
         1.0;
}

bool is_penetrating_contact(const Context& ctx, const Vec4& c, const MsmsLocalEvaluation& ev) {
  const Vec3 normal_a = BeamSurface::outward_normal(ev.a);
  return -ev.g.dot(normal_a) < 0.0 && normal_a.dot(BeamSurface::outward_normal(ev.b)) < 0.0 &&
         (inside_section(ctx.a, c[0], ev.b.position) || inside_section(ctx.b, c[2], ev.a.position));
}

// Move from a saddle of f along the physical direction `direction` (either sign),
// halving from a step of about ℓ/2 until f decreases. Returns false if it never does.
bool leave_saddle(const Context& ctx, Vec4& c, const Vec4& direction, double f0) {
  const Vec4 step = bounded_step(0.5 * ctx.section_size * direction);
  for (double t = 1.0; t > 1e-6; t *= 0.5) {
    for (double sign : {1.0, -1.0}) {
      const Vec4 trial = c + sign * t * step;
      if (objective(ctx, trial) < f0) {
        c = wrapped(trial);
        return true;
      }
    }
  }
  return false;
}

// Step 1: safeguarded minimization of f (shifted Newton, step bound, Armijo).
PhaseOutcome minimize_distance(const Context& ctx, Vec4& c, int& iterations,
                               MsmsLocalEvaluation& ev) {
  int outside_iterations = 0;
  for (int it = 0;; ++it) {
    ev = evaluate_msms_local(ctx.a, ctx.b, c);
    if (!finite(ev)) return PhaseOutcome::failed;
    if (intersecting(ctx, ev)) return PhaseOutcome::intersection;
    const Vec4 d = column_scaling(ev);
    const Mat4 hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
    const Eigen::LLT<Mat4> llt(hs);
    const bool positive_definite =
        llt.info() == Eigen::Success && llt.matrixLLT().diagonal().minCoeff() > 1e-8;
    if (residual_converged(ctx, ev)) {
      if (positive_definite) return PhaseOutcome::converged;
      // A critical point that is not a minimum. With s < 0 and opposed normals it is
      // the penetrating saddle (accepted); otherwise leave it along the most
      // negative curvature.
      if (is_penetrating_contact(ctx, c, ev) || it >= ctx.options.max_iterations) {
        return PhaseOutcome::converged;
      }
      const Eigen::SelfAdjointEigenSolver<Mat4> eig(hs);
      if (eig.eigenvalues()[0] >= -1e-10) return PhaseOutcome::converged;
      if (!leave_saddle(ctx, c, d.cwiseProduct(Vec4(eig.eigenvectors().col(0))),
                        0.5 * ev.g.squaredNorm())) {
        return PhaseOutcome::converged;
      }
      ++iterations;
      continue;
    }
    if (it >= ctx.options.max_iterations) return PhaseOutcome::failed;
    if (escaped(c)) return PhaseOutcome::escaped;
    // An iterate inside the other body: the minimization would only slide into the
    // intersection curve (slowly when the surfaces are nearly tangent); the wanted
    // root is the penetrating saddle (step 2b).
    if (it > 0 && is_penetrating_contact(ctx, c, ev)) return PhaseOutcome::intersection;

    const Vec4 rs = d.cwiseProduct(ev.residual);
    Vec4 step_scaled;
    if (positive_definite) {
      step_scaled = -llt.solve(rs);
    } else {
      const Eigen::SelfAdjointEigenSolver<Mat4> eig(hs);
      const Vec4 lambda = eig.eigenvalues();
      const double shift = std::max(0.0, -lambda[0]) + 1e-3 * std::max(std::abs(lambda[3]), 1e-12);
      const Vec4 projected = eig.eigenvectors().transpose() * rs;
      step_scaled = -eig.eigenvectors() * (projected.array() / (lambda.array() + shift)).matrix();
    }
    const Vec4 step = bounded_step(d.cwiseProduct(step_scaled));
    const double f0 = 0.5 * ev.g.squaredNorm();
    const double slope = ev.residual.dot(step);
    // Round-off of f = ½|g|² from surface points of size |Γ|: about |g| ε |Γ| (4.10).
    const double f_noise = objective_noise(ev);
    double t = 1.0;
    // Next to the minimum the predicted decrease is below the round-off of f and a
    // line search would only follow noise: take the Newton step.
    bool accepted = positive_definite && -slope <= f_noise;
    for (int k = 0; !accepted && k < kMaxBacktracks; ++k, t *= 0.5) {
      if (objective(ctx, c + t * step) <= f0 + kArmijo * t * slope + f_noise) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // Next to a minimum the decrease of f drowns in round-off: take the full
      // Newton step if H is positive definite and it reduces the scaled residual.
      if (!positive_definite) return PhaseOutcome::failed;
      const MsmsLocalEvaluation trial = evaluate_msms_local(ctx.a, ctx.b, c + step);
      if (!(column_scaling(trial).cwiseProduct(trial.residual).cwiseAbs().maxCoeff() <
            rs.cwiseAbs().maxCoeff())) {
        return PhaseOutcome::failed;
      }
      t = 1.0;
    }
    const Vec4 next = wrapped(c + t * step);
    const bool leaving = leaving_element(ctx.options, c, next);
    outside_iterations =
        beyond(next, 1.0 + ctx.options.zeta_tolerance + kOutsideSlack) ? outside_iterations + 1 : 0;
    c = next;
    ++iterations;
    if (leaving || outside_iterations >= kMaxOutsideIterations) {
      ev = evaluate_msms_local(ctx.a, ctx.b, c);
      return PhaseOutcome::escaped;
    }
  }
}

// Step 2a: Newton on r (saddle search by continuation), step bound only.
PhaseOutcome newton_on_residual(const Context& ctx, Vec4& c, int& iterations, int max_iterations,
                                MsmsLocalEvaluation& ev) {
  for (int it = 0;; ++it) {
    ev = evaluate_msms_local(ctx.a, ctx.b, c);
    if (!finite(ev)) return PhaseOutcome::failed;
    if (intersecting(ctx, ev)) return PhaseOutcome::intersection;
    if (residual_converged(ctx, ev)) return PhaseOutcome::converged;
    if (it >= max_iterations) return PhaseOutcome::failed;
    if (escaped(c)) return PhaseOutcome::escaped;
    const Vec4 d = column_scaling(ev);
    const Mat4 hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
    const Vec4 step_scaled = -minimum_norm_solve(hs, d.cwiseProduct(ev.residual));
    if (!step_scaled.allFinite()) return PhaseOutcome::failed;
    const Vec4 next = wrapped(c + bounded_step(d.cwiseProduct(step_scaled)));
    const bool leaving = leaving_element(ctx.options, c, next);
    c = next;
    ++iterations;
    if (leaving) {
      ev = evaluate_msms_local(ctx.a, ctx.b, c);
      return PhaseOutcome::escaped;
    }
  }
}

// Scaling of the normal-alignment residual: e1, e2 → sines × ℓ, e3, e4 → g·t̂_B.
Vec4 alignment_scaling(const Context& ctx, const BeamSurface& a, const BeamSurface& b,
                       const Vec4& c) {
  const SurfacePoint pa = a.evaluate(c[0], c[1]);
  const SurfacePoint pb = b.evaluate(c[2], c[3]);
  return Vec4(ctx.section_size / pa.d_zeta.norm(), ctx.section_size / pa.d_theta.norm(),
              1.0 / pb.d_zeta.norm(), 1.0 / pb.d_theta.norm());
}

// Step 2b: Newton with backtracking on the normal-alignment system e(c) = 0.
PhaseOutcome solve_normal_alignment(const Context& ctx, Vec4& c, int& iterations) {
  Vec4 e;
  Mat4 jacobian;
  for (int it = 0;; ++it) {
    msms_normal_alignment_system(ctx.a, ctx.b, c, e, jacobian);
    if (!e.allFinite() || !jacobian.allFinite()) return PhaseOutcome::failed;
    const Vec4 scaling = alignment_scaling(ctx, ctx.a, ctx.b, c);
    const double merit = 0.5 * scaling.cwiseProduct(e).squaredNorm();
    if (scaling.cwiseProduct(e).cwiseAbs().maxCoeff() <= ctx.options.tolerance * ctx.section_size) {
      return PhaseOutcome::converged;
    }
    if (it >= ctx.options.max_iterations) return PhaseOutcome::failed;
    if (escaped(c)) return PhaseOutcome::escaped;
    const Vec4 step =
        bounded_step(-minimum_norm_solve(scaling.asDiagonal() * jacobian, scaling.cwiseProduct(e)));
    if (!step.allFinite()) return PhaseOutcome::failed;
    // Round-off of the merit function: |S e| ε (ℓ + |Γ_A| + |Γ_B|) (4.14); when the
    // predicted decrease 2·merit is below it, the Newton step is taken as it is.
    const double noise =
        8.0 * kEps *
        (std::sqrt(2.0 * merit) * (ctx.section_size + ctx.a.position(c[0], c[1]).norm() +
                                   ctx.b.position(c[2], c[3]).norm()) +
         merit);
    double t = 1.0;
    bool accepted = 2.0 * merit <= noise;
    Vec4 e_trial;
    Mat4 j_trial;
    for (int k = 0; !accepted && k < kMaxBacktracks; ++k, t *= 0.5) {
      msms_normal_alignment_system(ctx.a, ctx.b, c + t * step, e_trial, j_trial);
      const double trial = 0.5 * scaling.cwiseProduct(e_trial).squaredNorm();
      if (std::isfinite(trial) && trial <= merit * (1.0 - 2.0 * kArmijo * t) + noise) {
        accepted = true;
        break;
      }
    }
    if (!accepted) return PhaseOutcome::failed;
    c = wrapped(c + t * step);
    ++iterations;
  }
}

// Fill the solution at c (ev: the evaluation at c) and classify it (header comment, step 3).
void classify(const Context& ctx, const Vec4& c, const MsmsLocalEvaluation& ev,
              PhaseOutcome outcome, MsmsLocalSolution& out) {
  out.c = c;
  out.point_a = ev.a.position;
  out.point_b = ev.b.position;
  out.normal_a = BeamSurface::outward_normal(ev.a);
  out.normal_b = BeamSurface::outward_normal(ev.b);
  out.gap = -ev.g.dot(out.normal_a);
  const double g_norm = ev.g.norm();
  if (g_norm > 0.0) {
    out.normal = (out.gap >= 0.0 ? 1.0 : -1.0) * ev.g / g_norm;
  } else {
    out.normal = -out.normal_a;
  }
  const Vec4 d = column_scaling(ev);
  const Mat4 hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
  const double reference = std::max(g_norm / ctx.section_size, 1e-300);
  // Conditioning without an eigen-solve: ‖(D H D)⁻¹‖_2 = 1/min|λ| ≤ ‖(D H D)⁻¹‖_F ≤
  // 2/min|λ| (4×4), so 1/‖(D H D)⁻¹‖_F ∈ [min|λ|/2, min|λ|]. Only when this lower
  // bound does not clear the near-parallel threshold (or H is singular) are the
  // eigenvalues computed, so the classification is the exact one.
  const double min_abs_lower_bound = 1.0 / hs.inverse().norm();
  if (std::isfinite(min_abs_lower_bound) &&
      min_abs_lower_bound > ctx.options.near_parallel_tolerance * reference) {
    out.near_parallel_measure = min_abs_lower_bound / reference;
  } else {
    const Vec4 lambda =
        Eigen::SelfAdjointEigenSolver<Mat4>(hs, Eigen::EigenvaluesOnly).eigenvalues();
    out.near_parallel_measure = lambda.cwiseAbs().minCoeff() / reference;
  }
  // Inertia (Sylvester): negative pivots of P (D H D) Pᵀ = L Dₗ Lᵀ.
  const Eigen::LDLT<Mat4> ldlt(hs);
  out.negative_hessian_eigenvalues = static_cast<int>((ldlt.vectorD().array() < 0.0).count());

  const bool all_finite = finite(ev) && out.normal_a.allFinite() && out.normal_b.allFinite() &&
                          std::isfinite(out.near_parallel_measure);
  const bool tiny_gap = intersecting(ctx, ev);
  const bool anti_parallel = touch_normals_anti_parallel(ctx, out.normal_a, out.normal_b);
  const bool phase_converged =
      outcome == PhaseOutcome::converged || outcome == PhaseOutcome::intersection;
  const double zeta_limit = 1.0 + ctx.options.zeta_tolerance;
  const bool inside = std::abs(out.c[0]) <= zeta_limit && std::abs(out.c[2]) <= zeta_limit;
  const bool opposed = out.normal_a.dot(out.normal_b) < 0.0;
  // (4.7) checked at the returned point itself, whatever the phase reported. A point
  // with |g| ≤ τ_int ℓ that does not satisfy it is on (or next to) an intersection
  // curve, also when its normals happen to be nearly anti-parallel (shallow overlap).
  out.residual_converged = all_finite && residual_converged(ctx, ev);
  const bool converged = phase_converged && out.residual_converged;
  if (!all_finite) {
    out.status = LocalStatus::not_converged;
  } else if (outcome == PhaseOutcome::escaped || !inside) {
    out.status = LocalStatus::outside_element;
  } else if (phase_converged && tiny_gap && (!anti_parallel || !out.residual_converged)) {
    out.status = LocalStatus::intersection_root;
  } else if (!tiny_gap && out.near_parallel_measure <= ctx.options.near_parallel_tolerance) {
    out.status = LocalStatus::near_parallel;
  } else if (!converged) {
    out.status = LocalStatus::not_converged;
  } else if (!opposed) {
    out.status = LocalStatus::normals_not_opposed;
  } else {
    out.status = LocalStatus::converged;
  }
  out.in_contact = out.gap < 0.0 && inside && opposed &&
                   (out.status == LocalStatus::converged ||
                    (out.status == LocalStatus::near_parallel && out.residual_converged));
}

// Step 2b from a list of starts: the normal-alignment system from each start (if it
// fails there, Newton on r from the same start), the root polished by Newton on r. A
// root off the intersection curve (or a tangential touch) that passes (4.11) when
// s < 0 is a candidate; the first one is returned, or, with `best_of_all` (parallel
// chords, (4.15'')), the candidate with opposed normals and the largest s over all
// starts (the least penetration). Returns false
// if there is none; `out` and `ev` then hold no meaning.
bool saddle_search_from_scratch(const Context& ctx, const Vec4* starts, int start_count,
                                bool best_of_all, MsmsLocalSolution& out, int& iterations,
                                MsmsLocalEvaluation& ev) {
  bool found = false;
  MsmsLocalSolution candidate;
  MsmsLocalEvaluation candidate_ev;
  for (int k = 0; k < start_count; ++k) {
    Vec4 c = starts[k];
    PhaseOutcome polish = PhaseOutcome::failed;
    if (solve_normal_alignment(ctx, c, iterations) == PhaseOutcome::converged) {
      polish = newton_on_residual(ctx, c, iterations, 10, candidate_ev);
    }
    if (polish != PhaseOutcome::converged && polish != PhaseOutcome::intersection) {
      c = starts[k];
      polish = newton_on_residual(ctx, c, iterations, ctx.options.max_iterations, candidate_ev);
    }
    if (polish != PhaseOutcome::converged && polish != PhaseOutcome::intersection) continue;
    classify(ctx, c, candidate_ev, polish, candidate);
    if (candidate.status == LocalStatus::intersection_root || !candidate.residual_converged ||
        (intersecting(ctx, candidate_ev) &&
         !touch_normals_anti_parallel(ctx, candidate.normal_a, candidate.normal_b))) {
      continue;
    }
    if (best_of_all && !(candidate.normal_a.dot(candidate.normal_b) < 0.0)) continue;
    if (candidate.gap < 0.0 && !is_penetrating_contact(ctx, c, candidate_ev)) continue;
    if (!found || candidate.gap > out.gap) {
      out = candidate;
      ev = candidate_ev;
      found = true;
    }
    if (!best_of_all) return true;
  }
  return found;
}

}  // namespace

double internal::msms_section_size(const BeamSurface& a, const BeamSurface& b) {
  return std::max({a.section().a(), a.section().b(), b.section().a(), b.section().b()});
}

Eigen::Vector4d internal::msms_column_scaling(const MsmsLocalEvaluation& ev) {
  Vec4 d;
  for (int i = 0; i < 4; ++i) d[i] = 1.0 / std::max(ev.jacobian.col(i).norm(), 1e-300);
  return d;
}

Eigen::Matrix4d internal::msms_hessian_pseudo_inverse(const MsmsLocalEvaluation& ev,
                                                      double drop_threshold, int* dropped) {
  const Vec4 d = msms_column_scaling(ev);
  const Mat4 hs = d.asDiagonal() * ev.hessian * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Mat4> eig(hs);
  Vec4 inverse_lambda;
  int count = 0;
  for (int i = 0; i < 4; ++i) {
    const double lambda = eig.eigenvalues()[i];
    const bool keep = std::abs(lambda) > drop_threshold;
    inverse_lambda[i] = keep ? 1.0 / lambda : 0.0;
    if (!keep) ++count;
  }
  if (dropped != nullptr) *dropped = count;
  const Mat4& v = eig.eigenvectors();
  return d.asDiagonal() * (v * inverse_lambda.asDiagonal() * v.transpose()) * d.asDiagonal();
}

MsmsLocalEvaluation internal::evaluate_msms_local(const BeamSurface& a, const BeamSurface& b,
                                                  const Eigen::Vector4d& c) {
  MsmsLocalEvaluation ev;
  ev.a = a.evaluate(c[0], c[1]);
  ev.b = b.evaluate(c[2], c[3]);
  ev.g = ev.a.position - ev.b.position;
  ev.jacobian.col(0) = ev.a.d_zeta;
  ev.jacobian.col(1) = ev.a.d_theta;
  ev.jacobian.col(2) = -ev.b.d_zeta;
  ev.jacobian.col(3) = -ev.b.d_theta;
  ev.residual = ev.jacobian.transpose() * ev.g;
  ev.hessian = ev.jacobian.transpose() * ev.jacobian;
  const double a_zt = ev.g.dot(ev.a.d_zeta_theta);
  const double b_zt = ev.g.dot(ev.b.d_zeta_theta);
  ev.hessian(0, 1) += a_zt;
  ev.hessian(1, 0) += a_zt;
  ev.hessian(0, 0) += ev.g.dot(ev.a.d_zeta_zeta);
  ev.hessian(1, 1) += ev.g.dot(ev.a.d_theta_theta);
  ev.hessian(2, 2) -= ev.g.dot(ev.b.d_zeta_zeta);
  ev.hessian(2, 3) -= b_zt;
  ev.hessian(3, 2) -= b_zt;
  ev.hessian(3, 3) -= ev.g.dot(ev.b.d_theta_theta);
  return ev;
}

void internal::msms_normal_alignment_system(const BeamSurface& a, const BeamSurface& b,
                                            const Eigen::Vector4d& c, Eigen::Vector4d& residual,
                                            Eigen::Matrix4d& jacobian) {
  const SurfacePoint pa = a.evaluate(c[0], c[1]);
  const SurfacePoint pb = b.evaluate(c[2], c[3]);
  const Vec3 g = pa.position - pb.position;
  const Vec3 m = pb.d_theta.cross(pb.d_zeta);
  const double m_norm = m.norm();
  const Vec3 n = m / m_norm;
  const Mat3 projector = (Mat3::Identity() - n * n.transpose()) / m_norm;
  const Vec3 dn_dzeta =
      projector * (pb.d_zeta_theta.cross(pb.d_zeta) + pb.d_theta.cross(pb.d_zeta_zeta));
  const Vec3 dn_dtheta =
      projector * (pb.d_theta_theta.cross(pb.d_zeta) + pb.d_theta.cross(pb.d_zeta_theta));

  residual << pa.d_zeta.dot(n), pa.d_theta.dot(n), g.dot(pb.d_zeta), g.dot(pb.d_theta);
  jacobian << pa.d_zeta_zeta.dot(n), pa.d_zeta_theta.dot(n), pa.d_zeta.dot(dn_dzeta),
      pa.d_zeta.dot(dn_dtheta), pa.d_zeta_theta.dot(n), pa.d_theta_theta.dot(n),
      pa.d_theta.dot(dn_dzeta), pa.d_theta.dot(dn_dtheta), pa.d_zeta.dot(pb.d_zeta),
      pa.d_theta.dot(pb.d_zeta), -pb.d_zeta.squaredNorm() + g.dot(pb.d_zeta_zeta),
      -pb.d_theta.dot(pb.d_zeta) + g.dot(pb.d_zeta_theta), pa.d_zeta.dot(pb.d_theta),
      pa.d_theta.dot(pb.d_theta), -pb.d_zeta.dot(pb.d_theta) + g.dot(pb.d_zeta_theta),
      -pb.d_theta.squaredNorm() + g.dot(pb.d_theta_theta);
}

namespace {

// θ of the superellipse point whose outward normal is along (dx, dy) (section frame):
// the normal ∝ (sgn x |x|ⁿ⁻¹/aⁿ, sgn y |y|ⁿ⁻¹/bⁿ), and θ = atan2(y/b, x/a).
double support_angle(const SuperellipseSection& section, double dx, double dy) {
  const double p = 1.0 / (section.n() - 1.0);
  const double x = std::copysign(std::pow(section.a() * std::abs(dx), p), dx);
  const double y = std::copysign(std::pow(section.b() * std::abs(dy), p), dy);
  return wrap_angle(std::atan2(y, x));
}

// The chords are parallel for (4.15'): |h_A × h_B| ≤ kCrossingChords |h_A| |h_B|.
bool parallel_chords(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b) {
  const Vec3 half_a = 0.5 * (a.position[1] - a.position[0]);
  const Vec3 half_b = 0.5 * (b.position[1] - b.position[0]);
  return half_a.cross(half_b).squaredNorm() <=
         kCrossingChords * kCrossingChords * half_a.squaredNorm() * half_b.squaredNorm();
}

}  // namespace

Eigen::Vector4d msms_initial_guess(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b) {
  const Vec3 half_a = 0.5 * (a.position[1] - a.position[0]);
  const Vec3 half_b = 0.5 * (b.position[1] - b.position[0]);
  const double aa = half_a.squaredNorm();
  const double bb = half_b.squaredNorm();
  const Eigen::Vector2d st =
      chord_closest_parameters(a.position[0], a.position[1], b.position[0], b.position[1]);
  double s = st[0];
  double t = st[1];
  const auto chord_point = [](const ElementSurfaceNodes& nodes, double zeta) {
    return 0.5 * (1.0 - zeta) * nodes.position[0] + 0.5 * (1.0 + zeta) * nodes.position[1];
  };
  Vec3 direction = chord_point(b, t) - chord_point(a, s);
  const double size = std::max({a.section->a(), a.section->b(), b.section->a(), b.section->b()});
  if (direction.norm() <= 1e-9 * size) {
    direction = half_a.cross(half_b);
    if (direction.norm() <= 1e-12 * std::sqrt(aa * bb)) {
      direction = half_a.unitOrthogonal();
    }
  }
  const BeamSurface surface_a(a);
  const BeamSurface surface_b(b);
  const auto angles = [&](double zeta_a, double zeta_b, const Vec3& v) {
    const Mat3 frame_a = surface_a.interpolated_frame(zeta_a);
    const Mat3 frame_b = surface_b.interpolated_frame(zeta_b);
    return Eigen::Vector2d(
        support_angle(*a.section, frame_a.col(0).dot(v), frame_a.col(1).dot(v)),
        support_angle(*b.section, -frame_b.col(0).dot(v), -frame_b.col(1).dot(v)));
  };
  Eigen::Vector2d theta = angles(s, t, direction);
  // Crossing chords (4.15'): the contact normal is ±m, m = h_A × h_B, on the side of B's
  // chord; the points are the closest points of the chords shifted by the section
  // points facing along ±m, which for straight untwisted elements is the exact
  // solution (the support points are not on the common perpendicular of the axes, and
  // at small crossing angles that shift moves the point far along the axes).
  const Vec3 m = half_a.cross(half_b);
  if (!parallel_chords(a, b)) {
    const double side = m.dot(direction);
    const Vec3 normal = (side < 0.0 ? -1.0 : 1.0) * m.normalized();
    for (int pass = 0; pass < 2; ++pass) {
      theta = angles(s, t, normal);
      const Vec3 offset_a = surface_a.position(s, theta[0]) - chord_point(a, s);
      const Vec3 offset_b = surface_b.position(t, theta[1]) - chord_point(b, t);
      const Eigen::Vector2d shifted =
          chord_closest_parameters(a.position[0] + offset_a, a.position[1] + offset_a,
                                   b.position[0] + offset_b, b.position[1] + offset_b);
      s = shifted[0];
      t = shifted[1];
    }
    theta = angles(s, t, normal);
  }
  return Eigen::Vector4d(s, theta[0], t, theta[1]);
}

double internal::msms_support_angle(const SuperellipseSection& section, double dx, double dy) {
  return support_angle(section, dx, dy);
}

bool internal::msms_point_inside_section(const BeamSurface& surface, double zeta,
                                         const Vec3& point) {
  return inside_section(surface, zeta, point);
}

MsmsLocalSolution solve_msms_local_problem(const ElementSurfaceNodes& a,
                                           const ElementSurfaceNodes& b,
                                           const Eigen::Vector4d& start, bool was_penetrating,
                                           const MsmsLocalOptions& options) {
  return internal::solve_msms_local_problem(BeamSurface(a), BeamSurface(b), start, was_penetrating,
                                            options);
}

namespace {

// A solution that solves the problem: converged, or near_parallel with (4.7) at its
// point and opposed normals (a contact configuration; (4.18)).
bool solved(const MsmsLocalSolution& s) {
  return s.status == LocalStatus::converged ||
         (s.status == LocalStatus::near_parallel && s.residual_converged &&
          s.normal_a.dot(s.normal_b) < 0.0);
}

// Phases 1, 2a and 2b from `start` (header comment).
MsmsLocalSolution solve_by_local_newton(const Context& ctx, const Eigen::Vector4d& start,
                                        bool was_penetrating, MsmsLocalEvaluation& ev) {
  const BeamSurface& a = ctx.a;
  const BeamSurface& b = ctx.b;
  const MsmsLocalOptions& options = ctx.options;
  MsmsLocalSolution out;
  int iterations = 0;
  const bool stale_start =
      !was_penetrating && beyond(start, 1.0 + options.zeta_tolerance + kOutsideMargin);
  const Vec4 guess = wrapped(msms_initial_guess(a.nodes(), b.nodes()));
  const Vec4 first = stale_start ? guess : wrapped(start);
  const bool first_is_guess = (guess - first).cwiseAbs().maxCoeff() <= 1e-12;
  Vec4 c = first;
  PhaseOutcome outcome = was_penetrating
                             ? newton_on_residual(ctx, c, iterations, options.max_iterations, ev)
                             : minimize_distance(ctx, c, iterations, ev);
  // A minimization from a history start that leaves the element is repeated once from
  // the chord guess (4.15'): at small crossing angles a step from a nearby start can
  // run far along the axes although the point is inside.
  if (outcome == PhaseOutcome::escaped && !was_penetrating && !first_is_guess) {
    c = guess;
    outcome = minimize_distance(ctx, c, iterations, ev);
  }
  // A minimization that leaves the element ends there (phase 1 item 6); a
  // continuation that does (phase 2) falls back on the search from scratch (phase 3).
  if (outcome == PhaseOutcome::escaped && !was_penetrating) {
    classify(ctx, c, ev, outcome, out);
    out.iterations = iterations;
    return out;
  }
  if (outcome == PhaseOutcome::converged &&
      (!was_penetrating || -ev.g.dot(BeamSurface::outward_normal(ev.a)) >= 0.0 ||
       is_penetrating_contact(ctx, c, ev))) {
    classify(ctx, c, ev, outcome, out);
    out.iterations = iterations;
    return out;
  }
  if (outcome == PhaseOutcome::intersection || was_penetrating) {
    // Parallel chords (4.15''): the 2-D problem of the sections can have several
    // penetrating roots; eight more starts facing along the directions kπ/4 of A's
    // section, and the root with the least penetration is kept.
    std::array<Vec4, 10> starts;
    starts[0] = first;
    starts[1] = guess;
    int start_count = first_is_guess ? 1 : 2;
    const bool parallel_scratch = parallel_chords(a.nodes(), b.nodes());
    if (parallel_scratch) {
      const Mat3 frame_a = a.interpolated_frame(guess[0]);
      const Mat3 frame_b = b.interpolated_frame(guess[2]);
      for (int k = 0; k < 8; ++k) {
        const double angle = 0.25 * std::numbers::pi * k;
        const Vec3 v = std::cos(angle) * frame_a.col(0) + std::sin(angle) * frame_a.col(1);
        starts[start_count++] = Vec4(
            guess[0], support_angle(a.section(), frame_a.col(0).dot(v), frame_a.col(1).dot(v)),
            guess[2], support_angle(b.section(), -frame_b.col(0).dot(v), -frame_b.col(1).dot(v)));
      }
    }
    if (saddle_search_from_scratch(ctx, starts.data(), start_count, parallel_scratch, out,
                                   iterations, ev)) {
      out.iterations = iterations;
      return out;
    }
  }
  ev = evaluate_msms_local(a, b, c);
  classify(ctx, c, ev, outcome, out);
  out.iterations = iterations;
  return out;
}

// Phase 2c: the Newton polish from the global minimizer of (4.22); false if it finds
// no classified point.
bool polish_global_start(const Context& ctx, const MsmsGlobalStart& global,
                         MsmsLocalSolution& candidate, int& iterations, MsmsLocalEvaluation& ev) {
  Vec4 c = global.c;
  if (global.signed_distance >= 0.0) {
    const PhaseOutcome outcome = minimize_distance(ctx, c, iterations, ev);
    if (outcome != PhaseOutcome::intersection) {
      classify(ctx, c, ev, outcome, candidate);
      return true;
    }
    c = global.c;
  }
  return saddle_search_from_scratch(ctx, &c, 1, false, candidate, iterations, ev);
}

}  // namespace

MsmsLocalSolution internal::solve_msms_local_problem(const BeamSurface& a, const BeamSurface& b,
                                                     const Eigen::Vector4d& start,
                                                     bool was_penetrating,
                                                     const MsmsLocalOptions& options,
                                                     MsmsLocalEvaluation* final_evaluation) {
  const Context ctx{a, b, options, section_size(a, b)};
  MsmsLocalEvaluation local_ev;
  MsmsLocalEvaluation& ev = final_evaluation != nullptr ? *final_evaluation : local_ev;
  MsmsLocalSolution out = solve_by_local_newton(ctx, start, was_penetrating, ev);
  if (!options.global_fallback || was_penetrating ||
      !needs_msms_global_search(a.nodes(), b.nodes(), out)) {
    return out;
  }
  out.global_search = true;
  BoxMinimizerOptions search;
  search.global_evaluations = options.global_evaluations;
  search.local_evaluations = options.global_evaluations / 2;
  const MsmsGlobalStart global = msms_global_start(a, b, 1.0 + options.zeta_tolerance, search);
  if (!global.found) return out;
  MsmsLocalSolution candidate;
  MsmsLocalEvaluation candidate_ev;
  int iterations = 0;
  const bool classified = polish_global_start(ctx, global, candidate, iterations, candidate_ev);
  if (classified && solved(candidate) && !solved(out)) {
    candidate.iterations = out.iterations + iterations;
    candidate.global_search = true;
    candidate.global_search_recovered = true;
    ev = candidate_ev;
    return candidate;
  }
  out.iterations += iterations;
  return out;
}

}  // namespace bc
