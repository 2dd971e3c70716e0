// beamcontact: the command line of the benchmark harness.
//   beamcontact run SCENE [--out DIR] [--formulation F] [--penalty EPS] [--no-vtk]
//   beamcontact check SCENE...
//   beamcontact suite NAME [--results DIR] [--runs DIR]
// Exit codes: 0 success, 1 a run did not converge, 2 bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"
#include "benchmarks/harness/suite.hpp"

namespace {

constexpr int kExitNotConverged = 1;
constexpr int kExitBadInput = 2;

int run_command(const std::string& scene_file, const std::string& out,
                const std::string& formulation, std::optional<double> penalty, bool no_vtk,
                bool quiet) {
  bc::Scene scene = bc::read_scene(scene_file);
  bc::RunOptions options;
  options.output_dir =
      out.empty() ? std::filesystem::path("runs") / scene.name : std::filesystem::path(out);
  if (!formulation.empty()) options.formulation = formulation;
  options.penalty = penalty;
  if (no_vtk) options.vtk = false;
  options.progress = !quiet;
  const bc::RunOutcome outcome = bc::run_scene(std::move(scene), options);
  const bc::SolveResult& solve = outcome.solve;
  if (solve.converged) {
    std::fprintf(stderr,
                 "%s: converged, %d sub-steps, %d Newton iterations, %d bisections, %.3f s -> %s\n",
                 scene_file.c_str(), solve.substeps, solve.newton_iterations, solve.bisections,
                 outcome.wall_time_s, outcome.output_dir.string().c_str());
    return 0;
  }
  std::fprintf(stderr, "%s: NOT converged: stopped at t = %.6g: %s (outputs up to there in %s)\n",
               scene_file.c_str(), solve.final_time, solve.failure.c_str(),
               outcome.output_dir.string().c_str());
  return kExitNotConverged;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"beamcontact: benchmark harness for beam-to-beam contact formulations"};
  app.set_version_flag("--version", BEAMCONTACT_VERSION);
  app.require_subcommand(1);

  std::string scene_file, out, formulation;
  std::optional<double> penalty;
  bool no_vtk = false, quiet = false;
  CLI::App* run = app.add_subcommand("run", "solve one scene and write its outputs");
  run->add_option("scene", scene_file, "scene file (TOML)")->required();
  run->add_option("--out", out, "output folder (default: runs/<scene name>)");
  run->add_option("--formulation", formulation,
                  "contact formulation: none, msms, point_to_point, line_to_line, node_to_surface");
  run->add_option("--penalty", penalty, "penalty parameter [N/m], overrides the scene");
  run->add_flag("--no-vtk", no_vtk, "do not write ParaView files");
  run->add_flag("--quiet", quiet, "no progress line");

  std::vector<std::string> check_files;
  CLI::App* check = app.add_subcommand("check", "validate scene files without solving");
  check->add_option("scenes", check_files, "scene files (TOML)")->required();

  std::string suite_name, results_dir = "results", runs_dir = "runs";
  CLI::App* suite =
      app.add_subcommand("suite", "run a named suite and write its tables and figures");
  suite->add_option("name", suite_name, "suite name (" + bc::suite_names() + ")")->required();
  suite->add_option("--results", results_dir, "folder for tables and figures");
  suite->add_option("--runs", runs_dir, "folder for the individual runs");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return run_command(scene_file, out, formulation, penalty, no_vtk, quiet);
    if (*check) {
      for (const std::string& file : check_files) {
        bc::Scene scene = bc::read_scene(file);
        bc::apply_run_options(scene, bc::RunOptions{});
        std::printf("%s: ok (%zu beams, %zu elements, %zu nodes, %zu steps, contact %s)\n",
                    file.c_str(), scene.model.beams.size(), scene.model.elements.size(),
                    scene.model.nodes.size(), scene.model.steps.size(),
                    scene.contact.formulation.c_str());
      }
      return 0;
    }
    if (*suite) {
      return bc::run_suite(suite_name, BEAMCONTACT_SOURCE_DIR, results_dir, runs_dir)
                 ? 0
                 : kExitNotConverged;
    }
  } catch (const bc::SceneError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return kExitBadInput;
  }
  return 0;
}
