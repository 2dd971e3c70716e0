#include "formulations/all_angle/all_angle_contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

namespace bc {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// Acute angle between two directions [rad].
double acute_angle(const Vec3& u, const Vec3& v) {
  const double c = std::abs(u.dot(v)) / std::max(u.norm() * v.norm(), 1e-300);
  return std::acos(std::min(1.0, c));
}

}  // namespace

double all_angle_weight(double angle, double line_angle, double point_angle) {
  if (angle <= line_angle) return 0.0;
  if (angle >= point_angle) return 1.0;
  return 0.5 *
         (1.0 - std::cos(std::numbers::pi * (angle - line_angle) / (point_angle - line_angle)));
}

AllAngleSettings read_all_angle_settings(const Model& model, const ContactSettings& settings,
                                         const SettingsReader& reader) {
  AllAngleSettings all;
  all.penalty = choose_penalty(settings, reader, "all_angle", 1.0, "");
  all.line = read_ltl_settings_from(model, settings, reader, "all_angle", "line_penalty");
  all.point.parallel_angle = 0.5 * kDegree;
  all.point.tolerance = all.line.projection.tolerance;
  all.point.max_iterations = all.line.projection.max_iterations;
  const double line_angle = reader.number_in("line_angle_deg", 10.0, 0.0, 89.0, true, false);
  const double point_angle = reader.number_in("point_angle_deg", 20.0, 0.0, 90.0, true, false);
  if (!(point_angle > line_angle)) {
    reader.fail("point_angle_deg",
                "expected point_angle_deg > line_angle_deg = " + format_setting(line_angle) +
                    ", found " + format_setting(point_angle));
  }
  all.line_angle = line_angle * kDegree;
  all.point_angle = point_angle * kDegree;
  // Point-to-point acts only above φ_l, where its closest points are well defined.
  all.point.parallel_angle = std::min(all.point.parallel_angle, 0.5 * all.line_angle);
  return all;
}

AllAnglePairEvaluator::AllAnglePairEvaluator(const Model& model, AllAngleSettings all)
    : settings_(std::move(all)), line_(model, settings_.line) {
  for (const NamedSection& section : model.sections) {
    radius_of_section_.push_back(equivalent_radius(section.section, settings_.line.radius));
  }
}

AllAngleContact::AllAngleContact(const Model& model, const ContactSettings& settings,
                                 AllAngleSettings all, SettingsUsed used)
    : ElementPairContact(model, settings),
      evaluator_(model, std::move(all)),
      used_(std::move(used)) {
  used_.emplace_back("line_penalty_source", evaluator_.settings().line.penalty.source);
  used_.emplace_back("weight", "fixed per sub-step from the crossing angle at its start");
}

template <int NA, int NB>
double AllAnglePairEvaluator::crossing_angle(const Model& model, const ModelState& state,
                                             const CandidatePair& pair) const {
  const Centerline<NA> a =
      element_centerline<NA>(model, state, pair.element_a, Configuration::converged);
  const Centerline<NB> b =
      element_centerline<NB>(model, state, pair.element_b, Configuration::converged);
  const Eigen::Vector2d start =
      chord_closest_parameters(a.nodes[0], a.nodes[1], b.nodes[0], b.nodes[1]);
  PtpLocalOptions options = settings_.point;
  options.parallel_angle = 0.0;  // only the angle is wanted here
  const double length =
      std::max(radius_of_section_[model.beams[model.elements[pair.element_a].beam].section],
               radius_of_section_[model.beams[model.elements[pair.element_b].beam].section]);
  const PtpLocalSolution<NA, NB> closest = solve_ptp_local_problem(a, b, start, length, options);
  if (closest.status == LocalStatus::converged) {
    return acute_angle(closest.a.tangent, closest.b.tangent);
  }
  // No interior closest points (parallel, or beyond the ends): the chords' angle.
  return acute_angle(a.nodes[1] - a.nodes[0], b.nodes[1] - b.nodes[0]);
}

