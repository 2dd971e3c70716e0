// Multi-point MS-MS for near-parallel pairs (docs/formulation.md (5.11)–(5.16)); see
// msms_multi_point.hpp.
#include "formulations/msms/msms_multi_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "formulations/msms/msms_global_search.hpp"
#include "formulations/msms/msms_local_problem_internal.hpp"

namespace bc {

using internal::MsmsLocalEvaluation;

namespace {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kMaxZetaStep = 0.5;
constexpr double kMaxThetaStep = 0.5;  // rad
constexpr double kZetaEscape = 4.0;    // |ζ_B| beyond this: the point has left B
constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;
constexpr int kPolishIterations = 3;
constexpr double kSingularStep = 1e-10;  // σ/σ_max below this: a singular direction
constexpr int kRingSamples = 32;         // θ_A samples of the sampled start (5.13a)
constexpr int kGoldenSteps = 40;         // golden-section steps refining the best sample

// Offsets of the end-node displacement DOFs in the pair layout (msms_pair_kernel.hpp):
// u_A1, u_A2, u_B1, u_B2.
constexpr int kDisplacementOffset[4] = {0, 6, 12, 18};

double degrees_to_radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// x = sin² of the chord angle = 1 − q, q = N²/(P Q), N = h_A·h_B, P = |h_A|², Q = |h_B|²,
// with its gradient and Hessian over (h_A, h_B) (6 variables).
struct ChordAngle {
  double x = 0.0;
  Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();
};

ChordAngle chord_angle(const Vec3& ha, const Vec3& hb, bool with_hessian) {
  ChordAngle out;
  const double n = ha.dot(hb);
  const double p = ha.squaredNorm();
  const double q = hb.squaredNorm();
  out.x = std::max(0.0, 1.0 - n * n / (p * q));
  // ∂q/∂h_A = a u, ∂q/∂h_B = a v with a = 2N/(PQ), u = h_B − (N/P) h_A, v = h_A − (N/Q) h_B.
  const double a = 2.0 * n / (p * q);
  const Vec3 u = hb - (n / p) * ha;
  const Vec3 v = ha - (n / q) * hb;
  out.gradient.head<3>() = -a * u;
  out.gradient.tail<3>() = -a * v;
  if (!with_hessian) return out;
  const Mat3 identity = Mat3::Identity();
  const Vec3 da_dha = (2.0 / (p * q)) * (hb - (2.0 * n / p) * ha);
  const Vec3 da_dhb = (2.0 / (p * q)) * (ha - (2.0 * n / q) * hb);
  const Mat3 du_dha =
      -(ha * hb.transpose()) / p - (n / p) * identity + (2.0 * n / (p * p)) * (ha * ha.transpose());
  const Mat3 du_dhb = identity - (ha * ha.transpose()) / p;
  const Mat3 dv_dhb =
      -(hb * ha.transpose()) / q - (n / q) * identity + (2.0 * n / (q * q)) * (hb * hb.transpose());
  Eigen::Matrix<double, 6, 6> hq;
  hq.topLeftCorner<3, 3>() = u * da_dha.transpose() + a * du_dha;
  hq.topRightCorner<3, 3>() = u * da_dhb.transpose() + a * du_dhb;
  hq.bottomRightCorner<3, 3>() = v * da_dhb.transpose() + a * dv_dhb;
  hq.bottomLeftCorner<3, 3>() = hq.topRightCorner<3, 3>().transpose();
  // Exact symmetry (the blocks are symmetric up to round-off).
  out.hessian = -0.5 * (hq + hq.transpose());
  return out;
}

// S(t) = 10t³ − 15t⁴ + 6t⁵ and its first two derivatives (C² at t = 0 and t = 1).
struct Smoothstep {
  double value, first, second;
};
Smoothstep smootherstep(double t) {
  return {t * t * t * (10.0 + t * (-15.0 + 6.0 * t)), 30.0 * t * t * (1.0 - t) * (1.0 - t),
          60.0 * t * (1.0 - t) * (1.0 - 2.0 * t)};
}

Vec3 chord_point(const ElementSurfaceNodes& nodes, double zeta) {
  return 0.5 * (1.0 - zeta) * nodes.position[0] + 0.5 * (1.0 + zeta) * nodes.position[1];
}

struct RingContext {
  const BeamSurface& a;
  const BeamSurface& b;
  const MsmsLocalOptions& options;
  double section_size;  // ℓ
};

double residual_tolerance(const RingContext& ctx, const MsmsLocalEvaluation& ev) {
  return std::max(ctx.options.tolerance * ctx.section_size,
                  64.0 * kEps * (ev.a.position.norm() + ev.b.position.norm()));
}

// max_i |D r|_i over the N free coordinates, the last N of c (4.7): θ_A, ζ_B, θ_B of a
// ring point (N = 3), ζ_B, θ_B of a face point (N = 2).
template <int N = 3>
double scaled_free_residual(const MsmsLocalEvaluation& ev) {
  return internal::msms_column_scaling(ev)
      .tail<N>()
      .cwiseProduct(ev.residual.tail<N>())
      .cwiseAbs()
      .maxCoeff();
}

// The free block of H in the scaled form of (4.6): D_y H_yy D_y, with D_y.
template <int N>
struct ScaledFreeHessian {
  Eigen::Matrix<double, N, 1> d;
  Eigen::Matrix<double, N, N> hs;
};
template <int N = 3>
ScaledFreeHessian<N> scaled_free_hessian(const MsmsLocalEvaluation& ev) {
  ScaledFreeHessian<N> out;
  out.d = internal::msms_column_scaling(ev).tail<N>();
  out.hs = out.d.asDiagonal() * ev.hessian.bottomRightCorner<N, N>() * out.d.asDiagonal();
  return out;
}

// The kernels' outputs before a point is solved: no energy, force, moment or tangent.
void clear_response(MsmsPairResult& out) {
  out.energy = 0.0;
  out.force_on_a.setZero();
  out.moment_on_a_about_axis_point.setZero();
  out.tangent.setZero();
  out.residual.setZero();
}

Vec3 bounded_step(const Vec3& step) {
  const double ratio = std::max({1.0, std::abs(step[1]) / kMaxZetaStep,
                                 std::max(std::abs(step[0]), std::abs(step[2])) / kMaxThetaStep});
  return step / ratio;
}

Vec4 with_free(const Vec4& c, const Vec3& y) { return Vec4(c[0], y[0], y[1], y[2]); }

Vec4 wrapped(Vec4 c) {
  c[1] = wrap_angle(c[1]);
  c[3] = wrap_angle(c[3]);
  return c;
}

enum class RingOutcome { converged, escaped, failed };

// The normal-alignment system (4.12) without its ζ_A row and column: rows
// [Γ_A,θ·n_B, g·Γ_B,ζ, g·Γ_B,θ] over y, by Newton with backtracking on ½|S e|² (as step
// 2b of the single point, (4.13)–(4.14)).
RingOutcome solve_ring_alignment(const RingContext& ctx, Vec4& c, int& iterations) {
  Vec4 e4;
  Mat4 j4;
  Vec4 e_trial;
  Mat4 j_trial;
  for (int it = 0;; ++it) {
    internal::msms_normal_alignment_system(ctx.a, ctx.b, c, e4, j4);
    if (!e4.allFinite() || !j4.allFinite()) return RingOutcome::failed;
    const SurfacePoint pa = ctx.a.evaluate(c[0], c[1]);
    const SurfacePoint pb = ctx.b.evaluate(c[2], c[3]);
    const Vec3 scaling(ctx.section_size / pa.d_theta.norm(), 1.0 / pb.d_zeta.norm(),
                       1.0 / pb.d_theta.norm());
    const Vec3 scaled = scaling.cwiseProduct(e4.tail<3>());
    if (scaled.cwiseAbs().maxCoeff() <= ctx.options.tolerance * ctx.section_size) {
      return RingOutcome::converged;
    }
    // (4.7) itself, the test the point is classified by: at a small gap it is met long
    // before the alignment rows (which lack the factor |g|) are, e.g. along a flat face
    // (n ≫ 2), where their root is of high multiplicity and Newton crawls.
    const MsmsLocalEvaluation ev = internal::evaluate_msms_local(ctx.a, ctx.b, c);
    if (ev.g.norm() > ctx.options.intersection_tolerance * ctx.section_size &&
        scaled_free_residual(ev) <= residual_tolerance(ctx, ev)) {
      return RingOutcome::converged;
    }
    if (it >= ctx.options.max_iterations) return RingOutcome::failed;
    if (std::abs(c[2]) > kZetaEscape) return RingOutcome::escaped;
    const Mat3 jacobian = scaling.asDiagonal() * j4.bottomRightCorner<3, 3>();
    Eigen::JacobiSVD<Mat3> svd(jacobian, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd.setThreshold(kSingularStep);
    const Vec3 step = bounded_step(-svd.solve(scaled));
    if (!step.allFinite()) return RingOutcome::failed;
    const double merit = 0.5 * scaled.squaredNorm();
    const double noise =
        8.0 * kEps *
        (std::sqrt(2.0 * merit) * (ctx.section_size + pa.position.norm() + pb.position.norm()) +
         merit);
    double t = 1.0;
    bool accepted = 2.0 * merit <= noise;
    for (int k = 0; !accepted && k < kMaxBacktracks; ++k, t *= 0.5) {
      internal::msms_normal_alignment_system(ctx.a, ctx.b, with_free(c, c.tail<3>() + t * step),
                                             e_trial, j_trial);
      const double trial = 0.5 * scaling.cwiseProduct(e_trial.tail<3>()).squaredNorm();
      if (std::isfinite(trial) && trial <= merit * (1.0 - 2.0 * kArmijo * t) + noise) {
        accepted = true;
        break;
      }
    }
    if (!accepted) return RingOutcome::failed;
    c = wrapped(with_free(c, c.tail<3>() + t * step));
    ++iterations;
  }
}

// Newton on the free residual r_y with the free Hessian block, kept only while it
// reduces the scaled residual: the alignment root is polished to (4.7) at round-off.
void polish_ring(const RingContext& ctx, Vec4& c, int& iterations, MsmsLocalEvaluation& ev) {
  ev = internal::evaluate_msms_local(ctx.a, ctx.b, c);
  for (int it = 0; it < kPolishIterations; ++it) {
    const double current = scaled_free_residual(ev);
    if (!(current > residual_tolerance(ctx, ev))) return;
    const ScaledFreeHessian<3> h = scaled_free_hessian(ev);
    const Vec3 step = bounded_step(
        -h.d.cwiseProduct(h.hs.fullPivLu().solve(h.d.cwiseProduct(ev.residual.tail<3>()))));
    if (!step.allFinite()) return;
    const Vec4 trial = wrapped(with_free(c, c.tail<3>() + step));
    const MsmsLocalEvaluation trial_ev = internal::evaluate_msms_local(ctx.a, ctx.b, trial);
    if (!(scaled_free_residual(trial_ev) < current)) return;
    c = trial;
    ev = trial_ev;
    ++iterations;
  }
}

// Classification of a ring point (5.13): as the single point's (4.17)–(4.18) on the three
// free coordinates, with ζ_B ∈ [−1, 1) as "inside".
void classify_ring(const RingContext& ctx, const Vec4& c, const MsmsLocalEvaluation& ev,
                   RingOutcome outcome, MsmsLocalSolution& out) {
  out.c = c;
  out.point_a = ev.a.position;
  out.point_b = ev.b.position;
  out.normal_a = BeamSurface::outward_normal(ev.a);
  out.normal_b = BeamSurface::outward_normal(ev.b);
  // g ⟂ B's surface at a ring point (not ⟂ A's: ζ_A is held), so the gap is taken along
  // B's normal, s = g·n_B, |s| = |g| (5.13).
  out.gap = ev.g.dot(out.normal_b);
  const double g_norm = ev.g.norm();
  out.normal = g_norm > 0.0 ? Vec3((out.gap >= 0.0 ? 1.0 : -1.0) * ev.g / g_norm) : -out.normal_a;
  const Vec3 lambda =
      Eigen::SelfAdjointEigenSolver<Mat3>(scaled_free_hessian(ev).hs, Eigen::EigenvaluesOnly)
          .eigenvalues();
  const double reference = std::max(g_norm / ctx.section_size, 1e-300);
  out.near_parallel_measure = lambda.cwiseAbs().minCoeff() / reference;
  out.negative_hessian_eigenvalues = static_cast<int>((lambda.array() < 0.0).count());

  const bool all_finite = ev.g.allFinite() && ev.hessian.allFinite() && out.normal_a.allFinite() &&
                          out.normal_b.allFinite() && std::isfinite(out.near_parallel_measure);
  out.residual_converged = all_finite && scaled_free_residual(ev) <= residual_tolerance(ctx, ev);
  const bool inside = c[2] >= -1.0 && c[2] < 1.0;
  const bool tiny_gap = g_norm <= ctx.options.intersection_tolerance * ctx.section_size;
  const bool anti_parallel =
      1.0 + out.normal_a.dot(out.normal_b) <= std::max(ctx.options.tolerance, 4.0 * kEps);
  const bool opposed = out.normal_a.dot(out.normal_b) < 0.0;
  if (!all_finite) {
    out.status = LocalStatus::not_converged;
  } else if (outcome == RingOutcome::escaped || !inside) {
    out.status = LocalStatus::outside_element;
  } else if (tiny_gap && (!anti_parallel || !out.residual_converged)) {
    out.status = LocalStatus::intersection_root;
  } else if (!tiny_gap && out.near_parallel_measure <= ctx.options.near_parallel_tolerance) {
    out.status = LocalStatus::near_parallel;
  } else if (!out.residual_converged) {
    out.status = LocalStatus::not_converged;
  } else if (!opposed) {
    out.status = LocalStatus::normals_not_opposed;
  } else {
    out.status = LocalStatus::converged;
  }
  const bool solved = out.status == LocalStatus::converged ||
                      (out.status == LocalStatus::near_parallel && out.residual_converged);
  // A penetration must pass (4.11): the point of one surface inside the other's section.
  const bool plausible = out.gap >= 0.0 ||
                         internal::msms_point_inside_section(ctx.a, c[0], ev.b.position) ||
                         internal::msms_point_inside_section(ctx.b, c[2], ev.a.position);
  out.in_contact = out.gap < 0.0 && inside && opposed && solved && plausible;
}

bool usable(const MsmsLocalSolution& s) {
  return s.status == LocalStatus::converged || s.status == LocalStatus::outside_element ||
         s.status == LocalStatus::normals_not_opposed ||
         (s.status == LocalStatus::near_parallel && s.residual_converged);
}

// The sampled start (5.13a), for where Newton from the history and chord starts fails
// (a flat face, n ≫ 2, tilted against a flat face: the deepest point is at the end of the
// flat, and Newton crawls along it): the signed distance φ(θ_A) of A's ring point to B
// (project_on_surface, (4.23)) sampled at kRingSamples angles, the best sample refined by
// golden section between its neighbours, and its projection on B as [ζ_B, θ_B].
Vec4 sampled_ring_start(const RingContext& ctx, double zeta_a) {
  const double limit = 1.0 + kMaxZetaStep;
  const auto phi = [&](double theta) {
    return project_on_surface(ctx.b, ctx.a.position(zeta_a, theta), limit).signed_distance;
  };
  const double spacing = 2.0 * std::numbers::pi / kRingSamples;
  int best = 0;
  double best_value = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kRingSamples; ++k) {
    const double value = phi(k * spacing);
    if (value < best_value) {
      best_value = value;
      best = k;
    }
  }
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double low = (best - 1) * spacing;
  double high = (best + 1) * spacing;
  double x1 = high - golden * (high - low);
  double x2 = low + golden * (high - low);
  double f1 = phi(x1);
  double f2 = phi(x2);
  for (int it = 0; it < kGoldenSteps; ++it) {
    if (f1 <= f2) {
      high = x2;
      x2 = x1;
      f2 = f1;
      x1 = high - golden * (high - low);
      f1 = phi(x1);
    } else {
      low = x1;
      x1 = x2;
      f1 = f2;
      x2 = low + golden * (high - low);
      f2 = phi(x2);
    }
  }
  const double theta_a = f1 <= f2 ? x1 : x2;
  const SurfaceProjection projection =
      project_on_surface(ctx.b, ctx.a.position(zeta_a, theta_a), limit);
  return wrapped(Vec4(zeta_a, theta_a, projection.zeta, projection.theta));
}

MsmsLocalSolution solve_ring(const RingContext& ctx, double zeta_a, const Vec4& start,
                             MsmsLocalEvaluation& ev) {
  const Vec4 guess = wrapped(msms_ring_initial_guess(ctx.a.nodes(), ctx.b.nodes(), zeta_a));
  Vec4 first = start;
  first[0] = zeta_a;
  const bool start_usable = first.allFinite() && std::abs(first[2]) <= 1.0 + kMaxZetaStep;
  MsmsLocalSolution out;
  int iterations = 0;
  // Starts: the history (if usable), the chord guess, the sampled start.
  const int start_count = start_usable ? 3 : 2;
  for (int k = 0; k < start_count; ++k) {
    const int kind = start_usable ? k : k + 1;
    Vec4 c = kind == 0 ? wrapped(first) : (kind == 1 ? guess : sampled_ring_start(ctx, zeta_a));
    const RingOutcome outcome = solve_ring_alignment(ctx, c, iterations);
    polish_ring(ctx, c, iterations, ev);
    classify_ring(ctx, c, ev, outcome, out);
    // A penetration that fails (4.11) is a far-side root: try the other start.
    const bool far_side = out.gap < 0.0 && out.status == LocalStatus::converged && !out.in_contact;
    if (usable(out) && !far_side) break;
  }
  out.iterations = iterations;
  return out;
}

}  // namespace

MsmsBlend msms_multi_point_blend(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                 const MsmsMultiPointOptions& options, bool with_hessian) {
  MsmsBlend blend;
  if (!options.enabled()) return blend;
  const Vec3 ha = 0.5 * (a.position[1] - a.position[0]);
  const Vec3 hb = 0.5 * (b.position[1] - b.position[0]);
  const ChordAngle angle = chord_angle(ha, hb, with_hessian);
  const double x_full = std::pow(std::sin(degrees_to_radians(options.full_angle_deg)), 2);
  const double x_off = std::pow(std::sin(degrees_to_radians(options.off_angle_deg)), 2);
  const double width = x_off - x_full;
  const double t = std::clamp((x_off - angle.x) / width, 0.0, 1.0);
  const Smoothstep s = smootherstep(t);
  blend.weight = s.value;
  if (!blend.blending()) return blend;
  // λ = S(t(x)), dt/dx = −1/width; h_A = (x_A2 − x_A1)/2, h_B likewise.
  const double dl_dx = -s.first / width;
  const double d2l_dx2 = s.second / (width * width);
  Eigen::Matrix<double, 24, 6> map = Eigen::Matrix<double, 24, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    map(kDisplacementOffset[0] + i, i) = -0.5;
    map(kDisplacementOffset[1] + i, i) = 0.5;
    map(kDisplacementOffset[2] + i, 3 + i) = -0.5;
    map(kDisplacementOffset[3] + i, 3 + i) = 0.5;
  }
  blend.gradient = map * (dl_dx * angle.gradient);
  if (!with_hessian) return blend;
  const Eigen::Matrix<double, 6, 6> h6 =
      d2l_dx2 * angle.gradient * angle.gradient.transpose() + dl_dx * angle.hessian;
  blend.hessian = map * h6 * map.transpose();
  return blend;
}

