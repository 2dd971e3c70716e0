#include "benchmarks/harness/suite_tables_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "benchmarks/harness/output_files.hpp"
#include "benchmarks/harness/run_record_internal.hpp"

namespace bc {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---------------------------------------------------------------------------
// Reading records defensively: a field that is absent, null or of another type is
// "unknown" (a blank cell), never an error.

std::optional<double> number_at(const json& object, std::string_view key) {
  if (!object.is_object()) return std::nullopt;
  const auto found = object.find(key);
  if (found == object.end() || !found->is_number()) return std::nullopt;
  const double value = found->get<double>();
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

std::string text_at(const json& object, std::string_view key) {
  if (!object.is_object()) return {};
  const auto found = object.find(key);
  if (found == object.end() || !found->is_string()) return {};
  return found->get<std::string>();
}

const json& object_at(const json& object, std::string_view key) {
  static const json kNull;
  if (!object.is_object()) return kNull;
  const auto found = object.find(key);
  return found == object.end() ? kNull : *found;
}

Cell number_cell(std::optional<double> value) {
  if (!value) return std::monostate{};
  return *value;
}

Cell integer_cell(std::optional<double> value) {
  if (!value) return std::monostate{};
  return static_cast<long long>(std::llround(*value));
}

Cell text_cell(const std::string& text) {
  if (text.empty()) return std::monostate{};
  return text;
}

std::optional<double> number_of(const Cell& cell) {
  if (const double* d = std::get_if<double>(&cell)) return *d;
  if (const long long* i = std::get_if<long long>(&cell)) return static_cast<double>(*i);
  return std::nullopt;
}

std::string text_of(const Cell& cell) {
  if (const std::string* s = std::get_if<std::string>(&cell)) return *s;
  return {};
}

// ---------------------------------------------------------------------------
// Errors against a reference run, from the records' copies of monitors.csv.

struct MonitorHistory {
  std::vector<double> time;
  std::map<std::string, std::vector<std::array<double, 3>>> displacement, force;
};

MonitorHistory read_monitors(const fs::path& file) {
  const CsvTable table = read_csv_file(file);
  MonitorHistory history;
  const int time_column = table.column("time");
  if (time_column < 0) return history;
  std::set<std::string> names;
  for (const std::string& column : table.header) {
    if (column.size() > 3 && column.ends_with(".ux"))
      names.insert(column.substr(0, column.size() - 3));
  }
  for (std::size_t row = 0; row < table.rows.size(); ++row) {
    const std::optional<double> t = table.number(row, time_column);
    if (!t) continue;
    history.time.push_back(*t);
    for (const std::string& name : names) {
      std::array<double, 3> u{}, f{};
      const char* u_names[3] = {".ux", ".uy", ".uz"};
      const char* f_names[3] = {".fx", ".fy", ".fz"};
      for (int k = 0; k < 3; ++k) {
        u[k] = table.number(row, table.column(name + u_names[k])).value_or(0.0);
        f[k] = table.number(row, table.column(name + f_names[k])).value_or(0.0);
      }
      history.displacement[name].push_back(u);
      history.force[name].push_back(f);
    }
  }
  return history;
}

double norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

std::array<double, 3> difference(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

std::vector<std::string> chosen_monitors(const json& list, const MonitorHistory& history) {
  std::vector<std::string> names;
  if (list.is_array()) {
    for (const json& name : list) {
      if (name.is_string()) names.push_back(name.get<std::string>());
    }
  }
  if (names.empty()) {
    for (const auto& [name, values] : history.displacement) names.push_back(name);
  }
  return names;
}

/// max_m |u_m(end) − u_ref,m(end)| / max_m |u_ref,m(end)|.
std::optional<double> displacement_error(const MonitorHistory& run, const MonitorHistory& ref,
                                         const std::vector<std::string>& monitors) {
  double difference_max = 0.0, scale = 0.0;
  for (const std::string& name : monitors) {
    const auto u = run.displacement.find(name);
    const auto u_ref = ref.displacement.find(name);
    if (u == run.displacement.end() || u_ref == ref.displacement.end() || u->second.empty() ||
        u_ref->second.empty()) {
      return std::nullopt;
    }
    difference_max =
        std::max(difference_max, norm(difference(u->second.back(), u_ref->second.back())));
    scale = std::max(scale, norm(u_ref->second.back()));
  }
  if (!(scale > 0.0)) return std::nullopt;
  return difference_max / scale;
}

/// R_ref(t), linear between the reference's rows; nothing outside its time range.
std::optional<std::array<double, 3>> interpolate(const MonitorHistory& ref,
                                                 const std::vector<std::array<double, 3>>& values,
                                                 double t) {
  const std::vector<double>& times = ref.time;
  if (times.empty() || t < times.front() - 1e-12 || t > times.back() + 1e-12) return std::nullopt;
  const auto upper = std::lower_bound(times.begin(), times.end(), t);
  if (upper == times.begin()) return values.front();
  if (upper == times.end()) return values.back();
  const std::size_t j = static_cast<std::size_t>(upper - times.begin());
  const double t0 = times[j - 1], t1 = times[j];
  const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  std::array<double, 3> r{};
  for (int k = 0; k < 3; ++k) r[k] = (1.0 - w) * values[j - 1][k] + w * values[j][k];
  return r;
}

/// max_{t,m} |R_m(t) − R_ref,m(t)| / max_{t,m} |R_ref,m(t)| over the run's times inside
/// the reference's time range.
std::optional<double> reaction_error(const MonitorHistory& run, const MonitorHistory& ref,
                                     const std::vector<std::string>& monitors) {
  double difference_max = 0.0, scale = 0.0;
  bool any = false;
  for (const std::string& name : monitors) {
    const auto r = run.force.find(name);
    const auto r_ref = ref.force.find(name);
    if (r == run.force.end() || r_ref == ref.force.end()) return std::nullopt;
    for (const std::array<double, 3>& value : r_ref->second) scale = std::max(scale, norm(value));
    for (std::size_t i = 0; i < run.time.size(); ++i) {
      const std::optional<std::array<double, 3>> expected =
          interpolate(ref, r_ref->second, run.time[i]);
      if (!expected) continue;
      any = true;
      difference_max = std::max(difference_max, norm(difference(r->second[i], *expected)));
    }
  }
  if (!any || !(scale > 0.0)) return std::nullopt;
  return difference_max / scale;
}

std::optional<std::array<double, 3>> end_force(const json& record) {
  const json& contacts = object_at(record, "contacts");
  const json& force = object_at(contacts, "end_force");
  if (!force.is_array() || force.size() != 3) return std::nullopt;
  std::array<double, 3> f{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!force[k].is_number()) return std::nullopt;
    f[k] = force[k].get<double>();
  }
  return f;
}

// ---------------------------------------------------------------------------

const std::vector<std::string>& timing_columns() {
  static const std::vector<std::string> columns{"wall_time_s",
                                                "solve_time_s",
                                                "output_time_s",
                                                "assembly_time_s",
                                                "linear_solve_time_s",
                                                "contact_time_s",
                                                "broad_phase_time_s",
                                                "time_per_newton_iteration_s",
                                                "process_time_s",
                                                "peak_rss_mb",
                                                "reused"};
  return columns;
}

constexpr std::array<std::string_view, 6> kStatuses{"converged",         "outside_element",
                                                    "intersection_root", "near_parallel",
                                                    "not_converged",     "normals_not_opposed"};

}  // namespace

bool is_timing_column(std::string_view column) {
  if (column.starts_with("timings.")) return true;
  const std::vector<std::string>& columns = timing_columns();
  return std::find(columns.begin(), columns.end(), column) != columns.end();
}

const Cell& SuiteTable::at(std::size_t row, std::string_view column) const {
  static const Cell kBlank;
  const auto found = std::find(columns.begin(), columns.end(), column);
  if (found == columns.end() || row >= rows.size()) return kBlank;
  return rows[row][static_cast<std::size_t>(found - columns.begin())];
}

/// Why a run's result says little, from its own counters: it did not converge (and
/// why), or it converged without ever finding the contact its reference run found
/// (how its local problems ended, and the equivalent radius it used for a section
/// that is not a circle), or, without a reference, the contact the closed form predicts
/// or another formulation found on the same scene (`peer_contacts`: the most active
/// contacts of any run of the scene), or, against the closed form, that it saw a
/// section that is not a circle as one. Empty when none applies.
std::string contact_remark(const json& record, const json* reference, double peer_contacts);

/// The remark, followed by how many attempts the tunnelling guard rejected
/// (docs/formulation.md (6.10)) when it rejected any.
std::string run_remark(const json& record, const json* reference, double peer_contacts) {
  std::string remark = contact_remark(record, reference, peer_contacts);
  const std::optional<double> detected =
      number_at(object_at(object_at(record, "summary"), "tunnelling"), "detected");
  if (detected && *detected > 0.0) {
    remark += std::string(remark.empty() ? "" : "; ") +
              std::to_string(static_cast<long long>(*detected)) +
              " attempts rejected by the tunnelling guard";
  }
  return remark;
}

std::string contact_remark(const json& record, const json* reference, double peer_contacts) {
  const json& summary = object_at(record, "summary");
  if (text_at(record, "status") != "converged") {
    std::string failure = text_at(record, "failure");
    if (failure.empty()) failure = text_at(summary, "failure");
    if (failure.size() > 160) failure = failure.substr(0, 157) + "...";
    return "did not converge" + (failure.empty() ? std::string() : ": " + failure);
  }
  if (text_at(record, "formulation") == "none") return "";
  const std::optional<double> active = number_at(object_at(record, "contacts"), "active_max");
  const std::optional<double> analytic = number_at(record, "analytic_force");
  if (reference == nullptr && analytic && *analytic > 0.0 && active && *active <= 0.0) {
    std::ostringstream text;
    text << "no contact found (the closed form has F = " << std::setprecision(4) << *analytic
         << " N)";
    return text.str();
  }
  if (reference == nullptr && active && *active <= 0.0 && peer_contacts > 0.0) {
    return "no contact found (another formulation has up to " +
           std::to_string(static_cast<long long>(peer_contacts)) + " on this scene)";
  }
  // Compared with the closed form (7.4d), which has the true (superelliptic) section, a
  // method that sees the section as a circle differs from it by that alone.
  const std::string radius_used =
      text_at(object_at(summary, "contact_settings"), "equivalent_radius_used");
  constexpr std::string_view kUsed = "yes: ";
  if (reference == nullptr && analytic && radius_used.rfind(kUsed, 0) == 0) {
    return radius_used.substr(kUsed.size()) + " (the closed form has the true section)";
  }
  if (reference == nullptr) return "";
  const std::optional<double> reference_active =
      number_at(object_at(*reference, "contacts"), "active_max");
  if (!active || *active > 0.0 || !reference_active || *reference_active <= 0.0) return "";
  std::vector<std::pair<double, std::string>> outcomes;
  const json& counts = object_at(summary, "local_status_counts");
  if (counts.is_object()) {
    for (const auto& [status, count] : counts.items()) {
      if (count.is_number() && count.get<double>() > 0.0) {
        outcomes.emplace_back(count.get<double>(), status);
      }
    }
  }
  std::sort(outcomes.begin(), outcomes.end(), std::greater<>());
  std::string text = "no contact found (the reference has " +
                     std::to_string(static_cast<long long>(*reference_active)) + ")";
  if (!outcomes.empty()) {
    text += "; its local problems ended";
    for (std::size_t k = 0; k < outcomes.size() && k < 3; ++k) {
      text += (k == 0 ? " " : ", ") + std::to_string(static_cast<long long>(outcomes[k].first)) +
              " " + outcomes[k].second;
    }
  }
  const std::string radius = text_at(object_at(summary, "contact_settings"), "equivalent_radius");
  if (!radius.empty()) text += "; circular-section method with equivalent_radius = " + radius;
  return text;
}

/// Converged sub-steps after the first one with an active contact that have none
/// (`steps.csv`, `contacts.csv` of the run's record): a contact lost on the way, or
/// one that opens as the scene intends. Blank when the files are missing or no
/// sub-step ever had a contact.
std::optional<double> substeps_without_contact(const fs::path& record_dir) {
  const CsvTable steps = read_csv_file(record_dir / "steps.csv");
  const CsvTable contacts = read_csv_file(record_dir / "contacts.csv");
  const int step_column = steps.column("substep");
  const int contact_column = contacts.column("substep");
  if (step_column < 0 || contact_column < 0) return std::nullopt;
  std::set<long long> with_contact;
  for (std::size_t row = 0; row < contacts.rows.size(); ++row) {
    if (const std::optional<double> s = contacts.number(row, contact_column)) {
      with_contact.insert(static_cast<long long>(*s));
    }
  }
  if (with_contact.empty()) return std::nullopt;
  long long lost = 0;
  for (std::size_t row = 0; row < steps.rows.size(); ++row) {
    const std::optional<double> s = steps.number(row, step_column);
    if (s && static_cast<long long>(*s) > *with_contact.begin() &&
        !with_contact.contains(static_cast<long long>(*s))) {
      ++lost;
    }
  }
  return static_cast<double>(lost);
}

SuiteTable make_suite_table(const std::vector<json>& records, const fs::path& records_dir) {
  // Dynamic columns: formulation settings swept, local statuses, timings.*, pairs_*.
  std::vector<std::string> setting_columns;
  std::set<std::string> statuses, timing_keys, pair_keys;
  for (const json& record : records) {
    for (const json& key : object_at(record, "sweep_order")) {
      if (!key.is_string()) continue;
      const std::string name = key.get<std::string>();
      if (name == "penalty" || name == "refine" || name == "substeps") continue;
      if (std::find(setting_columns.begin(), setting_columns.end(), name) ==
          setting_columns.end()) {
        setting_columns.push_back(name);
      }
    }
    const json& summary = object_at(record, "summary");
    const json& counts = object_at(summary, "local_status_counts");
    if (counts.is_object()) {
      for (const auto& [status, count] : counts.items()) {
        if (count.is_number()) statuses.insert(status);
      }
    }
    const json& timings = object_at(summary, "timings");
    if (timings.is_object()) {
      for (const auto& [key, value] : timings.items()) {
        if (value.is_number()) timing_keys.insert(key);
      }
    }
    if (summary.is_object()) {
      for (const auto& [key, value] : summary.items()) {
        if (key.starts_with("pairs_") && value.is_number()) pair_keys.insert(key);
      }
    }
  }
  std::sort(setting_columns.begin(), setting_columns.end());
  std::vector<std::string> status_columns;
  for (const std::string_view status : kStatuses) {
    if (statuses.count(std::string(status)) > 0) status_columns.push_back(std::string(status));
  }
  for (const std::string& status : statuses) {
    if (std::find(status_columns.begin(), status_columns.end(), status) == status_columns.end()) {
      status_columns.push_back(status);
    }
  }

  SuiteTable table;
  std::vector<std::string>& columns = table.columns;
  columns = {"run",         "role",   "scene",           "scene_name",
             "formulation", "refine", "substeps_factor", "penalty"};
  columns.insert(columns.end(), setting_columns.begin(), setting_columns.end());
  for (const char* column :
       {"status", "converged", "exit_code", "final_time", "failure", "substeps", "bisections",
        "newton_iterations", "line_search_shortened", "newton_per_substep_median",
        "newton_per_substep_max", "newton_order_median", "local_iterations_max"}) {
    columns.push_back(column);
  }
  for (const std::string& status : status_columns) columns.push_back("local." + status);
  for (const char* column : {"global_searches",
                             "global_recoveries",
                             "max_penetration",
                             "active_contacts_max",
                             "active_contacts_mean",
                             "substeps_without_contact",
                             "contact_force_end",
                             "contact_force_sum_end",
                             "contact_extent_end",
                             "contact_force_roughness",
                             "reference",
                             "error",
                             "error_kind",
                             "force_error",
                             "displacement_error",
                             "reaction_error",
                             "penetration_difference",
                             "analytic_force",
                             "scene_reference_error",
                             "scene_reference_passed",
                             "remark",
                             "verify_checked",
                             "verify_above_tolerance",
                             "verify_largest_disagreement"}) {
    columns.push_back(column);
  }
  for (const std::string& key : pair_keys) columns.push_back(key);
  columns.insert(columns.end(), timing_columns().begin(), timing_columns().end());
  for (const std::string& key : timing_keys) columns.push_back("timings." + key);

  std::map<std::string, const json*> by_name;
  for (const json& record : records) by_name[text_at(record, "name")] = &record;
  std::map<std::string, MonitorHistory> histories;
  const auto history_of = [&](const std::string& name) -> const MonitorHistory& {
    auto found = histories.find(name);
    if (found == histories.end()) {
      found = histories.emplace(name, read_monitors(records_dir / name / "monitors.csv")).first;
    }
    return found->second;
  };

  // The most active contacts of any run of each scene (for the remark).
  std::map<std::string, double> peer_contacts;
  for (const json& record : records) {
    const std::optional<double> active = number_at(object_at(record, "contacts"), "active_max");
    double& most = peer_contacts[text_at(record, "scene")];
    if (active) most = std::max(most, *active);
  }

  for (const json& record : records) {
    std::map<std::string, Cell> cell;
    const json& summary = object_at(record, "summary");
    const json& sweep = object_at(record, "sweep");
    const std::string name = text_at(record, "name");
    const std::string status = text_at(record, "status");
    cell["run"] = name;
    cell["role"] = text_at(record, "role");
    cell["scene"] = text_at(record, "scene");
    cell["scene_name"] = text_at(record, "scene_name");
    cell["formulation"] = text_at(record, "formulation");
    const auto factor = [&](const char* key) -> Cell {
      const std::string text = text_at(sweep, key);
      return text.empty() ? Cell(1LL) : Cell(std::stoll(text));
    };
    cell["refine"] = factor("refine");
    cell["substeps_factor"] = factor("substeps");
    {
      const std::string penalty = text_at(object_at(summary, "contact_settings"), "penalty");
      char* end = nullptr;
      const double value = penalty.empty() ? 0.0 : std::strtod(penalty.c_str(), &end);
      cell["penalty"] = penalty.empty() || !std::isfinite(value) ? Cell() : Cell(value);
    }
    for (const std::string& key : setting_columns) cell[key] = text_cell(text_at(sweep, key));
    cell["status"] = status;
    cell["converged"] = status == "converged" ? 1LL : 0LL;
    const json& process = object_at(record, "process");
    cell["exit_code"] =
        process.value("signal", 0) != 0 ? Cell() : integer_cell(number_at(process, "exit_code"));
    cell["final_time"] = number_cell(number_at(summary, "final_time"));
    cell["failure"] = text_cell(text_at(record, "failure"));
    cell["substeps"] = integer_cell(number_at(summary, "substeps"));
    cell["bisections"] = integer_cell(number_at(summary, "bisections"));
    cell["newton_iterations"] = integer_cell(number_at(summary, "newton_iterations"));
    cell["line_search_shortened"] =
        integer_cell(number_at(object_at(summary, "line_search"), "shortened_steps"));
    const json& steps = object_at(record, "steps");
    cell["newton_per_substep_median"] = number_cell(number_at(steps, "iterations_median"));
    cell["newton_per_substep_max"] = integer_cell(number_at(steps, "iterations_max"));
    cell["newton_order_median"] = number_cell(number_at(record, "newton_order_median"));
    cell["local_iterations_max"] = integer_cell(number_at(summary, "local_iterations_max"));
    const json& counts = object_at(summary, "local_status_counts");
    for (const std::string& s : status_columns) {
      cell["local." + s] = integer_cell(number_at(counts, s));
    }
    const json& global = object_at(summary, "global_searches");
    cell["global_searches"] = integer_cell(number_at(global, "called"));
    cell["global_recoveries"] = integer_cell(number_at(global, "recovered"));
    cell["max_penetration"] = number_cell(number_at(summary, "max_penetration"));
    const json& contacts = object_at(record, "contacts");
    cell["active_contacts_max"] = integer_cell(number_at(contacts, "active_max"));
    cell["active_contacts_mean"] = number_cell(number_at(contacts, "active_mean"));
    cell["substeps_without_contact"] = integer_cell(substeps_without_contact(records_dir / name));
    const std::optional<std::array<double, 3>> force = end_force(record);
    cell["contact_force_end"] = force ? Cell(norm(*force)) : Cell();
    cell["contact_force_sum_end"] = number_cell(number_at(contacts, "end_force_sum"));
    cell["contact_extent_end"] = number_cell(number_at(contacts, "end_extent"));
    cell["contact_force_roughness"] = number_cell(number_at(contacts, "force_roughness"));

    // Errors against the reference.
    const json& compared = object_at(record, "compared_to");
    const std::string kind = text_at(compared, "kind");
    std::optional<double> force_error, displacement_err, reaction_err, penetration_difference;
    const bool converged = status == "converged";
    if (kind == "analytic") {
      cell["reference"] = std::string("analytic: crossing cantilevers");
      const std::optional<double> analytic = number_at(record, "analytic_force");
      cell["analytic_force"] = number_cell(analytic);
      if (converged && analytic && force && *analytic > 0.0) {
        force_error = std::abs(norm(*force) - *analytic) / *analytic;
      }
    } else if (kind == "run") {
      const std::string reference = text_at(compared, "run");
      cell["reference"] = "run: " + reference;
      const auto found = by_name.find(reference);
      if (converged && found != by_name.end() && text_at(*found->second, "status") == "converged") {
        const json& ref = *found->second;
        const std::optional<std::array<double, 3>> ref_force = end_force(ref);
        if (force && ref_force && norm(*ref_force) > 0.0) {
          force_error = norm(difference(*force, *ref_force)) / norm(*ref_force);
        }
        const MonitorHistory& run_history = history_of(name);
        const MonitorHistory& ref_history = history_of(reference);
        displacement_err = displacement_error(
            run_history, ref_history,
            chosen_monitors(object_at(compared, "displacement_monitors"), ref_history));
        reaction_err =
            reaction_error(run_history, ref_history,
                           chosen_monitors(object_at(compared, "reaction_monitors"), ref_history));
        const std::optional<double> penetration = number_at(summary, "max_penetration");
        const std::optional<double> ref_penetration =
            number_at(object_at(ref, "summary"), "max_penetration");
        if (penetration && ref_penetration) {
          penetration_difference = std::abs(*penetration - *ref_penetration);
        }
      }
    }
    cell["force_error"] = number_cell(force_error);
    cell["displacement_error"] = number_cell(displacement_err);
    cell["reaction_error"] = number_cell(reaction_err);
    cell["penetration_difference"] = number_cell(penetration_difference);

    std::optional<double> scene_error;
    bool scene_passed = true;
    const json& scene_references = object_at(record, "scene_references");
    if (scene_references.is_array()) {
      for (const json& check : scene_references) {
        const std::optional<double> error = number_at(check, "error");
        if (!error) {
          scene_passed = false;
          continue;
        }
        scene_error = std::max(scene_error.value_or(0.0), *error);
        scene_passed = scene_passed && check.value("passed", false);
      }
    }
    const bool has_scene_references = scene_references.is_array() && !scene_references.empty();
    if (kind.empty() && has_scene_references)
      cell["reference"] = std::string("scene [[reference]]");
    cell["scene_reference_error"] = number_cell(scene_error);
    cell["scene_reference_passed"] =
        has_scene_references && scene_error ? Cell(scene_passed ? 1LL : 0LL) : Cell();
    std::optional<double> primary = scene_error;
    if (!kind.empty()) {
      const std::string chosen = text_at(compared, "primary");
      if (chosen == "force" || kind == "analytic") {
        primary = force_error;
      } else if (chosen == "reaction") {
        primary = reaction_err;
      } else if (chosen == "penetration") {
        primary = penetration_difference;
      } else {
        primary = displacement_err;
      }
      cell["error_kind"] = kind == "analytic" ? std::string("force") : chosen;
    } else if (scene_error) {
      cell["error_kind"] = std::string("scene");
    }
    cell["error"] = number_cell(primary);
    {
      const auto found = by_name.find(text_at(compared, "run"));
      cell["remark"] = text_cell(
          run_remark(record, kind == "run" && found != by_name.end() ? found->second : nullptr,
                     peer_contacts[text_at(record, "scene")]));
    }

    {
      const json& verification = object_at(summary, "verification");
      cell["verify_checked"] = integer_cell(number_at(verification, "checked"));
      cell["verify_above_tolerance"] = integer_cell(number_at(verification, "above_tolerance"));
      cell["verify_largest_disagreement"] =
          number_cell(number_at(verification, "largest_disagreement"));
    }

    for (const std::string& key : pair_keys) cell[key] = number_cell(number_at(summary, key));
    cell["wall_time_s"] = number_cell(number_at(summary, "wall_time_s"));
    cell["solve_time_s"] = number_cell(number_at(summary, "solve_time_s"));
    cell["output_time_s"] = number_cell(number_at(summary, "output_time_s"));
    cell["assembly_time_s"] = number_cell(number_at(summary, "assembly_time_s"));
    cell["linear_solve_time_s"] = number_cell(number_at(summary, "linear_solve_time_s"));
    cell["contact_time_s"] = number_cell(number_at(summary, "contact_time_s"));
    cell["broad_phase_time_s"] = number_cell(number_at(summary, "broad_phase_time_s"));
    const std::optional<double> solve = number_at(summary, "solve_time_s");
    const std::optional<double> iterations = number_at(summary, "newton_iterations");
    cell["time_per_newton_iteration_s"] =
        solve && iterations && *iterations > 0 ? Cell(*solve / *iterations) : Cell();
    cell["process_time_s"] = number_cell(number_at(process, "elapsed_s"));
    const std::optional<double> rss = number_at(process, "peak_rss_kb");
    cell["peak_rss_mb"] = rss && *rss > 0 ? Cell(*rss / 1024.0) : Cell();
    cell["reused"] = process.value("reused", false) ? 1LL : 0LL;
    const json& timings = object_at(summary, "timings");
    for (const std::string& key : timing_keys) {
      cell["timings." + key] = number_cell(number_at(timings, key));
    }

    std::vector<Cell> row;
    row.reserve(columns.size());
    for (const std::string& column : columns) row.push_back(cell[column]);
    table.rows.push_back(std::move(row));
  }
  return table;
}

// ---------------------------------------------------------------------------
// Writers

namespace {

std::string csv_field(const Cell& cell) {
  if (const double* d = std::get_if<double>(&cell)) {
    if (!std::isfinite(*d)) return {};
    char text[40];
    std::snprintf(text, sizeof text, "%.10g", *d);
    return text;
  }
  if (const long long* i = std::get_if<long long>(&cell)) return std::to_string(*i);
  if (const std::string* s = std::get_if<std::string>(&cell)) {
    if (s->find_first_of(",\"\n\r") == std::string::npos) return *s;
    std::string quoted = "\"";
    for (const char c : *s) {
      if (c == '"') quoted += '"';
      quoted += c;
    }
    return quoted + "\"";
  }
  return {};
}

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

/// A number for Markdown and LaTeX: `digits` significant digits, "–" when blank.
std::string human(const Cell& cell, int digits = 4, const char* blank = "–") {
  if (const long long* i = std::get_if<long long>(&cell)) return std::to_string(*i);
  const std::optional<double> value = number_of(cell);
  if (!value) {
    const std::string text = text_of(cell);
    return text.empty() ? blank : text;
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, *value);
  return text;
}

std::string scientific(const Cell& cell, const char* blank = "–") {
  const std::optional<double> value = number_of(cell);
  if (!value) return blank;
  return format("%.2e", *value);
}

std::string markdown_escape(std::string text) {
  std::string out;
  for (const char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string latex_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '_': out += "\\_"; break;
      case '&': out += "\\&"; break;
      case '%': out += "\\%"; break;
      case '#': out += "\\#"; break;
      case '$': out += "\\$"; break;
      case '{': out += "\\{"; break;
      case '}': out += "\\}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

/// "penalty 1e8, refine 2" from a row's sweep columns (values as in the run name).
std::string sweep_text(const json& record) {
  std::string text;
  const json& sweep = object_at(record, "sweep");
  for (const json& key : object_at(record, "sweep_order")) {
    if (!key.is_string()) continue;
    if (!text.empty()) text += ", ";
    text += key.get<std::string>() + " " + text_at(sweep, key.get<std::string>());
  }
  return text;
}

std::string join_row(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const std::string& cell : cells) {
    line += ' ';
    line += markdown_escape(cell);
    line += " |";
  }
  return line + "\n";
}

std::string header_row(const std::vector<std::string>& cells) {
  std::string line = join_row(cells) + "|";
  for (std::size_t i = 0; i < cells.size(); ++i) line += "---|";
  return line + "\n";
}

}  // namespace

void write_runs_csv(const fs::path& file, const SuiteTable& table) {
  std::string out;
  for (std::size_t i = 0; i < table.columns.size(); ++i) {
    if (i > 0) out += ',';
    out += table.columns[i];
  }
  out += '\n';
  for (const std::vector<Cell>& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) out += ',';
      out += csv_field(row[i]);
    }
    out += '\n';
  }
  write_file_atomically(file, out);
}

