// The tables of a suite from its run records (run_record_internal.hpp), written by
// one writer for every output: runs.csv (one row per run, every field, blank where a
// value does not apply or is unknown; never NaN), table.tex (booktabs), README.md
// (Markdown tables, each with its definitions, the figures with their command) and
// suite.json (what the results index and `beamcontact merge` read). The column
// definitions are in docs/harness.md "What a run records". Internal to the harness.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

namespace bc {

/// One cell: blank, a number, an integer or a text.
using Cell = std::variant<std::monostate, double, long long, std::string>;

struct SuiteTable {
  std::vector<std::string> columns;     ///< in runs.csv order
  std::vector<std::vector<Cell>> rows;  ///< one per record, in record order
  const Cell& at(std::size_t row, std::string_view column) const;
};

/// Columns that measure time or memory of the machine (they differ from run to run of
/// the same input); every other column is determined by the inputs and the program.
bool is_timing_column(std::string_view column);

/// The table of `records` (errors against references computed here, from the
/// records' own copies of monitors.csv; `records_dir` holds them).
SuiteTable make_suite_table(const std::vector<nlohmann::json>& records,
                            const std::filesystem::path& records_dir);

/// What the harness states about how a results folder was made.
struct SuiteProvenance {
  std::string suite;  ///< name
  std::string description;
  std::string command;            ///< the exact command that regenerated the folder
  std::string provenance;         ///< machine and build (bc::provenance_line())
  std::string plot_command;       ///< how the figures were made (empty: none)
  std::string no_figures_reason;  ///< why there are none, when there are none
  int newton_log_substeps = 0;    ///< [suite] newton_log_substeps: the README's Newton logs
};

/// A figure written by the plot script (its figures.json).
struct SuiteFigure {
  std::string file;
  std::string title;
  std::string description;
};

void write_runs_csv(const std::filesystem::path& file, const SuiteTable& table);
void write_table_tex(const std::filesystem::path& file, const SuiteTable& table,
                     const SuiteProvenance& provenance);
void write_suite_readme(const std::filesystem::path& file, const SuiteTable& table,
                        const std::vector<nlohmann::json>& records,
                        const SuiteProvenance& provenance, const std::vector<SuiteFigure>& figures);

/// <results>/README.md: every subfolder with a suite.json (name, description, runs,
/// machine and build, command), then other subfolders with a README.md.
void write_results_index(const std::filesystem::path& results_dir);

/// The figures listed in `out`/figures.json (empty if absent or unreadable).
std::vector<SuiteFigure> read_figure_list(const std::filesystem::path& out);

}  // namespace bc
