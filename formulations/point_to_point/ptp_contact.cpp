#include "formulations/point_to_point/ptp_contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "formulations/point_to_point/ptp_pair_kernel.hpp"

namespace bc {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

EquivalentRadius radius_rule(const std::string& text) {
  if (text == "max") return EquivalentRadius::max;
  if (text == "area") return EquivalentRadius::area;
  return EquivalentRadius::min;
}

// How far (ξ, η) lie beyond the elements' ends (6.7), and the end each left through.
double overshoot(const Eigen::Vector2d& c) {
  return std::max({0.0, std::abs(c[0]) - 1.0, std::abs(c[1]) - 1.0});
}
int side_of(double xi) { return xi > 1.0 ? 1 : (xi < -1.0 ? -1 : 0); }

}  // namespace

PtpSettings read_ptp_settings(const Model&, const ContactSettings& settings,
                              const SettingsReader& reader) {
  PtpSettings ptp;
  ptp.penalty = choose_penalty(settings, reader, "point_to_point", 1.0, "");
  ptp.local.parallel_angle =
      kDegree * reader.number_in("parallel_angle_deg", 1.0, 0.0, 89.0, true, false);
  ptp.radius = radius_rule(reader.choice("equivalent_radius", "min", {"min", "max", "area"}));
  ptp.local.tolerance =
      reader.number_in("local_tolerance", ptp.local.tolerance, 0.0, 1e-2, true, false);
  ptp.local.max_iterations =
      reader.integer_in("local_max_iterations", ptp.local.max_iterations, 1, 100000);
  return ptp;
}

PointToPointContact::PointToPointContact(const Model& model, const ContactSettings& settings,
                                         PtpSettings ptp, SettingsUsed used)
    : ElementPairContact(model, settings), settings_(std::move(ptp)), used_(std::move(used)) {
  bool any_non_circular = false;
  for (const NamedSection& section : model.sections) {
    radius_of_section_.push_back(equivalent_radius(section.section, settings_.radius));
    any_non_circular = any_non_circular || !is_circular(section.section);
  }
  used_.emplace_back("equivalent_radius_used",
                     any_non_circular ? "yes: non-circular sections seen as circles of radius " +
                                            std::string(to_string(settings_.radius))
                                      : "no: every section is circular");
}

template <int NA, int NB>
void add_point_to_point_point(const Model& model, const ModelState& state,
                              const CandidatePair& pair, const ContactPointHistory* previous,
                              double radius_a, double radius_b, double penalty,
                              const PtpLocalOptions& options, bool with_tangent, double scale,
                              int point, PairEvaluation& out) {
  const Centerline<NA> a = element_centerline<NA>(model, state, pair.element_a);
  const Centerline<NB> b = element_centerline<NB>(model, state, pair.element_b);
  const bool has_history = previous != nullptr && previous->valid;
  const bool was_active = has_history && previous->active;
  const Eigen::Vector2d start =
      has_history ? Eigen::Vector2d(previous->values[0], previous->values[1])
                  : chord_closest_parameters(a.nodes[0], a.nodes[1], b.nodes[0], b.nodes[1]);
  PtpPairResult<NA, NB> result;
  ptp_pair_kernel(a, b, radius_a, radius_b, penalty, start, options, with_tangent, result);
  const PtpLocalSolution<NA, NB>& local = result.local;
  out.count_local_problem(local.status, local.iterations);
  ContactPointHistory& history = out.histories[point];
  history = ContactPointHistory{};
  if (local.status == LocalStatus::not_converged ||
      local.status == LocalStatus::intersection_root ||
      local.status == LocalStatus::near_parallel) {
    // No trustworthy point: keep the old start; a pair in contact must be resolved.
    if (previous != nullptr) history = *previous;
    if (was_active) {
      out.fail("closest points " + std::string(to_string(local.status)) +
               (local.status == LocalStatus::near_parallel
                    ? " (tangents within " +
                          format_setting(options.parallel_angle * 180.0 / std::numbers::pi) + "°)"
                    : std::string()) +
               " for a pair in contact");
    }
    return;
  }
  history.values[0] = local.c[0];
  history.values[1] = local.c[1];
  history.valid = true;
  history.active = result.active;
  if (local.status == LocalStatus::outside_element || (result.active && overshoot(local.c) > 0.0)) {
    out.hand_overs.push_back(HandOver{point, side_of(local.c[0]), side_of(local.c[1]), history});
  }
  if (!result.active) return;

  ContactPointContribution& contribution = out.add_contribution(point);
  contribution.overshoot = overshoot(local.c);
  contribution.penetration = -result.gap;
  contribution.residual = scale * result.residual;
  if (with_tangent) contribution.tangent = scale * result.tangent;
  ContactReport& report = contribution.report;
  report.zeta_a = local.c[0];
  report.zeta_b = local.c[1];
  report.gap = result.gap;
  report.point_a = local.a.position - radius_a * result.normal;
  report.point_b = local.b.position + radius_b * result.normal;
  report.force_on_a = scale * result.force_on_a;
  report.status = local.status;
  report.local_iterations = local.iterations;
}