void write_table_tex(const fs::path& file, const SuiteTable& table,
                     const SuiteProvenance& provenance) {
  std::string out =
      "% Suite " + provenance.suite + ": generated by " + provenance.command +
      "; do not edit.\n% Needs \\usepackage{booktabs}. Columns as in README.md (runs.csv: "
      "every field).\n\\begin{tabular}{lllrrrrrrr}\n\\toprule\nscene & formulation & sweep & "
      "conv. & sub-steps & Newton & its/sub-step & max pen. [m] & error & wall [s] \\\\\n"
      "\\midrule\n";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    std::string sweep;
    for (const std::string& column : {std::string("refine"), std::string("substeps_factor")}) {
      const std::optional<double> factor = number_of(table.at(r, column));
      if (factor && *factor != 1.0) {
        sweep += (sweep.empty() ? "" : ", ") + column.substr(0, column.find('_')) + " " +
                 human(table.at(r, column));
      }
    }
    const std::optional<double> penalty = number_of(table.at(r, "penalty"));
    if (penalty) {
      std::string text = format("%.3g", *penalty);  // 1e+08 → $10^{8}$
      const std::size_t e = text.find('e');
      if (e != std::string::npos) {
        const int exponent = std::stoi(text.substr(e + 1));
        const std::string mantissa = text.substr(0, e);
        text = (mantissa == "1" ? std::string() : mantissa + "\\cdot ") + "10^{" +
               std::to_string(exponent) + "}";
      }
      sweep = "$\\varepsilon = " + text + "$" + (sweep.empty() ? "" : ", ") + sweep;
    }
    const bool converged = text_of(table.at(r, "status")) == "converged";
    out += latex_escape(text_of(table.at(r, "scene_name"))) + " & " +
           latex_escape(text_of(table.at(r, "formulation"))) + " & " + sweep + " & " +
           (converged ? "yes" : "no") + " & " + human(table.at(r, "substeps"), 4, "--") + " & " +
           human(table.at(r, "newton_iterations"), 4, "--") + " & " +
           human(table.at(r, "newton_per_substep_median"), 3, "--") + " / " +
           human(table.at(r, "newton_per_substep_max"), 3, "--") + " & " +
           scientific(table.at(r, "max_penetration"), "--") + " & " +
           scientific(table.at(r, "error"), "--") + " & " +
           human(table.at(r, "wall_time_s"), 3, "--") + " \\\\\n";
  }
  out += "\\bottomrule\n\\end{tabular}\n";
  write_file_atomically(file, out);
}

