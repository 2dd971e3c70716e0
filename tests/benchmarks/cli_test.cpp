// End-to-end tests of the beamcontact command line (benchmarks/cli/main.cpp): the
// built binary is run as a user would, in an empty working folder, with stdout and
// stderr captured to files. Checked: `check` accepts every shipped scene; bad input
// (scene errors, a bogus option) exits with code 2, names the file and the key and
// writes nothing; a run that cannot converge exits with code 1 and leaves complete,
// finite outputs up to the last converged sub-step; a good run writes every output
// with its exact header; the progress line appears only on a terminal.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using bc::read_text;

const std::string kBinary = std::string(BEAMCONTACT_BINARY_DIR) + "/bin/beamcontact";
const fs::path kScenes = fs::path(BEAMCONTACT_SOURCE_DIR) / "benchmarks" / "scenes";

constexpr int kExitNotConverged = 1;
constexpr int kExitBadInput = 2;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

/// An empty folder for one test: <TempDir>/beamcontact_cli_<test>_<pid>, with
/// `work` (the working folder of the runs, empty) and `capture` (stdout, stderr).
class Sandbox {
 public:
  Sandbox() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(::testing::TempDir()) /
            ("beamcontact_cli_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(work());
    fs::create_directories(root_ / "capture");
  }
  ~Sandbox() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  fs::path root() const { return root_; }
  fs::path work() const { return root_ / "work"; }
  fs::path capture(const std::string& name) const { return root_ / "capture" / name; }

  /// Write a scene file next to (not inside) the working folder.
  fs::path scene(const std::string& name, const std::string& text) const {
    const fs::path path = root_ / (name + ".toml");
    write_text(path, text);
    return path;
  }

  bool work_is_empty() const { return fs::is_empty(work()); }

 private:
  fs::path root_;
};

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

/// Run `beamcontact ARGS` in the sandbox's working folder, no terminal attached.
CliRun run_cli(const Sandbox& sandbox, const std::vector<std::string>& args) {
  std::string command = "cd " + quoted(sandbox.work().string()) + " && " + quoted(kBinary);
  for (const std::string& arg : args) {
    command += ' ';
    command += quoted(arg);
  }
  command += " < /dev/null > " + quoted(sandbox.capture("stdout").string()) + " 2> " +
             quoted(sandbox.capture("stderr").string());
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_text(sandbox.capture("stdout"));
  run.err = read_text(sandbox.capture("stderr"));
  return run;
}

/// Run `beamcontact ARGS` with stderr on a pseudo-terminal; returns what it showed.
std::string run_cli_on_terminal(const Sandbox& sandbox, const std::vector<std::string>& args) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
    ADD_FAILURE() << "cannot open a pseudo-terminal";
    return {};
  }
  const std::string slave_name = ptsname(master);
  std::vector<std::string> argv_text{kBinary};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_text) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const std::string work = sandbox.work().string();

  const pid_t child = fork();
  if (child == 0) {
    setsid();
    const int slave = open(slave_name.c_str(), O_RDWR);
    const int null = open("/dev/null", O_RDWR);
    if (slave < 0 || null < 0 || chdir(work.c_str()) != 0) _exit(127);
    dup2(null, 0);
    dup2(null, 1);
    dup2(slave, 2);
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
    } else if (count < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child closed the terminal
    }
  }
  close(master);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << shown;
  return shown;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// Alphanumeric tokens of a text, lower case.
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

std::vector<fs::path> files_under(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// A small valid scene: a 1 m steel rod of 4 quadratic elements clamped at its start,
/// monitored at its tip, a 300 N tip force in 2 sub-steps. `extra` is appended.
std::string rod_scene(const std::string& extra = "") {
  return R"(# Test scene of cli_test.cpp: clamped rod with a tip force.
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

[[step]]
name = "load"
end_time = 1.0
substeps = 2

  [[step.load]]
  node = "rod.end"
  force = [0.0, 0.0, -300.0]
)" + extra;
}

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the scene";
  if (at == std::string::npos) return text;
  std::string result = text;
  result.replace(at, from.size(), to);
  return result;
}

