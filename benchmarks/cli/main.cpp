// beamcontact: the command line of the benchmark harness.
//   beamcontact run SCENE [--out DIR] [--formulation F] [--penalty EPS] [--refine N]
//                         [--convergence strict|paper]
//                   [--substeps-factor N] [--set FORMULATION.KEY=VALUE]... [--no-vtk]
//                   [--snapshot-times T,...] [--verify] [--quiet]
//   beamcontact check SCENE...
//   beamcontact bench SUITE [--out DIR] [--runs DIR] [--jobs N] [--shard i/N]
//                     [--filter REGEX] [--dry-run] [--force]      (alias: suite)
//   beamcontact merge OUT SHARD_OUT...
//   beamcontact formulations [--markdown]
// Exit codes (kExit* below, listed in --help): 0 success, 1 a run did not converge,
// 2 bad input (scene or suite file, command line), 3 an output could not be written,
// 4 internal error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <tuple>

#include "benchmarks/harness/bench.hpp"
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
    "Scene limits (checked by run and check before solving): at most 200000 elements,\n"
    "100000 initial sub-steps and an estimated 10000 MB of VTK output per scene; raise\n"
    "them in the scene's [limits] table (max_elements, max_substeps, max_output_mb).\n"
    "Every number in a scene is finite and at most 1e50 in magnitude.\n\n"
    "Exit codes:\n"
    "  0  success (every run converged; check: every scene valid)\n"
    "  1  a run did not converge (its outputs hold what converged; the reason is in\n"
    "     summary.json and on stderr; bench: the failed runs are listed)\n"
    "  2  bad input: a scene or suite file, a suite name, a command-line option or\n"
    "     BEAMCONTACT_DATA_DIR (nothing is written)\n"
    "  3  an output file or folder could not be written (permissions, full disk)\n"
    "  4  internal error (please report it with the scene)";

struct RunArguments {
  std::string scene_file;
  std::string out;
  std::string formulation;
  std::optional<double> penalty;
  std::optional<int> refine;
  std::optional<int> substeps_factor;
  std::string convergence;
  std::vector<std::string> settings;
  std::vector<double> snapshot_times;
  bool no_vtk = false;
  bool verify = false;
  bool quiet = false;
};

/// "FORMULATION.KEY=VALUE" of --set: VALUE true/false, an integer, a number, or a
/// string ("quoted" to force a string).
bc::SceneOverrides::Setting parse_setting(const std::string& text) {
  const bc::OverrideOrigin origin{"command line", "--set " + text, 0};
  const std::size_t equals = text.find('=');
  const std::size_t dot = text.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= equals) {
    throw bc::SceneError(
        "command line", "--set",
        "expected FORMULATION.KEY=VALUE (e.g. msms.local_tolerance=1e-10), found '" + text + "'");
  }
  bc::SceneOverrides::Setting setting;
  setting.formulation = text.substr(0, dot);
  setting.key = text.substr(dot + 1, equals - dot - 1);
  setting.origin = origin;
  const std::string value = text.substr(equals + 1);
  long long integer = 0;
  double number = 0.0;
  const char* begin = value.data();
  const char* end = value.data() + value.size();
  const char* start = !value.empty() && value[0] == '+' ? begin + 1 : begin;
  if (value == "true" || value == "false") {
    setting.value.value = value == "true";
  } else if (value.size() >= 2 && value.front() == '"' && value.back() == '"') {
    setting.value.value = value.substr(1, value.size() - 2);
  } else if (auto r = std::from_chars(start, end, integer); r.ec == std::errc() && r.ptr == end) {
    setting.value.value = integer;
  } else if (auto d = std::from_chars(start, end, number); d.ec == std::errc() && d.ptr == end) {
    setting.value.value = number;
  } else {
    setting.value.value = value;
  }
  return setting;
}

