// Named suites of scenes × formulations, run by `beamcontact suite NAME`. Each
// suite writes its runs under RUNS/<suite>/<scene>[_<formulation>]/ and a table
// results/<suite>/README.md (+ summary.csv, summary.json) stating the command
// that regenerates it and the machine and build that produced it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bc {

struct SuiteEntry {
  std::string scene;        ///< path relative to benchmarks/scenes/
  std::string formulation;  ///< empty: the scene's own
};

/// The suite names: "default" first, then the others.
std::vector<std::string> suite_names();
/// The entries of a suite; throws std::invalid_argument for an unknown name.
std::vector<SuiteEntry> suite_entries(const std::string& name);

/// Runs a suite; returns true if every run converged.
bool run_suite(const std::string& name, const std::filesystem::path& data_dir,
               const std::filesystem::path& results_dir, const std::filesystem::path& runs_dir);

}  // namespace bc