void write_suite_readme(const fs::path& file, const SuiteTable& table,
                        const std::vector<json>& records, const SuiteProvenance& provenance,
                        const std::vector<SuiteFigure>& figures) {
  std::ostringstream out;
  std::size_t converged = 0, references = 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    converged += text_of(table.at(r, "status")) == "converged" ? 1 : 0;
    references += text_of(table.at(r, "role")) == "reference" ? 1 : 0;
  }
  out << "# Suite `" << provenance.suite << "`\n\n";
  if (!provenance.description.empty()) out << provenance.description << "\n\n";
  out << "Generated by `" << provenance.command << "` on " << provenance.provenance
      << ". Do not edit by hand: rerun the command.\n\n"
      << table.rows.size() << " runs (" << references << " of them reference runs), " << converged
      << " converged, " << (table.rows.size() - converged) << " not. Every field of every run is "
      << "in [`runs.csv`](runs.csv) (one row per run; a blank cell: the value does not apply "
      << "or is unknown); [`table.tex`](table.tex) is the first table for LaTeX (booktabs). "
      << "The columns are defined in `docs/harness.md` (\"What a run records\").\n\n";

  const auto label = [&](std::size_t r) {
    std::string text =
        text_of(table.at(r, "scene_name")) + " / " + text_of(table.at(r, "formulation"));
    const std::string sweep = sweep_text(records[r]);
    if (!sweep.empty()) text += " / " + sweep;
    if (text_of(table.at(r, "role")) == "reference") text += " (reference)";
    return text;
  };

  out << "## Runs\n\n"
      << "Converged: the run reached its end time (else where it stopped). Sub-steps: converged "
      << "sub-steps; bisections: halvings of a failed sub-step. Newton: iterations over all "
      << "attempts; per sub-step: median / max over the converged sub-steps (`steps.csv`); "
      << "order: median observed order of convergence log(e₂/e₁)/log(e₁/e₀) of successive "
      << "L-errors above round-off. Max penetration: the deepest penetration of any converged "
      << "sub-step [m]. Active contacts: max / mean over the converged sub-steps "
      << "(`contacts.csv`).\n\n"
      << header_row({"run", "converged", "sub-steps", "bisections", "Newton", "per sub-step",
                     "order", "max penetration [m]", "active contacts"});
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::string status = text_of(table.at(r, "status"));
    std::string converged_text = "yes";
    if (status == "not_converged") {
      converged_text = "**no** (t = " + human(table.at(r, "final_time")) + ")";
    } else if (status != "converged") {
      converged_text = "**failed**";
    }
    out << join_row({label(r), converged_text, human(table.at(r, "substeps")),
                     human(table.at(r, "bisections")), human(table.at(r, "newton_iterations")),
                     human(table.at(r, "newton_per_substep_median"), 3) + " / " +
                         human(table.at(r, "newton_per_substep_max")),
                     human(table.at(r, "newton_order_median"), 3),
                     scientific(table.at(r, "max_penetration")),
                     human(table.at(r, "active_contacts_max")) + " / " +
                         human(table.at(r, "active_contacts_mean"), 3)});
  }

  // One row per scene and formulation (non-reference runs), when a suite compares
  // formulations: what the issue of the comparison asks to read at a glance.
  std::set<std::string> formulations;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (text_of(table.at(r, "role")) != "reference") {
      formulations.insert(text_of(table.at(r, "formulation")));
    }
  }
  if (formulations.size() > 1) {
    std::vector<std::size_t> order;
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (text_of(table.at(r, "role")) != "reference") order.push_back(r);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return text_of(table.at(a, "scene_name")) < text_of(table.at(b, "scene_name"));
    });
    bool certified = false;
    for (const std::size_t r : order) {
      certified =
          certified || !std::holds_alternative<std::monostate>(table.at(r, "verify_checked"));
    }
    std::vector<std::string> columns{"scene",        "formulation", "converged",
                                     "Newton",       "bisections",  "max penetration [m]",
                                     "contact lost", "error",       "kind"};
    if (certified) columns.push_back("certified gaps off / checked");
    columns.insert(columns.end(), {"solve [s]", "remark"});
    out << "\n## Formulations compared\n\n"
        << "Per scene, every formulation that ran it: converged, Newton iterations, bisections, "
        << "max penetration [m], contact lost (converged sub-steps after the first contact "
        << "without any: a contact lost on the way, or one that opens as the scene intends; – "
        << "never in contact), the headline error against the scene's reference (kind as in "
        << "the next table), "
        << (certified ? "with `verify` the certified MS-MS gaps that disagree beyond their "
                        "tolerance / the gaps certified (`summary.json` `verification`; "
                        "– for other formulations), "
                      : "")
        << "solve time [s], and a remark where the result says little: the run "
        << "did not converge (its reason), or it converged without finding the contact its "
        << "reference found (how its local problems ended, from its status counters) or the "
        << "closed form predicts.\n\n"
        << header_row(columns);
    for (const std::size_t r : order) {
      std::string formulation = text_of(table.at(r, "formulation"));
      const std::string sweep = sweep_text(records[r]);
      if (!sweep.empty()) formulation += " / " + sweep;
      const std::string status = text_of(table.at(r, "status"));
      const std::string remark = text_of(table.at(r, "remark"));
      std::vector<std::string> row{text_of(table.at(r, "scene_name")),
                                   formulation,
                                   status == "converged" ? "yes" : "**no**",
                                   human(table.at(r, "newton_iterations")),
                                   human(table.at(r, "bisections")),
                                   scientific(table.at(r, "max_penetration")),
                                   human(table.at(r, "substeps_without_contact")),
                                   scientific(table.at(r, "error")),
                                   human(table.at(r, "error_kind"))};
      if (certified) {
        const Cell& checked = table.at(r, "verify_checked");
        row.push_back(std::holds_alternative<std::monostate>(checked) ||
                              text_of(table.at(r, "formulation")) != "msms"
                          ? "–"
                          : human(table.at(r, "verify_above_tolerance")) + " / " + human(checked));
      }
      row.insert(row.end(), {human(table.at(r, "solve_time_s"), 3), remark.empty() ? "–" : remark});
      out << join_row(row);
    }
  }

  // Newton logs of the first sub-steps: per scene, its first run and the runs with
  // the paper's convergence test, side by side (the form of the paper's appendix).
  if (provenance.newton_log_substeps > 0) {
    std::map<std::string, std::vector<std::size_t>> by_scene;
    std::vector<std::string> scene_order;
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (text_of(table.at(r, "role")) == "reference") continue;
      const json& log = object_at(records[r], "newton_log");
      if (!log.is_array() || log.empty()) continue;
      const std::string scene = text_of(table.at(r, "scene_name"));
      std::vector<std::size_t>& runs = by_scene[scene];
      if (runs.empty()) scene_order.push_back(scene);
      const bool paper_test = text_at(object_at(records[r], "sweep"), "convergence") == "paper";
      if (runs.empty() || paper_test) runs.push_back(r);
    }
    if (!scene_order.empty()) {
      out << "\n## Newton logs\n\n"
          << "The first " << provenance.newton_log_substeps << " sub-steps of each scene's "
          << "first run and of its runs with the paper's convergence test, in the form of the "
          << "paper's convergence appendix (`newton.csv`): the L-error (max-norm of the free "
          << "residual [N, N m]) before each linear solve, from iteration 0 (the prescribed "
          << "increment of the sub-step imposed, nothing solved yet), and the D-error (max-norm "
          << "of the increment [m, rad]) of the solve that produced the iterate. A sub-step "
          << "that converged after k solves has rows 0 to k.\n";
    }
    for (const std::string& scene : scene_order) {
      const std::vector<std::size_t>& runs = by_scene[scene];
      std::vector<std::string> header{"sub-step", "iteration"};
      std::map<std::pair<int, int>, std::vector<std::string>> rows;
      for (std::size_t c = 0; c < runs.size(); ++c) {
        std::string name = text_of(table.at(runs[c], "formulation"));
        const std::string sweep = sweep_text(records[runs[c]]);
        if (!sweep.empty()) name += " / " + sweep;
        header.push_back(name + ": L-error");
        header.push_back("D-error");
        for (const json& entry : object_at(records[runs[c]], "newton_log")) {
          const std::optional<double> substep = number_at(entry, "substep");
          const std::optional<double> iteration = number_at(entry, "iteration");
          if (!substep || !iteration || *substep > provenance.newton_log_substeps) continue;
          std::vector<std::string>& row =
              rows[{static_cast<int>(*substep), static_cast<int>(*iteration)}];
          row.resize(2 * runs.size(), "");
          row[2 * c] = scientific(number_cell(number_at(entry, "l_error")));
          row[2 * c + 1] = scientific(number_cell(number_at(entry, "d_error")));
        }
      }
      out << "\n### " << scene << "\n\n" << header_row(header);
      for (const auto& [key, values] : rows) {
        std::vector<std::string> cells{std::to_string(key.first), std::to_string(key.second)};
        for (const std::string& value : values) cells.push_back(value.empty() ? "" : value);
        out << join_row(cells);
      }
    }
  }

  // Errors against references.
  bool any_reference = false;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    any_reference = any_reference || !text_of(table.at(r, "reference")).empty();
  }
  if (any_reference) {
    out << "\n## Errors against references\n\n"
        << "Reference: the suite's `[[reference]]` for the scene, or the scene's own "
        << "`[[reference]]` values. Error: the headline error, of the kind shown (`error_kind` in "
        << "runs.csv): the force error against an analytic reference, the error the suite's "
        << "`[[reference]]` names as `primary` against a reference run (default displacement), "
        << "else the largest scene reference error. Force: |F − F_ref| / |F_ref| with F the "
           "resultant contact "
        << "force on beam A at the end (against the crossing cantilevers' closed form "
        << "F = δ₀/(c_A + c_B + 1/ε) with the run's own penalty: | |F| − F | / F). "
        << "Displacement: max over the monitors of |u − u_ref| at the end / max |u_ref|. "
        << "Reaction: max over the run's times and the monitors of |R(t) − R_ref(t)| / max "
        << "|R_ref| (reaction forces, R_ref linear in time between its sub-steps). Penetration: "
        << "|max penetration − reference's| [m]. Scene: max over the scene's `[[reference]]` "
        << "values of |computed − value| / scale. Blank: the run or its reference did not "
        << "converge, or the error does not apply.\n\n"
        << header_row({"run", "reference", "error", "kind", "force", "displacement", "reaction",
                       "penetration [m]", "scene"});
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const std::string reference = text_of(table.at(r, "reference"));
      if (reference.empty()) continue;
      std::string scene = scientific(table.at(r, "scene_reference_error"));
      const std::optional<double> passed = number_of(table.at(r, "scene_reference_passed"));
      if (passed && *passed == 0.0) scene += " **exceeds its tolerance**";
      out << join_row({label(r), reference, scientific(table.at(r, "error")),
                       human(table.at(r, "error_kind")), scientific(table.at(r, "force_error")),
                       scientific(table.at(r, "displacement_error")),
                       scientific(table.at(r, "reaction_error")),
                       scientific(table.at(r, "penetration_difference")), scene});
    }
  }

  // Scene reference values, one row per check.
  std::ostringstream checks;
  for (std::size_t r = 0; r < records.size(); ++r) {
    const json& list = object_at(records[r], "scene_references");
    if (!list.is_array()) continue;
    for (const json& check : list) {
      std::string error = scientific(number_cell(number_at(check, "error")));
      if (check.contains("passed") && check["passed"].is_boolean() &&
          !check["passed"].get<bool>()) {
        error += " **exceeded**";
      }
      checks << join_row({label(r), text_at(check, "monitor"), text_at(check, "quantity"),
                          format("%.9g", number_at(check, "computed").value_or(0.0)),
                          format("%.9g", number_at(check, "value").value_or(0.0)), error,
                          format("%.0e", number_at(check, "tolerance").value_or(0.0)),
                          text_at(check, "source")});
    }
  }
  if (!checks.str().empty()) {
    out << "\n## Scene reference values\n\n"
        << "The scenes' own `[[reference]]` end values: computed (the last row of "
        << "`monitors.csv`) against the reference value; error = |computed − value| / scale.\n\n"
        << header_row({"run", "monitor", "quantity", "computed", "reference", "error / scale",
                       "tolerance", "source"})
        << checks.str();
  }

  // Local problems.
  std::vector<std::string> local_columns;
  for (const std::string& column : table.columns) {
    if (column.starts_with("local.")) local_columns.push_back(column);
  }
  bool any_contact = false;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    any_contact = any_contact || number_of(table.at(r, "local_iterations_max")).has_value();
  }
  if (any_contact) {
    out << "\n## Local problems\n\n"
        << "Every local (closest-point) problem solved at the converged iteration of each "
        << "converged sub-step, counted by its outcome (`docs/architecture.md`, `LocalStatus`); "
        << "max iterations: the most iterations one local problem took.\n\n";
    std::vector<std::string> head{"run", "max iterations"};
    for (const std::string& column : local_columns) head.push_back(column.substr(6));
    out << header_row(head);
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (!number_of(table.at(r, "local_iterations_max"))) continue;
      std::vector<std::string> cells{label(r), human(table.at(r, "local_iterations_max"))};
      for (const std::string& column : local_columns) cells.push_back(human(table.at(r, column)));
      out << join_row(cells);
    }
  }

  // Cost.
  std::vector<std::string> extra;
  for (const std::string& column : table.columns) {
    if (column.starts_with("timings.") || column.starts_with("pairs_")) extra.push_back(column);
  }
  out << "\n## Cost\n\n"
      << "Wall: the solve including output [s] (`summary.json`); solve: wall without writing "
      << "ParaView files; assembly, linear solve, contact, broad phase: parts of the solve; per "
      << "iteration: solve / Newton iterations [ms]; process: the run's process as the harness "
      << "timed it (start-up and reading included); peak RSS: its peak resident memory "
      << "(`wait4`) [MB]. A reused run shows the times of the run it reuses. Times depend on the "
      << "machine and its load (runs execute in parallel).\n\n";
  std::vector<std::string> head{
      "run",         "wall [s]",        "solve [s]",          "assembly [s]", "linear solve [s]",
      "contact [s]", "broad phase [s]", "per iteration [ms]", "process [s]",  "peak RSS [MB]"};
  head.insert(head.end(), extra.begin(), extra.end());
  out << header_row(head);
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::optional<double> per_iteration =
        number_of(table.at(r, "time_per_newton_iteration_s"));
    std::vector<std::string> cells{
        label(r) + (number_of(table.at(r, "reused")).value_or(0) == 1 ? " (reused)" : ""),
        human(table.at(r, "wall_time_s"), 3),
        human(table.at(r, "solve_time_s"), 3),
        human(table.at(r, "assembly_time_s"), 3),
        human(table.at(r, "linear_solve_time_s"), 3),
        human(table.at(r, "contact_time_s"), 3),
        human(table.at(r, "broad_phase_time_s"), 3),
        per_iteration ? format("%.3g", 1e3 * *per_iteration) : "–",
        human(table.at(r, "process_time_s"), 3),
        human(table.at(r, "peak_rss_mb"), 3)};
    for (const std::string& column : extra) cells.push_back(human(table.at(r, column)));
    out << join_row(cells);
  }

  // Failures.
  std::ostringstream failures;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (text_of(table.at(r, "status")) == "converged") continue;
    failures << "* `" << text_of(table.at(r, "run"))
             << "`: " << markdown_escape(text_of(table.at(r, "failure"))) << "\n";
  }
  if (!failures.str().empty()) {
    out << "\n## Runs that did not converge\n\n" << failures.str();
  }

  out << "\n## Figures\n\n";
  if (figures.empty()) {
    out << "None: "
        << (provenance.no_figures_reason.empty() ? "no data to plot" : provenance.no_figures_reason)
        << ".\n";
  } else {
    out << "Made by the harness after the tables with `" << provenance.plot_command
        << "` (rerun it alone to remake them from `runs.csv` and `records/`).\n";
    for (const SuiteFigure& figure : figures) {
      out << "\n### " << figure.title << "\n\n"
          << figure.description << " Command: `" << provenance.plot_command << "`.\n\n!["
          << figure.title << "](" << figure.file << ")\n";
    }
  }
  write_file_atomically(file, out.str());
}