Eigen::Vector4d msms_ring_initial_guess(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                        double zeta_a) {
  const Vec3 x = chord_point(a, zeta_a);
  const Vec3 mid_b = 0.5 * (b.position[0] + b.position[1]);
  const Vec3 hb = 0.5 * (b.position[1] - b.position[0]);
  const double zeta_b = (x - mid_b).dot(hb) / hb.squaredNorm();
  Vec3 direction = (mid_b + zeta_b * hb) - x;
  const double size = std::max({a.section->a(), a.section->b(), b.section->a(), b.section->b()});
  if (direction.norm() <= 1e-9 * size) {
    const Vec3 ha = 0.5 * (a.position[1] - a.position[0]);
    direction = ha.cross(hb);
    if (direction.norm() <= 1e-12 * ha.norm() * hb.norm()) direction = ha.unitOrthogonal();
  }
  const BeamSurface surface_a(a);
  const BeamSurface surface_b(b);
  const Mat3 frame_a = surface_a.interpolated_frame(zeta_a);
  const Mat3 frame_b = surface_b.interpolated_frame(zeta_b);
  return Eigen::Vector4d(zeta_a,
                         internal::msms_support_angle(*a.section, frame_a.col(0).dot(direction),
                                                      frame_a.col(1).dot(direction)),
                         zeta_b,
                         internal::msms_support_angle(*b.section, -frame_b.col(0).dot(direction),
                                                      -frame_b.col(1).dot(direction)));
}

