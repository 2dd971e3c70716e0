#include "tests/support/formulation_pair.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "beams/system_assembly.hpp"
#include "formulations/contact_factory.hpp"

namespace bc::test_support {

Scene crossing_pair_scene(const CrossingPair& pair) {
  const double angle = pair.angle_deg * std::numbers::pi / 180.0;
  const Vec3 top(0.1, 0.0, 2.0 * pair.b - pair.overlap);
  const Vec3 tb(std::cos(angle), std::sin(angle), 0.0);
  std::ostringstream text;
  text.precision(17);
  text << "[[material]]\nname = \"steel\"\nE = 2.0e11\nnu = 0.3\n"
       << "[[section]]\nname = \"section\"\na = " << pair.a << "\nb = " << pair.b
       << "\nn = " << pair.n << "\n";
  const auto beam = [&](const char* name, const Vec3& p, const Vec3& q) {
    text << "[[beam]]\nname = \"" << name << "\"\nstart = [" << p.x() << ", " << p.y() << ", "
         << p.z() << "]\nend = [" << q.x() << ", " << q.y() << ", " << q.z()
         << "]\nelements = 1\nelement_type = \"" << pair.element_type
         << "\"\nsection = \"section\"\nmaterial = \"steel\"\nb_axis = [0.0, 0.0, 1.0]\n";
  };
  beam("A", Vec3(-1.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0));
  beam("B", top - 0.9 * tb, top + 1.1 * tb);
  text << "[[step]]\nname = \"hold\"\nend_time = 1.0\nsubsteps = 1\n"
       << "[contact]\nformulation = \"" << pair.formulation << "\"\npenalty = " << pair.penalty
       << "\n[contact." << pair.formulation << "]\n"
       << pair.table << "\n";
  return parse_scene(text.str(), "crossing_pair.toml");
}

FormulationPairEvaluator::FormulationPairEvaluator(const Scene& scene, ModelState base)
    : scene_(scene), base_(std::move(base)) {}

Evaluated FormulationPairEvaluator::operator()(const Eigen::VectorXd& delta, bool with_tangent) {
  const Model& model = scene_.model;
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(model, scene_.contact);
  ModelState state = base_;
  state.increment += delta;
  if (move_converged) {
    // The same current positions, reached from converged positions moved by δu.
    for (std::size_t node = 0; node < model.nodes.size(); ++node) {
      const int at = kDofsPerNode * static_cast<int>(node);
      state.position_converged[node] += delta.segment<3>(at);
      state.increment.segment<3>(at) = base_.increment.segment<3>(at);
    }
  }
  ModelState converged = state;
  converged.increment.setZero();
  contact->begin_substep(model, converged);
  SystemAssembly assembly(model.dof_count());
  assembly.clear(with_tangent);
  const bool assembled = contact->assemble(model, state, assembly);
  EXPECT_TRUE(assembled) << contact->failure_reason();
  contact->commit(model, state);
  reports_ = contact->reports();
  Evaluated out;
  out.residual = assembly.residual();
  for (const ContactReport& report : reports_) {
    out.energy += 0.5 * report.force_on_a.norm() * std::abs(report.gap);
  }
  if (with_tangent) out.tangent = Eigen::MatrixXd(assembly.tangent());
  return out;
}

PairCheck check_formulation_pair(const CrossingPair& pair, double step) {
  const Scene scene = crossing_pair_scene(pair);
  FormulationPairEvaluator evaluate(scene, moved_state(scene.model));
  PairCheck check;
  check.energy = evaluate(Eigen::VectorXd::Zero(evaluate.dof_count()), false).energy;
  check.reports = evaluate.reports();
  check.smallest_gap = std::numeric_limits<double>::infinity();
  for (const ContactReport& report : check.reports) {
    check.smallest_gap = std::min(check.smallest_gap, std::abs(report.gap));
  }
  check.errors =
      check_derivatives(std::ref(evaluate), Eigen::VectorXd::Constant(evaluate.dof_count(), step));
  char text[96];
  std::snprintf(text, sizeof text, "residual %.2e tangent %.2e over %zu points",
                check.errors.residual, check.errors.tangent, check.reports.size());
  ::testing::Test::RecordProperty("fd_errors_" + pair.formulation + "_" + pair.element_type + "_" +
                                      std::to_string(static_cast<int>(pair.angle_deg)),
                                  text);
  return check;
}

ModelState moved_state(const Model& model) {
  ModelState state = initial_state(model);
  for (int dof = 0; dof < model.dof_count(); ++dof) {
    state.increment[dof] = 1e-4 * std::sin(1.0 + 0.7 * dof);
  }
  return state;
}

}  // namespace bc::test_support
