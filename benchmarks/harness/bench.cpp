#include "benchmarks/harness/bench.hpp"

#include <regex.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>

#include "benchmarks/harness/output_files.hpp"
#include "benchmarks/harness/process.hpp"
#include "benchmarks/harness/provenance.hpp"
#include "benchmarks/harness/run_record_internal.hpp"
#include "benchmarks/harness/scene.hpp"
#include "benchmarks/harness/suite.hpp"
#include "benchmarks/harness/suite_tables_internal.hpp"

namespace bc {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

std::string fnv1a64_hex(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
  return buffer;
}

/// A path as the user would type it: relative to the working folder when inside it.
std::string display_path(const fs::path& path) {
  std::error_code error;
  const fs::path current = fs::current_path(error);
  const fs::path absolute = fs::absolute(path, error).lexically_normal();
  if (!error) {
    const fs::path relative = absolute.lexically_relative(current);
    if (!relative.empty() && *relative.begin() != "..") return relative.string();
  }
  return path.string();
}

std::string read_text_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::optional<json> read_json_file(const fs::path& file) {
  if (!fs::is_regular_file(file)) return std::nullopt;
  try {
    return json::parse(read_text_file(file));
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

std::string format_seconds(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  char text[32];
  if (total >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
  }
  return text;
}

/// The program's own identity beyond version and commit: a hash of the executable
/// when the build has local changes (or no known commit), empty otherwise.
const std::string& executable_identity() {
  static const std::string identity = [] {
    const std::string& commit = build_info().git_commit;
    if (!commit.ends_with("-dirty") && commit != "unknown") return std::string();
    return fnv1a64_hex(read_text_file(self_executable()));
  }();
  return identity;
}

/// What identifies a run's result: the scene file's content, the arguments (every
/// override), the program version and commit (and the executable itself for a build
/// with local changes).
json fingerprint_of(const SuiteRun& run) {
  json fingerprint = {{"program_version", build_info().version},
                      {"git_commit", build_info().git_commit},
                      {"scene", run.scene},
                      {"scene_bytes", run.scene_text.size()},
                      {"scene_fnv1a64", fnv1a64_hex(run.scene_text)},
                      {"arguments", run.arguments}};
  if (!executable_identity().empty()) fingerprint["executable_fnv1a64"] = executable_identity();
  return fingerprint;
}

/// The earlier result in `run_dir` if it has the same fingerprint and finished (converged
/// or not); nothing otherwise.
std::optional<RunProcess> reusable(const fs::path& run_dir, const json& fingerprint) {
  const std::optional<json> harness = read_json_file(run_dir / "harness.json");
  if (!harness || !harness->is_object() || harness->value("fingerprint", json()) != fingerprint) {
    return std::nullopt;
  }
  RunProcess process;
  process.exit_code = harness->value("exit_code", -1);
  process.signal = harness->value("signal", 0);
  process.peak_rss_kb = harness->value("peak_rss_kb", 0L);
  process.elapsed_s = harness->value("elapsed_s", 0.0);
  process.reused = true;
  if (process.signal != 0 || (process.exit_code != 0 && process.exit_code != 1) ||
      !fs::is_regular_file(run_dir / "summary.json")) {
    return std::nullopt;
  }
  return process;
}

/// Empty the run folder of an earlier run (only folders the harness wrote).
void prepare_run_folder(const fs::path& run_dir) {
  std::error_code error;
  if (fs::exists(run_dir, error)) {
    const bool ours = fs::exists(run_dir / "harness.json") ||
                      fs::exists(run_dir / "summary.json") || fs::exists(run_dir / "log.txt") ||
                      fs::is_empty(run_dir, error);
    if (!fs::is_directory(run_dir) || !ours) {
      throw OutputError("cannot use " + run_dir.string() +
                        " as a run folder: it exists and was not written by beamcontact");
    }
    fs::remove_all(run_dir, error);
    if (error) throw OutputError("cannot clear " + run_dir.string() + ": " + error.message());
  }
  create_output_folder(run_dir);
}

/// Remove the record folders of runs that are not in `keep` (an earlier, different
/// selection of runs).
void remove_records_except(const fs::path& records_dir, const std::set<std::string>& keep) {
  std::error_code error;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(records_dir, error)) {
    if (keep.count(entry.path().filename().string()) == 0) stale.push_back(entry.path());
  }
  for (const fs::path& folder : stale) {
    fs::remove_all(folder, error);
    if (error) throw OutputError("cannot remove " + folder.string() + ": " + error.message());
  }
}

/// The last non-empty lines of a log, joined.
std::string log_tail(const fs::path& log, std::size_t lines = 3) {
  std::istringstream in(read_text_file(log));
  std::vector<std::string> kept;
  for (std::string line; std::getline(in, line);) {
    const std::size_t cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    kept.push_back(line);
    if (kept.size() > lines) kept.erase(kept.begin());
  }
  std::string text;
  for (const std::string& line : kept) text += (text.empty() ? "" : " / ") + line;
  return text;
}

/// Progress on stderr: a bar rewritten in place on a terminal, nothing otherwise.
class Progress {
 public:
  Progress(std::size_t total, bool wanted) : total_(total), terminal_(wanted && isatty(2) == 1) {}
  ~Progress() {
    if (terminal_ && drawn_) std::fputc('\n', stderr);
  }
  void started() {
    running_ += 1;
    draw();
  }
  void finished(bool executed, bool failed) {
    ++done_;
    if (executed) {
      --running_;
      ++executed_;
    }
    failed_ += failed ? 1 : 0;
    draw();
  }
  void tick() {
    const auto now = Clock::now();
    if (now - last_ >= std::chrono::seconds(1)) draw();
  }
  /// Everything to execute from now on (the reused runs are done at once).
  void set_to_execute(std::size_t count) { to_execute_ = count; }

 private:
  void draw() {
    if (!terminal_) return;
    last_ = Clock::now();
    const double elapsed = std::chrono::duration<double>(last_ - start_).count();
    constexpr int kWidth = 30;
    const int filled = total_ == 0 ? kWidth : static_cast<int>(kWidth * done_ / total_);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '-');
    std::string eta = "--:--";
    if (executed_ > 0 && to_execute_ >= executed_) {
      const double per_run = elapsed / static_cast<double>(executed_);
      eta = format_seconds(per_run * static_cast<double>(to_execute_ - executed_));
    }
    std::fprintf(stderr, "\r[%s] %zu/%zu runs, %zu running, %zu failed, elapsed %s, ETA %s   ",
                 bar.c_str(), done_, total_, running_, failed_, format_seconds(elapsed).c_str(),
                 eta.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

  std::size_t total_;
  bool terminal_;
  bool drawn_ = false;
  std::size_t done_ = 0, running_ = 0, executed_ = 0, failed_ = 0, to_execute_ = 0;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

struct Selection {
  std::vector<SuiteRun> runs;          ///< this shard's, in execution order
  std::vector<std::string> all_names;  ///< every selected run of every shard, sorted
  std::string expansion_hash;          ///< identifies the expansion (shards must agree)
};

Selection select_runs(std::vector<SuiteRun> runs, const BenchOptions& options,
                      const std::string& suite_file) {
  if (!options.filter.empty()) {
    regex_t pattern;
    const int status = regcomp(&pattern, options.filter.c_str(), REG_EXTENDED | REG_NOSUB);
    if (status != 0) {
      char message[256];
      regerror(status, &pattern, message, sizeof message);
      throw SceneError("command line", "--filter",
                       "not a POSIX extended regular expression: " + std::string(message));
    }
    std::set<std::string> keep;
    for (const SuiteRun& run : runs) {
      if (regexec(&pattern, run.name.c_str(), 0, nullptr, 0) != 0) continue;
      keep.insert(run.name);
      if (run.compared_to.kind == "run") keep.insert(run.compared_to.run);
    }
    regfree(&pattern);
    if (keep.empty()) {
      throw SceneError("command line", "--filter",
                       "'" + options.filter + "' matches no run of " + suite_file +
                           " (list them with --dry-run)");
    }
    std::erase_if(runs, [&](const SuiteRun& run) { return keep.count(run.name) == 0; });
  }
  std::vector<std::size_t> by_name(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) by_name[i] = i;
  std::sort(by_name.begin(), by_name.end(),
            [&](std::size_t a, std::size_t b) { return runs[a].name < runs[b].name; });
  Selection selection;
  std::string identity;
  std::set<std::size_t> mine;
  for (std::size_t k = 0; k < by_name.size(); ++k) {
    const SuiteRun& run = runs[by_name[k]];
    selection.all_names.push_back(run.name);
    identity += run.name + '\n' + fnv1a64_hex(run.scene_text) + '\n';
    for (const std::string& argument : run.arguments) identity += argument + '\n';
    if (options.shard_count == 0 ||
        static_cast<int>(k % static_cast<std::size_t>(options.shard_count)) ==
            options.shard_index - 1) {
      mine.insert(by_name[k]);
    }
  }
  selection.expansion_hash = fnv1a64_hex(identity);
  // Execution order: reference runs first, then the others, each in expansion order.
  for (const bool reference : {true, false}) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (mine.count(i) > 0 && runs[i].reference == reference) selection.runs.push_back(runs[i]);
    }
  }
  return selection;
}

std::vector<std::string> child_arguments(const SuiteRun& run, const fs::path& run_dir) {
  std::vector<std::string> argv{self_executable().string(), "run",
                                run.scene_file.string(),    "--out",
                                run_dir.string(),           "--quiet"};
  argv.insert(argv.end(), run.arguments.begin(), run.arguments.end());
  return argv;
}

/// The tables, figures, README and suite.json of `out` from its records; the results
/// index when `out` is a folder of results/; the summary on stdout. 0: every run
/// converged, 1 otherwise.
int write_outputs(const fs::path& out, json suite_info, bool make_figures) {
  const fs::path records_dir = out / "records";
  const std::vector<json> records = load_run_records(records_dir);
  const SuiteTable table = make_suite_table(records, records_dir);
  SuiteProvenance provenance;
  provenance.suite = suite_info.value("suite", std::string());
  provenance.description = suite_info.value("description", std::string());
  provenance.command = suite_info.value("command", std::string());
  provenance.newton_log_substeps = suite_info.value("newton_log_substeps", 0);
  provenance.provenance = provenance_line();
  write_runs_csv(out / "runs.csv", table);
  write_table_tex(out / "table.tex", table, provenance);

  // Figures: the one plot script, with the interpreter found at configure time.
  for (const SuiteFigure& figure : read_figure_list(out)) {
    std::error_code ignored;
    fs::remove(out / figure.file, ignored);
  }
  std::error_code ignored;
  fs::remove(out / "figures.json", ignored);
  const std::string python = plot_interpreter();
  if (!make_figures) {
    provenance.no_figures_reason = "--no-figures was given";
  } else if (python.empty()) {
    provenance.no_figures_reason =
        "no python3 with matplotlib and numpy was found when the program was configured";
    std::fprintf(stderr, "warning: %s; figures not made\n", provenance.no_figures_reason.c_str());
  } else {
    // The interpreter by its path when it is the system's, else by its name.
    const std::string interpreter = python.starts_with("/usr/") || python.starts_with("/bin/")
                                        ? python
                                        : fs::path(python).filename().string();
    provenance.plot_command =
        interpreter + " benchmarks/plots/suite_figures.py " + display_path(out);
    const fs::path script = data_directory() / "plots" / "suite_figures.py";
    const int status = run_program({python, script.string(), out.string()});
    if (status != 0) {
      provenance.no_figures_reason = "the plot script exited with " + std::to_string(status);
      std::fprintf(stderr, "warning: the plot script %s exited with %d; figures may be missing\n",
                   script.string().c_str(), status);
    }
  }
  const std::vector<SuiteFigure> figures = read_figure_list(out);
  write_suite_readme(out / "README.md", table, records, provenance, figures);

  std::size_t converged = 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const Cell& status = table.at(r, "status");
    converged +=
        std::holds_alternative<std::string>(status) && std::get<std::string>(status) == "converged"
            ? 1
            : 0;
  }
  suite_info["provenance"] = provenance.provenance;
  suite_info["runs"] = table.rows.size();
  suite_info["converged"] = converged;
  json figure_files = json::array();
  for (const SuiteFigure& figure : figures) figure_files.push_back(figure.file);
  suite_info["figures"] = figure_files;
  write_file_atomically(out / "suite.json", suite_info.dump(2) + "\n");
  const fs::path parent = fs::absolute(out).lexically_normal().parent_path();
  if (parent.filename() == "results") write_results_index(parent);

  // The summary on stdout.
  std::size_t width = 3;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    width = std::max(width, std::get<std::string>(table.at(r, "run")).size());
  }
  const auto number = [&](std::size_t r, const char* column, const char* pattern) {
    const Cell& cell = table.at(r, column);
    char text[32] = "-";
    if (const double* d = std::get_if<double>(&cell)) std::snprintf(text, sizeof text, pattern, *d);
    if (const long long* i = std::get_if<long long>(&cell)) {
      std::snprintf(text, sizeof text, "%lld", *i);
    }
    return std::string(text);
  };
  std::printf("suite %s: %zu runs, %zu converged, %zu not\n", provenance.suite.c_str(),
              table.rows.size(), converged, table.rows.size() - converged);
  std::printf("%-*s  %-13s %8s %9s %9s %9s %9s\n", static_cast<int>(width), "run", "status",
              "Newton", "sub-steps", "wall [s]", "RSS [MB]", "error");
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const bool reused = std::get<long long>(table.at(r, "reused")) == 1;
    std::printf("%-*s  %-13s %8s %9s %9s %9s %9s%s\n", static_cast<int>(width),
                std::get<std::string>(table.at(r, "run")).c_str(),
                std::get<std::string>(table.at(r, "status")).c_str(),
                number(r, "newton_iterations", "%.0f").c_str(),
                number(r, "substeps", "%.0f").c_str(), number(r, "wall_time_s", "%.3g").c_str(),
                number(r, "peak_rss_mb", "%.1f").c_str(), number(r, "error", "%.2e").c_str(),
                reused ? "  (reused)" : "");
  }
  if (converged < table.rows.size()) {
    std::printf("failed runs:\n");
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (std::get<std::string>(table.at(r, "status")) == "converged") continue;
      const Cell& failure = table.at(r, "failure");
      std::printf("  %s: %s\n", std::get<std::string>(table.at(r, "run")).c_str(),
                  std::holds_alternative<std::string>(failure)
                      ? std::get<std::string>(failure).c_str()
                      : "(no reason recorded)");
    }
  }
  std::printf("tables and figures: %s (runs.csv, README.md, table.tex%s)\n",
              display_path(out).c_str(), figures.empty() ? "" : ", figures");
  std::fflush(stdout);
  return converged == table.rows.size() ? 0 : 1;
}