MsmsLocalSolution solve_msms_ring_point(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                        double zeta_a, const Eigen::Vector4d& start,
                                        const MsmsLocalOptions& options) {
  const BeamSurface surface_a(a);
  const BeamSurface surface_b(b);
  const RingContext ctx{surface_a, surface_b, options,
                        internal::msms_section_size(surface_a, surface_b)};
  MsmsLocalEvaluation ev;
  return solve_ring(ctx, zeta_a, start, ev);
}

void msms_ring_pair_kernel(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                           double penalty, double zeta_a, const Eigen::Vector4d& start,
                           const MsmsLocalOptions& options, bool with_tangent,
                           MsmsPairResult& out) {
  const BeamSurface surface_a(a);
  const BeamSurface surface_b(b);
  const RingContext ctx{surface_a, surface_b, options,
                        internal::msms_section_size(surface_a, surface_b)};
  MsmsLocalEvaluation ev;
  out.local = solve_ring(ctx, zeta_a, start, ev);
  out.active = out.local.in_contact;
  clear_response(out);
  if (!out.active) return;
  // (5.14): ∂y*/∂d = −H_yy⁻¹ F_yd, ζ_A held; H⁻¹ of (5.3) becomes H_yy⁻¹ embedded with
  // zeros in the ζ_A row and column. A near_parallel ring point (flat face on flat face)
  // drops the singular directions of D H_yy D as (5.7) does.
  Mat4 h_inverse = Mat4::Zero();
  if (with_tangent) {
    const ScaledFreeHessian<3> h = scaled_free_hessian(ev);
    Mat3 hs_inverse;
    if (out.local.status == LocalStatus::near_parallel) {
      const Eigen::SelfAdjointEigenSolver<Mat3> eigen(h.hs);
      const double drop =
          options.near_parallel_tolerance * std::max(ev.g.norm() / ctx.section_size, 1e-300);
      Vec3 inverse_values = Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        const double value = eigen.eigenvalues()[k];
        if (std::abs(value) > drop) inverse_values[k] = 1.0 / value;
      }
      hs_inverse =
          eigen.eigenvectors() * inverse_values.asDiagonal() * eigen.eigenvectors().transpose();
    } else {
      hs_inverse = h.hs.fullPivLu().inverse();
    }
    h_inverse.bottomRightCorner<3, 3>() = h.d.asDiagonal() * hs_inverse * h.d.asDiagonal();
  }
  internal::msms_penalty_response(surface_a, surface_b, ev, penalty, h_inverse, with_tangent,
                                  out.residual, out.tangent, out.energy, out.force_on_a,
                                  out.moment_on_a_about_axis_point);
}

