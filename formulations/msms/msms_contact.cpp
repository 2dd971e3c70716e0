#include "formulations/msms/msms_contact.hpp"

#include "formulations/msms/msms_pair_kernel.hpp"

namespace bc {

ElementSurfaceNodes element_surface_nodes(const Model& model, const ModelState& state,
                                          int element) {
  const Element& e = model.elements[element];
  ElementSurfaceNodes nodes;
  for (int end = 0; end < 2; ++end) {
    const int node = e.nodes[end];
    nodes.position[end] = state.position(node);
    nodes.rotation_converged[end] = state.rotation_converged[node];
    nodes.alpha[end] = state.rodrigues_increment(node);
  }
  nodes.section = &model.section_of(e);
  return nodes;
}

MsmsContact::MsmsContact(const Model& model, const ContactSettings& settings)
    : ElementPairContact(model, settings) {
  options_.tolerance = settings.local_tolerance;
  options_.max_iterations = settings.local_max_iterations;
  // Report points slightly beyond an element end as contacts ("possible
  // neighbours"); the manager decides which pair carries them.
  options_.zeta_tolerance = kPossibleNeighbourZeta;
}

void MsmsContact::evaluate_pair(const Model& model, const ModelState& state,
                                const CandidatePair& pair, const PairHistory* previous,
                                bool with_tangent, PairEvaluation& out) {
  const ElementSurfaceNodes a = element_surface_nodes(model, state, pair.element_a);
  const ElementSurfaceNodes b = element_surface_nodes(model, state, pair.element_b);
  const bool has_history = previous != nullptr && previous->has_coordinates;
  const Eigen::Vector4d start = has_history ? previous->coordinates : msms_initial_guess(a, b);
  const bool was_penetrating = has_history && previous->penetrating;

  MsmsPairResult result;
  msms_pair_kernel(a, b, settings().penalty, start, was_penetrating, options_, with_tangent,
                   result);
  const MsmsLocalSolution& local = result.local;

  out.status = local.status;
  out.local_iterations = local.iterations;
  out.dof_count = 24;
  end_node_dofs(model, pair.element_a, out.dofs, 0);
  end_node_dofs(model, pair.element_b, out.dofs, 12);

  if (local.status == LocalStatus::not_converged ||
      local.status == LocalStatus::intersection_root) {
    // Keep the old start; a pair that was in contact must be resolved.
    if (previous != nullptr) out.history = *previous;
    out.failed = was_penetrating;
    return;
  }
  out.history.coordinates = local.c;
  out.history.has_coordinates = true;
  out.history.penetrating = result.active;
  if (!result.active) return;

  out.contributes = true;
  out.residual = result.residual;
  if (with_tangent) out.tangent = result.tangent;
  out.penetration = std::max(0.0, -local.gap);
  ContactReport report;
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
  out.points.push_back(report);
}

}  // namespace bc
