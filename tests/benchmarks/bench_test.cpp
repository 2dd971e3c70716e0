// The benchmark harness (docs/harness.md): suite files read and validated
// (benchmarks/harness/suite.hpp), scene overrides (refine, substeps, penalty,
// formulation settings), and `beamcontact bench` / `merge` run as a user runs them:
// every kind of bad suite input exits with 2 naming the file, the key and the line;
// sweeps expand to the expected runs with their overrides applied; shards are
// disjoint and cover the suite; runs are reused unless --force; merged shards give
// the tables of the unsharded run; a run that cannot converge is listed and exits
// with 1; runs.csv, README.md, table.tex and the figures are written, without NaN; a
// bench killed with SIGKILL midway leaves the earlier tables, records and finished runs
// readable, and rerunning it reuses the finished runs and completes.
// Tiny scenes and suites live in a temporary data folder (BEAMCONTACT_DATA_DIR).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "benchmarks/harness/analytic.hpp"
#include "benchmarks/harness/run_record_internal.hpp"
#include "benchmarks/harness/scene.hpp"
#include "benchmarks/harness/suite.hpp"
#include "benchmarks/harness/suite_tables_internal.hpp"
#include "formulations/registry.hpp"
#include "tests/test_support.hpp"

extern char** environ;

namespace bc {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = std::string(BEAMCONTACT_BINARY_DIR) + "/bin/beamcontact";
const fs::path kSource(BEAMCONTACT_SOURCE_DIR);
constexpr int kExitNotConverged = 1;
constexpr int kExitBadInput = 2;

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

/// A clamped rod of 4 quadratic elements with a tip force (2 sub-steps); its tip
/// deflection is checked against Timoshenko's to 5 %.
std::string rod_scene(const std::string& extra = "") {
  return R"(# Test scene of bench_test.cpp: clamped rod with a tip force.
[scene]
name = "rod"

[[material]]
name = "steel"
E = 2.0e11
nu = 0.3

[[section]]
name = "circle"
a = 0.05
b = 0.05
n = 2

[[beam]]
name = "rod"
start = [0.0, 0.0, 0.0]
end = [1.0, 0.0, 0.0]
elements = 4
section = "circle"
material = "steel"

[[support]]
node = "rod.start"
dofs = "all"

[[monitor]]
name = "tip"
node = "rod.end"

[[monitor]]
name = "middle"
node = "rod.4"

[[monitor]]
name = "clamp"
node = "rod.start"

[[reference]]
monitor = "tip"
quantity = "uz"
value = -1.0236e-4
tolerance = 0.05
source = "Timoshenko, to 5 %"

[[step]]
name = "load"
end_time = 1.0
substeps = 2

  [[step.load]]
  node = "rod.end"
  force = [0.0, 0.0, -300.0]

[output]
vtk = false
)" + extra;
}

/// The rod with a second step it cannot converge in (cli_test.cpp explains the numbers).
std::string impossible_scene() {
  std::ostringstream roll;
  roll.precision(17);
  const double pi = 3.14159265358979;
  const double bending_stiffness = 2.0e11 * pi * 0.05 * 0.05 * 0.05 * 0.05 / 4.0;
  roll << "\n[[step]]\nname = \"roll\"\nend_time = 2.0\nsubsteps = 1\nadaptive = false\n\n"
       << "  [[step.load]]\n  node = \"rod.end\"\n  moment = [0.0, "
       << -0.3 * pi * bending_stiffness << ", 0.0]\n\n[solver]\nmax_iterations = 6\n";
  std::string text = rod_scene(roll.str());
  text.replace(text.find("name = \"rod\"\n\n[[material]]"), 12, "name = \"impossible\"");
  return text;
}

const char* kTinySuite = R"(# The test suite of bench_test.cpp.
[suite]
description = "tiny test suite"

[[runs]]
scenes = ["tiny/rod.toml"]

  [runs.sweep]
  refine = [1, 2]

[[runs]]
scenes = ["tiny/crossing.toml"]
formulations = ["msms", "point_to_point"]

[[reference]]
scene = "tiny/rod.toml"
refine = 4

[[reference]]
scene = "tiny/crossing.toml"
analytic = "crossing_cantilevers"

[[picture]]
scene = "tiny/crossing.toml"
times = [0.0, 1.0]
)";

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

/// A temporary data folder (scenes/tiny/, suites/, plots/ → the source's) and a working
/// folder, with BEAMCONTACT_DATA_DIR pointing at the data folder.
class BenchSandbox {
 public:
  BenchSandbox() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(::testing::TempDir()) /
            ("beamcontact_bench_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(work());
    fs::create_directories(root_ / "capture");
    fs::create_directories(data() / "suites");
    fs::create_symlink(kSource / "benchmarks" / "plots", data() / "plots");
    scene("tiny/rod.toml", rod_scene());
    scene("tiny/impossible.toml", impossible_scene());
    scene("tiny/crossing.toml",
          read_text(kSource / "benchmarks/scenes/validation/crossing_cantilevers_circular.toml"));
    suite("tiny", kTinySuite);
    setenv("BEAMCONTACT_DATA_DIR", data().c_str(), 1);
  }
  ~BenchSandbox() {
    unsetenv("BEAMCONTACT_DATA_DIR");
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  BenchSandbox(const BenchSandbox&) = delete;
  BenchSandbox& operator=(const BenchSandbox&) = delete;

  fs::path work() const { return root_ / "work"; }
  fs::path data() const { return root_ / "data"; }
  fs::path scenes() const { return data() / "scenes"; }
  void scene(const std::string& relative, const std::string& text) const {
    write_text(scenes() / relative, text);
  }
  fs::path suite(const std::string& name, const std::string& text) const {
    write_text(data() / "suites" / (name + ".toml"), text);
    return data() / "suites" / (name + ".toml");
  }

  /// Starts `beamcontact ARGS` in the working folder in a process group of its own
  /// (so that a test can kill it with its children) and returns its pid.
  pid_t start(const std::vector<std::string>& args) const {
    std::vector<std::string> argv_text{kBinary};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& arg : argv_text) argv.push_back(arg.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addchdir_np(&actions, work().c_str());
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    pid_t child = -1;
    if (posix_spawn(&child, argv[0], &actions, &attributes, argv.data(), environ) != 0) child = -1;
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    return child;
  }

  /// `beamcontact ARGS` in the working folder (argument vector, no shell).
  CliRun run(const std::vector<std::string>& args) const {
    std::vector<std::string> argv_text{kBinary};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& arg : argv_text) argv.push_back(arg.data());
    argv.push_back(nullptr);
    const std::string out = (root_ / "capture" / "stdout").string();
    const std::string err = (root_ / "capture" / "stderr").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addchdir_np(&actions, work().c_str());
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t child = 0;
    CliRun run;
    if (posix_spawn(&child, argv[0], &actions, nullptr, argv.data(), environ) == 0) {
      int status = 0;
      waitpid(child, &status, 0);
      run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    posix_spawn_file_actions_destroy(&actions);
    run.out = read_text(out);
    run.err = read_text(err);
    return run;
  }

 private:
  fs::path root_;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// runs.csv as rows of column → cell.
std::vector<std::map<std::string, std::string>> read_runs_csv(const fs::path& file) {
  const std::vector<std::string> lines = lines_of(read_text(file));
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const std::vector<std::string> header = split(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    // No field of these runs holds a comma (failure texts are only in the failing test).
    const std::vector<std::string> fields = split(lines[i]);
    EXPECT_EQ(fields.size(), header.size()) << lines[i];
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < fields.size(); ++k) row[header[k]] = fields[k];
    rows.push_back(row);
  }
  return rows;
}

/// Alphanumeric tokens, lower case.
std::vector<std::string> tokens_of(const std::string& text) {
  std::vector<std::string> tokens;
  std::string token;
  for (const char ch : text + " ") {
    if (std::isalnum(static_cast<unsigned char>(ch))) {
      token += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    } else if (!token.empty()) {
      tokens.push_back(token);
      token.clear();
    }
  }
  return tokens;
}

void expect_no_nonfinite_under(const fs::path& folder) {
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string extension = entry.path().extension().string();
    if (extension == ".png") continue;
    EXPECT_NE(extension, ".tmp") << entry.path();
    for (const std::string& token : tokens_of(read_text(entry.path()))) {
      EXPECT_TRUE(token != "nan" && token != "inf" && token != "infinity")
          << entry.path() << " holds '" << token << "'";
    }
  }
}

