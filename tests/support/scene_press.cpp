#include "tests/support/scene_press.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "formulations/contact_factory.hpp"

namespace bc::test_support {

ScenePress press(const Scene& scene) {
  const std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, scene.contact);
  EXPECT_NE(contact, nullptr);
  ScenePress run;
  ModelState state = initial_state(scene.model);
  SolveObserver observer;
  observer.on_iteration = [&](const NewtonRecord& record) { run.iterations.push_back(record); };
  observer.on_substep = [&](const SubstepRecord&, const ModelState&,
                            const std::vector<NodeReaction>&) {
    run.force_on_a = Vec3::Zero();
    double largest = 0.0;
    for (const ContactReport& report : contact->reports()) {
      run.force_on_a += report.force_on_a;
      if (report.force_on_a.norm() > largest) {
        largest = report.force_on_a.norm();
        run.point_a = report.point_a;
      }
    }
  };
  run.result = solve_static(scene.model, state, contact.get(), observer);
  return run;
}

}  // namespace bc::test_support