template <int NA, int NB>
void AllAnglePairEvaluator::evaluate_point_part(const Model& model, const ModelState& state,
                                                const CandidatePair& pair,
                                                const std::vector<ContactPointHistory>& previous,
                                                bool with_tangent, double scale,
                                                PairEvaluation& out) const {
  const int point = line_.point_capacity();
  const double radius_a =
      radius_of_section_[model.beams[model.elements[pair.element_a].beam].section];
  const double radius_b =
      radius_of_section_[model.beams[model.elements[pair.element_b].beam].section];
  const ContactPointHistory* before =
      point < static_cast<int>(previous.size()) ? &previous[point] : nullptr;
  add_point_to_point_point<NA, NB>(model, state, pair, before, radius_a, radius_b,
                                   settings_.penalty.value, settings_.point, with_tangent, scale,
                                   point, out);
}

void AllAnglePairEvaluator::evaluate(const Model& model, const ModelState& state,
                                     const CandidatePair& pair,
                                     const std::vector<ContactPointHistory>& previous,
                                     bool with_tangent, PairEvaluation& out) const {
  out.dof_count = ElementPairContact::displacement_dofs(model, pair.element_a, out.dofs, 0);
  out.dof_count +=
      ElementPairContact::displacement_dofs(model, pair.element_b, out.dofs, out.dof_count);
  out.histories.assign(line_.point_capacity() + 1, ContactPointHistory{});
  with_node_counts(
      model.elements[pair.element_a].type, model.elements[pair.element_b].type,
      [&](auto na, auto nb) {
        constexpr int NA = decltype(na)::value;
        constexpr int NB = decltype(nb)::value;
        const double weight = all_angle_weight(crossing_angle<NA, NB>(model, state, pair),
                                               settings_.line_angle, settings_.point_angle);
        if (weight < 1.0) {
          line_.evaluate(model, state, pair, previous, with_tangent, 1.0 - weight, 0, out);
        }
        if (weight > 0.0) {
          evaluate_point_part<NA, NB>(model, state, pair, previous, with_tangent, weight, out);
        }
      });
}

void AllAngleContact::evaluate_pair(const Model& model, const ModelState& state,
                                    const CandidatePair& pair,
                                    const std::vector<ContactPointHistory>& previous,
                                    bool with_tangent, PairEvaluation& out) {
  evaluator_.evaluate(model, state, pair, previous, with_tangent, out);
}

std::optional<ContactPointHistory> AllAngleContact::transfer_history(
    const ContactPointHistory& exit, int side_a, int side_b, bool swapped) const {
  // Only the point-to-point point is handed over (the line part is segmented).
  ContactPointHistory moved = exit;
  moved.values[0] -= 2.0 * side_a;
  moved.values[1] -= 2.0 * side_b;
  if (swapped) std::swap(moved.values[0], moved.values[1]);
  return moved;
}

FormulationEntry all_angle_formulation_entry() {
  FormulationEntry entry;
  entry.name = "all_angle";
  entry.aliases = {"aa"};
  entry.summary =
      "line-to-line below line_angle_deg, point-to-point above point_angle_deg, blended in "
      "between (after Meier, Popp & Wall 2017)";
  entry.documentation = "docs/formulation.md §10";
  entry.capability = {"circular; others through an equivalent radius (min, max or area)",
                      "all: line-to-line ≤ 10°, point-to-point ≥ 20° (defaults), blended between",
                      "line part: segments × gauss_points; point part: 1",
                      "N/m (point), N/m² (line_penalty)"};
  entry.setting_keys = {"penalty",         "line_penalty",        "line_angle_deg",
                        "point_angle_deg", "penalty_law",         "regularization_gap",
                        "segments",        "gauss_points",        "equivalent_radius",
                        "local_tolerance", "local_max_iterations"};
  bind_formulation<AllAngleContact>(entry, &read_all_angle_settings);
  return entry;
}

}  // namespace bc