std::string quoted_if_needed(const std::string& text) {
  if (!text.empty() && text.find_first_of(" \t'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) {
    return text;
  }
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

}  // namespace

std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  int index = 0, count = 0;
  try {
    std::size_t used = 0;
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("index");
    count = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("count");
  } catch (const std::exception&) {
    throw SceneError("command line", "--shard", "expected i/N (e.g. 2/8), found '" + text + "'");
  }
  if (count < 1 || index < 1 || index > count) {
    throw SceneError("command line", "--shard",
                     "expected i/N with 1 ≤ i ≤ N, found '" + text + "'");
  }
  return {index, count};
}

int run_bench(const BenchOptions& options) {
  const fs::path data_dir = data_directory();
  const fs::path suite_file = find_suite(options.suite, data_dir);
  const Suite suite = read_suite(suite_file, data_dir / "scenes");
  const Selection selection = select_runs(expand_suite(suite), options, suite_file.string());
  const fs::path out = options.out.empty() ? fs::path("results") / suite.name : options.out;
  const fs::path runs_dir = options.runs.empty() ? fs::path("runs") / suite.name : options.runs;
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  const bool named = suite_file.parent_path() == data_dir / "suites";
  std::string command =
      "beamcontact bench " + quoted_if_needed(named ? suite.name : display_path(suite_file));
  command += " --out " + quoted_if_needed(display_path(out)) + " --runs " +
             quoted_if_needed(display_path(runs_dir)) + " --jobs " + std::to_string(jobs);
  if (options.shard_count > 0) {
    command += " --shard " + std::to_string(options.shard_index) + "/" +
               std::to_string(options.shard_count);
  }
  if (!options.filter.empty()) command += " --filter " + quoted_if_needed(options.filter);
  if (options.force) command += " --force";
  if (!options.figures) command += " --no-figures";

  if (options.dry_run) {
    std::printf("suite %s (%s): %zu runs%s, %zu here\n", suite.name.c_str(),
                display_path(suite_file).c_str(), selection.all_names.size(),
                options.shard_count > 0
                    ? (" in " + std::to_string(options.shard_count) + " shards").c_str()
                    : "",
                selection.runs.size());
    for (std::size_t i = 0; i < selection.runs.size(); ++i) {
      const SuiteRun& run = selection.runs[i];
      const fs::path run_dir = runs_dir / run.name;
      const char* state = options.force                            ? "run"
                          : reusable(run_dir, fingerprint_of(run)) ? "reuse"
                                                                   : "run";
      std::string arguments;
      for (const std::string& argument : run.arguments) {
        arguments += ' ';
        arguments += quoted_if_needed(argument);
      }
      std::printf("%4zu  %-5s %s%s\n      beamcontact run %s --out %s --quiet%s\n", i + 1, state,
                  run.name.c_str(), run.reference ? "  (reference)" : "",
                  quoted_if_needed(display_path(run.scene_file)).c_str(),
                  quoted_if_needed(display_path(run_dir)).c_str(), arguments.c_str());
    }
    return 0;
  }

  create_output_folder(out);
  create_output_folder(runs_dir);
  // The records of the last complete bench stay until this one has replaced them, so
  // that a bench killed midway leaves the earlier tables and records readable.
  const fs::path records_dir = out / "records";
  create_output_folder(records_dir);

  // Reused runs first, then the others at most `jobs` at a time.
  Progress progress(selection.runs.size(), options.progress);
  const bool terminal = options.progress && isatty(2) == 1;
  std::size_t reported = 0;
  const auto report = [&](const SuiteRun& run, const json& record) {
    ++reported;
    if (terminal) return;
    const json& summary = record["summary"];
    double wall = 0.0;
    if (summary.is_object() && summary.contains("wall_time_s") &&
        summary["wall_time_s"].is_number()) {
      wall = summary["wall_time_s"].get<double>();
    }
    std::fprintf(stderr, "[%zu/%zu] %s: %s%s (%.3g s)\n", reported, selection.runs.size(),
                 run.name.c_str(), record["status"].get<std::string>().c_str(),
                 record["process"]["reused"].get<bool>() ? ", reused" : "", wall);
  };
  std::vector<const SuiteRun*> pending;
  for (const SuiteRun& run : selection.runs) {
    const fs::path run_dir = runs_dir / run.name;
    std::optional<RunProcess> earlier;
    if (!options.force) earlier = reusable(run_dir, fingerprint_of(run));
    if (!earlier) {
      pending.push_back(&run);
      continue;
    }
    const json record = make_run_record(run, run_dir, *earlier);
    store_run_record(record, run_dir, records_dir);
    progress.finished(false, record["status"] != "converged");
    report(run, record);
  }
  progress.set_to_execute(pending.size());

  struct Running {
    const SuiteRun* run;
    fs::path dir;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  const auto finish = [&](const ChildExit& exit) {
    const auto found = running.find(exit.pid);
    if (found == running.end()) return;
    const Running& child = found->second;
    RunProcess process;
    process.exit_code = exit.exit_code;
    process.signal = exit.signal;
    process.peak_rss_kb = exit.peak_rss_kb;
    // The run's own peak (VmHWM, summary.json) where it wrote one: wait4's is floored
    // by the harness's own (process.hpp, own_peak_rss_kb).
    if (const std::optional<json> summary = read_json_file(child.dir / "summary.json");
        summary && summary->is_object() && summary->value("peak_rss_kb", 0L) > 0) {
      process.peak_rss_kb = summary->value("peak_rss_kb", 0L);
    }
    process.elapsed_s = std::chrono::duration<double>(Clock::now() - child.start).count();
    process.log_tail = log_tail(child.dir / "log.txt");
    json harness = {{"fingerprint", fingerprint_of(*child.run)},
                    {"command", child_arguments(*child.run, child.dir)},
                    {"exit_code", process.exit_code},
                    {"signal", process.signal},
                    {"peak_rss_kb", process.peak_rss_kb},
                    {"elapsed_s", process.elapsed_s}};
    harness["command"][0] = "beamcontact";
    write_file_atomically(child.dir / "harness.json", harness.dump(2) + "\n");
    const json record = make_run_record(*child.run, child.dir, process);
    store_run_record(record, child.dir, records_dir);
    progress.finished(true, record["status"] != "converged");
    report(*child.run, record);
    running.erase(found);
  };
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && running.size() < static_cast<std::size_t>(jobs)) {
      const SuiteRun& run = *pending[next++];
      const fs::path run_dir = runs_dir / run.name;
      prepare_run_folder(run_dir);
      const pid_t pid = spawn_program(child_arguments(run, run_dir), run_dir / "log.txt");
      running[pid] = Running{&run, run_dir, Clock::now()};
      progress.started();
    }
    if (std::optional<ChildExit> exit = wait_for_child(false)) {
      finish(*exit);
      continue;
    }
    progress.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  json info = {{"suite", suite.name},
               {"description", suite.description},
               {"suite_file", named ? "suites/" + suite.name + ".toml" : display_path(suite_file)},
               {"command", command},
               {"filter", options.filter},
               {"shard", options.shard_count > 0 ? json({{"index", options.shard_index},
                                                         {"count", options.shard_count}})
                                                 : json(nullptr)},
               {"expansion_hash", selection.expansion_hash},
               {"newton_log_substeps", suite.newton_log_substeps},
               {"all_runs", selection.all_names}};
  json here = json::array();
  std::set<std::string> names;
  for (const SuiteRun& run : selection.runs) {
    here.push_back(run.name);
    names.insert(run.name);
  }
  info["runs_here"] = here;
  remove_records_except(records_dir, names);
  return write_outputs(out, info, options.figures);
}

