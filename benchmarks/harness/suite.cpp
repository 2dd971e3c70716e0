#include "benchmarks/harness/suite.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "benchmarks/harness/output_files.hpp"
#include "benchmarks/harness/process.hpp"
#include "benchmarks/harness/provenance.hpp"
#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"

namespace bc {
namespace {

const std::map<std::string, std::vector<SuiteEntry>>& suites() {
  static const std::map<std::string, std::vector<SuiteEntry>> table{
      {"validation",
       {{"validation/cantilever_tip_load.toml", ""},
        {"validation/cantilever_tip_load_linear.toml", ""},
        {"validation/roll_up_circle.toml", ""},
        {"validation/bathe_bolourchi.toml", ""}}},
      {"paper",
       {{"paper/cantilever_case1.toml", ""},
        {"paper/cantilever_case2.toml", ""},
        {"paper/cantilever_case3.toml", ""},
        {"paper/cantilever_case4.toml", ""},
        {"paper/fibres_twisting.toml", ""}}},
  };
  return table;
}

}  // namespace

std::vector<std::string> suite_names() {
  std::vector<std::string> names{"default"};
  for (const auto& [name, entries] : suites()) names.push_back(name);
  return names;
}

std::vector<SuiteEntry> suite_entries(const std::string& name) {
  if (name == "default") {
    std::vector<SuiteEntry> entries = suites().at("validation");
    const auto& paper = suites().at("paper");
    entries.insert(entries.end(), paper.begin(), paper.end());
    return entries;
  }
  const auto found = suites().find(name);
  if (found == suites().end()) {
    std::string known;
    for (const std::string& suite : suite_names()) known += (known.empty() ? "" : ", ") + suite;
    throw std::invalid_argument("unknown suite '" + name + "' (expected one of " + known + ")");
  }
  return found->second;
}

namespace {

bool run_plots(const std::string& script, const std::filesystem::path& data_dir,
               const std::filesystem::path& runs, const std::filesystem::path& results) {
  const std::string python = plot_interpreter();
  if (python.empty()) {
    std::fprintf(stderr,
                 "warning: no python3 with matplotlib was found at configure time; "
                 "figures not made\n");
    return false;
  }
  return run_program({python, (data_dir / "plots" / script).string(), runs.string(),
                      results.string()}) == 0;
}

}  // namespace

bool run_suite(const std::string& name, const std::filesystem::path& data_dir,
               const std::filesystem::path& results_dir, const std::filesystem::path& runs_dir) {
  if (name == "default") {
    const bool validation = run_suite("validation", data_dir, results_dir, runs_dir);
    const bool paper = run_suite("paper", data_dir, results_dir, runs_dir);
    return validation && paper;
  }
  const std::vector<SuiteEntry> entries = suite_entries(name);
  // Validate every scene before solving any.
  std::vector<Scene> scenes;
  for (const SuiteEntry& entry : entries) {
    scenes.push_back(read_scene(data_dir / "scenes" / entry.scene));
    RunOptions options;
    if (!entry.formulation.empty()) options.formulation = entry.formulation;
    apply_run_options(scenes.back(), options);
  }
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream table;
  table << "| scene | formulation | converged | sub-steps | Newton iterations | bisections | "
           "max penetration [m] | wall time [s] |\n|---|---|---|---|---|---|---|---|\n";
  std::ostringstream csv;
  csv << "scene,formulation,converged,substeps,newton_iterations,bisections,max_penetration,wall_"
         "time_s\n";
  bool all_converged = true;
  std::ostringstream references;
  references << "| scene | monitor | quantity | computed | reference | error / scale | tolerance | "
                "source |\n|---|---|---|---|---|---|---|---|\n";
  bool any_reference = false;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    Scene& scene = scenes[i];
    const std::string label =
        scene.name + (entries[i].formulation.empty() ? "" : "_" + entries[i].formulation);
    std::fprintf(stderr, "[%zu/%zu] %s\n", i + 1, entries.size(), label.c_str());
    RunOptions options;
    options.output_dir = runs_dir / name / label;
    if (!entries[i].formulation.empty()) options.formulation = entries[i].formulation;
    const RunOutcome outcome = run_scene(scene, options);
    all_converged = all_converged && outcome.solve.converged;
    const double penetration = outcome.has_contact ? outcome.contact.max_penetration : 0.0;
    char line[512];
    std::snprintf(
        line, sizeof line, "| %s | %s | %s | %d | %d | %d | %s | %.3f |\n", scene.name.c_str(),
        outcome.formulation.c_str(), outcome.solve.converged ? "yes" : "**no**",
        outcome.solve.substeps, outcome.solve.newton_iterations, outcome.solve.bisections,
        outcome.has_contact ? std::to_string(penetration).c_str() : "–", outcome.wall_time_s);
    table << line;
    for (const ReferenceCheck& check : outcome.references) {
      any_reference = true;
      char reference_line[768];
      std::snprintf(reference_line, sizeof reference_line,
                    "| %s | %s | %s | %.9g | %.9g | %.2e | %.0e%s | %s |\n", scene.name.c_str(),
                    check.reference.monitor.c_str(), check.reference.quantity.c_str(),
                    check.computed, check.reference.value, check.error, check.reference.tolerance,
                    check.passed ? "" : " **exceeded**", check.reference.source.c_str());
      references << reference_line;
    }
    csv << scene.name << ',' << outcome.formulation << ',' << (outcome.solve.converged ? 1 : 0)
        << ',' << outcome.solve.substeps << ',' << outcome.solve.newton_iterations << ','
        << outcome.solve.bisections << ',' << penetration << ',' << outcome.wall_time_s << '\n';
    rows.push_back({{"scene", scene.name},
                    {"formulation", outcome.formulation},
                    {"converged", outcome.solve.converged},
                    {"substeps", outcome.solve.substeps},
                    {"newton_iterations", outcome.solve.newton_iterations},
                    {"bisections", outcome.solve.bisections},
                    {"max_penetration", penetration},
                    {"wall_time_s", outcome.wall_time_s},
                    {"failure", outcome.solve.failure}});
  }
  std::ostringstream readme;
  readme << "# Suite `" << name << "`\n\n"
         << "Generated by `build/bin/beamcontact suite " << name
         << " --results results --runs runs` "
         << "on " << provenance_line() << ". Do not edit by hand.\n\n"
         << table.str();
  if (any_reference) {
    readme << "\n## Computed against reference values\n\n" << references.str();
  }
  const std::filesystem::path folder = results_dir / name;
  write_file_atomically(folder / "README.md", readme.str());
  write_file_atomically(folder / "summary.csv", csv.str());
  nlohmann::json summary = provenance_json();
  summary["suite"] = name;
  summary["runs"] = rows;
  write_file_atomically(folder / "summary.json", summary.dump(2) + "\n");
  if (name == "paper") run_plots("paper_figures.py", data_dir, runs_dir / name, folder);
  return all_converged;
}

}  // namespace bc
