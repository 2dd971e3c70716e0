// beamcontact: the command line of the benchmark harness.
//   beamcontact run SCENE [--out DIR] [--formulation F] [--penalty EPS] [--no-vtk] [--quiet]
//   beamcontact check SCENE...
//   beamcontact suite NAME [--results DIR] [--runs DIR]
//   beamcontact formulations [--markdown]
// Exit codes (kExit* below, listed in --help): 0 success, 1 a run did not converge,
// 2 bad input (scene file or command line), 3 an output could not be written,
// 4 internal error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "benchmarks/harness/output_files.hpp"
#include "benchmarks/harness/provenance.hpp"
#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"
#include "benchmarks/harness/suite.hpp"
#include "formulations/contact_factory.hpp"
#include "formulations/registry.hpp"

namespace {

constexpr int kExitSuccess = 0;
constexpr int kExitNotConverged = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitOutputFailed = 3;
constexpr int kExitInternalError = 4;

constexpr const char* kExitCodeHelp =
    "Exit codes:\n"
    "  0  success (every run converged; check: every scene valid)\n"
    "  1  a run did not converge (its outputs hold what converged; the reason is in\n"
    "     summary.json and on stderr)\n"
    "  2  bad input: a scene file, a suite name, a command-line option or\n"
    "     BEAMCONTACT_DATA_DIR (nothing is written)\n"
    "  3  an output file or folder could not be written (permissions, full disk)\n"
    "  4  internal error (please report it with the scene)";

struct RunArguments {
  std::string scene_file;
  std::string out;
  std::string formulation;
  std::optional<double> penalty;
  bool no_vtk = false;
  bool quiet = false;
};

int run_command(const RunArguments& arguments) {
  bc::Scene scene = bc::read_scene(arguments.scene_file);
  bc::RunOptions options;
  options.output_dir = arguments.out.empty() ? std::filesystem::path("runs") / scene.name
                                             : std::filesystem::path(arguments.out);
  if (!arguments.formulation.empty()) options.formulation = arguments.formulation;
  options.penalty = arguments.penalty;
  if (arguments.no_vtk) options.vtk = false;
  options.progress = !arguments.quiet;
  const bc::RunOutcome outcome = bc::run_scene(std::move(scene), options);
  const bc::SolveResult& solve = outcome.solve;
  const std::string& file = arguments.scene_file;
  if (solve.converged) {
    std::fprintf(stderr,
                 "%s: converged, %d sub-steps, %d Newton iterations, %d bisections, %.3f s -> %s\n",
                 file.c_str(), solve.substeps, solve.newton_iterations, solve.bisections,
                 outcome.wall_time_s, outcome.output_dir.string().c_str());
    return kExitSuccess;
  }
  std::fprintf(stderr, "%s: NOT converged: stopped at t = %.6g: %s (outputs up to there in %s)\n",
               file.c_str(), solve.final_time, solve.failure.c_str(),
               outcome.output_dir.string().c_str());
  return kExitNotConverged;
}

int check_command(const std::vector<std::string>& files) {
  for (const std::string& file : files) {
    bc::Scene scene = bc::read_scene(file);
    bc::apply_run_options(scene, bc::RunOptions{});
    std::printf("%s: ok (%zu beams, %zu elements, %zu nodes, %zu steps, contact %s)\n",
                file.c_str(), scene.model.beams.size(), scene.model.elements.size(),
                scene.model.nodes.size(), scene.model.steps.size(),
                scene.contact.formulation.c_str());
  }
  return kExitSuccess;
}

int formulations_command(bool markdown) {
  if (markdown) {
    std::fputs(bc::formulation_support_table().c_str(), stdout);
    return kExitSuccess;
  }
  for (const bc::FormulationEntry& entry : bc::formulation_registry()) {
    std::printf("%s", entry.name.c_str());
    for (const std::string& alias : entry.aliases) std::printf(" (%s)", alias.c_str());
    std::printf(": %s\n", entry.summary.c_str());
    std::printf("  sections: %s\n  crossing angles: %s\n  points per pair: %s\n",
                entry.capability.sections.c_str(), entry.capability.crossing_angles.c_str(),
                entry.capability.points_per_pair.c_str());
    std::printf("  penalty [%s]; settings in [contact.%s]:", entry.capability.penalty_unit.c_str(),
                entry.name.c_str());
    for (const std::string_view key : entry.setting_keys) {
      std::printf(" %.*s", static_cast<int>(key.size()), key.data());
    }
    std::printf("\n  maths: %s\n", entry.documentation.c_str());
  }
  return kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"beamcontact " + bc::build_info().version +
               ": benchmark harness for beam-to-beam contact formulations"};
  app.set_version_flag("--version", std::string(bc::build_info().version) + " (commit " +
                                        bc::build_info().git_commit + ", " +
                                        bc::build_info().build_type + ")");
  app.require_subcommand(1);
  app.footer(kExitCodeHelp);
  app.option_defaults()->always_capture_default();

