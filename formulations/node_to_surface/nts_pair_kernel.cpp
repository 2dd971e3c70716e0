// Node-to-surface pair kernel (docs/formulation.md §11, (11.1)–(11.14)); see
// nts_pair_kernel.hpp.
#include "formulations/node_to_surface/nts_pair_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace bc {
namespace {

constexpr double kPi = std::numbers::pi;
// Relative slack of the enclosure radii (11.8): the distance to the chord carries a
// round-off of a few ε_mach of the coordinates; 1e-9 keeps the test conservative.
constexpr double kEnclosureSlack = 1e-9;
// A start from a separated history beyond |ζ| = 1 + band + this is stale (as MS-MS, §4
// "Start"): the extended surface of a twisted element has far-away local minima.
constexpr double kStaleHistoryMargin = 0.25;
// Newton's step on the Legendre recurrence for the Gauss nodes: stop below this |Δx|.
constexpr double kGaussNodeTolerance = 1e-15;
constexpr int kGaussMaxIterations = 100;
// Positions sampled around the master section to test whether a new point inside it could
// be nearer to another face than to the root found: 16 (spacing π/8) sees every face of a
// near-rectangle (two samples per face and its corners) at a cost of ~16 position
// evaluations, far less than restarting the projection from every face.
constexpr int kSectionSamples = 16;

// P_n(x) and P_n'(x) by the three-term recurrence.
std::pair<double, double> legendre(int n, double x) {
  double p0 = 1.0, p1 = x;
  if (n == 0) return {1.0, 0.0};
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return {p1, n * (x * p1 - p0) / (x * x - 1.0)};
}

// The nearest converged root wins when the start had no history and landed inside.
bool better(const NtsProjection& candidate, const NtsProjection& best) {
  return candidate.status == LocalStatus::converged && candidate.distance < best.distance;
}

ElementSurfaceNodes converged_nodes(const NtsElement& element) {
  ElementSurfaceNodes nodes = element.nodes;
  nodes.position = element.position_converged;
  nodes.alpha = {Vec3::Zero(), Vec3::Zero()};
  return nodes;
}

// Residual and tangent of one active point (11.11)–(11.14).
void evaluate_active_point(const BeamSurface& slave, const BeamSurface& master,
                           const SurfacePoint& slave_point, double penalty, bool with_tangent,
                           NtsActivePoint& out) {
  const NtsProjection& projection = out.projection;
  const SurfacePoint& q = projection.master;
  const Vec3 e = out.slave_point - q.position;
  const double scale = penalty * out.area;
  Eigen::Matrix<double, 3, kNtsPairDofs> de;
  de.leftCols<12>() = slave.dof_jacobian(slave_point);
  de.rightCols<12>() = -master.dof_jacobian(q);
  out.energy = 0.5 * scale * e.squaredNorm();
  out.residual.noalias() = scale * (de.transpose() * e);
  out.force_on_slave = -scale * e;
  if (!with_tangent) return;

  // F_cd = ∂r/∂d with r = −G_Mᵀ e (2×24), (11.13).
  Eigen::Matrix<double, 2, kNtsPairDofs> f_cd;
  f_cd.row(0).noalias() = -q.d_zeta.transpose() * de;
  f_cd.row(1).noalias() = -q.d_theta.transpose() * de;
  f_cd.block<2, 12>(0, 12) += master.contracted_mixed_hessian(q, -e);
  // H⁻¹ = D (D H D)⁻¹ D; D H D is well conditioned at an active point (its smaller
  // eigenvalue is above the near_parallel threshold), so the closed-form 2×2 inverse is
  // accurate.
  const Eigen::Vector2d& d = projection.scaling;
  const Eigen::Matrix2d hs = d.asDiagonal() * projection.hessian * d.asDiagonal();
  const double det = hs(0, 0) * hs(1, 1) - hs(0, 1) * hs(1, 0);
  Eigen::Matrix2d hs_inverse;
  hs_inverse << hs(1, 1), -hs(0, 1), -hs(1, 0), hs(0, 0);
  hs_inverse /= det;
  const Eigen::Matrix2d h_inverse = d.asDiagonal() * hs_inverse * d.asDiagonal();

  // K = [∂e/∂d; F_cd]ᵀ [ε_p dA ∂e/∂d; −ε_p dA H⁻¹ F_cd] + the α_i α_i blocks of the
  // contracted DOF Hessians (lower triangle, then mirrored).
  Eigen::Matrix<double, 5, kNtsPairDofs> left;
  Eigen::Matrix<double, 5, kNtsPairDofs> right;
  left.topRows<3>() = de;
  left.bottomRows<2>() = f_cd;
  right.topRows<3>() = scale * de;
  right.bottomRows<2>().noalias() = (-scale * h_inverse).lazyProduct(f_cd);
  out.tangent.triangularView<Eigen::Lower>() = left.transpose().lazyProduct(right);
  const Vec3 w = scale * e;
  for (int node = 0; node < 2; ++node) {
    out.tangent.block<3, 3>(6 * node + 3, 6 * node + 3) +=
        slave.contracted_rotation_hessian(slave_point, w, node);
    out.tangent.block<3, 3>(12 + 6 * node + 3, 12 + 6 * node + 3) +=
        master.contracted_rotation_hessian(q, -w, node);
  }
  out.tangent.triangularView<Eigen::StrictlyUpper>() = out.tangent.transpose();
}

}  // namespace