std::vector<SuiteFigure> read_figure_list(const fs::path& out) {
  std::vector<SuiteFigure> figures;
  std::ifstream in(out / "figures.json", std::ios::binary);
  if (!in) return figures;
  try {
    const json list = json::parse(in);
    for (const json& entry : list.value("figures", json::array())) {
      SuiteFigure figure{text_at(entry, "file"), text_at(entry, "title"),
                         text_at(entry, "description")};
      if (!figure.file.empty() && fs::is_regular_file(out / figure.file)) {
        figures.push_back(figure);
      }
    }
  } catch (const json::exception&) {
    figures.clear();
  }
  return figures;
}

void write_results_index(const fs::path& results_dir) {
  std::vector<fs::path> folders;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(results_dir, error)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  std::ostringstream out;
  out << "# Results\n\nGenerated by `beamcontact bench` (each suite folder's README states the "
         "exact command); never edited by hand. Suite files: `benchmarks/suites/`, their format: "
         "`docs/harness.md`.\n\n"
      << header_row({"suite", "description", "runs", "converged", "machine and build", "command"});
  std::ostringstream others;
  for (const fs::path& folder : folders) {
    const std::string name = folder.filename().string();
    std::ifstream in(folder / "suite.json", std::ios::binary);
    json suite;
    if (in) {
      try {
        suite = json::parse(in);
      } catch (const json::exception&) {
        suite = nullptr;
      }
    }
    if (suite.is_object()) {
      out << join_row({"[" + name + "/](" + name + "/README.md)", text_at(suite, "description"),
                       human(integer_cell(number_at(suite, "runs"))),
                       human(integer_cell(number_at(suite, "converged"))),
                       text_at(suite, "provenance"), "`" + text_at(suite, "command") + "`"});
    } else if (fs::is_regular_file(folder / "README.md")) {
      others << "* [" << name << "/](" << name << "/README.md)\n";
    }
  }
  if (!others.str().empty())
    out << "\nOther results (their README states how they were made):\n\n" << others.str();
  write_file_atomically(results_dir / "README.md", out.str());
}

}  // namespace bc
