// The one interface through which every beam-to-beam contact formulation
// (msms, point_to_point, line_to_line, node_to_surface) enters the solver, and
// the per-contact report each of them produces (docs/architecture.md "The contact
// layer").
//
// A formulation receives candidate element pairs from the broad phase, owns the
// per-point histories (last local solution, active flag), and adds residual and
// tangent blocks of its active contact points. History is committed
// with a converged sub-step and rolled back on bisection (contact management:
// docs/formulation.md §6). The local statuses are those of docs/formulation.md §4
// ("Classification"); a pair acts by (4.18).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "beams/force_contribution.hpp"
#include "beams/model.hpp"

namespace bc {

/// Outcome of one local (closest-point) problem (docs/formulation.md §4, "Classification").
/// Every outcome is reported.
enum class LocalStatus {
  converged,            ///< a proper contact point
  outside_element,      ///< ζ beyond the element (and its possible-neighbour band, (6.5)):
                        ///< belongs to a neighbouring pair
  intersection_root,    ///< g = 0 spurious root on an intersection curve
  near_parallel,        ///< H singular or near-singular: the point is not unique
  not_converged,        ///< iteration cap reached or non-finite values
  normals_not_opposed,  ///< n_A · n_B ≥ 0 at the solution: not a contact configuration
};
inline constexpr int kLocalStatusCount = 6;
inline constexpr std::array<LocalStatus, kLocalStatusCount> kAllLocalStatuses{
    LocalStatus::converged,     LocalStatus::outside_element, LocalStatus::intersection_root,
    LocalStatus::near_parallel, LocalStatus::not_converged,   LocalStatus::normals_not_opposed};
std::string_view to_string(LocalStatus status);

/// One active contact point at a converged sub-step (force on beam A, global).
/// Convective coordinates: ζ along each element ([−1, 1] inside; for centerline
/// formulations the curve parameter ξ of the element), θ around the section where
/// the formulation has one (MS-MS, node-to-surface), otherwise absent.
struct ContactReport {
  int beam_a = -1, element_a = -1, beam_b = -1, element_b = -1;  ///< element index within its beam
  int point = 0;  ///< index of the contact point within its element pair
  double zeta_a = 0.0, zeta_b = 0.0;
  std::optional<double> theta_a, theta_b;
  double gap = 0.0;  ///< signed, negative in penetration [m]
  Vec3 point_a = Vec3::Zero(), point_b = Vec3::Zero();
  Vec3 force_on_a = Vec3::Zero();  ///< [N]
  LocalStatus status = LocalStatus::converged;
  int local_iterations = 0;
};

/// Counters of a formulation over a run (committed sub-steps only).
struct ContactStatistics {
  std::array<long, kLocalStatusCount> status_counts{};  ///< one per local problem solved
  /// The same counts over every iteration of every rejected (bisected or failed)
  /// attempt: why a run that could not converge did not.
  std::array<long, kLocalStatusCount> rejected_status_counts{};
  int active_contacts_max = 0;   ///< most contact points of one sub-step
  int local_iterations_max = 0;  ///< most iterations of one local problem
  double max_penetration = 0.0;  ///< ≥ 0 [m]
  double broad_phase_time_s = 0.0;
  double contact_time_s = 0.0;
  /// Candidate pairs over every contact evaluation (every Newton iteration): offered
  /// by the broad phase, screened out before their local problems (6.4a), evaluated.
  long pairs_offered = 0;
  long pairs_screened = 0;
  long pairs_evaluated = 0;
  double pair_evaluation_time_s = 0.0;  ///< in the formulations' pair evaluations
  /// Global fallbacks of the local problems (MS-MS, docs/formulation.md (4.22)–(4.24))
  /// over every contact evaluation: called, and those whose result replaced Newton's.
  long global_searches = 0;
  long global_search_recoveries = 0;
};

class ContactFormulation : public ForceContribution {
 public:
  /// Contacts of the last committed sub-step.
  virtual std::vector<ContactReport> reports() const = 0;
  virtual ContactStatistics statistics() const = 0;
  /// Canonical registered name.
  virtual std::string_view name() const = 0;
  /// The settings it runs with, "key = value" (penalty and its origin included).
  virtual std::vector<std::pair<std::string, std::string>> settings_used() const = 0;
};

}  // namespace bc
