#include "formulations/msms/msms_contact.hpp"

#include "formulations/msms/msms_pair_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

namespace bc {

ElementSurfaceNodes element_surface_nodes(const Model& model, const ModelState& state, int element,
                                          MsmsSurface surface) {
  const Element& e = model.elements[element];
  ElementSurfaceNodes nodes;
  for (int end = 0; end < 2; ++end) {
    const int node = e.nodes[end];
    nodes.position[end] = state.position(node);
    nodes.rotation_converged[end] = state.rotation_converged[node];
    nodes.alpha[end] = state.rodrigues_increment(node);
  }
  nodes.section = &model.section_of(e);
  if (surface == MsmsSurface::hermite) {
    nodes.hermite_length =
        (model.nodes[e.nodes[1]].reference_position - model.nodes[e.nodes[0]].reference_position)
            .norm();
  }
  return nodes;
}

namespace {

// Face points need a ring within every flat section's footprint: A's ring spacing L_e/K
// at most the narrowest flat section's width 2 min(a, b) (5.17), else a crossing could fall
// between two rings. Returns the message, empty if the mesh resolves them.
std::string face_point_spacing_problem(const Model& model, const MsmsMultiPointOptions& options) {
  if (options.face_points <= 0 || options.points <= 0) return "";
  double narrowest = std::numeric_limits<double>::infinity();
  for (const NamedSection& named : model.sections) {
    if (named.section.n() >= options.face_min_exponent) {
      narrowest = std::min(narrowest, 2.0 * std::min(named.section.a(), named.section.b()));
    }
  }
  double widest_spacing = 0.0;
  int element_of_widest = -1;
  for (int e = 0; e < static_cast<int>(model.elements.size()); ++e) {
    const Element& element = model.elements[e];
    if (model.section_of(element).n() < options.face_min_exponent) continue;
    const double length = (model.nodes[element.nodes[1]].reference_position -
                           model.nodes[element.nodes[0]].reference_position)
                              .norm();
    const double spacing = length / options.points;
    if (spacing > widest_spacing) {
      widest_spacing = spacing;
      element_of_widest = e;
    }
  }
  // (A relative 10⁻⁹ for the round-off of lengths computed from coordinates.)
  constexpr double kSlack = 1.0 + 1e-9;
  if (element_of_widest < 0 || widest_spacing <= kSlack * narrowest) return "";
  const Element& element = model.elements[element_of_widest];
  std::ostringstream message;
  message << "expected ring points no farther apart than the narrowest flat section is wide ("
          << narrowest << " m), got " << widest_spacing << " m on element " << element.index_in_beam
          << " of beam '" << model.beams[element.beam].name
          << "' (its length over multi_point = " << options.points
          << "); a contact could fall between two rings. Raise multi_point to at least "
          << static_cast<int>(std::ceil(widest_spacing * options.points / (kSlack * narrowest)))
          << " or refine the mesh";
  return message.str();
}

}  // namespace

MsmsSettings read_msms_settings(const Model& model, const ContactSettings& settings,
                                const SettingsReader& reader) {
  MsmsSettings msms;
  msms.penalty = choose_penalty(settings, reader, "msms", 1.0, "");
  msms.local.tolerance =
      reader.number_in("local_tolerance", msms.local.tolerance, 0.0, 1e-2, true, false);
  msms.local.max_iterations =
      reader.integer_in("local_max_iterations", msms.local.max_iterations, 1, 100000);
  msms.local.global_fallback = reader.boolean("global_fallback", msms.local.global_fallback);
  msms.local.global_evaluations =
      reader.integer_in("global_evaluations", msms.local.global_evaluations, 10, 1000000);
  // Points slightly beyond an element end act as contacts ("possible neighbours",
  // (6.5)); the manager decides which pair carries them.
  msms.local.zeta_tolerance = kPossibleNeighbourZeta;
  msms.multi_point.points = reader.integer_in("multi_point", msms.multi_point.points, 0, 64);
  msms.multi_point.face_points =
      reader.integer_in("face_points", msms.multi_point.face_points, 0, 256);
  msms.multi_point.face_min_exponent = reader.number_in(
      "face_points_min_exponent", msms.multi_point.face_min_exponent, 2.0, 1e6, true, true);
  msms.multi_point.face_full_angle_deg = reader.number_in(
      "face_points_full_angle", msms.multi_point.face_full_angle_deg, 0.0, 89.0, false, true);
  msms.multi_point.face_off_angle_deg = reader.number_in(
      "face_points_off_angle", msms.multi_point.face_off_angle_deg, 0.0, 90.0, true, false);
  msms.multi_point.full_angle_deg = reader.number_in(
      "multi_point_full_angle", msms.multi_point.full_angle_deg, 0.0, 45.0, false, true);
  msms.multi_point.off_angle_deg = reader.number_in(
      "multi_point_off_angle", msms.multi_point.off_angle_deg, 0.0, 45.0, true, false);
  msms.surface = reader.choice("surface", "chord", {"chord", "hermite"}) == "hermite"
                     ? MsmsSurface::hermite
                     : MsmsSurface::chord;
  if (msms.multi_point.face_points > 0 && !msms.multi_point.enabled()) {
    reader.fail("face_points",
                "expected multi_point > 0 (face points replace the ring points), got "
                "face_points = " +
                    std::to_string(msms.multi_point.face_points) + " with multi_point = 0");
  }
  if (const std::string problem = face_point_spacing_problem(model, msms.multi_point);
      !problem.empty()) {
    reader.fail("multi_point", problem);
  }
  if (!(msms.multi_point.face_off_angle_deg > msms.multi_point.face_full_angle_deg)) {
    reader.fail("face_points_off_angle",
                "expected an angle [deg] larger than face_points_full_angle (" +
                    std::to_string(msms.multi_point.face_full_angle_deg) + "), got " +
                    std::to_string(msms.multi_point.face_off_angle_deg));
  }
  if (!(msms.multi_point.off_angle_deg > msms.multi_point.full_angle_deg)) {
    reader.fail("multi_point_off_angle",
                "expected an angle [deg] larger than multi_point_full_angle (" +
                    std::to_string(msms.multi_point.full_angle_deg) + "), got " +
                    std::to_string(msms.multi_point.off_angle_deg));
  }
  return msms;
}

ContactStatistics MsmsContact::statistics() const {
  ContactStatistics statistics = ElementPairContact::statistics();
  statistics.global_searches = global_searches_;
  statistics.global_search_recoveries = global_search_recoveries_;
  return statistics;
}

MsmsContact::MsmsContact(const Model& model, const ContactSettings& settings, MsmsSettings msms,
                         SettingsUsed used)
    : ElementPairContact(model, settings), settings_(std::move(msms)), used_(std::move(used)) {}

namespace {

// History layout of the MS-MS point: values[0..3] = c = [ζ_A, θ_A, ζ_B, θ_B].
Eigen::Vector4d coordinates_of(const ContactPointHistory& history) {
  return Eigen::Vector4d(history.values[0], history.values[1], history.values[2],
                         history.values[3]);
}

void store_coordinates(const Eigen::Vector4d& c, ContactPointHistory& history) {
  for (int k = 0; k < 4; ++k) history.values[k] = c[k];
}

// How far the point lies beyond its elements' ends (6.7).
double overshoot(const Eigen::Vector4d& c) {
  return std::max({0.0, std::abs(c[0]) - 1.0, std::abs(c[2]) - 1.0});
}

int side_of(double zeta) { return zeta > 1.0 ? 1 : (zeta < -1.0 ? -1 : 0); }

// A ring point without history whose start projects beyond B by more than this (in ζ_B)
// is not solved in this pair.
constexpr double kRingProjectionSlack = 0.5;

}  // namespace

void MsmsContact::evaluate_pair(const Model& model, const ModelState& state,
                                const CandidatePair& pair,
                                const std::vector<ContactPointHistory>& previous, bool with_tangent,
                                PairEvaluation& out) {
  const ElementSurfaceNodes a =
      element_surface_nodes(model, state, pair.element_a, settings_.surface);
  const ElementSurfaceNodes b =
      element_surface_nodes(model, state, pair.element_b, settings_.surface);
  out.dof_count = 24;
  end_node_dofs(model, pair.element_a, out.dofs, 0);
  end_node_dofs(model, pair.element_b, out.dofs, 12);
  const MsmsMultiPointOptions& multi_point = settings_.multi_point;
  out.histories.assign(1 + multi_point.points * std::max(1, multi_point.face_points),
                       ContactPointHistory{});
  if (!multi_point.enabled()) {
    static const MsmsBlend single_point_only{};
    evaluate_single_point(a, b, previous, single_point_only, with_tangent, out);
    return;
  }
  // Flat on flat: face points, blended with the single point over their own angles.
  MsmsMultiPointOptions blend_options = multi_point;
  const bool face_points = multi_point.face_points_for(*a.section, *b.section);
  if (face_points) {
    blend_options.full_angle_deg = multi_point.face_full_angle_deg;
    blend_options.off_angle_deg = multi_point.face_off_angle_deg;
  }
  const MsmsBlend blend = msms_multi_point_blend(a, b, blend_options, with_tangent);
  if (blend.weight < 1.0) evaluate_single_point(a, b, previous, blend, with_tangent, out);
  if (blend.weight > 0.0 && face_points) {
    evaluate_face_points(a, b, previous, blend, with_tangent, out);
  } else if (blend.weight > 0.0) {
    evaluate_ring_points(a, b, previous, blend, with_tangent, out);
  }
}

namespace {

void fill_report(const MsmsPairResult& result, ContactPointContribution& contribution,
                 bool with_tangent) {
  const MsmsLocalSolution& local = result.local;
  contribution.penetration = std::max(0.0, -local.gap);
  contribution.residual = result.residual;
  if (with_tangent) contribution.tangent = result.tangent;
  ContactReport& report = contribution.report;
  report.zeta_a = local.c[0];
  report.theta_a = local.c[1];
  report.zeta_b = local.c[2];
  report.theta_b = local.c[3];
  report.gap = local.gap;
  report.point_a = local.point_a;
  report.point_b = local.point_b;
  report.force_on_a = result.force_on_a;
  report.status = local.status;
  report.local_iterations = local.iterations;
}

}  // namespace

void MsmsContact::evaluate_single_point(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                        const std::vector<ContactPointHistory>& previous,
                                        const MsmsBlend& blend, bool with_tangent,
                                        PairEvaluation& out) {
  const bool has_history = !previous.empty() && previous.front().valid;
  const Eigen::Vector4d start =
      has_history ? coordinates_of(previous.front()) : msms_initial_guess(a, b);
  const bool was_penetrating = has_history && previous.front().active;

  MsmsPairResult result;
  msms_pair_kernel(a, b, settings_.penalty.value, start, was_penetrating, settings_.local,
                   with_tangent, result);
  const MsmsLocalSolution& local = result.local;

  out.count_local_problem(local.status, local.iterations);
  global_searches_ += local.global_search ? 1 : 0;
  global_search_recoveries_ += local.global_search_recovered ? 1 : 0;
  ContactPointHistory& history = out.histories.front();

  if (local.status == LocalStatus::not_converged ||
      local.status == LocalStatus::intersection_root) {
    // Keep the old start; a pair that was in contact must be resolved.
    if (!previous.empty()) history = previous.front();
    if (was_penetrating) {
      out.fail("local problem " + std::string(to_string(local.status)) + " for a pair in contact");
    }
    return;
  }
  store_coordinates(local.c, history);
  history.valid = true;
  history.active = result.active;
  // A contact that left the elements (or is about to: a point slightly beyond an
  // end) is offered to the neighbouring pair beyond that end.
  if (local.status == LocalStatus::outside_element || (result.active && overshoot(local.c) > 0.0)) {
    out.hand_overs.push_back(HandOver{0, side_of(local.c[0]), side_of(local.c[2]), history});
  }
  if (!result.active) return;
  if (blend.weight > 0.0) {
    scale_into_blend(1.0 - blend.weight, -blend.gradient, -blend.hessian, with_tangent, result);
  }
  ContactPointContribution& contribution = out.add_contribution(0);
  contribution.identity = 0;
  contribution.overshoot = overshoot(local.c);
  fill_report(result, contribution, with_tangent);
}

namespace {

// The history of point `slot` if it has a valid one.
const ContactPointHistory* history_at(const std::vector<ContactPointHistory>& previous, int slot) {
  return slot < static_cast<int>(previous.size()) && previous[slot].valid ? &previous[slot]
                                                                          : nullptr;
}

// What follows the kernel of a ring or face point: its history; a failure if it acted and
// no longer solves (the solver bisects); else, if it acts, its contribution with the share
// λ·share of the blend (5.16). `label()` names the point in the failure ("ring point 2").
template <class Label>
void record_multi_point(MsmsPairResult& result, int slot, const ContactPointHistory* previous,
                        double share, const MsmsBlend& blend, bool with_tangent, const Label& label,
                        PairEvaluation& out) {
  const MsmsLocalSolution& local = result.local;
  out.count_local_problem(local.status, local.iterations);
  ContactPointHistory& history = out.histories[slot];
  if (local.status == LocalStatus::not_converged ||
      local.status == LocalStatus::intersection_root) {
    if (previous != nullptr) history = *previous;
    if (previous != nullptr && previous->active) {
      out.fail(label() + ": local problem " + std::string(to_string(local.status)) +
               " for a point in contact");
    }
    return;
  }
  store_coordinates(local.c, history);
  history.valid = true;
  history.active = result.active;
  if (!result.active) return;
  scale_into_blend(blend.weight * share, share * blend.gradient, share * blend.hessian,
                   with_tangent, result);
  ContactPointContribution& contribution = out.add_contribution(slot);
  contribution.identity = static_cast<std::uint64_t>(slot);
  contribution.may_duplicate = false;
  contribution.overshoot = 0.0;
  fill_report(result, contribution, with_tangent);
}

}  // namespace

void MsmsContact::evaluate_ring_points(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                       const std::vector<ContactPointHistory>& previous,
                                       const MsmsBlend& blend, bool with_tangent,
                                       PairEvaluation& out) {
  const int points = settings_.multi_point.points;
  const double weight = 1.0 / points;
  MsmsPairResult result;
  for (int k = 0; k < points; ++k) {
    const int slot = 1 + k;
    const double zeta_a = msms_ring_zeta(k, points);
    const ContactPointHistory* history = history_at(previous, slot);
    const Eigen::Vector4d start =
        history != nullptr ? coordinates_of(*history) : msms_ring_initial_guess(a, b, zeta_a);
    // A ring whose projection lies well beyond B belongs to a neighbouring pair (5.13).
    if (history == nullptr && std::abs(start[2]) > 1.0 + kRingProjectionSlack) continue;
    msms_ring_pair_kernel(a, b, settings_.penalty.value, zeta_a, start, settings_.local,
                          with_tangent, result);
    record_multi_point(
        result, slot, history, weight, blend, with_tangent,
        [k] { return "ring point " + std::to_string(k); }, out);
  }
}

void MsmsContact::evaluate_face_points(const ElementSurfaceNodes& a, const ElementSurfaceNodes& b,
                                       const std::vector<ContactPointHistory>& previous,
                                       const MsmsBlend& blend, bool with_tangent,
                                       PairEvaluation& out) {
  const int rings = settings_.multi_point.points;
  const int per_ring = settings_.multi_point.face_points;
  const double ring_weight = 1.0 / rings;
  const std::vector<double> face_weights = msms_face_point_weights(*a.section, per_ring);
  const BeamSurface surface_a(a);
  const BeamSurface surface_b(b);
  MsmsPairResult result;
  for (int k = 0; k < rings; ++k) {
    const double zeta_a = msms_ring_zeta(k, rings);
    const int first_slot = 1 + k * per_ring;
    // As for ring points: a ring projecting well beyond B, and without history, belongs to
    // a neighbouring pair.
    bool any_history = false;
    for (int j = 0; j < per_ring && !any_history; ++j) {
      any_history = history_at(previous, first_slot + j) != nullptr;
    }
    if (!any_history &&
        std::abs(msms_ring_initial_guess(a, b, zeta_a)[2]) > 1.0 + kRingProjectionSlack) {
      continue;
    }
    for (int j = 0; j < per_ring; ++j) {
      const int slot = first_slot + j;
      const ContactPointHistory* history = history_at(previous, slot);
      const Eigen::Vector4d start =
          history != nullptr ? coordinates_of(*history) : Eigen::Vector4d::Zero();
      msms_face_point_kernel(surface_a, surface_b, settings_.penalty.value, zeta_a,
                             msms_face_point_theta(j, per_ring), start, history != nullptr,
                             settings_.local, with_tangent, result);
      record_multi_point(
          result, slot, history, ring_weight * face_weights[j], blend, with_tangent,
          [k, j] { return "face point " + std::to_string(k) + "." + std::to_string(j); }, out);
    }
  }
}

std::optional<ContactPointHistory> MsmsContact::transfer_history(const ContactPointHistory& exit,
                                                                 int side_a, int side_b,
                                                                 bool swapped) const {
  ContactPointHistory moved = exit;
  moved.values[0] -= 2.0 * side_a;
  moved.values[2] -= 2.0 * side_b;
  if (swapped) {
    std::swap(moved.values[0], moved.values[2]);
    std::swap(moved.values[1], moved.values[3]);
  }
  return moved;
}

MsmsSurface msms_surface_of(const ContactSettings& settings) {
  static const FormulationTable empty;
  const auto table = settings.tables.find("msms");
  const SettingsReader reader(table == settings.tables.end() ? empty : table->second,
                              "contact.msms", msms_formulation_entry().setting_keys);
  return reader.choice("surface", "chord", {"chord", "hermite"}) == "hermite" ? MsmsSurface::hermite
                                                                              : MsmsSurface::chord;
}

FormulationEntry msms_formulation_entry() {
  FormulationEntry entry;
  entry.name = "msms";
  entry.aliases = {"ms-ms"};
  entry.summary =
      "master-surface to master-surface, one point per element pair (Gay Neto, Pimenta & "
      "Wriggers 2016)";
  entry.documentation = "docs/formulation.md §4–§6";
  entry.capability = {
      "superellipse n ≥ 2 (circle, ellipse, near-rectangle)",
      "all; near-parallel pairs act on one point (reported near_parallel) unless "
      "multi_point is set",
      "1; with multi_point = K, K ring points below multi_point_off_angle (blended); with "
      "face_points = M, K M face points on pairs of flat sections",
      "N/m"};
  entry.setting_keys = {"penalty",
                        "local_tolerance",
                        "local_max_iterations",
                        "global_fallback",
                        "global_evaluations",
                        "multi_point",
                        "multi_point_full_angle",
                        "multi_point_off_angle",
                        "face_points",
                        "face_points_min_exponent",
                        "face_points_full_angle",
                        "face_points_off_angle",
                        "surface"};
  bind_formulation<MsmsContact>(entry, &read_msms_settings);
  return entry;
}

}  // namespace bc