TEST(CliTest, CheckAcceptsEveryShippedScene) {
  const Sandbox sandbox;
  std::vector<fs::path> scenes;
  for (const auto& entry : fs::recursive_directory_iterator(kScenes)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml")
      scenes.push_back(entry.path());
  }
  ASSERT_GE(scenes.size(), 9u);
  for (const fs::path& scene : scenes) {
    const CliRun run = run_cli(sandbox, {"check", scene.string()});
    EXPECT_EQ(run.exit_code, 0) << scene << "\n" << run.err;
    EXPECT_NE(run.out.find(scene.string() + ": ok"), std::string::npos) << run.out;
  }
  EXPECT_TRUE(sandbox.work_is_empty());
}

struct BadScene {
  std::string name;
  std::string text;
  std::string key;  ///< the TOML path the error must name
};

std::vector<BadScene> bad_scenes() {
  const std::string good = rod_scene();
  return {
      {"unknown_key", replaced(good, "elements = 4", "elemnts = 4"), "beam[0].elemnts"},
      {"exponent_below_two", replaced(good, "n = 2", "n = 1.5"), "section[0].n"},
      {"no_material_table",
       replaced(good, "[[material]]\nname = \"steel\"\nE = 2.0e11\nnu = 0.3\n", ""),
       "beam[0].material"},
      {"beam_without_material", replaced(good, "material = \"steel\"\n", ""), "beam[0].material"},
      {"monitor_index_out_of_range",
       replaced(good, "node = \"rod.end\"\n\n[[step]]", "node = \"rod.99\"\n\n[[step]]"),
       "monitor[0].node"},
      {"monitor_on_unknown_beam",
       replaced(good, "node = \"rod.end\"\n\n[[step]]", "node = \"ghost.end\"\n\n[[step]]"),
       "monitor[0].node"},
      {"negative_penalty", rod_scene("\n[contact]\nformulation = \"msms\"\npenalty = -1.0e9\n"),
       "contact.penalty"},
      {"unknown_formulation", rod_scene("\n[contact]\nformulation = \"magic\"\npenalty = 1.0e9\n"),
       "contact.formulation"},
  };
}

TEST(CliTest, BadScenesExitWithTwoNameTheKeyAndWriteNothing) {
  const Sandbox sandbox;
  for (const BadScene& bad : bad_scenes()) {
    SCOPED_TRACE(bad.name);
    const fs::path scene = sandbox.scene(bad.name, bad.text);
    const fs::path out = sandbox.work() / "out";
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"run", scene.string(), "--out", out.string()},
          std::vector<std::string>{"check", scene.string()}}) {
      SCOPED_TRACE(args.front());
      const CliRun run = run_cli(sandbox, args);
      EXPECT_EQ(run.exit_code, kExitBadInput) << run.err;
      EXPECT_NE(run.err.find(scene.string() + ": " + bad.key + ":"), std::string::npos) << run.err;
      EXPECT_FALSE(fs::exists(out));
      EXPECT_TRUE(sandbox.work_is_empty());
    }
  }
}

