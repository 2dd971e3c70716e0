// Uses the installed library the way another program would: reads a shipped scene
// from the installed data folder, solves it and compares the tip deflection with
// the value the scene declares as its reference. Exit 0 only if it matches.
#include <beamcontact/beams/model_state.hpp>
#include <beamcontact/beams/static_solver.hpp>
#include <beamcontact/benchmarks/harness/scene.hpp>
#include <cmath>
#include <cstdio>

int main() {
  const bc::Scene scene = bc::read_scene(CONSUMER_SCENE);
  bc::ModelState state = bc::initial_state(scene.model);
  const bc::SolveResult result = bc::solve_static(scene.model, state, nullptr, {});
  if (!result.converged || scene.references.empty()) {
    std::fprintf(stderr, "consumer: solve failed or no reference: %s\n", result.failure.c_str());
    return 1;
  }
  const bc::ReferenceValue& reference = scene.references.front();
  int node = -1;
  for (const bc::Monitor& monitor : scene.model.monitors) {
    if (monitor.name == reference.monitor) node = monitor.node;
  }
  const double computed =
      reference.component < 3
          ? bc::total_displacement(scene.model, state, node)[reference.component]
          : state.rotation_total[node][reference.component - 3];
  const double error = std::abs(computed - reference.value) / reference.scale;
  std::printf("consumer: %s %s.%s = %.9g, reference %.9g, error %.2e\n", scene.name.c_str(),
              reference.monitor.c_str(), reference.quantity.c_str(), computed, reference.value,
              error);
  return error <= reference.tolerance ? 0 : 1;
}