int merge_bench(const fs::path& out, const std::vector<fs::path>& shards, bool figures) {
  if (shards.empty())
    throw SceneError("command line", "SHARD_OUT", "give at least one shard folder");
  std::optional<json> first;
  std::set<std::string> covered;
  std::map<std::string, std::string> origin;
  const fs::path out_absolute = fs::absolute(out).lexically_normal();
  for (const fs::path& shard : shards) {
    if (fs::absolute(shard).lexically_normal() == out_absolute) {
      throw SceneError(shard.string(), "", "the merged folder must not be one of the shards");
    }
    const std::optional<json> info = read_json_file(shard / "suite.json");
    if (!info || !info->is_object() || !info->contains("expansion_hash")) {
      throw SceneError(shard.string(), "suite.json",
                       "not the output folder of `beamcontact bench` (no readable suite.json)");
    }
    if (!first) {
      first = info;
    } else if (info->value("expansion_hash", std::string()) !=
                   first->value("expansion_hash", std::string()) ||
               info->value("suite", std::string()) != first->value("suite", std::string())) {
      throw SceneError(shard.string(), "suite.json",
                       "comes from another suite, filter or program version than " +
                           shards.front().string() + " (the expanded runs differ)");
    }
    for (const json& name : info->value("runs_here", json::array())) {
      const std::string run = name.get<std::string>();
      if (!covered.insert(run).second) {
        throw SceneError(shard.string(), "suite.json",
                         "run " + run + " is also in " + origin[run] + ": the shards overlap");
      }
      origin[run] = shard.string();
    }
  }
  std::vector<std::string> missing;
  for (const json& name : first->value("all_runs", json::array())) {
    if (covered.count(name.get<std::string>()) == 0) missing.push_back(name.get<std::string>());
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    throw SceneError("command line", "SHARD_OUT",
                     std::to_string(missing.size()) +
                         " runs of the suite are in none of the "
                         "given shards (" +
                         list + (missing.size() > 5 ? ", ..." : "") +
                         "): give every shard's folder");
  }

  create_output_folder(out);
  const fs::path records_dir = out / "records";
  std::error_code error;
  fs::remove_all(records_dir, error);
  create_output_folder(records_dir);
  for (const fs::path& shard : shards) {
    const std::optional<json> info = read_json_file(shard / "suite.json");
    for (const json& name : info->value("runs_here", json::array())) {
      const fs::path from = shard / "records" / name.get<std::string>();
      if (!fs::is_regular_file(from / "record.json")) {
        throw SceneError(shard.string(), "records",
                         "the record of run " + name.get<std::string>() + " is missing");
      }
      fs::copy(from, records_dir / name.get<std::string>(),
               fs::copy_options::recursive | fs::copy_options::overwrite_existing, error);
      if (error) {
        throw OutputError("cannot copy " + from.string() + " to " + records_dir.string() + ": " +
                          error.message());
      }
    }
  }
  std::string command = "beamcontact merge " + quoted_if_needed(display_path(out));
  if (!figures) command += " --no-figures";
  for (const fs::path& shard : shards) command += " " + quoted_if_needed(display_path(shard));
  json info = *first;
  info["command"] = command;
  info["shard"] = nullptr;
  info["runs_here"] = info["all_runs"];
  info["merged_from"] = json::array();
  for (const fs::path& shard : shards) info["merged_from"].push_back(display_path(shard));
  return write_outputs(out, info, figures);
}

}  // namespace bc
