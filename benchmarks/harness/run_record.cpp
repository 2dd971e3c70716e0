#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

#include "benchmarks/harness/analytic.hpp"
#include "benchmarks/harness/output_files.hpp"
#include "benchmarks/harness/run_record_internal.hpp"

namespace bc {

namespace fs = std::filesystem;
using nlohmann::json;

int CsvTable::column(std::string_view name) const {
  const auto found = std::find(header.begin(), header.end(), name);
  return found == header.end() ? -1 : static_cast<int>(found - header.begin());
}

std::optional<double> CsvTable::number(std::size_t row, int column) const {
  if (column < 0 || row >= rows.size()) return std::nullopt;
  const std::vector<std::string>& cells = rows[row];
  if (static_cast<std::size_t>(column) >= cells.size()) return std::nullopt;
  const std::string& cell = cells[static_cast<std::size_t>(column)];
  if (cell.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

CsvTable read_csv_file(const fs::path& file) {
  CsvTable table;
  std::ifstream in(file, std::ios::binary);
  if (!in) return table;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false;
  bool any = false;
  const auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (table.header.empty()) {
      table.header = std::move(row);
    } else {
      table.rows.push_back(std::move(row));
    }
    row.clear();
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
      any = true;
    } else if (c == '\n') {
      end_row();
    } else if (c != '\r') {
      cell += c;
      any = true;
    }
  }
  if (any || !cell.empty()) end_row();
  return table;
}

namespace {

json number_or_null(std::optional<double> value) {
  if (value && std::isfinite(*value)) return *value;
  return nullptr;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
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

/// The penalty the formulation ran with, from summary.json's contact_settings.
std::optional<double> penalty_used(const json& summary) {
  if (!summary.is_object()) return std::nullopt;
  const auto settings = summary.find("contact_settings");
  if (settings == summary.end() || !settings->is_object()) return std::nullopt;
  const auto penalty = settings->find("penalty");
  if (penalty == settings->end() || !penalty->is_string()) return std::nullopt;
  const std::string text = penalty->get<std::string>();
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(value) || !(value > 0.0)) return std::nullopt;
  return value;
}

std::string signal_text(int signal) {
  const char* name = strsignal(signal);
  return "killed by signal " + std::to_string(signal) +
         (name ? " (" + std::string(name) + ")" : "");
}

}  // namespace

std::optional<double> observed_newton_order(const CsvTable& newton) {
  const int substep_column = newton.column("substep");
  const int error_column = newton.column("l_error");
  const int iteration_column = newton.column("iteration");
  if (substep_column < 0 || error_column < 0) return std::nullopt;
  std::vector<double> orders;
  std::vector<double> errors;
  const auto finish = [&] {
    const double floor = errors.empty() ? 0.0 : errors.back();
    for (std::size_t k = 2; k < errors.size(); ++k) {
      const double e0 = errors[k - 2], e1 = errors[k - 1], e2 = errors[k];
      if (e0 > e1 && e1 > e2 && e2 > 100.0 * floor && e2 > 0.0) {
        orders.push_back(std::log(e2 / e1) / std::log(e1 / e0));
      }
    }
    errors.clear();
  };
  std::optional<double> current;
  for (std::size_t row = 0; row < newton.rows.size(); ++row) {
    const std::optional<double> substep = newton.number(row, substep_column);
    const std::optional<double> error = newton.number(row, error_column);
    if (!substep || !error) continue;
    // A new attempt starts at iteration 0 (a retried sub-step keeps its number).
    const std::optional<double> iteration =
        iteration_column < 0 ? std::nullopt : newton.number(row, iteration_column);
    if ((current && *current != *substep) || (iteration && *iteration == 0.0)) finish();
    current = substep;
    errors.push_back(*error);
  }
  finish();
  if (orders.empty()) return std::nullopt;
  return median(orders);
}

json make_run_record(const SuiteRun& run, const fs::path& run_dir, const RunProcess& process) {
  json record;
  record["record_version"] = kRecordVersion;
  record["name"] = run.name;
  record["order"] = run.order;
  record["role"] = run.reference ? "reference" : "run";
  record["scene"] = run.scene;
  record["scene_name"] = run.scene_model ? run.scene_model->name : run.scene;
  record["formulation"] = run.formulation;
  json sweep = json::object();
  json sweep_order = json::array();
  for (const auto& [key, value] : run.sweep) {
    sweep[key] = value;
    sweep_order.push_back(key);
  }
  record["sweep"] = sweep;
  record["sweep_order"] = sweep_order;
  record["arguments"] = run.arguments;
  record["compared_to"] = {{"kind", run.compared_to.kind},
                           {"run", run.compared_to.run},
                           {"displacement_monitors", run.compared_to.displacement_monitors},
                           {"reaction_monitors", run.compared_to.reaction_monitors},
                           {"primary", run.compared_to.primary}};
  record["process"] = {
      {"exit_code", process.exit_code},
      {"signal", process.signal},
      {"peak_rss_kb", process.peak_rss_kb},
      {"elapsed_s", std::isfinite(process.elapsed_s) ? json(process.elapsed_s) : json(nullptr)},
      {"reused", process.reused}};

  const std::optional<json> summary = read_json_file(run_dir / "summary.json");
  record["summary"] = summary ? *summary : json(nullptr);
  const bool converged = summary && summary->value("converged", false) && process.exit_code == 0;
  std::string failure;
  std::string status = converged ? "converged" : "failed";
  if (process.signal != 0) {
    failure = signal_text(process.signal);
  } else if (summary && !summary->value("converged", false) && process.exit_code == 1) {
    status = "not_converged";
    failure = summary->value("failure", std::string());
    if (const auto t = summary->find("final_time"); t != summary->end() && t->is_number()) {
      char text[64];
      std::snprintf(text, sizeof text, "stopped at t = %.6g: ", t->get<double>());
      failure = text + failure;
    }
  } else if (!converged) {
    failure = "exit code " + std::to_string(process.exit_code);
    if (!process.log_tail.empty()) failure += ": " + process.log_tail;
  }
  record["status"] = status;
  record["failure"] = failure;

  // Newton iterations per converged sub-step (steps.csv).
  const CsvTable steps = read_csv_file(run_dir / "steps.csv");
  std::vector<double> iterations;
  std::vector<double> substeps;
  for (std::size_t row = 0; row < steps.rows.size(); ++row) {
    const std::optional<double> its = steps.number(row, steps.column("iterations"));
    const std::optional<double> substep = steps.number(row, steps.column("substep"));
    if (its && substep) {
      iterations.push_back(*its);
      substeps.push_back(*substep);
    }
  }
  record["steps"] = {
      {"count", iterations.size()},
      {"iterations_median", iterations.empty() ? json(nullptr) : json(median(iterations))},
      {"iterations_max", iterations.empty()
                             ? json(nullptr)
                             : json(*std::max_element(iterations.begin(), iterations.end()))}};

  // Active contacts per converged sub-step and the force at the end (contacts.csv).
  if (fs::is_regular_file(run_dir / "contacts.csv")) {
    const CsvTable contacts = read_csv_file(run_dir / "contacts.csv");
    std::map<double, int> count;
    for (const double substep : substeps) count[substep] = 0;
    const int substep_column = contacts.column("substep");
    const double last = substeps.empty() ? -1.0 : substeps.back();
    double force[3] = {0.0, 0.0, 0.0};
    double force_sum = 0.0;
    // The last sub-step's contact points per beam pair, for the extent of the contact.
    std::map<std::pair<std::string, std::string>, std::vector<std::array<double, 3>>> points;
    const int beam_a_column = contacts.column("beam_a");
    const int beam_b_column = contacts.column("beam_b");
    for (std::size_t row = 0; row < contacts.rows.size(); ++row) {
      const std::optional<double> substep = contacts.number(row, substep_column);
      if (!substep) continue;
      ++count[*substep];
      if (*substep != last) continue;
      const char* force_columns[3] = {"fx", "fy", "fz"};
      const char* point_columns[3] = {"x", "y", "z"};
      double magnitude = 0.0;
      std::array<double, 3> point{};
      for (int k = 0; k < 3; ++k) {
        const double f = contacts.number(row, contacts.column(force_columns[k])).value_or(0.0);
        force[k] += f;
        magnitude += f * f;
        point[k] = contacts.number(row, contacts.column(point_columns[k])).value_or(0.0);
      }
      force_sum += std::sqrt(magnitude);
      if (beam_a_column >= 0 && beam_b_column >= 0) {
        const std::vector<std::string>& cells = contacts.rows[row];
        const auto cell = [&](int column) {
          return column < static_cast<int>(cells.size()) ? cells[column] : std::string();
        };
        points[{cell(beam_a_column), cell(beam_b_column)}].push_back(point);
      }
    }
    // Extent: the largest distance between two contact points of one beam pair.
    double extent = 0.0;
    for (const auto& [beams, list] : points) {
      for (std::size_t i = 0; i < list.size(); ++i) {
        for (std::size_t j = i + 1; j < list.size(); ++j) {
          double d2 = 0.0;
          for (int k = 0; k < 3; ++k) d2 += (list[i][k] - list[j][k]) * (list[i][k] - list[j][k]);
          extent = std::max(extent, std::sqrt(d2));
        }
      }
    }
    // Roughness of the resultant's history in the scene's last load step (the drag of a
    // sliding scene, after the press that made the contact): max_k |F_k − (F_{k−1} +
    // F_{k+1})/2| over three consecutive converged sub-steps that all have contact,
    // relative to the mean |F| over that step's sub-steps with contact.
    double last_step_start = -std::numeric_limits<double>::infinity();
    if (run.scene_model && run.scene_model->model.steps.size() >= 2) {
      const std::vector<LoadStep>& load_steps = run.scene_model->model.steps;
      last_step_start = load_steps[load_steps.size() - 2].end_time;
    }
    std::map<double, std::array<double, 3>> resultant;
    const int fx_column = contacts.column("fx");
    const int time_column = contacts.column("time");
    for (std::size_t row = 0; row < contacts.rows.size(); ++row) {
      const std::optional<double> substep = contacts.number(row, substep_column);
      if (!substep) continue;
      if (!(contacts.number(row, time_column).value_or(last_step_start) > last_step_start)) {
        continue;
      }
      std::array<double, 3>& f = resultant[*substep];
      for (int k = 0; k < 3; ++k) f[k] += contacts.number(row, fx_column + k).value_or(0.0);
    }
    std::vector<double> magnitudes;
    std::vector<double> order;
    for (const auto& [substep, f] : resultant) {
      magnitudes.push_back(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
      order.push_back(substep);
    }
    double roughness_max = 0.0;
    double magnitude_sum = 0.0;
    for (const double m : magnitudes) magnitude_sum += m;
    for (std::size_t k = 1; k + 1 < magnitudes.size(); ++k) {
      if (order[k - 1] + 1.0 != order[k] || order[k] + 1.0 != order[k + 1]) continue;
      roughness_max = std::max(
          roughness_max, std::abs(magnitudes[k] - 0.5 * (magnitudes[k - 1] + magnitudes[k + 1])));
    }
    const double magnitude_mean =
        magnitudes.empty() ? 0.0 : magnitude_sum / static_cast<double>(magnitudes.size());
    int active_max = 0;
    double active_sum = 0.0;
    for (const auto& [substep, n] : count) {
      active_max = std::max(active_max, n);
      active_sum += n;
    }
    record["contacts"] = {
        {"active_max", active_max},
        {"active_mean",
         count.empty() ? json(nullptr) : json(active_sum / static_cast<double>(count.size()))},
        {"end_force", substeps.empty() ? json(nullptr) : json({force[0], force[1], force[2]})},
        {"end_force_sum", substeps.empty() ? json(nullptr) : json(force_sum)},
        {"end_extent", substeps.empty() ? json(nullptr) : json(extent)},
        {"force_roughness", magnitude_mean > 0.0 && magnitudes.size() >= 3
                                ? json(roughness_max / magnitude_mean)
                                : json(nullptr)}};
  } else {
    record["contacts"] = nullptr;
  }

  const CsvTable newton = read_csv_file(run_dir / "newton.csv");
  record["newton_order_median"] = number_or_null(observed_newton_order(newton));
  // The iterations of the first sub-steps, for the README's Newton logs.
  record["newton_log"] = json::array();
  {
    const int substep = newton.column("substep"), iteration = newton.column("iteration");
    const int l_error = newton.column("l_error"), d_error = newton.column("d_error");
    for (std::size_t row = 0; row < newton.rows.size() && substep >= 0 && iteration >= 0; ++row) {
      const std::optional<double> s = newton.number(row, substep);
      if (!s || *s > kNewtonLogSubsteps) break;
      record["newton_log"].push_back({{"substep", *s},
                                      {"iteration", number_or_null(newton.number(row, iteration))},
                                      {"l_error", number_or_null(newton.number(row, l_error))},
                                      {"d_error", number_or_null(newton.number(row, d_error))}});
    }
  }

  // The crossing cantilevers' closed form (7.4d) with the penalty the formulation used.
  record["analytic_force"] = nullptr;
  if (run.compared_to.kind == "analytic" && run.scene_model && summary) {
    if (const std::optional<double> penalty = penalty_used(*summary)) {
      try {
        record["analytic_force"] =
            crossing_cantilevers_contact(crossing_cantilevers(*run.scene_model), *penalty).force;
      } catch (const std::invalid_argument&) {
        // not applicable: left blank (the suite reader checked the scene as written)
      }
    }
  }

  // The scene's own [[reference]] end values against the last monitors row.
  json references = json::array();
  if (run.scene_model && converged) {
    const CsvTable monitors = read_csv_file(run_dir / "monitors.csv");
    for (const ReferenceValue& reference : run.scene_model->references) {
      const std::string column = reference.monitor + "." + reference.quantity;
      const std::optional<double> computed =
          monitors.rows.empty()
              ? std::nullopt
              : monitors.number(monitors.rows.size() - 1, monitors.column(column));
      json entry = {{"monitor", reference.monitor},
                    {"quantity", reference.quantity},
                    {"value", reference.value},
                    {"scale", reference.scale},
                    {"tolerance", reference.tolerance},
                    {"source", reference.source},
                    {"computed", number_or_null(computed)}};
      if (computed) {
        const double error = std::abs(*computed - reference.value) / reference.scale;
        entry["error"] = error;
        entry["passed"] = error <= reference.tolerance;
      } else {
        entry["error"] = nullptr;
        entry["passed"] = nullptr;
      }
      references.push_back(entry);
    }
  }
  record["scene_references"] = references;

  json snapshots = json::array();
  const CsvTable index = read_csv_file(run_dir / "snapshots" / "index.csv");
  for (std::size_t row = 0; row < index.rows.size(); ++row) {
    const int file_column = index.column("file");
    if (file_column < 0 || index.rows[row].size() <= static_cast<std::size_t>(file_column)) {
      continue;
    }
    snapshots.push_back(
        {{"requested_time", number_or_null(index.number(row, index.column("requested_time")))},
         {"substep", number_or_null(index.number(row, index.column("substep")))},
         {"time", number_or_null(index.number(row, index.column("time")))},
         {"file", "snapshots/" + index.rows[row][static_cast<std::size_t>(file_column)]}});
  }
  record["snapshots"] = snapshots;
  return record;
}

void store_run_record(const json& record, const fs::path& run_dir, const fs::path& records_dir) {
  const fs::path folder = records_dir / record.at("name").get<std::string>();
  // record.json goes last: a folder without one (a bench killed while storing it) is
  // not a record (load_run_records skips it), and no stale file outlives a rerun.
  std::error_code error;
  fs::remove_all(folder, error);
  if (error) throw OutputError("cannot clear " + folder.string() + ": " + error.message());
  create_output_folder(folder);
  for (const char* file : {"summary.json", "steps.csv", "monitors.csv", "contacts.csv"}) {
    if (fs::is_regular_file(run_dir / file)) {
      write_file_atomically(folder / file, read_text_file(run_dir / file));
    }
  }
  for (const json& snapshot : record.at("snapshots")) {
    const std::string file = snapshot.at("file").get<std::string>();
    if (fs::is_regular_file(run_dir / file)) {
      write_file_atomically(folder / file, read_text_file(run_dir / file));
    }
  }
  write_file_atomically(folder / "record.json", record.dump(1) + "\n");
}

std::vector<json> load_run_records(const fs::path& records_dir) {
  std::vector<json> records;
  std::error_code error;
  if (!fs::is_directory(records_dir, error)) return records;
  for (const auto& entry : fs::directory_iterator(records_dir, error)) {
    const fs::path file = entry.path() / "record.json";
    if (!entry.is_directory() || !fs::is_regular_file(file)) continue;
    const std::optional<json> record = read_json_file(file);
    if (!record || !record->is_object() || record->value("record_version", 0) != kRecordVersion ||
        !record->contains("name") || record->at("name") != entry.path().filename().string()) {
      throw OutputError("not a run record of this version: " + file.string());
    }
    records.push_back(*record);
  }
  std::sort(records.begin(), records.end(), [](const json& a, const json& b) {
    const auto key = [](const json& r) {
      return std::make_pair(r.value("order", std::size_t{0}), r.value("name", std::string()));
    };
    return key(a) < key(b);
  });
  return records;
}

}  // namespace bc