void PointToPointContact::evaluate_pair(const Model& model, const ModelState& state,
                                        const CandidatePair& pair,
                                        const std::vector<ContactPointHistory>& previous,
                                        bool with_tangent, PairEvaluation& out) {
  out.dof_count = displacement_dofs(model, pair.element_a, out.dofs, 0);
  out.dof_count += displacement_dofs(model, pair.element_b, out.dofs, out.dof_count);
  out.histories.assign(1, ContactPointHistory{});
  const double radius_a =
      radius_of_section_[model.beams[model.elements[pair.element_a].beam].section];
  const double radius_b =
      radius_of_section_[model.beams[model.elements[pair.element_b].beam].section];
  const ContactPointHistory* before = previous.empty() ? nullptr : &previous.front();
  with_node_counts(model.elements[pair.element_a].type, model.elements[pair.element_b].type,
                   [&](auto na, auto nb) {
                     add_point_to_point_point<decltype(na)::value, decltype(nb)::value>(
                         model, state, pair, before, radius_a, radius_b, settings_.penalty.value,
                         settings_.local, with_tangent, 1.0, 0, out);
                   });
}

std::optional<ContactPointHistory> PointToPointContact::transfer_history(
    const ContactPointHistory& exit, int side_a, int side_b, bool swapped) const {
  ContactPointHistory moved = exit;
  moved.values[0] -= 2.0 * side_a;
  moved.values[1] -= 2.0 * side_b;
  if (swapped) std::swap(moved.values[0], moved.values[1]);
  return moved;
}

// The element pairs that occur: linear and quadratic elements on either side.
template void add_point_to_point_point<2, 2>(const Model&, const ModelState&, const CandidatePair&,
                                             const ContactPointHistory*, double, double, double,
                                             const PtpLocalOptions&, bool, double, int,
                                             PairEvaluation&);
template void add_point_to_point_point<2, 3>(const Model&, const ModelState&, const CandidatePair&,
                                             const ContactPointHistory*, double, double, double,
                                             const PtpLocalOptions&, bool, double, int,
                                             PairEvaluation&);
template void add_point_to_point_point<3, 2>(const Model&, const ModelState&, const CandidatePair&,
                                             const ContactPointHistory*, double, double, double,
                                             const PtpLocalOptions&, bool, double, int,
                                             PairEvaluation&);
template void add_point_to_point_point<3, 3>(const Model&, const ModelState&, const CandidatePair&,
                                             const ContactPointHistory*, double, double, double,
                                             const PtpLocalOptions&, bool, double, int,
                                             PairEvaluation&);

FormulationEntry point_to_point_formulation_entry() {
  FormulationEntry entry;
  entry.name = "point_to_point";
  entry.aliases = {"ptp"};
  entry.summary =
      "closest points of the two centerlines, one point per element pair (Wriggers & "
      "Zavarise 1997)";
  entry.documentation = "docs/formulation.md §9";
  entry.capability = {"circular; others through an equivalent radius (min, max or area)",
                      "above parallel_angle_deg (default 1°); below it near_parallel, no force",
                      "1", "N/m"};
  entry.setting_keys = {"penalty", "parallel_angle_deg", "equivalent_radius", "local_tolerance",
                        "local_max_iterations"};
  bind_formulation<PointToPointContact>(entry, &read_ptp_settings);
  return entry;
}

}  // namespace bc