std::string_view to_string(ZetaRule rule) { return rule == ZetaRule::gauss ? "gauss" : "uniform"; }

void gauss_legendre(int count, std::vector<double>& nodes, std::vector<double>& weights) {
  if (count < 1) throw std::invalid_argument("gauss_legendre: count must be >= 1");
  nodes.assign(count, 0.0);
  weights.assign(count, 0.0);
  for (int i = 0; i < (count + 1) / 2; ++i) {
    // Root i of P_n, counted from x = 1 downwards (Tricomi's start).
    double x = std::cos(kPi * (i + 0.75) / (count + 0.5));
    double derivative = 0.0;
    for (int it = 0; it < kGaussMaxIterations; ++it) {
      const auto [value, slope] = legendre(count, x);
      derivative = slope;
      const double dx = value / slope;
      x -= dx;
      if (std::abs(dx) <= kGaussNodeTolerance) break;
    }
    derivative = legendre(count, x).second;
    const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
    nodes[count - 1 - i] = x;
    nodes[i] = -x;
    weights[i] = weights[count - 1 - i] = weight;
  }
  if (count % 2 == 1) nodes[count / 2] = 0.0;
}

NtsSlaveGrid make_nts_slave_grid(const SuperellipseSection& section, int n_zeta, int n_theta,
                                 ZetaRule rule) {
  if (n_zeta < 1 || n_theta < 1) {
    throw std::invalid_argument("make_nts_slave_grid: need n_zeta >= 1 and n_theta >= 1, got " +
                                std::to_string(n_zeta) + " and " + std::to_string(n_theta));
  }
  NtsSlaveGrid grid;
  grid.section = &section;
  if (rule == ZetaRule::gauss) {
    gauss_legendre(n_zeta, grid.zeta, grid.zeta_weight);
  } else {
    grid.zeta.resize(n_zeta);
    grid.zeta_weight.assign(n_zeta, 2.0 / n_zeta);
    for (int i = 0; i < n_zeta; ++i) grid.zeta[i] = -1.0 + (2.0 * i + 1.0) / n_zeta;
  }
  grid.theta_weight = 2.0 * kPi / n_theta;
  grid.theta.resize(n_theta);
  grid.section_points.resize(n_theta);
  for (int j = 0; j < n_theta; ++j) {
    grid.theta[j] = grid.theta_weight * (j + 0.5);
    grid.section_points[j] = section.point(grid.theta[j]);
  }
  return grid;
}

