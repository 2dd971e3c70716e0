#include "benchmarks/harness/run_scene.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "benchmarks/harness/run_output.hpp"
#include "formulations/contact_factory.hpp"
#include "formulations/registry.hpp"
#include "formulations/search/contact_certificate.hpp"

namespace bc {
namespace {

// One progress line on stderr, rewritten in place; silent when stderr is not a terminal.
class ProgressLine {
 public:
  ProgressLine(std::string scene, bool wanted)
      : scene_(std::move(scene)), enabled_(wanted && isatty(2)) {}
  ~ProgressLine() {
    if (enabled_ && written_) std::fputc('\n', stderr);
  }
  void show(int converged, double time, const std::string& step, int iterations) {
    if (!enabled_) return;
    std::fprintf(stderr, "\r%s: step '%s', sub-step %d, t = %.5g, Newton iterations %d   ",
                 scene_.c_str(), step.c_str(), converged + 1, time, iterations);
    std::fflush(stderr);
    written_ = true;
  }

 private:
  std::string scene_;
  bool enabled_;
  bool written_ = false;
};

}  // namespace

void apply_run_options(Scene& scene, const RunOptions& options) {
  const std::string file = scene.source.string();
  if (options.formulation) {
    const FormulationEntry* entry = find_formulation(*options.formulation);
    if (*options.formulation != "none" && entry == nullptr) {
      throw SceneError(file, "--formulation",
                       "unknown formulation '" + *options.formulation +
                           "'; registered: " + formulation_names_with_aliases());
    }
    scene.contact.formulation = entry == nullptr ? "none" : entry->name;
  }
  if (options.penalty) {
    if (!(*options.penalty > 0.0) || !(*options.penalty <= 1e50)) {
      throw SceneError(file, "--penalty",
                       "expected a penalty in (0, 1e50] (in the formulation's unit), found " +
                           std::to_string(*options.penalty));
    }
    // The selected formulation's own penalty, in its own unit (N/m for msms and ptp).
    if (scene.contact.formulation != "none") {
      scene.contact.tables[scene.contact.formulation]["penalty"] =
          SettingValue{*options.penalty, 0};
    }
  }
  if (options.vtk) scene.output.vtk = *options.vtk;
  check_output_limit(scene);
  try {
    check_contact_settings(scene.model, scene.contact);
  } catch (const ContactSettingsError& error) {
    throw SceneError(file, error.key(), error.message());
  } catch (const std::invalid_argument& error) {
    throw SceneError(file, "contact", error.what());
  }
}

RunOutcome run_scene(Scene scene, const RunOptions& options) {
  apply_run_options(scene, options);
  std::unique_ptr<ContactFormulation> contact =
      make_contact_formulation(scene.model, scene.contact);

  RunOutcome outcome;
  outcome.formulation = scene.contact.formulation;
  outcome.has_contact = contact != nullptr;
  outcome.output_dir = options.output_dir;

  RunRecorder recorder(scene, options.output_dir, scene.contact.formulation);
  recorder.write_vtu_in_background();
  if (contact) recorder.set_contact_settings(contact->settings_used());
  const bool verify = options.verify && contact != nullptr;
  const bool msms = scene.contact.formulation == "msms";
  CertificateSettings certificate_settings;
  if (msms) certificate_settings.surface = msms_surface_of(scene.contact);
  if (verify) recorder.enable_verification();
  if (!options.snapshot_times.empty()) recorder.set_snapshot_times(options.snapshot_times);
  ProgressLine progress(scene.name, options.progress);
  int total_iterations = 0;
  SolveObserver observer;
  observer.on_iteration = [&](const NewtonRecord& record) {
    recorder.record_iteration(record);
    ++total_iterations;
  };
  observer.on_attempt = [&](int converged, double time, const std::string& step) {
    progress.show(converged, time, step, total_iterations);
  };
  observer.on_substep = [&](const SubstepRecord& record, const ModelState& state,
                            const std::vector<NodeReaction>& reactions) {
    const std::vector<ContactReport> reports =
        contact ? contact->reports() : std::vector<ContactReport>{};
    if (!verify) {
      recorder.record_substep(record, state, reactions, reports);
      return;
    }
    const auto verify_start = std::chrono::steady_clock::now();
    std::vector<ContactCertificate> certificates;
    certificates.reserve(reports.size());
    for (const ContactReport& report : reports) {
      if (msms) {
        certificates.push_back(
            certify_msms_contact(scene.model, state, report, certificate_settings));
      } else {
        ContactCertificate skipped;
        skipped.skipped_reason = "not MS-MS";
        certificates.push_back(std::move(skipped));
      }
    }
    recorder.add_verification_time(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - verify_start).count());
    recorder.record_substep(record, state, reactions, reports, &certificates);
  };

  ModelState state = initial_state(scene.model);
  const auto start = std::chrono::steady_clock::now();
  outcome.solve = solve_static(scene.model, state, contact.get(), observer);
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (contact) outcome.contact = contact->statistics();
  if (outcome.solve.converged) {
    for (const ReferenceValue& reference : scene.references) {
      const auto monitor =
          std::find_if(scene.model.monitors.begin(), scene.model.monitors.end(),
                       [&](const Monitor& m) { return m.name == reference.monitor; });
      const int node = monitor->node;
      const Vec3 values = reference.component < 3 ? total_displacement(scene.model, state, node)
                                                  : state.rotation_total[node];
      ReferenceCheck check{reference, values[reference.component % 3], 0.0, false};
      check.error = std::abs(check.computed - reference.value) / reference.scale;
      check.passed = check.error <= reference.tolerance;
      outcome.references.push_back(check);
    }
  }
  recorder.finish(outcome.solve, contact ? &outcome.contact : nullptr, outcome.wall_time_s);
  return outcome;
}

}  // namespace bc
