// Node-to-surface formulation in the solver (docs/formulation.md §11); see nts_contact.hpp.
#include "formulations/node_to_surface/nts_contact.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "formulations/msms/msms_contact.hpp"

namespace bc {
namespace {

ZetaRule zeta_rule_of(const std::string& text) {
  return text == "uniform" ? ZetaRule::uniform : ZetaRule::gauss;
}

int side_of(double zeta) { return zeta > 1.0 ? 1 : (zeta < -1.0 ? -1 : 0); }

}  // namespace

double nts_penalty_length(const Model& model) {
  double length = 0.0;
  for (const NamedSection& section : model.sections) {
    length = std::max({length, section.section.a(), section.section.b()});
  }
  return length;
}

NtsSettings read_nts_settings(const Model& model, const ContactSettings& settings,
                              const SettingsReader& reader) {
  NtsSettings nts;
  const double length = nts_penalty_length(model);
  const double scale = length > 0.0 ? 1.0 / (length * length) : 0.0;
  nts.penalty = choose_penalty(settings, reader, "node_to_surface", scale,
                               "/ ℓ², ℓ = " + format_setting(length) +
                                   " m (the largest semi-axis over the model's sections)");
  if (!(nts.penalty.value > 0.0)) {
    reader.fail("penalty",
                "the model has no section to scale [contact] penalty by; give penalty in "
                "[contact.node_to_surface] [N/m³]");
  }
  nts.points_zeta = reader.integer_in("points_zeta", nts.points_zeta, 1, 64);
  nts.points_theta = reader.integer_in("points_theta", nts.points_theta, 4, 256);
  nts.zeta_rule = zeta_rule_of(reader.choice("zeta_rule", "gauss", {"gauss", "uniform"}));
  nts.symmetric = reader.boolean("symmetric", nts.symmetric);
  nts.local.tolerance =
      reader.number_in("local_tolerance", nts.local.tolerance, 0.0, 1e-2, true, false);
  nts.local.max_iterations =
      reader.integer_in("local_max_iterations", nts.local.max_iterations, 1, 100000);
  // Projections slightly beyond an element end act ("possible neighbours", (6.5)); the
  // manager keeps one copy of each slave point.
  nts.local.zeta_tolerance = kPossibleNeighbourZeta;
  return nts;
}

NtsElement nts_element(const Model& model, const ModelState& state, int element) {
  NtsElement out;
  out.nodes = element_surface_nodes(model, state, element);
  const Element& e = model.elements[element];
  for (int end = 0; end < 2; ++end)
    out.position_converged[end] = state.position_converged[e.nodes[end]];
  return out;
}

NodeToSurfaceContact::NodeToSurfaceContact(const Model& model, const ContactSettings& settings,
                                           NtsSettings nts, SettingsUsed used)
    : ElementPairContact(model, settings), settings_(std::move(nts)), used_(std::move(used)) {
  for (const NamedSection& section : model.sections) {
    grid_of_section_.push_back(make_nts_slave_grid(section.section, settings_.points_zeta,
                                                   settings_.points_theta, settings_.zeta_rule));
  }
  used_.emplace_back("slave", settings_.symmetric
                                  ? "both elements of each pair (two passes, half the penalty each)"
                                  : "element_a of each pair (the lower global element index: the "
                                    "beam listed first in the scene)");
}

const NtsSlaveGrid& NodeToSurfaceContact::grid_of(const Model& model, int element) const {
  return grid_of_section_[model.beams[model.elements[element].beam].section];
}

void NodeToSurfaceContact::evaluate_pass(const NtsElement& slave, int slave_element,
                                         const NtsSlaveGrid& grid, const NtsElement& master,
                                         int offset, int total_points, bool slave_is_a,
                                         const std::vector<ContactPointHistory>& previous,
                                         bool with_tangent, PairEvaluation& out) {
  const int count = grid.point_count();
  // The pass's slice of the pair's histories (shorter or empty: no history).
  const int available = std::clamp(static_cast<int>(previous.size()) - offset, 0, count);
  previous_.resize(available);
  for (int k = 0; k < available; ++k) {
    const ContactPointHistory& h = previous[offset + k];
    previous_[k] = NtsPointHistory{Eigen::Vector2d(h.values[0], h.values[1]), h.valid, h.active};
  }
  const double penalty =
      settings_.symmetric ? 0.5 * settings_.penalty.value : settings_.penalty.value;
  nts_pair_kernel(slave, grid, master, penalty, previous_, settings_.local, with_tangent, result_);

  if (result_.any_valid && out.histories.empty()) out.histories.resize(total_points);
  for (int k = 0; k < count; ++k) {
    const NtsPointState& state = result_.points[k];
    const bool was_active = k < available && previous_[k].active;
    if (state.projected) {
      out.count_local_problem(state.status, state.iterations);
      if (was_active && (state.status == LocalStatus::not_converged ||
                         state.status == LocalStatus::near_parallel)) {
        out.failed = true;
      }
    }
    if (out.histories.empty()) continue;
    ContactPointHistory& history = out.histories[offset + k];
    history.values[0] = state.c[0];
    history.values[1] = state.c[1];
    history.valid = state.valid;
    history.active = state.active;
    // A point that acted and now leaves the master across an end (or acts beyond it) is
    // offered to the neighbouring pair there (the manager hands over only points that
    // acted before).
    const int side = side_of(state.c[0]);
    if (was_active && state.projected && side != 0 &&
        (state.status == LocalStatus::outside_element || state.active)) {
      out.hand_overs.push_back(
          HandOver{offset + k, slave_is_a ? 0 : side, slave_is_a ? side : 0, history});
    }
  }

  for (const NtsActivePoint& point : result_.active) {
    ContactPointContribution& contribution = out.add_contribution(offset + point.point);
    const NtsProjection& projection = point.projection;
    contribution.identity = nts_point_identity(slave_element, point.point);
    contribution.overshoot = std::max(0.0, std::abs(projection.c[0]) - 1.0);
    contribution.penetration = std::max(0.0, -projection.gap);
    ContactReport& report = contribution.report;
    report.gap = projection.gap;
    report.status = projection.status;
    report.local_iterations = projection.iterations;
    if (slave_is_a) {
      contribution.residual = point.residual;
      if (with_tangent) contribution.tangent = point.tangent;
      report.zeta_a = point.slave_c[0];
      report.theta_a = point.slave_c[1];
      report.zeta_b = projection.c[0];
      report.theta_b = projection.c[1];
      report.point_a = point.slave_point;
      report.point_b = projection.master.position;
      report.force_on_a = point.force_on_slave;
    } else {
      // Kernel order [slave = B, master = A] → pair order [A, B].
      contribution.residual.head<12>() = point.residual.tail<12>();
      contribution.residual.tail<12>() = point.residual.head<12>();
      if (with_tangent) {
        contribution.tangent.topLeftCorner<12, 12>() = point.tangent.bottomRightCorner<12, 12>();
        contribution.tangent.topRightCorner<12, 12>() = point.tangent.bottomLeftCorner<12, 12>();
        contribution.tangent.bottomLeftCorner<12, 12>() = point.tangent.topRightCorner<12, 12>();
        contribution.tangent.bottomRightCorner<12, 12>() = point.tangent.topLeftCorner<12, 12>();
      }
      report.zeta_a = projection.c[0];
      report.theta_a = projection.c[1];
      report.zeta_b = point.slave_c[0];
      report.theta_b = point.slave_c[1];
      report.point_a = projection.master.position;
      report.point_b = point.slave_point;
      report.force_on_a = -point.force_on_slave;
    }
  }
}

void NodeToSurfaceContact::evaluate_pair(const Model& model, const ModelState& state,
                                         const CandidatePair& pair,
                                         const std::vector<ContactPointHistory>& previous,
                                         bool with_tangent, PairEvaluation& out) {
  const NtsElement a = nts_element(model, state, pair.element_a);
  const NtsElement b = nts_element(model, state, pair.element_b);
  out.dof_count = 24;
  end_node_dofs(model, pair.element_a, out.dofs, 0);
  end_node_dofs(model, pair.element_b, out.dofs, 12);
  const NtsSlaveGrid& grid_a = grid_of(model, pair.element_a);
  const NtsSlaveGrid& grid_b = grid_of(model, pair.element_b);
  const int count_a = grid_a.point_count();
  const int total = count_a + (settings_.symmetric ? grid_b.point_count() : 0);
  evaluate_pass(a, pair.element_a, grid_a, b, 0, total, true, previous, with_tangent, out);
  if (settings_.symmetric) {
    evaluate_pass(b, pair.element_b, grid_b, a, count_a, total, false, previous, with_tangent, out);
  }
}

std::optional<ContactPointHistory> NodeToSurfaceContact::transfer_history(
    const ContactPointHistory& exit, int side_a, int side_b, bool swapped) const {
  if (swapped) return std::nullopt;
  ContactPointHistory moved = exit;
  moved.values[0] -= 2.0 * (side_a + side_b);  // one of them is 0: the slave never moves
  return moved;
}

FormulationEntry node_to_surface_formulation_entry() {
  FormulationEntry entry;
  entry.name = "node_to_surface";
  entry.aliases = {"nts"};
  entry.summary =
      "slave points on one element's surface projected onto the other's, pressure penalty "
      "with tributary areas (node-to-surface baseline)";
  entry.documentation = "docs/formulation.md §11";
  entry.capability = {"superellipse n ≥ 2 (both surfaces as in MS-MS)",
                      "all; parallel contact spreads over many slave points",
                      "points_zeta × points_theta slave points (default 8 × 16; two-pass: both "
                      "elements')",
                      "N/m³"};
  entry.setting_keys = {"penalty",   "points_zeta",     "points_theta",        "zeta_rule",
                        "symmetric", "local_tolerance", "local_max_iterations"};
  bind_formulation<NodeToSurfaceContact>(entry, &read_nts_settings);
  return entry;
}

}  // namespace bc