/// The message of the SceneError that reading and expanding `suite_text` throws.
std::string suite_error(const BenchSandbox& sandbox, const std::string& suite_text) {
  const fs::path file = sandbox.suite("bad", suite_text);
  try {
    expand_suite(read_suite(file, sandbox.scenes()));
  } catch (const SceneError& error) {
    EXPECT_EQ(error.file(), file.string()) << error.what();
    return error.what();
  }
  ADD_FAILURE() << "no error for:\n" << suite_text;
  return {};
}

// ---------------------------------------------------------------------------

TEST(BenchSuiteTest, EveryKindOfBadSuiteInputIsNamedWithFileKeyAndLine) {
  const BenchSandbox sandbox;
  const std::string file = (sandbox.data() / "suites" / "bad.toml").string();
  struct Bad {
    std::string text;
    std::string expected;  ///< after "<file>: "
  };
  const std::vector<Bad> bad{
      {"[[run]]\nscenes = [\"tiny/rod.toml\"]\n", "run: unknown key 'run' (did you mean 'runs'?)"},
      {"[[runs]]\nscene = [\"tiny/rod.toml\"]\n",
       "runs[0].scene: unknown key 'scene' (did you mean 'scenes'?)"},
      {"[suite]\ndescripton = \"x\"\n[[runs]]\nscenes = [\"tiny/rod.toml\"]\n",
       "suite.descripton: unknown key 'descripton' (did you mean 'description'?)"},
      {"[[runs]]\nscenes = [\"tiny/rdo.toml\"]\n",
       "runs[0].scenes: no scene file 'tiny/rdo.toml' in the scene folder"},
      {"[[runs]]\nscenes = [\"tiny/*.tmol\"]\n",
       "runs[0].scenes: the pattern 'tiny/*.tmol' matches no"},
      {"[[runs]]\nscenes = [\"tiny/crossing.toml\"]\nformulations = [\"msm\"]\n",
       "runs[0].formulations: unknown formulation 'msm' (did you mean 'msms'?)"},
      {"[[runs]]\nscenes = [\"tiny/crossing.toml\"]\n[runs.sweep]\nmsms.local_tolernce = [1e-10]\n",
       "runs[0].sweep.msms.local_tolernce: unknown key 'local_tolernce' (did you mean "
       "'local_tolerance'?)"},
      {"[[runs]]\nscenes = [\"tiny/crossing.toml\"]\n[runs.sweep]\nmssm.local_tolerance = "
       "[1e-10]\n",
       "runs[0].sweep.mssm: unknown key 'mssm' (did you mean 'msms'?)"},
      {"[[runs]]\nscenes = [\"tiny/crossing.toml\"]\nformulations = [\"msms\"]\n[runs.sweep]\n"
       "point_to_point.parallel_angle_deg = [1.0]\n",
       "runs[0].sweep.point_to_point.parallel_angle_deg: no run of this block uses formulation "
       "'point_to_point'"},
      {"[[runs]]\nscenes = [\"tiny/crossing.toml\"]\n[runs.sweep]\nrefine = [0, 2]\n",
       "runs[0].sweep.refine: expected integers in [1, 1000], found 0 at position 0"},
      {"[[runs]]\nscenes = [\"tiny/crossing.toml\"]\n[runs.sweep]\npenalty = [1e8, -1.0]\n",
       "runs[0].sweep.penalty: expected finite numbers > 0, found -1 at position 1"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[runs.sweep]\npenalty = [1e8]\n",
       "runs[0].sweep.penalty: no run of this block has a contact formulation"},
      {"[[runs]]\nscenes = [\"tiny/crossing.toml\"]\n[runs.sweep]\nmsms.local_tolerance = [0.5]\n",
       "runs[0].sweep.msms.local_tolerance: "},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[runs.sweep]\nrefine = [1, 1]\n",
       "runs[0].sweep.refine: the value 1 is listed twice"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"\n", "TOML syntax error at line 2"},
      {"[suite]\ninclude = [\"tinny\"]\n",
       "suite.include: no suite 'tinny' next to this file (did "
       "you mean 'tiny'?)"},
      {"[suite]\ndescription = \"no runs\"\n", "runs: the suite has no [[runs]]"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[[reference]]\nscene = \"tiny/crossing.toml\"\n"
       "analytic = \"crossing_cantilevers\"\n",
       "reference[0]: no run of the suite uses scene 'tiny/crossing.toml'"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[[reference]]\nscene = \"tiny/rod.toml\"\n"
       "analytic = \"crossing_cantilevers\"\n",
       "reference[0]: the analytic reference 'crossing_cantilevers' does not apply to scene "
       "'tiny/rod.toml': needs exactly two beams"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[[reference]]\nscene = \"tiny/rod.toml\"\n"
       "analytic = \"crosing_cantilevers\"\n",
       "reference[0].analytic: unknown analytic reference 'crosing_cantilevers' (did you mean "
       "'crossing_cantilevers'?)"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[[reference]]\nscene = \"tiny/rod.toml\"\n"
       "refine = 2\ndisplacement_monitors = [\"tpi\"]\n",
       "reference[0]: scene 'tiny/rod.toml' has no monitor 'tpi' (monitors: tip, middle, clamp)"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[[reference]]\nscene = \"tiny/rod.toml\"\n"
       "refine = [2, 4]\n",
       "reference[0].refine: expected one value for the reference run, found an array"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[[picture]]\nscene = \"tiny/rod.toml\"\n"
       "formulation = \"msms\"\n",
       "picture[0]: no run of the suite uses scene 'tiny/rod.toml' with formulation 'msms'"},
      {"[[runs]]\nscenes = [\"tiny/rod.toml\"]\n[runs.sweep]\nrefine = [300000]\n",
       "runs[0].sweep.refine: expected integers in [1, 1000], found 300000"},
  };
  for (const Bad& entry : bad) {
    const std::string message = suite_error(sandbox, entry.text);
    EXPECT_NE(message.find(file + ": " + entry.expected), std::string::npos)
        << "expected: " << entry.expected << "\ngot: " << message;
  }
  // Lines: the sweep value that the scene reader rejects is named with its line.
  const std::string tolerance = suite_error(
      sandbox,
      "[[runs]]\nscenes = [\"tiny/crossing.toml\"]\n\n[runs.sweep]\nmsms.local_tolerance = "
      "[1e-10, 0.5]\n");
  EXPECT_NE(tolerance.find("(line 5)"), std::string::npos) << tolerance;
  EXPECT_NE(tolerance.find("contact.msms.local_tolerance"), std::string::npos) << tolerance;
  EXPECT_NE(tolerance.find("crossing.toml"), std::string::npos) << tolerance;
  const std::string unknown = suite_error(sandbox, "\n\n[[runz]]\n");
  EXPECT_NE(unknown.find("(line 3)"), std::string::npos) << unknown;
  // An include cycle.
  sandbox.suite("cycle_a", "[suite]\ninclude = [\"cycle_b\"]\n");
  sandbox.suite("cycle_b", "[suite]\ninclude = [\"cycle_a\"]\n");
  try {
    read_suite(sandbox.data() / "suites" / "cycle_a.toml", sandbox.scenes());
    ADD_FAILURE() << "no error for an include cycle";
  } catch (const SceneError& error) {
    EXPECT_NE(std::string(error.what()).find("include cycle: cycle_a → cycle_b → cycle_a"),
              std::string::npos)
        << error.what();
  }
}