TEST(CliTest, BogusFormulationExitsWithTwoAndWritesNothing) {
  const Sandbox sandbox;
  const fs::path out = sandbox.work() / "out";
  const CliRun run =
      run_cli(sandbox, {"run", (kScenes / "validation/cantilever_tip_load.toml").string(),
                        "--formulation", "bogus", "--out", out.string()});
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.err;
  EXPECT_NE(run.err.find("--formulation"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("'bogus'"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("registered: none, msms"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(sandbox.work_is_empty());

  // Without --out the default folder (runs/<scene>) is not created either.
  const CliRun default_out =
      run_cli(sandbox, {"run", (kScenes / "validation/cantilever_tip_load.toml").string(),
                        "--formulation", "bogus"});
  EXPECT_EQ(default_out.exit_code, kExitBadInput) << default_out.err;
  EXPECT_TRUE(sandbox.work_is_empty());
}

TEST(CliTest, NonPositivePenaltyOptionExitsWithTwoAndWritesNothing) {
  // Two rods far apart with MS-MS contact: a valid run except for the option.
  const Sandbox sandbox;
  const std::string text = rod_scene(R"(
[[beam]]
name = "far"
start = [0.0, 5.0, 0.0]
end = [1.0, 5.0, 0.0]
elements = 2
section = "circle"
material = "steel"

[contact]
formulation = "msms"
penalty = 1.0e9

[output]
vtk = false
)");
  const fs::path scene = sandbox.scene("two_rods", text);
  const fs::path out = sandbox.work() / "out";
  ASSERT_EQ(run_cli(sandbox, {"check", scene.string()}).exit_code, 0);
  for (const std::string penalty : {"-1e9", "0"}) {
    SCOPED_TRACE(penalty);
    const CliRun run =
        run_cli(sandbox, {"run", scene.string(), "--penalty=" + penalty, "--out", out.string()});
    EXPECT_EQ(run.exit_code, kExitBadInput) << run.err;
    EXPECT_NE(run.err.find("penalty"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(out);
  }
}

TEST(CliTest, RunThatCannotConvergeExitsWithOneAndKeepsFiniteConvergedOutputs) {
  // Step "load" converges in 2 sub-steps (3 iterations each); step "roll" asks for a
  // tip rotation of 0.3 π (moment 0.3 π E I / L) in one non-adaptive sub-step, which
  // takes Newton about 11 iterations: more than the 6 allowed.
  const Sandbox sandbox;
  const double bending_stiffness = 2.0e11 * 3.14159265358979 * 0.05 * 0.05 * 0.05 * 0.05 / 4.0;
  std::ostringstream roll;
  roll.precision(17);
  roll << "\n[[step]]\nname = \"roll\"\nend_time = 2.0\nsubsteps = 1\nadaptive = false\n\n"
       << "  [[step.load]]\n  node = \"rod.end\"\n  moment = [0.0, "
       << -0.3 * 3.14159265358979 * bending_stiffness << ", 0.0]\n\n[solver]\nmax_iterations = 6\n";
  const fs::path scene = sandbox.scene("impossible", rod_scene(roll.str()));
  const fs::path out = sandbox.work() / "out";
  const CliRun run = run_cli(sandbox, {"run", scene.string(), "--out", out.string()});
  ASSERT_EQ(run.exit_code, kExitNotConverged) << run.err;
  EXPECT_NE(run.err.find("NOT converged"), std::string::npos) << run.err;

  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary.at("converged"), false);
  EXPECT_EQ(summary.at("substeps"), 2);
  EXPECT_EQ(summary.at("final_time"), 1.0);
  const std::string failure = summary.at("failure");
  EXPECT_NE(failure.find("step 'roll'"), std::string::npos) << failure;
  EXPECT_NE(failure.find("t = 1 to t = 2"), std::string::npos) << failure;
  EXPECT_NE(failure.find("no convergence in 6 iterations"), std::string::npos) << failure;

  const std::vector<std::string> steps = lines_of(read_text(out / "steps.csv"));
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0], "substep,time,iterations,converged,bisections");
  EXPECT_TRUE(steps[1].starts_with("1,0.5,")) << steps[1];
  EXPECT_TRUE(steps[2].starts_with("2,1,")) << steps[2];
  for (std::size_t row = 1; row < steps.size(); ++row) {
    const std::vector<std::string> fields = bc::split(steps[row]);
    ASSERT_EQ(fields.size(), 5u) << steps[row];
    EXPECT_TRUE(bc::is_decimal(fields[0]) && bc::is_decimal(fields[1], true) &&
                bc::is_decimal(fields[2]) && fields[3] == "1" && fields[4] == "0")
        << steps[row];
  }
  // The Newton log holds the failed attempt too (sub-step 3), the monitors only t ≤ 1;
  // every attempt (two converged, one failed) has its iteration 0 row.
  const std::vector<std::string> newton = lines_of(read_text(out / "newton.csv"));
  ASSERT_EQ(newton.size(), 1u + 3u + summary.at("newton_iterations").get<std::size_t>());
  EXPECT_TRUE(newton[1].starts_with("1,0.5,0,")) << newton[1];
  EXPECT_TRUE(newton.back().starts_with("3,2,6,")) << newton.back();
  const std::vector<std::string> monitors = lines_of(read_text(out / "monitors.csv"));
  ASSERT_EQ(monitors.size(), 4u);
  EXPECT_TRUE(monitors.back().starts_with("1,")) << monitors.back();
  EXPECT_TRUE(fs::exists(out / "vtk" / "step_00002.vtu"));
  EXPECT_FALSE(fs::exists(out / "vtk" / "step_00003.vtu"));

  const std::vector<fs::path> files = files_under(out);
  ASSERT_GE(files.size(), 7u);  // 3 CSV, summary, results.pvd, 3 VTU
  for (const fs::path& file : files) {
    EXPECT_NE(file.extension(), ".tmp") << file;
    for (const std::string& token : tokens_of(read_text(file))) {
      EXPECT_TRUE(token != "nan" && token != "inf" && token != "infinity")
          << file << " holds '" << token << "'";
    }
  }
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << run.err;
}

TEST(CliTest, GoodRunWritesEveryOutputWithItsHeader) {
  const Sandbox sandbox;
  const fs::path out = sandbox.work() / "out";
  const CliRun run = run_cli(
      sandbox,
      {"run", (kScenes / "validation/cantilever_tip_load.toml").string(), "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;

  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  for (const char* key : {"scene", "formulation", "converged", "substeps", "bisections",
                          "newton_iterations", "wall_time_s", "final_time", "failure"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary.at("scene"), "cantilever_tip_load");
  EXPECT_TRUE(summary.at("formulation").is_null());
  EXPECT_EQ(summary.at("converged"), true);
  EXPECT_EQ(summary.at("substeps"), 1);
  EXPECT_EQ(summary.at("bisections"), 0);
  EXPECT_GE(summary.at("newton_iterations").get<int>(), 1);
  EXPECT_GT(summary.at("wall_time_s").get<double>(), 0.0);
  EXPECT_EQ(summary.at("final_time"), 1.0);
  EXPECT_EQ(summary.at("failure"), "");

  const std::vector<std::string> newton = lines_of(read_text(out / "newton.csv"));
  ASSERT_FALSE(newton.empty());
  EXPECT_EQ(newton[0], "substep,time,iteration,l_error,d_error");
  // One row per linear solve and one per attempt for iteration 0 (blank D-error).
  const std::size_t attempts =
      summary.at("substeps").get<std::size_t>() + summary.at("bisections").get<std::size_t>();
  EXPECT_EQ(newton.size(), 1u + attempts + summary.at("newton_iterations").get<std::size_t>());
  ASSERT_GE(newton.size(), 2u);
  EXPECT_TRUE(newton[1].ends_with(",")) << "iteration 0 has no D-error: " << newton[1];
  const std::vector<std::string> steps = lines_of(read_text(out / "steps.csv"));
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0], "substep,time,iterations,converged,bisections");
  EXPECT_TRUE(steps[1].starts_with("1,1,")) << steps[1];
  const std::vector<std::string> monitors = lines_of(read_text(out / "monitors.csv"));
  ASSERT_EQ(monitors.size(), 3u);
  EXPECT_EQ(monitors[0],
            "time,tip.ux,tip.uy,tip.uz,tip.rx,tip.ry,tip.rz,tip.fx,tip.fy,tip.fz,tip.mx,tip.my,"
            "tip.mz");
  // The scene turns VTK off, and there is no contact.
  EXPECT_FALSE(fs::exists(out / "vtk"));
  EXPECT_FALSE(fs::exists(out / "results.pvd"));
  EXPECT_FALSE(fs::exists(out / "contacts.csv"));
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("sub-step 1, t ="), std::string::npos) << run.err;
}

TEST(CliTest, VtkFilesFollowTheSceneAndNoVtk) {
  const Sandbox sandbox;
  const fs::path scene = sandbox.scene("rod", rod_scene());
  const fs::path with_vtk = sandbox.work() / "with_vtk";
  ASSERT_EQ(run_cli(sandbox, {"run", scene.string(), "--out", with_vtk.string()}).exit_code, 0);
  EXPECT_TRUE(fs::is_directory(with_vtk / "vtk"));
  EXPECT_TRUE(fs::exists(with_vtk / "results.pvd"));
  for (const char* step : {"step_00000.vtu", "step_00001.vtu", "step_00002.vtu"}) {
    EXPECT_TRUE(fs::exists(with_vtk / "vtk" / step)) << step;
  }
  const std::string pvd = read_text(with_vtk / "results.pvd");
  EXPECT_NE(pvd.find("file=\"vtk/step_00002.vtu\""), std::string::npos) << pvd;

  const fs::path without_vtk = sandbox.work() / "without_vtk";
  ASSERT_EQ(run_cli(sandbox, {"run", scene.string(), "--no-vtk", "--out", without_vtk.string()})
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(without_vtk / "summary.json"));
  EXPECT_FALSE(fs::exists(without_vtk / "vtk"));
  EXPECT_FALSE(fs::exists(without_vtk / "results.pvd"));
}

TEST(CliTest, ProgressLineOnlyOnATerminal) {
  const Sandbox sandbox;
  const fs::path scene = sandbox.scene("rod", rod_scene("\n[output]\nvtk = false\n"));
  const CliRun piped = run_cli(sandbox, {"run", scene.string(), "--out", "piped"});
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find('\r'), std::string::npos) << piped.err;
  EXPECT_EQ(piped.err.find("sub-step 1, t ="), std::string::npos) << piped.err;

  // The same run on a terminal rewrites its progress line in place.
  const std::string shown = run_cli_on_terminal(sandbox, {"run", scene.string(), "--out", "tty"});
  EXPECT_NE(shown.find("\rrod: step 'load', sub-step 1, t = 0.5"), std::string::npos) << shown;
  EXPECT_NE(shown.find("\rrod: step 'load', sub-step 2, t = 1"), std::string::npos) << shown;
  const std::string quiet =
      run_cli_on_terminal(sandbox, {"run", scene.string(), "--quiet", "--out", "tty_quiet"});
  EXPECT_EQ(quiet.find("sub-step 1, t ="), std::string::npos) << quiet;
}

}  // namespace

namespace {

constexpr int kExitOutputFailed = 3;

TEST(CliTest, UsageErrorsExitWithTwoAndWriteNothing) {
  const Sandbox sandbox;
  const std::string scene = (kScenes / "validation/cantilever_tip_load.toml").string();
  const std::vector<std::vector<std::string>> usages{
      {},                                   // no subcommand
      {"frobnicate"},                       // unknown subcommand
      {"run"},                              // missing scene
      {"run", scene, "--no-such-option"},   // unknown option
      {"run", scene, "--penalty"},          // option without its value
      {"run", scene, "--penalty", "lots"},  // value of the wrong type
      {"bench", "no_such_suite"},           // unknown suite
      {"suite", "no_such_suite"},           // the same through the alias
  };
  for (const std::vector<std::string>& args : usages) {
    const CliRun run = run_cli(sandbox, args);
    std::string shown;
    for (const std::string& arg : args) shown += arg + " ";
    EXPECT_EQ(run.exit_code, kExitBadInput) << "beamcontact " << shown << "\n" << run.err;
    EXPECT_FALSE(run.err.empty()) << "beamcontact " << shown;
    EXPECT_TRUE(sandbox.work_is_empty()) << "beamcontact " << shown;
  }
}

TEST(CliTest, HelpListsTheExitCodesAndShowsDefaults) {
  const Sandbox sandbox;
  const CliRun help = run_cli(sandbox, {"--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  for (const char* line :
       {"Exit codes:", "0  success", "1  a run did not converge", "2  bad input",
        "3  an output file or folder could not be written", "4  internal error"}) {
    EXPECT_NE(help.out.find(line), std::string::npos) << line << "\n" << help.out;
  }
  const CliRun bench_help = run_cli(sandbox, {"bench", "--help"});
  EXPECT_EQ(bench_help.exit_code, 0);
  EXPECT_NE(bench_help.out.find("default: results/<suite>"), std::string::npos) << bench_help.out;
  EXPECT_NE(bench_help.out.find("default: runs/<suite>"), std::string::npos) << bench_help.out;
  for (const char* option : {"--jobs", "--shard", "--filter", "--dry-run", "--force"}) {
    EXPECT_NE(bench_help.out.find(option), std::string::npos) << option << "\n" << bench_help.out;
  }
  const CliRun run_help = run_cli(sandbox, {"run", "--help"});
  EXPECT_NE(run_help.out.find("msms"), std::string::npos) << run_help.out;
  const CliRun version = run_cli(sandbox, {"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("commit"), std::string::npos) << version.out;
}

TEST(CliTest, AnUnwritableOutputFolderExitsWithThreeAndSaysSo) {
  const Sandbox sandbox;
  const fs::path scene = sandbox.scene("rod", rod_scene());
  // A regular file where the output folder should be: it cannot be created.
  const fs::path blocker = sandbox.work() / "blocker";
  std::ofstream(blocker) << "not a folder";
  const CliRun run =
      run_cli(sandbox, {"run", scene.string(), "--out", (blocker / "out").string(), "--no-vtk"});
  EXPECT_EQ(run.exit_code, kExitOutputFailed) << run.err;
  EXPECT_NE(run.err.find("output"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find((blocker / "out").string()), std::string::npos) << run.err;
}

TEST(CliTest, SummaryRecordsTheProgramAndTheMachine) {
  const Sandbox sandbox;
  const fs::path scene = sandbox.scene("rod", rod_scene());
  const fs::path out = sandbox.work() / "out";
  ASSERT_EQ(run_cli(sandbox, {"run", scene.string(), "--out", out.string(), "--no-vtk"}).exit_code,
            0);
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["schema_version"], 1);
  EXPECT_EQ(summary["program"]["name"], "beamcontact");
  EXPECT_FALSE(summary["program"]["version"].get<std::string>().empty());
  const std::string commit = summary["program"]["git_commit"];
  EXPECT_TRUE(commit == "unknown" || commit.size() >= 40) << commit;
  EXPECT_FALSE(summary["program"]["build_type"].get<std::string>().empty());
  // GCC in the Release build, clang in the sanitizer build (scripts/run_tests.sh).
  const std::string compiler = summary["program"]["compiler"].get<std::string>();
  EXPECT_TRUE(compiler.find("GNU") != std::string::npos ||
              compiler.find("Clang") != std::string::npos)
      << compiler;
  EXPECT_GE(summary["machine"]["cores"].get<int>(), 1);
  EXPECT_FALSE(summary["machine"]["cpu_model"].get<std::string>().empty());
}

}  // namespace

namespace {

// README.md's support table is the registry's, as printed by the program.
TEST(CliTest, TheReadmeSupportTableIsTheRegistryTable) {
  const Sandbox sandbox;
  const CliRun run = run_cli(sandbox, {"formulations", "--markdown"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string readme = read_text(fs::path(BEAMCONTACT_SOURCE_DIR) / "README.md");
  const std::string begin = "<!-- formulations:begin -->\n";
  const std::size_t from = readme.find(begin);
  const std::size_t to = readme.find("<!-- formulations:end -->");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(readme.substr(from + begin.size(), to - from - begin.size()), run.out)
      << "regenerate the block in README.md with: build/bin/beamcontact formulations --markdown";
  EXPECT_NE(run.out.find("| `msms` |"), std::string::npos);
  const CliRun listing = run_cli(sandbox, {"formulations"});
  EXPECT_EQ(listing.exit_code, 0);
  EXPECT_NE(listing.out.find("[contact.msms]"), std::string::npos) << listing.out;
}

}  // namespace