void nts_pair_kernel(const NtsElement& slave, const NtsSlaveGrid& grid, const NtsElement& master,
                     double penalty, std::span<const NtsPointHistory> previous,
                     const NtsProjectionOptions& options, bool with_tangent, NtsPairResult& out) {
  const SuperellipseSection* section = slave.nodes.section;
  if (grid.section == nullptr || section == nullptr || grid.section->a() != section->a() ||
      grid.section->b() != section->b() || grid.section->n() != section->n()) {
    throw std::invalid_argument("nts_pair_kernel: the slave grid was made for another section");
  }
  const BeamSurface s(slave.nodes);
  const BeamSurface m(master.nodes);
  const int n_zeta = static_cast<int>(grid.zeta.size());
  const int n_theta = static_cast<int>(grid.theta.size());
  out.points.resize(grid.point_count());
  out.active.clear();
  out.projected = 0;
  out.any_valid = false;
  out.energy = 0.0;
  out.residual.setZero();
  out.tangent.setZero();

  // Enclosure of the master (11.8): within (1 + band) R_M of its chord extended to
  // |ζ| ≤ 1 + band; a row of slave points lies within R_S of its axis point.
  const double band = 1.0 + options.zeta_tolerance;
  const double reach = band * m.section().bounding_radius() * (1.0 + kEnclosureSlack);
  const double row_reach = reach + s.section().bounding_radius() * (1.0 + kEnclosureSlack);
  const Vec3 chord_start = m.axis_point(-band);
  const Vec3 chord = m.axis_point(band) - chord_start;
  const double chord_squared = chord.squaredNorm();
  const auto distance_squared = [&](const Vec3& x) {
    const Vec3 offset = x - chord_start;
    const double t =
        chord_squared > 0.0 ? std::clamp(offset.dot(chord) / chord_squared, 0.0, 1.0) : 0.0;
    return (offset - t * chord).squaredNorm();
  };

  // Inside a circle the distance to the boundary has one minimum (the other stationary
  // point is a maximum); other sections can hold one per face.
  const SuperellipseSection& master_section = m.section();
  const bool several_minima = master_section.a() != master_section.b() || master_section.n() != 2.0;
  std::optional<BeamSurface> converged;  // the slave at x⁰, Q⁰, built when first needed
  for (int i = 0; i < n_zeta; ++i) {
    const double zeta = grid.zeta[i];
    const Vec3 axis = s.axis_point(zeta);
    const Mat3 frame = s.interpolated_frame(zeta);
    const bool row_far = distance_squared(axis) > row_reach * row_reach;
    for (int j = 0; j < n_theta; ++j) {
      const int k = i * n_theta + j;
      const NtsPointHistory before =
          k < static_cast<int>(previous.size()) ? previous[k] : NtsPointHistory{};
      NtsPointState& state = out.points[k];
      state = NtsPointState{before.c, before.valid, false, false, LocalStatus::not_converged, 0};
      if (row_far) {
        out.any_valid = out.any_valid || state.valid;
        continue;
      }
      const Vec3 p = axis + frame * grid.section_points[j].c;
      if (distance_squared(p) > reach * reach) {
        out.any_valid = out.any_valid || state.valid;
        continue;
      }

      const bool usable =
          before.valid && (before.active || std::abs(before.c[0]) <= band + kStaleHistoryMargin);
      const Eigen::Vector2d guess = usable ? before.c : nts_initial_guess(m, p, axis - p);
      NtsProjection projection = project_onto_surface(m, p, guess, options);
      int iterations = projection.iterations;
      if (!usable && several_minima && projection.status == LocalStatus::converged &&
          projection.gap < 0.0) {
        // A new point inside the master: its closest point is on the near face; with
        // flat faces (n > 2) or elongated sections every face can hold a local minimum.
        // Only if some point of the section at the ζ found is nearer to p than the root
        // can another face be nearer: then the other faces are tried from their centres
        // and from that nearest sample.
        const Eigen::Vector2d found = projection.c;
        double nearest = projection.distance;
        double nearest_theta = found[1];
        bool nearer_sample = false;
        for (int sample = 0; sample < kSectionSamples; ++sample) {
          const double theta = 2.0 * kPi * sample / kSectionSamples;
          const double d = (m.position(found[0], theta) - p).norm();
          if (d < nearest) {
            nearest = d;
            nearest_theta = theta;
            nearer_sample = true;
          }
        }
        if (nearer_sample) {
          for (int face = 0; face <= 4; ++face) {
            const double theta = face < 4 ? 0.5 * kPi * face : nearest_theta;
            if (face < 4 && std::abs(std::remainder(found[1] - theta, 2.0 * kPi)) < 0.25 * kPi) {
              continue;
            }
            NtsProjection candidate =
                project_onto_surface(m, p, Eigen::Vector2d(found[0], theta), options);
            iterations += candidate.iterations;
            if (better(candidate, projection)) projection = candidate;
          }
        }
      }
      ++out.projected;
      state.projected = true;
      state.status = projection.status;
      state.iterations = iterations;
      if (projection.status != LocalStatus::not_converged &&
          projection.status != LocalStatus::near_parallel) {
        state.c = projection.c;
        state.valid = true;
      }
      state.active = projection.status == LocalStatus::converged && projection.gap < 0.0;
      out.any_valid = out.any_valid || state.valid;
      if (!state.active) continue;

      NtsActivePoint& point = out.active.emplace_back();
      point.point = k;
      point.slave_c = Eigen::Vector2d(zeta, grid.theta[j]);
      point.projection = projection;
      point.projection.iterations = iterations;
      point.slave_point = p;
      if (!converged) converged.emplace(converged_nodes(slave));
      const SurfacePoint reference =
          converged->evaluate(zeta, grid.theta[j], grid.section_points[j]);
      point.area = reference.d_zeta.cross(reference.d_theta).norm() * grid.zeta_weight[i] *
                   grid.theta_weight;
      const SurfacePoint slave_point = s.evaluate(zeta, grid.theta[j], grid.section_points[j]);
      evaluate_active_point(s, m, slave_point, penalty, with_tangent, point);
      out.energy += point.energy;
      out.residual += point.residual;
      if (with_tangent) out.tangent += point.tangent;
    }
  }
}

}  // namespace bc