namespace {

// Newton on the two free coordinates y = [ζ_B, θ_B] of a face point (5.17): the
// projection of the fixed point Γ_A(ζ_a, θ_a) on B's surface, r_y = 0 with the free
// block of H, each step bounded and kept only while it reduces the scaled residual.
bool polish_face_point(const RingContext& ctx, Vec4& c, int& iterations, MsmsLocalEvaluation& ev) {
  ev = internal::evaluate_msms_local(ctx.a, ctx.b, c);
  const auto scaled_residual = scaled_free_residual<2>;
  for (int it = 0; it < ctx.options.max_iterations; ++it) {
    const double current = scaled_residual(ev);
    if (!std::isfinite(current)) return false;
    if (current <= residual_tolerance(ctx, ev)) return true;
    const ScaledFreeHessian<2> h = scaled_free_hessian<2>(ev);
    Eigen::Vector2d step =
        -h.d.cwiseProduct(h.hs.fullPivLu().solve(h.d.cwiseProduct(ev.residual.tail<2>())));
    const double ratio =
        std::max({1.0, std::abs(step[0]) / kMaxZetaStep, std::abs(step[1]) / kMaxThetaStep});
    step /= ratio;
    if (!step.allFinite()) return false;
    bool accepted = false;
    double t = 1.0;
    for (int k = 0; k < kMaxBacktracks; ++k, t *= 0.5) {
      Vec4 trial = c;
      trial.tail<2>() += t * step;
      trial = wrapped(trial);
      const MsmsLocalEvaluation trial_ev = internal::evaluate_msms_local(ctx.a, ctx.b, trial);
      if (scaled_residual(trial_ev) < current) {
        c = trial;
        ev = trial_ev;
        accepted = true;
        break;
      }
    }
    ++iterations;
    if (!accepted) return scaled_residual(ev) <= residual_tolerance(ctx, ev);
    if (std::abs(c[2]) > kZetaEscape) return false;
  }
  return scaled_residual(ev) <= residual_tolerance(ctx, ev);
}

MsmsLocalSolution solve_face_point(const RingContext& ctx, double zeta_a, double theta_a,
                                   const Vec4& start, bool start_valid, MsmsLocalEvaluation& ev) {
  MsmsLocalSolution out;
  Vec4 c;
  if (start_valid && start.allFinite() && std::abs(start[2]) <= 1.0 + kMaxZetaStep) {
    c = Vec4(zeta_a, theta_a, start[2], start[3]);
  } else {
    const SurfaceProjection projection =
        project_on_surface(ctx.b, ctx.a.position(zeta_a, theta_a), 1.0 + kMaxZetaStep);
    c = Vec4(zeta_a, theta_a, projection.zeta, projection.theta);
  }
  c = wrapped(c);
  int iterations = 0;
  const bool solved = polish_face_point(ctx, c, iterations, ev);
  out.c = c;
  out.iterations = iterations;
  out.point_a = ev.a.position;
  out.point_b = ev.b.position;
  out.normal_a = BeamSurface::outward_normal(ev.a);
  out.normal_b = BeamSurface::outward_normal(ev.b);
  out.gap = ev.g.dot(out.normal_b);
  const double g_norm = ev.g.norm();
  out.normal = g_norm > 0.0 ? Vec3((out.gap >= 0.0 ? 1.0 : -1.0) * ev.g / g_norm) : -out.normal_a;
  const Eigen::Vector2d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(
                                     scaled_free_hessian<2>(ev).hs, Eigen::EigenvaluesOnly)
                                     .eigenvalues();
  out.negative_hessian_eigenvalues = static_cast<int>((lambda.array() < 0.0).count());
  out.near_parallel_measure =
      lambda.cwiseAbs().minCoeff() / std::max(ev.g.norm() / ctx.section_size, 1e-300);
  out.residual_converged = solved && ev.g.allFinite() && out.normal_b.allFinite();
  const bool inside = c[2] >= -1.0 && c[2] < 1.0;
  if (!out.residual_converged || out.negative_hessian_eigenvalues > 0) {
    out.status = LocalStatus::not_converged;
  } else if (!inside) {
    out.status = LocalStatus::outside_element;
  } else {
    out.status = LocalStatus::converged;
  }
  out.in_contact = out.status == LocalStatus::converged && out.gap < 0.0 &&
                   internal::msms_point_inside_section(ctx.b, c[2], ev.a.position);
  return out;
}

}  // namespace