  RunArguments run_arguments;
  CLI::App* run = app.add_subcommand("run", "solve one scene and write its outputs");
  run->add_option("scene", run_arguments.scene_file, "scene file (TOML)")->required();
  run->add_option("--out", run_arguments.out, "output folder (default: runs/<scene name>)");
  run->add_option("--formulation", run_arguments.formulation,
                  "contact formulation, overrides the scene's [contact] formulation")
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            const std::vector<std::string>& names = bc::known_formulations();
            if (std::find(names.begin(), names.end(), name) != names.end()) return {};
            return "unknown formulation '" + name +
                   "' (registered: " + bc::formulation_names_with_aliases() + ")";
          },
          "FORMULATION"))
      ->option_text("one of: " + bc::formulation_names_with_aliases());
  run->add_option("--penalty", run_arguments.penalty,
                  "penalty parameter, overrides the scene (> 0; units of the formulation)");
  run->add_flag("--no-vtk", run_arguments.no_vtk, "do not write ParaView files");
  run->add_flag("--quiet", run_arguments.quiet, "no progress line");

  std::vector<std::string> check_files;
  CLI::App* check = app.add_subcommand("check", "validate scene files without solving");
  check->add_option("scenes", check_files, "scene files (TOML)")->required();

  std::string suite_name, results_dir = "results", runs_dir = "runs";
  CLI::App* suite =
      app.add_subcommand("suite", "run a named suite and write its tables and figures");
  suite->add_option("name", suite_name, "suite name")
      ->required()
      ->check(CLI::IsMember(bc::suite_names()));
  suite->add_option("--results", results_dir, "folder for tables and figures");
  suite->add_option("--runs", runs_dir, "folder for the individual runs");

  bool markdown = false;
  CLI::App* formulations = app.add_subcommand(
      "formulations", "list the registered contact formulations and what each supports");
  formulations->add_flag("--markdown", markdown,
                         "print the support table as Markdown (as in README.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int printed = app.exit(error);
    return printed == 0 ? kExitSuccess : kExitBadInput;
  }
  try {
    if (*run) return run_command(run_arguments);
    if (*check) return check_command(check_files);
    if (*formulations) return formulations_command(markdown);
    if (*suite) {
      return bc::run_suite(suite_name, bc::data_directory(), results_dir, runs_dir)
                 ? kExitSuccess
                 : kExitNotConverged;
    }
  } catch (const bc::SceneError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return kExitBadInput;
  } catch (const bc::DataDirectoryError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return kExitBadInput;
  } catch (const bc::OutputError& error) {
    std::fprintf(stderr, "error: output: %s\n", error.what());
    return kExitOutputFailed;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "internal error: %s\n", error.what());
    return kExitInternalError;
  }
  return kExitSuccess;
}
