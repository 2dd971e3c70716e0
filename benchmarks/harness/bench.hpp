// `beamcontact bench` and `beamcontact merge` (docs/harness.md): run every run of a
// suite as a separate child process of the same program (`beamcontact run ... --out
// <run folder> --quiet`, posix_spawn with an argument vector, at most `jobs` at a
// time), reuse runs whose inputs and program have not changed, and write the suite's
// tables and figures into the output folder:
//   runs.csv, README.md, table.tex, suite.json, figures.json and *.png (plot script),
//   records/<run>/ (the per-run records `merge` combines).
// Bad input (suite file, scenes, options) throws SceneError before anything runs; an
// output that cannot be written throws OutputError.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace bc {

struct BenchOptions {
  std::string suite;           ///< a name in <data>/suites, or a path to a .toml file
  std::filesystem::path out;   ///< tables and figures; empty: results/<suite name>
  std::filesystem::path runs;  ///< run folders; empty: runs/<suite name>
  int jobs = 0;                ///< runs at a time; ≤ 0: the machine's hardware threads
  int shard_index = 0;         ///< 1-based; 0: no sharding
  int shard_count = 0;
  std::string filter;    ///< POSIX extended regular expression on run names
  bool dry_run = false;  ///< list the runs, run nothing, write nothing
  bool force = false;    ///< rerun even runs that could be reused
  bool progress = true;  ///< progress bar on stderr (only if it is a terminal)
  bool figures = true;   ///< run the plot script (shards may leave it to merge)
};

/// Run a suite. Returns 0 when every selected run converged, 1 otherwise (the failed
/// runs are listed on stdout with their reason).
int run_bench(const BenchOptions& options);

/// Combine the records of shard output folders (each written by `bench --shard i/N`
/// of the same suite) into `out`, with the tables and figures of one unsharded run.
/// Throws SceneError when the shards do not belong together or do not cover the suite.
int merge_bench(const std::filesystem::path& out, const std::vector<std::filesystem::path>& shards,
                bool figures = true);

/// "i/N" → (i, N) with 1 ≤ i ≤ N; throws SceneError("--shard") otherwise.
std::pair<int, int> parse_shard(const std::string& text);

}  // namespace bc