TEST(BenchSuiteTest, BadSuitesExitWithTwoAndWriteNothing) {
  const BenchSandbox sandbox;
  const fs::path bad = sandbox.suite(
      "bad",
      "[[runs]]\nscenes = [\"tiny/crossing.toml\"]\n[runs.sweep]\nmsms.local_tolernce = [1]\n");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"bench", "bad"}, std::vector<std::string>{"bench", bad.string()},
        std::vector<std::string>{"bench", "no_such_suite"},
        std::vector<std::string>{"bench", "tiny", "--shard", "3/2"},
        std::vector<std::string>{"bench", "tiny", "--filter", "(unclosed"},
        std::vector<std::string>{"bench", "tiny", "--filter", "matches_nothing"},
        std::vector<std::string>{"run", (sandbox.scenes() / "tiny/crossing.toml").string(), "--set",
                                 "msms.local_tolerance=0.5"},
        std::vector<std::string>{"run", (sandbox.scenes() / "tiny/rod.toml").string(), "--penalty",
                                 "1e8"}}) {
    const CliRun run = sandbox.run(args);
    EXPECT_EQ(run.exit_code, kExitBadInput) << args[1] << "\n" << run.err;
    EXPECT_NE(run.err.find("error: "), std::string::npos) << run.err;
    EXPECT_TRUE(fs::is_empty(sandbox.work())) << args[1];
  }
  const CliRun named = sandbox.run({"bench", "bad"});
  EXPECT_NE(named.err.find("bad.toml: runs[0].sweep.msms.local_tolernce: unknown key"),
            std::string::npos)
      << named.err;
  const CliRun unknown = sandbox.run({"bench", "tinny"});
  EXPECT_NE(unknown.err.find("did you mean 'tiny'?"), std::string::npos) << unknown.err;
  const CliRun set = sandbox.run({"run", (sandbox.scenes() / "tiny/crossing.toml").string(),
                                  "--set", "msms.local_tolerance=0.5"});
  EXPECT_NE(set.err.find("command line: --set msms.local_tolerance=0.5: "), std::string::npos)
      << set.err;
}

TEST(BenchSuiteTest, SuiteVerifyPassesVerifyToEveryRun) {
  const BenchSandbox sandbox;
  for (const bool verify : {true, false}) {
    const fs::path file =
        sandbox.suite(verify ? "verified" : "unverified",
                      std::string("[suite]\nverify = ") + (verify ? "true" : "false") + R"(

[[runs]]
scenes = ["tiny/crossing.toml"]
formulations = ["msms", "ptp"]
)");
    const Suite suite = read_suite(file, sandbox.scenes());
    EXPECT_EQ(suite.verify, verify);
    const std::vector<SuiteRun> runs = expand_suite(suite);
    ASSERT_EQ(runs.size(), 2u);
    for (const SuiteRun& run : runs) {
      EXPECT_EQ(std::count(run.arguments.begin(), run.arguments.end(), "--verify"), verify ? 1 : 0)
          << run.name;
    }
  }
}

