// Node-to-surface penalty contact of one (slave, master) element pair: slave points on
// the slave surface, their projections onto the master surface, energy, residual and
// consistent tangent (docs/formulation.md §11, (11.1)–(11.13)); a pure function of the
// two elements' end nodes and the points' histories.
//
// Slave points (11.1)–(11.2): p_ij = Γ_S(ζ_i, θ_j), ζ_i Gauss–Legendre nodes on [−1, 1]
// (or the midpoints of n_ζ equal cells), θ_j = 2π (j + ½)/n_θ; point index k = i·n_θ + j.
// Cheap rejection (11.8): a row whose axis point x_S(ζ_i) is farther than R_S + 1.1 R_M
// from the master chord extended to |ζ| ≤ 1.1, and a point farther than 1.1 R_M from it,
// cannot be inside the master (its enclosure (3.12)) and is not projected.
// Every other point is projected (nts_projection.hpp), from its history if it has one
// (continuation), else from nts_initial_guess. A new point that lands inside a
// non-circular master (g < 0) and sees a point of the master section (16 samples at the
// ζ found) nearer than its root is also projected from the centres θ = kπ/2 of the other
// faces and from that sample, and keeps the nearest converged root, so that it sits on
// the near face (11.7).
//
// Active point (11.9): status converged (|ζ*| ≤ 1.1) and g = (p − Γ_M)·ν_M < 0. With the
// tributary area dA = |Γ⁰_S,ζ × Γ⁰_S,θ| w_i (2π/n_θ) of the slave point in the converged
// configuration x⁰, Q⁰ (frozen within the sub-step, (11.10)) and e = p − Γ_M(c*):
//   W = ½ ε_p dA g² = ε_p dA f(c*, d)                                          (11.11)
//   residual = ε_p dA (∂e/∂d)ᵀ e,   ∂e/∂d = [∂Γ_S/∂d_S(ζ_i, θ_j), −∂Γ_M/∂d_M(c*)]   (11.12)
//   tangent  = ε_p dA (F_dd − F_dc H⁻¹ F_cd)   (24×24, symmetric)                (11.13)
//     F_dd = (∂e/∂d)ᵀ(∂e/∂d) + ∂²(e·Γ_S)/∂d_S² ⊕ ∂²(−e·Γ_M)/∂d_M²   (e held fixed)
//     F_cd = −G_Mᵀ ∂e/∂d + [0 | ∂²(−e·Γ_M)/∂c∂d_M]   (2×24), G_M = [Γ_M,ζ  Γ_M,θ]
//   −H⁻¹ F_cd is the projection sensitivity ∂c*/∂d (kept).
// Pair DOFs d = [u_S1, α_S1, u_S2, α_S2, u_M1, α_M1, u_M2, α_M2] (24): the slave first.
// Force on the slave point −ε_p dA e = ε_p dA |g| ν_M (out of the master), the opposite
// at the master point (11.14). Units: ε_p in N/m³, dA in m², W in J.
#pragma once

#include <array>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "formulations/msms/beam_surface.hpp"
#include "formulations/node_to_surface/nts_projection.hpp"

namespace bc {

inline constexpr int kNtsPairDofs = 24;
using NtsPairVector = Eigen::Matrix<double, kNtsPairDofs, 1>;
using NtsPairMatrix = Eigen::Matrix<double, kNtsPairDofs, kNtsPairDofs>;

/// Where the slave points lie along ζ (11.1).
enum class ZetaRule { gauss, uniform };
std::string_view to_string(ZetaRule rule);

/// Gauss–Legendre nodes (ascending) and weights of `count` points on [−1, 1].
void gauss_legendre(int count, std::vector<double>& nodes, std::vector<double>& weights);

/// The slave points of one section: ζ_i with weights w_i, θ_j with weight 2π/n_θ, and the
/// section points c(θ_j) (evaluated once, (11.1)–(11.2)).
struct NtsSlaveGrid {
  const SuperellipseSection* section = nullptr;  ///< not owned
  std::vector<double> zeta, zeta_weight;         ///< n_ζ
  std::vector<double> theta;                     ///< n_θ [rad]
  double theta_weight = 0.0;                     ///< 2π/n_θ [rad]
  std::vector<SectionPoint> section_points;      ///< c(θ_j) and derivatives
  int point_count() const { return static_cast<int>(zeta.size() * theta.size()); }
};

/// Throws std::invalid_argument unless n_zeta ≥ 1 and n_theta ≥ 1.
NtsSlaveGrid make_nts_slave_grid(const SuperellipseSection& section, int n_zeta, int n_theta,
                                 ZetaRule rule);

/// One element for the kernel: its end nodes now and their converged positions x⁰ (the
/// converged rotations Q⁰ are in `nodes`); dA is evaluated at x⁰, Q⁰ (11.10).
struct NtsElement {
  ElementSurfaceNodes nodes;
  std::array<Vec3, 2> position_converged;
};

/// History of one slave point: its last projection.
struct NtsPointHistory {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();  ///< (ζ, θ) on the master
  bool valid = false;                           ///< c holds a previous projection
  bool active = false;                          ///< the point acted at its last evaluation
};

/// One slave point after an evaluation.
struct NtsPointState {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();  ///< new history (unchanged if not projected
  bool valid = false;                           ///<  or not trustworthy)
  bool active = false;
  bool projected = false;  ///< false: rejected by the enclosure test (11.8), no local problem
  LocalStatus status = LocalStatus::not_converged;  ///< of the projection (if projected)
  int iterations = 0;
};

/// One acting slave point.
struct NtsActivePoint {
  int point = 0;                                      ///< i·n_θ + j
  Eigen::Vector2d slave_c = Eigen::Vector2d::Zero();  ///< (ζ_i, θ_j)
  NtsProjection projection;                           ///< on the master
  Vec3 slave_point = Vec3::Zero();                    ///< p [m]
  double area = 0.0;                                  ///< dA [m²]
  double energy = 0.0;                                ///< [J]
  Vec3 force_on_slave = Vec3::Zero();                 ///< −ε_p dA e [N]
  NtsPairVector residual = NtsPairVector::Zero();     ///< over [slave, master] DOFs
  NtsPairMatrix tangent = NtsPairMatrix::Zero();      ///< (only if with_tangent)
};

struct NtsPairResult {
  std::vector<NtsPointState> points;   ///< one per slave point
  std::vector<NtsActivePoint> active;  ///< the acting points, by index
  int projected = 0;                   ///< local problems solved
  bool any_valid = false;              ///< some point holds a projection (history worth keeping)
  double energy = 0.0;                 ///< Σ W [J]
  NtsPairVector residual = NtsPairVector::Zero();  ///< Σ over the active points
  NtsPairMatrix tangent = NtsPairMatrix::Zero();   ///< Σ (only if with_tangent)
};

/// Node-to-surface contact of the slave points of `slave` on the surface of `master`.
/// @param grid      slave points of the slave's section (same a, b, n)
/// @param penalty   ε_p [N/m³], > 0
/// @param previous  the points' histories (index i·n_θ + j); missing entries (shorter or
///                  empty span): no history
/// @param out       filled completely; its vectors keep their capacity between calls
///                  (allocation-free once they have grown)
/// Throws std::invalid_argument if the grid belongs to another section.
void nts_pair_kernel(const NtsElement& slave, const NtsSlaveGrid& grid, const NtsElement& master,
                     double penalty, std::span<const NtsPointHistory> previous,
                     const NtsProjectionOptions& options, bool with_tangent, NtsPairResult& out);

}  // namespace bc
