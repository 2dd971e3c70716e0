#include "formulations/line_to_line/ltl_contact.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

namespace bc {
namespace {

EquivalentRadius radius_rule(const std::string& text) {
  if (text == "max") return EquivalentRadius::max;
  if (text == "area") return EquivalentRadius::area;
  return EquivalentRadius::min;
}

std::string length_text(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g m", value);
  return text;
}

}  // namespace

double largest_equivalent_radius(const Model& model, EquivalentRadius rule) {
  double largest = 0.0;
  for (const NamedSection& section : model.sections) {
    largest = std::max(largest, equivalent_radius(section.section, rule));
  }
  return largest;
}

LtlSettings read_ltl_settings_from(const Model& model, const ContactSettings& settings,
                                   const SettingsReader& reader, std::string_view formulation,
                                   std::string_view penalty_key) {
  LtlSettings ltl;
  ltl.radius = radius_rule(reader.choice("equivalent_radius", "min", {"min", "max", "area"}));
  const double length = std::max(largest_equivalent_radius(model, ltl.radius), 1e-300);
  if (penalty_key == "penalty") {
    ltl.penalty = choose_penalty(
        settings, reader, formulation, 1.0 / length,
        "/ ℓ, ℓ = " + length_text(length) + " the largest equivalent section radius");
  } else if (const std::optional<double> own = reader.optional_positive(penalty_key)) {
    ltl.penalty = {*own, "[contact." + std::string(formulation) + "] " + std::string(penalty_key)};
  } else {
    if (!(settings.penalty > 0.0)) {
      reader.fail(penalty_key, "give [contact] penalty or " + std::string(penalty_key) +
                                   " in [contact." + std::string(formulation) + "]");
    }
    ltl.penalty = {settings.penalty / length, "[contact] penalty / ℓ, ℓ = " + length_text(length) +
                                                  " the largest equivalent section radius"};
  }
  ltl.law = reader.choice("penalty_law", "linear", {"linear", "quadratic"}) == "quadratic"
                ? LinePenaltyLaw::quadratic
                : LinePenaltyLaw::linear;
  ltl.regularization_gap =
      reader.number_in("regularization_gap", 0.05 * length, 0.0, 1e300, true, false);
  ltl.segments = reader.integer_in("segments", ltl.segments, 1, 16);
  ltl.gauss_points = reader.integer_in("gauss_points", ltl.gauss_points, 1, 32);
  ltl.projection.tolerance =
      reader.number_in("local_tolerance", ltl.projection.tolerance, 0.0, 1e-2, true, false);
  ltl.projection.max_iterations =
      reader.integer_in("local_max_iterations", ltl.projection.max_iterations, 1, 100000);
  return ltl;
}

LtlSettings read_ltl_settings(const Model& model, const ContactSettings& settings,
                              const SettingsReader& reader) {
  return read_ltl_settings_from(model, settings, reader, "line_to_line", "penalty");
}

LineToLineIntegrator::LineToLineIntegrator(const Model& model, LtlSettings settings)
    : settings_(std::move(settings)), rule_(gauss_legendre(settings_.gauss_points)) {
  law_.law = settings_.law;
  law_.penalty = settings_.penalty.value;
  law_.regularization_gap = settings_.regularization_gap;
  for (const NamedSection& section : model.sections) {
    radius_of_section_.push_back(equivalent_radius(section.section, settings_.radius));
  }
}

template <int NS, int NM>
void LineToLineIntegrator::evaluate_of(const Model& model, const ModelState& state,
                                       const CandidatePair& pair,
                                       const std::vector<ContactPointHistory>& previous,
                                       bool with_tangent, double scale, int first_point,
                                       PairEvaluation& out) const {
  const int slave_element = pair.element_a;
  const int master_element = pair.element_b;
  const Centerline<NS> slave = element_centerline<NS>(model, state, slave_element);
  const Centerline<NM> master = element_centerline<NM>(model, state, master_element);
  const SlaveSegmentation parts =
      segment_slave(element_centerline<NS>(model, state, slave_element, Configuration::converged),
                    element_centerline<NM>(model, state, master_element, Configuration::converged));
  const Centerline<NS> reference =
      element_centerline<NS>(model, state, slave_element, Configuration::reference);
  const double radius_slave =
      radius_of_section_[model.beams[model.elements[slave_element].beam].section];
  const double radius_master =
      radius_of_section_[model.beams[model.elements[master_element].beam].section];
  const int segments = settings_.segments;
  const int gauss = settings_.gauss_points;
  LtlPointResult<NS, NM> result;
  for (int part = 0; part < parts.count; ++part) {
    const double length = (parts.hi[part] - parts.lo[part]) / segments;
    for (int segment = 0; segment < segments; ++segment) {
      for (int k = 0; k < gauss; ++k) {
        const int point = first_point + (part * segments + segment) * gauss + k;
        const double xi = parts.lo[part] + length * (segment + 0.5 * (1.0 + rule_.points[k]));
        const double weight =
            0.5 * length * rule_.weights[k] * reference.evaluate(xi).tangent.norm();
        const ContactPointHistory* before =
            point < static_cast<int>(previous.size()) && previous[point].valid ? &previous[point]
                                                                               : nullptr;
        const double start = before != nullptr ? before->values[0]
                                               : chord_projection_start(slave.position(xi), master);
        ltl_point_kernel(slave, master, xi, weight, radius_slave, radius_master, law_, start,
                         settings_.projection, with_tangent, result);
        const CenterlineProjection<NM>& projection = result.projection;
        out.count_local_problem(projection.status, projection.iterations);
        const bool was_active = before != nullptr && before->active;
        ContactPointHistory& history = out.histories[point];
        if (projection.status != LocalStatus::converged) {
          if (before != nullptr) history = *before;
          // Beyond the master (a strongly curved master, or a wild Newton iterate): the
          // point carries nothing here. A projection that fails on a point in contact
          // cannot be trusted: bisect.
          if (was_active && projection.status != LocalStatus::outside_element) {
            out.fail("projection of Gauss point " + std::to_string(point) + " (ξ = " +
                     format_setting(xi) + ") " + std::string(to_string(projection.status)) +
                     " at η = " + format_setting(projection.eta) + " while it was in contact");
          }
          continue;
        }
        history.values[0] = projection.eta;
        history.valid = true;
        history.active = result.acts;
        if (!result.acts) continue;
        ContactPointContribution& contribution = out.add_contribution(point);
        contribution.may_duplicate = false;
        contribution.penetration = std::max(0.0, -result.gap);
        contribution.residual = scale * result.residual;
        if (with_tangent) contribution.tangent = scale * result.tangent;
        ContactReport& report = contribution.report;
        report.zeta_a = xi;
        report.zeta_b = projection.eta;
        report.gap = result.gap;
        report.point_a = slave.position(xi) - radius_slave * result.normal;
        report.point_b = projection.master.position + radius_master * result.normal;
        report.force_on_a = scale * result.force_on_slave;
        report.status = projection.status;
        report.local_iterations = projection.iterations;
      }
    }
  }
}

void LineToLineIntegrator::evaluate(const Model& model, const ModelState& state,
                                    const CandidatePair& pair,
                                    const std::vector<ContactPointHistory>& previous,
                                    bool with_tangent, double scale, int first_point,
                                    PairEvaluation& out) const {
  with_node_counts(model.elements[pair.element_a].type, model.elements[pair.element_b].type,
                   [&](auto ns, auto nm) {
                     evaluate_of<decltype(ns)::value, decltype(nm)::value>(
                         model, state, pair, previous, with_tangent, scale, first_point, out);
                   });
}

LineToLineContact::LineToLineContact(const Model& model, const ContactSettings& settings,
                                     LtlSettings ltl, SettingsUsed used)
    : ElementPairContact(model, settings),
      integrator_(model, std::move(ltl)),
      used_(std::move(used)) {
  bool any_non_circular = false;
  for (const NamedSection& section : model.sections) {
    any_non_circular = any_non_circular || !is_circular(section.section);
  }
  used_.emplace_back("equivalent_radius_used",
                     any_non_circular ? "yes: non-circular sections seen as circles of radius " +
                                            std::string(to_string(integrator_.settings().radius))
                                      : "no: every section is circular");
  used_.emplace_back("slave", "the pair's first element (lower global index)");
  used_.emplace_back("length_measure", "reference arc length of the slave");
}

void LineToLineContact::evaluate_pair(const Model& model, const ModelState& state,
                                      const CandidatePair& pair,
                                      const std::vector<ContactPointHistory>& previous,
                                      bool with_tangent, PairEvaluation& out) {
  out.dof_count = displacement_dofs(model, pair.element_a, out.dofs, 0);
  out.dof_count += displacement_dofs(model, pair.element_b, out.dofs, out.dof_count);
  out.histories.assign(integrator_.point_capacity(), ContactPointHistory{});
  integrator_.evaluate(model, state, pair, previous, with_tangent, 1.0, 0, out);
}

FormulationEntry line_to_line_formulation_entry() {
  FormulationEntry entry;
  entry.name = "line_to_line";
  entry.aliases = {"ltl"};
  entry.summary =
      "Gauss points of the slave centerline projected onto the master, line penalty (Meier, "
      "Popp & Wall 2016)";
  entry.documentation = "docs/formulation.md §10";
  entry.capability = {"circular; others through an equivalent radius (min, max or area)",
                      "all, parallel included; few active Gauss points at large angles",
                      "segments × gauss_points per slave part", "N/m²"};
  entry.setting_keys = {"penalty",         "penalty_law",         "regularization_gap",
                        "segments",        "gauss_points",        "equivalent_radius",
                        "local_tolerance", "local_max_iterations"};
  bind_formulation<LineToLineContact>(entry, &read_ltl_settings);
  return entry;
}

}  // namespace bc
