// A scene solved with its own contact formulation, as the stress and closed-form tests
// use it: the solve's result, every Newton record, and at the last converged sub-step
// the resultant contact force on beam A and the contact point on A of the largest
// point force.
#pragma once

#include <vector>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"

namespace bc::test_support {

struct ScenePress {
  SolveResult result;
  Vec3 force_on_a = Vec3::Zero();        ///< resultant contact force at the last sub-step
  Vec3 point_a = Vec3::Zero();           ///< contact point on A of its largest point force
  std::vector<NewtonRecord> iterations;  ///< every Newton record of the run
};

/// Solves `scene` from its initial state with the formulation of its [contact] table.
ScenePress press(const Scene& scene);

}  // namespace bc::test_support