int run_command(const RunArguments& arguments) {
  bc::SceneOverrides overrides;
  const auto from = [](const char* option) {
    return bc::OverrideOrigin{"command line", option, 0};
  };
  if (!arguments.formulation.empty()) {
    overrides.formulation =
        bc::SceneOverrides::Formulation{arguments.formulation, from("--formulation")};
  }
  if (arguments.penalty) {
    if (!(*arguments.penalty > 0.0) || !std::isfinite(*arguments.penalty)) {
      throw bc::SceneError("command line", "--penalty",
                           "expected a finite penalty > 0 (in the formulation's unit), found " +
                               std::to_string(*arguments.penalty));
    }
    overrides.penalty = bc::SceneOverrides::Penalty{*arguments.penalty, from("--penalty")};
  }
  if (arguments.refine)
    overrides.refine = bc::SceneOverrides::Factor{*arguments.refine, from("--refine")};
  if (arguments.substeps_factor) {
    overrides.substeps =
        bc::SceneOverrides::Factor{*arguments.substeps_factor, from("--substeps-factor")};
  }
  if (!arguments.convergence.empty()) {
    overrides.convergence =
        bc::SceneOverrides::Convergence{arguments.convergence, from("--convergence")};
  }
  for (const std::string& setting : arguments.settings) {
    overrides.settings.push_back(parse_setting(setting));
  }
  if (!std::is_sorted(arguments.snapshot_times.begin(), arguments.snapshot_times.end()) ||
      std::any_of(arguments.snapshot_times.begin(), arguments.snapshot_times.end(),
                  [](double t) { return !std::isfinite(t) || t < 0.0; })) {
    throw bc::SceneError("command line", "--snapshot-times",
                         "expected finite times ≥ 0 in increasing order");
  }
  bc::Scene scene = bc::read_scene(arguments.scene_file, overrides);
  bc::RunOptions options;
  options.output_dir = arguments.out.empty() ? std::filesystem::path("runs") / scene.name
                                             : std::filesystem::path(arguments.out);
  if (arguments.no_vtk) options.vtk = false;
  options.progress = !arguments.quiet;
  options.verify = arguments.verify;
  options.snapshot_times = arguments.snapshot_times;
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
  run->add_option("--refine", run_arguments.refine,
                  "multiply every beam's element count (node references follow)")
      ->check(CLI::Range(1, 1000));
  run->add_option("--substeps-factor", run_arguments.substeps_factor,
                  "multiply every step's initial sub-step count")
      ->check(CLI::Range(1, 100000));
  run->add_option("--convergence", run_arguments.convergence,
                  "Newton convergence test, overrides [solver] convergence: strict, or paper "
                  "(the paper code's criteria, docs/formulation.md (2.25a))")
      ->check(CLI::IsMember({"strict", "paper"}));
  run->add_option("--set", run_arguments.settings,
                  "a formulation setting FORMULATION.KEY=VALUE, e.g. msms.local_tolerance=1e-10 "
                  "(repeatable)")
      ->type_name("FORMULATION.KEY=VALUE");
  run->add_option("--snapshot-times", run_arguments.snapshot_times,
                  "write surface snapshots (snapshots/) at these times, e.g. 0,1,2")
      ->delimiter(',');
  run->add_flag("--no-vtk", run_arguments.no_vtk, "do not write ParaView files");
  run->add_flag("--verify", run_arguments.verify,
                "certify the gap of every active MS-MS contact at every converged sub-step by "
                "an independent distance (GJK on exact prisms, FCL on tessellations); "
                "summary.json 'verification', contacts.csv verified_gap, verify_disagreement, "
                "verify_tolerance, verify_method");
  run->add_flag("--quiet", run_arguments.quiet, "no progress line");

  std::vector<std::string> check_files;
  CLI::App* check = app.add_subcommand("check", "validate scene files without solving");
  check->add_option("scenes", check_files, "scene files (TOML)")->required();

  bc::BenchOptions bench_options;
  std::string bench_out, bench_runs, shard;
  CLI::App* bench = app.add_subcommand(
      "bench", "run a suite (scenes x formulations x sweeps) and write its tables and figures");
  bench->alias("suite");
  bench
      ->add_option("suite", bench_options.suite,
                   "suite name (a file of <data>/suites) or path to a suite .toml file")
      ->required();
  bench->add_option("--out", bench_out,
                    "folder for the tables and figures (default: results/<suite>)");
  bench->add_option("--runs", bench_runs, "folder for the run folders (default: runs/<suite>)");
  bench
      ->add_option("--jobs,-j", bench_options.jobs,
                   "runs at a time (default 0: one per hardware thread)")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--shard", shard,
                    "run only shard i of N: the runs whose index mod N is i-1 in the sorted run "
                    "list (combine the shards with merge)");
  bench->add_option("--filter", bench_options.filter,
                    "only the runs whose name matches this POSIX extended regular expression (and "
                    "the reference runs they need)");
  bench->add_flag("--dry-run", bench_options.dry_run, "list the expanded runs, run nothing");
  bench->add_flag("--force", bench_options.force, "rerun runs that could be reused");
  bool no_figures = false;
  bench->add_flag("--no-figures", no_figures, "do not run the plot script (e.g. in shards)");

  std::string merge_out;
  std::vector<std::string> merge_shards;
  CLI::App* merge = app.add_subcommand(
      "merge", "combine the output folders of bench --shard runs into one set of tables");
  merge->add_option("out", merge_out, "folder for the merged tables and figures")->required();
  merge->add_option("shards", merge_shards, "the shards' output folders (bench --out)")->required();
  bool merge_no_figures = false;
  merge->add_flag("--no-figures", merge_no_figures, "do not run the plot script");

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
    if (*bench) {
      if (!shard.empty()) {
        std::tie(bench_options.shard_index, bench_options.shard_count) = bc::parse_shard(shard);
      }
      bench_options.out = bench_out;
      bench_options.runs = bench_runs;
      bench_options.figures = !no_figures;
      return bc::run_bench(bench_options) == 0 ? kExitSuccess : kExitNotConverged;
    }
    if (*merge) {
      std::vector<std::filesystem::path> shards(merge_shards.begin(), merge_shards.end());
      return bc::merge_bench(merge_out, shards, !merge_no_figures) == 0 ? kExitSuccess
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
