// The harness's record of one run of a suite: what the run folder holds (its
// summary.json, steps.csv, monitors.csv, contacts.csv, newton.csv, snapshots/) read
// into one JSON document with what only the harness knows (the process's exit, peak
// memory and time, the sweep, the reference), plus copies of the small run files
// the tables and figures need. A record folder is self-contained, so that records of
// several shards can be merged into one set of tables (docs/harness.md "Sharding").
// Internal to the harness: it exposes nlohmann::json.
//
// <records>/<run name>/
//   record.json    see make_run_record
//   summary.json, steps.csv, monitors.csv, contacts.csv   copies (those that exist)
//   snapshots/     copy of the run's surface snapshots (picture runs)
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/harness/suite.hpp"

namespace bc {

inline constexpr int kRecordVersion = 1;
/// Sub-steps of newton.csv a run record keeps ("newton_log"), the most a suite's
/// README can show ([suite] newton_log_substeps ≤ this).
inline constexpr int kNewtonLogSubsteps = 10;

/// A CSV file with a header line (RFC 4180 quoting); cells as text.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Index of a column, −1 if absent.
  int column(std::string_view name) const;
  /// The number in a cell, empty when blank, absent or not a finite number.
  std::optional<double> number(std::size_t row, int column) const;
};

/// Read a CSV file; empty table when the file is absent.
CsvTable read_csv_file(const std::filesystem::path& file);

/// How the run's process ended (or that its earlier result was reused).
struct RunProcess {
  int exit_code = -1;
  int signal = 0;
  long peak_rss_kb = 0;
  double elapsed_s = 0.0;  ///< wall time of the child process, as the harness saw it
  bool reused = false;
  std::string log_tail;  ///< the last lines of its output (for failures)
};

/// The record of `run` from its folder. Fields (absent values are null):
///   record_version, name, order, role ("run" | "reference"), scene (path in the suite),
///   scene_name, formulation, sweep {key: value text}, arguments [...], compared_to
///   {kind, run, displacement_monitors, reaction_monitors}, process {exit_code, signal,
///   peak_rss_kb, elapsed_s, reused}, status ("converged" | "not_converged" | "failed"),
///   failure (text; empty when converged), summary (summary.json as written, or null),
///   steps {count, iterations_median, iterations_max}, contacts {active_max, active_mean,
///   end_force [fx, fy, fz], end_force_sum (Σ |f|), end_extent (largest distance of two
///   contact points of one beam pair), force_roughness (largest second difference of the
///   resultant's magnitude over consecutive sub-steps of the last load step, relative to
///   its mean there)} (null without
///   contact), newton_order_median,
///   analytic_force (crossing cantilevers reference), scene_references [{monitor, quantity,
///   value, scale, tolerance, source, computed, error, passed}], snapshots [{requested_time,
///   substep, time, file}].
nlohmann::json make_run_record(const SuiteRun& run, const std::filesystem::path& run_dir,
                               const RunProcess& process);

/// Write `record` and copies of the run's small files into `records_dir`/<name>/.
void store_run_record(const nlohmann::json& record, const std::filesystem::path& run_dir,
                      const std::filesystem::path& records_dir);

/// Every record under `records_dir` (folders with a record.json), by order then name.
/// Throws OutputError naming a file that cannot be read as a record.
std::vector<nlohmann::json> load_run_records(const std::filesystem::path& records_dir);

/// Median of observed Newton orders log(e₂/e₁)/log(e₁/e₀) over triples of decreasing
/// L-errors of one sub-step above 100 × that sub-step's last error (newton.csv).
std::optional<double> observed_newton_order(const CsvTable& newton);

}  // namespace bc