double msms_face_point_theta(int j, int points) {
  return 2.0 * std::numbers::pi * (j + 0.5) / points;
}

std::vector<double> msms_face_point_weights(const SuperellipseSection& section, int points) {
  std::vector<double> weights(points);
  double perimeter = 0.0;
  for (int j = 0; j < points; ++j) {
    weights[j] = section.point(msms_face_point_theta(j, points)).c1.norm();
    perimeter += weights[j];
  }
  for (double& weight : weights) weight *= 4.0 / perimeter;
  return weights;
}

void msms_face_point_kernel(const BeamSurface& a, const BeamSurface& b, double penalty,
                            double zeta_a, double theta_a, const Eigen::Vector4d& start,
                            bool start_valid, const MsmsLocalOptions& options, bool with_tangent,
                            MsmsPairResult& out) {
  const RingContext ctx{a, b, options, internal::msms_section_size(a, b)};
  MsmsLocalEvaluation ev;
  out.local = solve_face_point(ctx, zeta_a, theta_a, start, start_valid, ev);
  out.active = out.local.in_contact;
  clear_response(out);
  if (!out.active) return;
  // (5.14) with only [ζ_B, θ_B] free.
  Mat4 h_inverse = Mat4::Zero();
  if (with_tangent) {
    const ScaledFreeHessian<2> h = scaled_free_hessian<2>(ev);
    h_inverse.bottomRightCorner<2, 2>() = h.d.asDiagonal() * h.hs.inverse() * h.d.asDiagonal();
  }
  internal::msms_penalty_response(a, b, ev, penalty, h_inverse, with_tangent, out.residual,
                                  out.tangent, out.energy, out.force_on_a,
                                  out.moment_on_a_about_axis_point);
}

void msms_face_point_kernel(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                            double penalty, double zeta_a, double theta_a,
                            const Eigen::Vector4d& start, bool start_valid,
                            const MsmsLocalOptions& options, bool with_tangent,
                            MsmsPairResult& out) {
  msms_face_point_kernel(BeamSurface(a), BeamSurface(b), penalty, zeta_a, theta_a, start,
                         start_valid, options, with_tangent, out);
}

void scale_into_blend(double share, const MsmsPairVector& share_gradient,
                      const MsmsPairMatrix& share_hessian, bool with_tangent, MsmsPairResult& out) {
  const double energy = out.energy;
  if (with_tangent) {
    out.tangent = share * out.tangent + share_gradient * out.residual.transpose() +
                  out.residual * share_gradient.transpose() + energy * share_hessian;
  }
  out.residual = share * out.residual + energy * share_gradient;
  out.energy = share * energy;
  out.force_on_a *= share;
  out.moment_on_a_about_axis_point *= share;
}

}  // namespace bc
