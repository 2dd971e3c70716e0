// Runs one scene through the static solver with the contact formulation it
// names (or an override), recording everything run_output.hpp writes.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_formulation.hpp"

namespace bc {

struct RunOptions {
  std::filesystem::path output_dir;        ///< where the outputs go (created)
  std::optional<std::string> formulation;  ///< overrides [contact] formulation
  std::optional<double> penalty;           ///< overrides [contact] penalty
  bool progress = true;                    ///< progress line on stderr (only if a terminal)
  std::optional<bool> vtk;                 ///< overrides [output] vtk
  std::vector<double> snapshot_times;      ///< surface snapshots for pictures (ascending)
  /// Certify every active MS-MS contact of every converged sub-step
  /// (formulations/search/contact_certificate.hpp); off: nothing is computed.
  bool verify = false;
};

/// A reference value of the scene against the computed end state.
struct ReferenceCheck {
  ReferenceValue reference;
  double computed = 0.0;
  double error = 0.0;  ///< |computed − value| / scale
  bool passed = false;
};

struct RunOutcome {
  SolveResult solve;
  double wall_time_s = 0.0;
  std::string formulation = "none";
  bool has_contact = false;
  ContactStatistics contact;
  std::filesystem::path output_dir;
  std::vector<ReferenceCheck> references;  ///< only for a converged run
};

/// Apply the overrides of `options` to the scene's settings and validate them
/// (throws SceneError naming the option). Nothing is written.
void apply_run_options(Scene& scene, const RunOptions& options);

/// Solve the scene and write its outputs. Invalid combinations are rejected
/// before anything is written (SceneError); a run that does not converge is an
/// outcome (solve.converged == false), with what converged kept on disk.
RunOutcome run_scene(Scene scene, const RunOptions& options);

}  // namespace bc