TEST(BenchSuiteTest, SweepsExpandWithTheirOverridesApplied) {
  const BenchSandbox sandbox;
  const fs::path file = sandbox.suite("sweeps", R"(
[[runs]]
scenes = ["tiny/crossing.toml"]
formulations = ["msms", "ptp"]

  [runs.sweep]
  penalty = [1e7, 1e8]
  refine = [1, 2]
  substeps = [3]
  msms.local_tolerance = [1e-10, 1e-12]

[[runs]]
scenes = ["tiny/*.toml"]
formulations = ["scene"]
)");
  const Suite suite = read_suite(file, sandbox.scenes());
  const std::vector<SuiteRun> runs = expand_suite(suite);
  // msms: 2 × 2 × 1 × 2 = 8, point_to_point: 2 × 2 × 1 = 4; then crossing, impossible, rod.
  ASSERT_EQ(runs.size(), 8u + 4u + 3u);
  std::map<std::string, const SuiteRun*> by_name;
  for (const SuiteRun& run : runs) by_name[run.name] = &run;
  EXPECT_EQ(by_name.size(), runs.size());
  const std::string base = "tiny.crossing__";
  for (const std::string& name :
       {base + "msms__penalty-1e7__refine-1__substeps-3__msms.local_tolerance-1e-10",
        base + "msms__penalty-1e8__refine-2__substeps-3__msms.local_tolerance-1e-12",
        base + "point_to_point__penalty-1e8__refine-2__substeps-3", base + "msms",
        std::string("tiny.rod__none"), std::string("tiny.impossible__none")}) {
    EXPECT_EQ(by_name.count(name), 1u) << name;
  }
  const SuiteRun& plain = *by_name.at(base + "msms");
  const SuiteRun& refined =
      *by_name.at(base + "msms__penalty-1e8__refine-2__substeps-3__msms.local_tolerance-1e-12");
  const SuiteRun& ptp = *by_name.at(base + "point_to_point__penalty-1e8__refine-2__substeps-3");
  const Model& coarse = plain.scene_model->model;
  const Model& fine = refined.scene_model->model;
  // refine 2 doubles every beam's elements; the monitors stay at the same points.
  ASSERT_EQ(coarse.beams.size(), fine.beams.size());
  for (std::size_t b = 0; b < coarse.beams.size(); ++b) {
    EXPECT_EQ(fine.beams[b].elements.size(), 2 * coarse.beams[b].elements.size());
  }
  ASSERT_EQ(coarse.monitors.size(), fine.monitors.size());
  for (std::size_t m = 0; m < coarse.monitors.size(); ++m) {
    EXPECT_LT((coarse.nodes[coarse.monitors[m].node].reference_position -
               fine.nodes[fine.monitors[m].node].reference_position)
                  .norm(),
              1e-12)
        << coarse.monitors[m].name;
  }
  EXPECT_EQ(fine.steps[0].substeps, 3 * coarse.steps[0].substeps);
  EXPECT_EQ(ptp.scene_model->contact.formulation, "point_to_point");
  // The penalty is the selected formulation's own; the other settings its table's.
  const auto& table = refined.scene_model->contact.tables.at("msms");
  EXPECT_EQ(std::get<double>(table.at("penalty").value), 1e8);
  EXPECT_EQ(std::get<double>(table.at("local_tolerance").value), 1e-12);
  EXPECT_EQ(
      std::get<double>(ptp.scene_model->contact.tables.at("point_to_point").at("penalty").value),
      1e8);
  EXPECT_EQ(ptp.scene_model->contact.tables.count("msms") == 0 ||
                ptp.scene_model->contact.tables.at("msms").count("local_tolerance") == 0,
            true);
  const std::vector<std::string> expected_arguments{
      "--penalty",         "1e8", "--refine", "2",
      "--substeps-factor", "3",   "--set",    "msms.local_tolerance=1e-12",
      "--no-vtk"};
  EXPECT_EQ(refined.arguments, expected_arguments);
  const std::vector<std::string> ptp_arguments{"--formulation",     "point_to_point",
                                               "--penalty",         "1e8",
                                               "--refine",          "2",
                                               "--substeps-factor", "3",
                                               "--no-vtk"};
  EXPECT_EQ(ptp.arguments, ptp_arguments);
}

TEST(BenchSuiteTest, RefinementMovesNodeReferencesToTheSamePoints) {
  const Scene coarse = parse_scene(rod_scene(), "rod.toml");
  SceneOverrides overrides;
  overrides.refine = SceneOverrides::Factor{3, {"suite.toml", "runs[0].sweep.refine", 4}};
  const Scene fine = parse_scene(rod_scene(), "rod.toml", overrides);
  EXPECT_EQ(fine.model.elements.size(), 3 * coarse.model.elements.size());
  EXPECT_EQ(fine.model.nodes.size(), 3 * (coarse.model.nodes.size() - 1) + 1);
  for (std::size_t m = 0; m < coarse.model.monitors.size(); ++m) {
    EXPECT_EQ(coarse.model.nodes[coarse.model.monitors[m].node].reference_position,
              fine.model.nodes[fine.model.monitors[m].node].reference_position);
  }
  // An index that is out of range in the file stays out of range, with the file's count.
  std::string bad = rod_scene();
  bad.replace(bad.find("\"rod.4\""), 7, "\"rod.12\"");
  try {
    parse_scene(bad, "rod.toml", overrides);
    ADD_FAILURE() << "rod.12 accepted";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.key(), "monitor[1].node");
    EXPECT_NE(std::string(error.what()).find("has 9 nodes (indices 0..8)"), std::string::npos)
        << error.what();
  }
  // A factor that exceeds a limit names the override.
  overrides.refine->factor = 300000;
  try {
    parse_scene(rod_scene(), "rod.toml", overrides);
    ADD_FAILURE() << "refine 300000 accepted";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.file(), "suite.toml");
    EXPECT_EQ(error.key(), "runs[0].sweep.refine");
    EXPECT_NE(std::string(error.what()).find("beam[0].elements of scene rod.toml 1200000"),
              std::string::npos)
        << error.what();
  }
}

TEST(BenchSuiteTest, TheAnalyticCrossingForceIsTheDocumentedOne) {
  for (const auto& [file, force] :
       {std::pair<const char*, double>{"validation/crossing_cantilevers_circular.toml", 281.9941},
        std::pair<const char*, double>{"validation/crossing_cantilevers_elliptic.toml",
                                       111.7495}}) {
    const CrossingCantilevers g = crossing_cantilevers(read_scene(scene_path(file)));
    EXPECT_NEAR(g.length_a, 0.98, 1e-12) << file;
    EXPECT_NEAR(g.length_b, 0.74, 1e-12) << file;
    EXPECT_NEAR(g.overlap, 1e-3, 1e-12) << file;
    EXPECT_NEAR(crossing_cantilevers_force(g, 1e8), force, 1e-3) << file;
  }
  EXPECT_THROW(crossing_cantilevers(read_scene(scene_path("paper/cantilever_case1.toml"))),
               std::invalid_argument);
}

// The record's contact measures of the last converged sub-step: the resultant, the sum of
// the point forces' magnitudes (a distributed contact) and the contact extent (the
// largest distance of two points of one beam pair), from a hand-written contacts.csv.
TEST(BenchRecordTest, ContactForceSumAndExtentAreOfTheLastSubstep) {
  const fs::path dir = fs::path(::testing::TempDir()) / "record_contact_measures";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_text(dir / "steps.csv", "substep,time,iterations\n1,0.5,3\n2,1,4\n");
  write_text(dir / "contacts.csv",
             "substep,time,beam_a,element_a,beam_b,element_b,fx,fy,fz,x,y,z\n"
             "1,0.5,A,0,B,0,0,0,-9,0,0,0\n"
             "2,1,A,0,B,0,0,3,-4,0.1,0,0\n"
             "2,1,A,1,B,1,0,-3,-4,0.4,0.4,0\n"
             "2,1,A,2,C,0,0,0,2,2.0,0,0\n");
  SuiteRun run;
  run.name = "measures";
  RunProcess process;
  process.exit_code = 1;
  const nlohmann::json record = make_run_record(run, dir, process);
  const nlohmann::json& contacts = record.at("contacts");
  EXPECT_EQ(contacts.at("active_max").get<int>(), 3);
  EXPECT_NEAR(contacts.at("end_force")[1].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(contacts.at("end_force")[2].get<double>(), -6.0, 1e-15);
  EXPECT_NEAR(contacts.at("end_force_sum").get<double>(), 5.0 + 5.0 + 2.0, 1e-12);
  // A–B: (0.1, 0, 0) to (0.4, 0.4, 0), 0.5 apart; A–C has one point; 2.0 across pairs
  // does not count.
  EXPECT_NEAR(contacts.at("end_extent").get<double>(), 0.5, 1e-12);
  // Two sub-steps: no second difference.
  EXPECT_TRUE(contacts.at("force_roughness").is_null());
}

// force_roughness: |F| = 10, 12, 10, 10 over four sub-steps: the largest second difference
// is |12 − 10| = 2 at sub-step 2, relative to the mean 10.5.
TEST(BenchRecordTest, ForceRoughnessIsTheLargestSecondDifferenceOverTheMean) {
  const fs::path dir = fs::path(::testing::TempDir()) / "record_force_roughness";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_text(dir / "steps.csv", "substep,time,iterations\n1,1,2\n2,2,2\n3,3,2\n4,4,2\n");
  write_text(dir / "contacts.csv",
             "substep,time,beam_a,element_a,beam_b,element_b,fx,fy,fz,x,y,z\n"
             "1,1,A,0,B,0,0,0,-10,0,0,0\n"
             "2,2,A,0,B,0,0,0,-6,0,0,0\n"
             "2,2,A,1,B,0,0,0,-6,0.1,0,0\n"
             "3,3,A,1,B,0,0,6,-8,0.1,0,0\n"
             "4,4,A,1,B,0,0,0,-10,0.1,0,0\n");
  SuiteRun run;
  run.name = "roughness";
  RunProcess process;
  process.exit_code = 1;
  const nlohmann::json record = make_run_record(run, dir, process);
  EXPECT_NEAR(record.at("contacts").at("force_roughness").get<double>(), 2.0 / 10.5, 1e-12);
}

TEST(BenchSuiteTest, EveryShippedSuiteReadsAndExpands) {
  const fs::path data = kSource / "benchmarks";
  std::map<std::string, std::size_t> counts;
  for (const std::string& name : suite_names(data)) {
    SCOPED_TRACE(name);
    const Suite suite = read_suite(data / "suites" / (name + ".toml"), data / "scenes");
    counts[name] = expand_suite(suite).size();
    EXPECT_GT(counts[name], 0u);
  }
  for (const char* name :
       {"validation", "paper", "accuracy", "default", "full", "stress", "scale"}) {
    EXPECT_EQ(counts.count(name), 1u) << name;
  }
  // default = validation + paper; accuracy: 2 scenes × every formulation × 3 penalties × 3 meshes.
  EXPECT_EQ(counts["default"], counts["validation"] + counts["paper"]);
  EXPECT_EQ(counts["accuracy"], 2 * formulation_registry().size() * 3 * 3);
}

TEST(BenchSuiteTest, TheDocumentedExampleSuiteParses) {
  const std::string text = read_text(kSource / "docs" / "harness.md");
  const std::size_t begin = text.find("```toml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + 8);
  const fs::path file = fs::path(::testing::TempDir()) / "harness_example.toml";
  write_text(file, text.substr(begin + 8, end - begin - 8));
  const fs::path data = kSource / "benchmarks";
  const std::vector<SuiteRun> runs = expand_suite(read_suite(file, data / "scenes"));
  EXPECT_GT(runs.size(), 1u);
  EXPECT_TRUE(std::any_of(runs.begin(), runs.end(), [](const SuiteRun& r) { return r.reference; }));
}

// ---------------------------------------------------------------------------

/// The run names of `bench ... --dry-run`.
std::vector<std::string> dry_run_names(const BenchSandbox& sandbox, std::vector<std::string> args) {
  args.push_back("--dry-run");
  const CliRun run = sandbox.run(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  std::vector<std::string> names;
  for (const std::string& line : lines_of(run.out)) {
    std::istringstream fields(line);
    std::string index, state, name;
    if (fields >> index >> state >> name && is_decimal(index) &&
        (state == "run" || state == "reuse")) {
      names.push_back(name);
    }
  }
  return names;
}

TEST(BenchCommandTest, ShardsAreDisjointAndCoverTheSuite) {
  const BenchSandbox sandbox;
  const std::vector<std::string> all = dry_run_names(sandbox, {"bench", "tiny"});
  ASSERT_EQ(all.size(), 5u);  // rod × refine 1, 2; crossing × msms, point_to_point; rod refine 4
  for (const int count : {2, 3, 7}) {
    std::multiset<std::string> covered;
    for (int i = 1; i <= count; ++i) {
      const std::vector<std::string> shard = dry_run_names(
          sandbox, {"bench", "tiny", "--shard", std::to_string(i) + "/" + std::to_string(count)});
      covered.insert(shard.begin(), shard.end());
    }
    EXPECT_EQ(covered, std::multiset<std::string>(all.begin(), all.end())) << count << " shards";
  }
  EXPECT_TRUE(fs::is_empty(sandbox.work()));
  // A filter keeps the matching runs and the reference runs they need.
  const std::vector<std::string> filtered =
      dry_run_names(sandbox, {"bench", "tiny", "--filter", "rod__none__refine-2$"});
  EXPECT_EQ(std::set<std::string>(filtered.begin(), filtered.end()),
            (std::set<std::string>{"tiny.rod__none__refine-2", "tiny.rod__none__refine-4"}));
}

TEST(BenchCommandTest, RunsAreReusedUnlessForced) {
  const BenchSandbox sandbox;
  const std::vector<std::string> args{"bench",     "tiny",   "--out", "results/tiny", "--runs",
                                      "runs/tiny", "--jobs", "2",     "--no-figures"};
  const CliRun first = sandbox.run(args);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  EXPECT_EQ(first.out.find("(reused)"), std::string::npos) << first.out;
  const fs::path summary = sandbox.work() / "runs/tiny/tiny.rod__none__refine-2/summary.json";
  const auto written = fs::last_write_time(summary);
  const CliRun second = sandbox.run(args);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  std::size_t reused = 0;
  for (const std::string& line : lines_of(second.out)) reused += line.ends_with("(reused)") ? 1 : 0;
  EXPECT_EQ(reused, 5u) << second.out;
  EXPECT_EQ(fs::last_write_time(summary), written);
  // A changed scene is run again; the others are reused.
  sandbox.scene("tiny/rod.toml", rod_scene("# changed\n"));
  const CliRun changed = sandbox.run(args);
  reused = 0;
  for (const std::string& line : lines_of(changed.out))
    reused += line.ends_with("(reused)") ? 1 : 0;
  EXPECT_EQ(reused, 2u) << changed.out;  // the two crossing runs
  std::vector<std::string> forced_args = args;
  forced_args.push_back("--force");
  const CliRun forced = sandbox.run(forced_args);
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_EQ(forced.out.find("(reused)"), std::string::npos) << forced.out;
  EXPECT_NE(fs::last_write_time(summary), written);
  const nlohmann::json harness = nlohmann::json::parse(
      read_text(sandbox.work() / "runs/tiny/tiny.rod__none__refine-2/harness.json"));
  EXPECT_GT(harness.at("peak_rss_kb").get<long>(), 0);
  EXPECT_EQ(harness.at("command")[0], "beamcontact");
}

TEST(BenchCommandTest, MergedShardsGiveTheTablesOfTheUnshardedRun) {
  const BenchSandbox sandbox;
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string index(1, shard[0]);
    const CliRun run =
        sandbox.run({"bench", "tiny", "--out", "shard" + index, "--runs", "runs_sharded", "--shard",
                     shard, "--jobs", "2", "--no-figures"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  const CliRun merged = sandbox.run({"merge", "merged", "shard1", "shard2", "--no-figures"});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  const CliRun whole = sandbox.run(
      {"bench", "tiny", "--out", "whole", "--runs", "runs_whole", "--jobs", "2", "--no-figures"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;

  const auto merged_rows = read_runs_csv(sandbox.work() / "merged" / "runs.csv");
  const auto whole_rows = read_runs_csv(sandbox.work() / "whole" / "runs.csv");
  ASSERT_EQ(merged_rows.size(), 5u);
  ASSERT_EQ(merged_rows.size(), whole_rows.size());
  const std::vector<std::string> header =
      split(lines_of(read_text(sandbox.work() / "whole/runs.csv"))[0]);
  EXPECT_EQ(header, split(lines_of(read_text(sandbox.work() / "merged/runs.csv"))[0]));
  std::size_t compared = 0;
  for (std::size_t r = 0; r < whole_rows.size(); ++r) {
    for (const std::string& column : header) {
      if (is_timing_column(column)) continue;
      EXPECT_EQ(merged_rows[r].at(column), whole_rows[r].at(column))
          << "run " << whole_rows[r].at("run") << ", column " << column;
      ++compared;
    }
  }
  EXPECT_GT(compared, 5u * 30u);
  // The errors against the reference run were computed across the shards.
  for (const auto& row : merged_rows) {
    if (row.at("run") == "tiny.rod__none__refine-1") {
      EXPECT_FALSE(row.at("displacement_error").empty());
      EXPECT_FALSE(row.at("reaction_error").empty());
      EXPECT_EQ(row.at("reference"), "run: tiny.rod__none__refine-4");
    }
    if (row.at("run").starts_with("tiny.crossing__msms")) {
      EXPECT_LT(std::stod(row.at("force_error")), 2e-3);
      EXPECT_EQ(row.at("error_kind"), "force");
    }
  }
  // Shards that do not cover the suite, or overlap, are bad input.
  const CliRun partial = sandbox.run({"merge", "partial", "shard1", "--no-figures"});
  EXPECT_EQ(partial.exit_code, kExitBadInput) << partial.err;
  EXPECT_NE(partial.err.find("in none of the given shards"), std::string::npos) << partial.err;
  const CliRun twice =
      sandbox.run({"merge", "twice", "shard1", "shard1", "shard2", "--no-figures"});
  EXPECT_EQ(twice.exit_code, kExitBadInput) << twice.err;
  EXPECT_NE(twice.err.find("the shards overlap"), std::string::npos) << twice.err;
}

TEST(BenchCommandTest, TheProgressBarIsShownOnlyOnATerminal) {
  const BenchSandbox sandbox;
  const std::vector<std::string> args{"bench", "tiny", "--no-figures", "--jobs", "1"};
  const CliRun piped = sandbox.run(args);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find('\r'), std::string::npos) << piped.err;
  EXPECT_NE(piped.err.find("[5/5] "), std::string::npos) << piped.err;  // one line per run

  // The same on a pseudo-terminal (stderr only): the bar is rewritten in place.
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_TRUE(master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0);
  const std::string slave = ptsname(master);
  std::vector<std::string> argv_text{kBinary, "bench",   "tiny",   "--no-figures", "--force",
                                     "--out", "tty_out", "--runs", "tty_runs"};
  std::vector<char*> argv;
  for (std::string& arg : argv_text) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const std::string work = sandbox.work().string();
  const pid_t child = fork();
  if (child == 0) {
    setsid();
    const int terminal = open(slave.c_str(), O_RDWR);
    const int null = open("/dev/null", O_RDWR);
    if (terminal < 0 || null < 0 || chdir(work.c_str()) != 0) _exit(127);
    dup2(null, 0);
    dup2(null, 1);
    dup2(terminal, 2);
    close(master);
    execv(argv[0], argv.data());
    _exit(127);
  }
  std::string shown;
  char buffer[4096];
  for (;;) {
    const ssize_t count = read(master, buffer, sizeof buffer);
    if (count > 0) {
      shown.append(buffer, static_cast<std::size_t>(count));
    } else if (!(count < 0 && errno == EINTR)) {
      break;  // EIO once the child closed the terminal
    }
  }
  close(master);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << shown;
  EXPECT_NE(shown.find("\r[###"), std::string::npos) << shown;
  EXPECT_NE(shown.find("5/5 runs"), std::string::npos) << shown;
  EXPECT_NE(shown.find("elapsed 0:"), std::string::npos) << shown;
  EXPECT_NE(shown.find("ETA "), std::string::npos) << shown;
  EXPECT_EQ(shown.find("[1/5] "), std::string::npos) << shown;
}

/// The run folders under `runs` with their harness.json's modification time (the
/// file the harness writes last, once the run's process has ended), or nothing.
std::map<std::string, std::optional<fs::file_time_type>> finished_runs(const fs::path& runs) {
  std::map<std::string, std::optional<fs::file_time_type>> result;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(runs, error)) {
    if (!entry.is_directory()) continue;
    const fs::path harness = entry.path() / "harness.json";
    std::optional<fs::file_time_type> time;
    if (fs::is_regular_file(harness, error)) time = fs::last_write_time(harness, error);
    result[entry.path().filename().string()] = time;
  }
  return result;
}

std::size_t reused_lines(const std::string& out) {
  std::size_t reused = 0;
  for (const std::string& line : lines_of(out)) reused += line.ends_with("(reused)") ? 1 : 0;
  return reused;
}

TEST(BenchCommandTest, ABenchKilledMidwayKeepsEarlierResultsAndARerunResumes) {
  const BenchSandbox sandbox;
  // Three runs one at a time, each of 400 equal sub-steps (tens of milliseconds in
  // Release, about a second under the sanitizers): long against the 2 ms polling below.
  std::string slow = rod_scene();
  slow.replace(slow.find("name = \"rod\"\n\n[[material]]"), 12, "name = \"slow\"");
  slow.replace(slow.find("substeps = 2"), 12, "substeps = 400\nadaptive = false");
  sandbox.scene("tiny/slow.toml", slow);
  sandbox.suite(
      "killed",
      "[[runs]]\nscenes = [\"tiny/slow.toml\"]\n\n  [runs.sweep]\n  refine = [1, 2, 3]\n");
  const std::vector<std::string> args{"bench", "killed", "--jobs", "1", "--no-figures"};
  const CliRun complete = sandbox.run(args);
  ASSERT_EQ(complete.exit_code, 0) << complete.out << complete.err;
  const fs::path results = sandbox.work() / "results/killed";
  const fs::path runs = sandbox.work() / "runs/killed";
  std::map<std::string, std::string> tables;
  for (const char* file : {"runs.csv", "README.md", "table.tex", "suite.json"}) {
    tables[file] = read_text(results / file);
    ASSERT_FALSE(tables[file].empty()) << file;
  }
  const auto before = finished_runs(runs);
  ASSERT_EQ(before.size(), 3u);

  // Run everything again (--force) and kill the bench and its runs with SIGKILL as soon
  // as the first run of this bench has finished and the second has started (its folder
  // cleared: no harness.json).
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  const pid_t bench = sandbox.start(forced);
  ASSERT_GT(bench, 0);
  bool first_finished = false;
  bool second_started = false;
  for (int poll = 0; poll < 60000 && !(first_finished && second_started); ++poll) {
    for (const auto& [name, time] : finished_runs(runs)) {
      if (time && before.count(name) && time != before.at(name)) first_finished = true;
      if (first_finished && !time) second_started = true;
    }
    if (!(first_finished && second_started)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  kill(-bench, SIGKILL);
  int status = 0;
  waitpid(bench, &status, 0);
  ASSERT_TRUE(first_finished && second_started) << "no run finished within 120 s";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the bench ended first";

  // The earlier tables are untouched; every record and every finished run parses.
  for (const auto& [file, text] : tables) EXPECT_EQ(read_text(results / file), text) << file;
  const std::vector<nlohmann::json> records = load_run_records(results / "records");
  EXPECT_EQ(records.size(), 3u);
  const auto after = finished_runs(runs);
  std::size_t finished = 0;
  for (const auto& [name, time] : after) {
    if (!time) continue;
    ++finished;
    const nlohmann::json summary = nlohmann::json::parse(read_text(runs / name / "summary.json"));
    EXPECT_TRUE(summary.at("converged").get<bool>()) << name;
    EXPECT_EQ(summary.at("substeps").get<int>(), 400) << name;
    nlohmann::json harness;
    EXPECT_NO_THROW(harness = nlohmann::json::parse(read_text(runs / name / "harness.json")))
        << name;
    EXPECT_TRUE(harness.is_object()) << name;
  }
  EXPECT_GE(finished, 1u);
  EXPECT_LT(finished, 3u) << "the kill came after the last run";

  // A rerun reuses every finished run, runs the interrupted one and writes the tables.
  const CliRun resumed = sandbox.run(args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_EQ(reused_lines(resumed.out), finished) << resumed.out;
  const auto rows = read_runs_csv(results / "runs.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) EXPECT_EQ(row.at("status"), "converged") << row.at("run");
  EXPECT_EQ(load_run_records(results / "records").size(), 3u);
  for (const auto& [name, time] : finished_runs(runs)) EXPECT_TRUE(time.has_value()) << name;
  expect_no_nonfinite_under(sandbox.work());
}

TEST(BenchCommandTest, ARunThatCannotConvergeIsListedAndExitsWithOne) {
  const BenchSandbox sandbox;
  sandbox.suite("failing", "[[runs]]\nscenes = [\"tiny/rod.toml\", \"tiny/impossible.toml\"]\n");
  const CliRun run = sandbox.run({"bench", "failing", "--no-figures"});
  ASSERT_EQ(run.exit_code, kExitNotConverged) << run.out << run.err;
  EXPECT_NE(run.out.find("suite failing: 2 runs, 1 converged, 1 not"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("failed runs:\n  tiny.impossible__none: stopped at t = 1: step 'roll'"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("no convergence in 6 iterations"), std::string::npos) << run.out;
  const std::string readme = read_text(sandbox.work() / "results/failing/README.md");
  EXPECT_NE(readme.find("## Runs that did not converge"), std::string::npos) << readme;
  EXPECT_NE(readme.find("**no** (t = 1)"), std::string::npos) << readme;
  expect_no_nonfinite_under(sandbox.work());
}

// The remark column names the attempts the tunnelling guard rejected
// (docs/formulation.md (6.10)): the thin-beam press with MS-MS rejects one.
TEST(BenchCommandTest, TheRemarkCountsTunnellingRejections) {
  const BenchSandbox sandbox;
  sandbox.scene("tiny/thin.toml",
                read_text(kSource / "benchmarks/scenes/stress/thin_beams_pass_through.toml"));
  sandbox.suite("thin", "[[runs]]\nscenes = [\"tiny/thin.toml\"]\n");
  const CliRun run = sandbox.run({"bench", "thin", "--no-figures"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto rows = read_runs_csv(sandbox.work() / "results/thin/runs.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("remark"), "1 attempts rejected by the tunnelling guard");
}

// Against the closed form (7.4d), which has the true section, the remark says when a
// method saw a non-circular section as a circle: point-to-point on the flat faces
// (n = 20) at 90°, 5.8 % off, and not MS-MS, which has the section.
TEST(BenchCommandTest, TheRemarkNamesACircleSeenForAnotherSection) {
  const BenchSandbox sandbox;
  sandbox.scene("tiny/flat.toml",
                read_text(kSource / "benchmarks/scenes/stress/flat_faces/n20_90deg.toml"));
  sandbox.suite("flat",
                "[[runs]]\nscenes = [\"tiny/flat.toml\"]\nformulations = [\"msms\", "
                "\"point_to_point\"]\n[[reference]]\nscene = \"tiny/flat.toml\"\n"
                "analytic = \"crossing_cantilevers\"\n");
  const CliRun run = sandbox.run({"bench", "flat", "--no-figures"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto rows = read_runs_csv(sandbox.work() / "results/flat/runs.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) {
    SCOPED_TRACE(row.at("formulation"));
    if (row.at("formulation") == "msms") {
      EXPECT_EQ(row.at("remark"), "");
      EXPECT_LT(std::stod(row.at("force_error")), 2e-4);
    } else {
      EXPECT_EQ(row.at("remark"),
                "non-circular sections seen as circles of radius min (the closed form has the "
                "true section)");
      EXPECT_GT(std::stod(row.at("force_error")), 0.05);
    }
  }
}

TEST(BenchCommandTest, TablesAndFiguresAreWrittenWithoutNaN) {
  const BenchSandbox sandbox;
  const CliRun run = sandbox.run({"bench", "tiny", "--jobs", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path out = sandbox.work() / "results" / "tiny";
  const auto rows = read_runs_csv(out / "runs.csv");
  ASSERT_EQ(rows.size(), 5u);
  std::set<std::string> names;
  for (const auto& row : rows) {
    names.insert(row.at("run"));
    EXPECT_EQ(row.at("status"), "converged") << row.at("run");
    EXPECT_FALSE(row.at("newton_per_substep_median").empty()) << row.at("run");
    EXPECT_FALSE(row.at("peak_rss_mb").empty()) << row.at("run");
    EXPECT_FALSE(row.at("wall_time_s").empty()) << row.at("run");
  }
  EXPECT_EQ(names, (std::set<std::string>{"tiny.rod__none__refine-1", "tiny.rod__none__refine-2",
                                          "tiny.rod__none__refine-4", "tiny.crossing__msms",
                                          "tiny.crossing__point_to_point"}));
  // Expansion order: the rod's runs, the crossing's, then the reference run.
  EXPECT_EQ(rows.front().at("run"), "tiny.rod__none__refine-1");
  EXPECT_EQ(rows.back().at("role"), "reference");
  for (const auto& row : rows) {
    if (row.at("run") == "tiny.crossing__msms") {
      EXPECT_FALSE(row.at("active_contacts_max").empty());
      EXPECT_FALSE(row.at("local.converged").empty());
      EXPECT_FALSE(row.at("analytic_force").empty());
      EXPECT_EQ(row.at("substeps_without_contact"), "0");  // made once, never lost
      EXPECT_TRUE(row.at("verify_checked").empty());       // no verify: blank
    }
    if (row.at("run") == "tiny.rod__none__refine-1") {
      EXPECT_TRUE(row.at("max_penetration").empty());  // no contact: blank, not 0 or NaN
      EXPECT_TRUE(row.at("substeps_without_contact").empty());
      EXPECT_EQ(row.at("scene_reference_passed"), "1");
    }
  }
  const std::string readme = read_text(out / "README.md");
  for (const char* text :
       {"# Suite `tiny`", "## Runs", "## Errors against references", "## Scene reference values",
        "## Local problems", "## Cost", "## Figures", "crossing_cantilevers_circular / msms",
        "rod / none / refine 2", "beamcontact bench tiny --out results/tiny"}) {
    EXPECT_NE(readme.find(text), std::string::npos) << text;
  }
  const std::string tex = read_text(out / "table.tex");
  for (const char* text : {"\\toprule", "\\midrule", "\\bottomrule", "crossing\\_cantilevers"}) {
    EXPECT_NE(tex.find(text), std::string::npos) << text << "\n" << tex;
  }
  // The results index of the folder results/.
  const std::string index = read_text(sandbox.work() / "results" / "README.md");
  EXPECT_NE(index.find("[tiny/](tiny/README.md)"), std::string::npos) << index;
  EXPECT_NE(index.find("`beamcontact bench tiny"), std::string::npos) << index;

  if (std::string(BEAMCONTACT_TEST_PYTHON).empty()) {
    GTEST_SKIP() << "no python3 with matplotlib was found at configure time: no figures";
  }
  const nlohmann::json figures = nlohmann::json::parse(read_text(out / "figures.json"));
  std::set<std::string> files;
  for (const nlohmann::json& figure : figures.at("figures")) {
    files.insert(figure.at("file").get<std::string>());
    EXPECT_NE(readme.find("](" + figure.at("file").get<std::string>() + ")"), std::string::npos);
  }
  for (const char* file : {"time_vs_error.png", "newton_per_substep.png", "penetration.png",
                           "cost_per_iteration.png", "picture_crossing_cantilevers_circular.png",
                           "monitors_crossing_cantilevers_circular.png"}) {
    EXPECT_EQ(files.count(file), 1u) << file;
    const std::string png = read_text(out / file);
    EXPECT_TRUE(png.size() > 1000 && png.substr(1, 3) == "PNG") << file;
  }
  // The picture run wrote its surface snapshots, with the VTU tessellation's points.
  const std::vector<std::string> snapshot =
      lines_of(read_text(out / "records/tiny.crossing__msms/snapshots/snapshot_0.csv"));
  ASSERT_FALSE(snapshot.empty());
  EXPECT_EQ(snapshot[0], "kind,beam,element,station,around,x,y,z");
  EXPECT_EQ(snapshot.size(), 1u + (30u + 24u) * 5u * 24u);  // elements × (ζ stations) × θ
  expect_no_nonfinite_under(sandbox.work());
}

}  // namespace
}  // namespace bc
