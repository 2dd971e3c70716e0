// Suite files (docs/harness.md): reading, validation and expansion into runs.
#include "benchmarks/harness/suite.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "benchmarks/harness/analytic.hpp"
#include "benchmarks/harness/toml_reader_internal.hpp"
#include "formulations/registry.hpp"

namespace bc {

namespace fs = std::filesystem;
using namespace toml_input;

std::string shortest_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  // 1e+08 → 1e8, 1e-07 → 1e-7
  const std::size_t e = text.find('e');
  if (e != std::string::npos) {
    std::string mantissa = text.substr(0, e);
    std::string exponent = text.substr(e + 1);
    bool negative = false;
    if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
      negative = exponent[0] == '-';
      exponent.erase(0, 1);
    }
    while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
    text = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return text;
}

std::string setting_argument(const SettingValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, long long>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, double>) {
          std::string text = shortest_number(v);
          if (text.find_first_of(".eni") == std::string::npos) text += ".0";
          return text;
        } else {
          return v;
        }
      },
      value.value);
}

namespace {

constexpr std::string_view kAnalyticCrossing = "crossing_cantilevers";
constexpr std::size_t kMaxNameLength = 200;  ///< run folder names (file systems allow 255)

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A value of a name or table in run names: [A-Za-z0-9.+-], others become '_'.
std::string name_part(const std::string& text) {
  std::string part;
  for (const char c : text) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '.' || c == '-' || c == '+' || c == '_';
    part += plain ? c : '_';
  }
  return part;
}

std::string value_text(const SettingValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, long long>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, double>) {
          return shortest_number(v);
        } else {
          return v;
        }
      },
      value.value);
}

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

/// The strings of an array key (one string is accepted as a list of one).
std::vector<std::pair<std::string, int>> string_list(const TableReader& reader,
                                                     std::string_view key) {
  std::vector<std::pair<std::string, int>> items;
  const toml::node* node = reader.find(key);
  if (node == nullptr) return items;
  if (node->is_string()) {
    items.emplace_back(node->as_string()->get(), line_of(*node));
    return items;
  }
  const toml::array* array = node->as_array();
  if (array == nullptr) reader.fail_type(key, "an array of strings");
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    if (!item.is_string()) {
      reader.fail(key, "expected an array of strings, found " + type_name(item) + " at position " +
                           std::to_string(i));
    }
    items.emplace_back(item.as_string()->get(), line_of(item));
  }
  return items;
}

/// A scalar TOML value as a setting value.
std::optional<SettingValue> scalar(const toml::node& node) {
  SettingValue value;
  value.line = line_of(node);
  if (node.is_boolean()) {
    value.value = node.as_boolean()->get();
  } else if (node.is_integer()) {
    value.value = static_cast<long long>(node.as_integer()->get());
  } else if (node.is_floating_point()) {
    value.value = node.as_floating_point()->get();
  } else if (node.is_string()) {
    value.value = node.as_string()->get();
  } else {
    return std::nullopt;
  }
  return value;
}

enum class ValueKind { number, integer, any };

/// The values of a sweep key: an array of scalars, or one scalar.
std::vector<SettingValue> sweep_values(const TableReader& reader, std::string_view key,
                                       ValueKind kind, long long min = 1, long long max = 1) {
  const toml::node& node = *reader.find(key);
  std::vector<const toml::node*> items;
  if (const toml::array* array = node.as_array()) {
    if (array->empty()) reader.fail(key, "expected at least one value, found an empty array");
    for (const toml::node& item : *array) items.push_back(&item);
  } else {
    items.push_back(&node);
  }
  std::vector<SettingValue> values;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const toml::node& item = *items[i];
    const std::string where =
        items.size() > 1 || node.is_array() ? " at position " + std::to_string(i) : std::string();
    const std::optional<SettingValue> value = scalar(item);
    if (!value) {
      reader.fail(key, "expected a number, a boolean or a string (or an array of them), found " +
                           type_name(item) + where);
    }
    if (kind == ValueKind::number) {
      if (!item.is_integer() && !item.is_floating_point()) {
        reader.fail(key, "expected numbers, found " + type_name(item) + where);
      }
      const double number = item.is_integer() ? static_cast<double>(item.as_integer()->get())
                                              : item.as_floating_point()->get();
      if (!std::isfinite(number) || !(number > 0.0)) {
        reader.fail(key, "expected finite numbers > 0, found " + format_number(number) + where);
      }
      values.push_back(SettingValue{number, value->line});
      continue;
    }
    if (kind == ValueKind::integer) {
      if (!item.is_integer())
        reader.fail(key, "expected integers, found " + type_name(item) + where);
      const long long number = item.as_integer()->get();
      if (number < min || number > max) {
        reader.fail(key, "expected integers in [" + std::to_string(min) + ", " +
                             std::to_string(max) + "], found " + std::to_string(number) + where);
      }
    }
    values.push_back(*value);
  }
  std::set<std::string> seen;
  for (const SettingValue& value : values) {
    if (!seen.insert(value_text(value)).second) {
      reader.fail(key, "the value " + value_text(value) + " is listed twice");
    }
  }
  return values;
}

std::vector<std::string_view> sweep_table_keys() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> keys{"penalty", "refine", "substeps", "convergence"};
    for (const FormulationEntry& entry : formulation_registry()) {
      keys.push_back(entry.name);
      keys.insert(keys.end(), entry.aliases.begin(), entry.aliases.end());
    }
    return keys;
  }();
  return {names.begin(), names.end()};
}

/// Reads penalty, refine, substeps, convergence and <formulation> tables of `reader` (a
/// [runs.sweep] table, or a [[reference]] with single values) in the canonical order: penalty,
/// refine, substeps, convergence, then the formulation settings by formulation and key.
std::vector<SweepKey> read_sweep_keys(const TableReader& reader, bool single) {
  std::vector<SweepKey> keys;
  // One key of `table` (reader or a formulation's sub-table).
  const auto read_key = [&](const TableReader& table, std::string_view key, std::string name,
                            std::string formulation, ValueKind kind, long long min, long long max) {
    const toml::node& node = *table.find(key);
    if (single && node.is_array()) {
      table.fail(key, "expected one value for the reference run, found an array");
    }
    keys.push_back({std::move(name), std::move(formulation), std::string(key),
                    sweep_values(table, key, kind, min, max),
                    OverrideOrigin{table.file(), table.key_path(key), line_of(node)}});
    if (keys.back().formulation.empty()) keys.back().setting.clear();
  };
  if (reader.has("penalty")) read_key(reader, "penalty", "penalty", "", ValueKind::number, 0, 0);
  if (reader.has("refine")) read_key(reader, "refine", "refine", "", ValueKind::integer, 1, 1000);
  if (reader.has("substeps")) {
    read_key(reader, "substeps", "substeps", "", ValueKind::integer, 1, 100000);
  }
  if (reader.has("convergence")) {
    read_key(reader, "convergence", "convergence", "", ValueKind::any, 0, 0);
    for (const SettingValue& value : keys.back().values) {
      const std::string* test = std::get_if<std::string>(&value.value);
      if (test == nullptr || (*test != "strict" && *test != "paper")) {
        reader.fail(
            "convergence",
            "expected \"strict\" or \"paper\" (or an array of them), found " + value_text(value));
      }
    }
  }
  std::set<std::string> formulations_seen;
  for (const FormulationEntry& entry : formulation_registry()) {
    std::vector<std::string> spellings{entry.name};
    spellings.insert(spellings.end(), entry.aliases.begin(), entry.aliases.end());
    for (const std::string& spelling : spellings) {
      if (!reader.has(spelling)) continue;
      if (!formulations_seen.insert(entry.name).second) {
        reader.fail(spelling,
                    "formulation '" + entry.name + "' is given twice (by its name and an alias)");
      }
      const TableReader settings(reader.file(), *reader.table(spelling), reader.key_path(spelling),
                                 entry.setting_keys);
      for (const std::string_view key : entry.setting_keys) {
        if (!settings.has(key)) continue;
        read_key(settings, key, entry.name + "." + std::string(key), entry.name, ValueKind::any, 0,
                 0);
      }
    }
  }
  return keys;
}

/// A formulation entry of a suite: "scene", or a registered name or alias (canonical).
std::string read_formulation_name(const TableReader& reader, std::string_view key,
                                  const std::string& name, bool allow_all) {
  if (name == "scene" || (allow_all && name == "all")) return name;
  if (name == "none") return name;
  if (const FormulationEntry* entry = find_formulation(name)) return entry->name;
  std::vector<std::string> names = accepted_formulation_names();
  names.push_back("scene");
  if (allow_all) names.push_back("all");
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::string_view closest = closest_name(name, views);
  reader.fail(key, "unknown formulation " + in_quotes(name) +
                       (closest.empty() ? "" : " (did you mean " + in_quotes(closest) + "?)") +
                       "; expected \"scene\" (the scene's own)" + (allow_all ? ", \"all\"" : "") +
                       " or a registered formulation: " + formulation_names_with_aliases());
}

/// Scene files named by `pattern` (relative to `folder`; wildcards * ? [ in the
/// file name only), sorted.
std::vector<std::string> scene_files(const TableReader& reader, std::string_view key,
                                     const std::string& pattern, const fs::path& folder) {
  const fs::path relative(pattern);
  if (relative.is_absolute() || pattern.find("..") != std::string::npos) {
    reader.fail(key,
                "expected a scene path relative to the scene folder, found " + in_quotes(pattern));
  }
  const std::string parent = relative.parent_path().string();
  if (parent.find_first_of("*?[") != std::string::npos) {
    reader.fail(key, "wildcards are allowed in the file name only, found " + in_quotes(pattern));
  }
  const fs::path directory = folder / relative.parent_path();
  std::vector<std::string> candidates;
  std::error_code error;
  if (fs::is_directory(directory, error)) {
    for (const auto& entry : fs::directory_iterator(directory, error)) {
      if (entry.is_regular_file() && entry.path().extension() == ".toml") {
        candidates.push_back(entry.path().filename().string());
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());
  const std::string file_pattern = relative.filename().string();
  const auto with_parent = [&](const std::string& name) {
    return parent.empty() ? name : parent + "/" + name;
  };
  if (file_pattern.find_first_of("*?[") == std::string::npos) {
    if (std::find(candidates.begin(), candidates.end(), file_pattern) != candidates.end()) {
      return {pattern};
    }
    const std::vector<std::string_view> views(candidates.begin(), candidates.end());
    const std::string_view closest = closest_name(file_pattern, views);
    reader.fail(
        key, "no scene file " + in_quotes(pattern) + " in the scene folder " + folder.string() +
                 (closest.empty()
                      ? std::string()
                      : " (did you mean " + in_quotes(with_parent(std::string(closest))) + "?)"));
  }
  std::vector<std::string> matches;
  for (const std::string& name : candidates) {
    if (fnmatch(file_pattern.c_str(), name.c_str(), 0) == 0) matches.push_back(with_parent(name));
  }
  if (matches.empty()) {
    reader.fail(key, "the pattern " + in_quotes(pattern) + " matches no scene file in " +
                         directory.string());
  }
  return matches;
}

class SuiteReader {
 public:
  explicit SuiteReader(fs::path scene_folder) : default_scene_folder_(std::move(scene_folder)) {}

  /// Reads `file` into `suite` (own entries first, then the includes').
  void read(const fs::path& file, Suite& suite, bool top) {
    const fs::path canonical = fs::weakly_canonical(file);
    if (std::find(stack_.begin(), stack_.end(), canonical) != stack_.end()) {
      std::string cycle;
      for (const fs::path& entry : stack_) cycle += entry.stem().string() + " → ";
      throw SceneError(file.string(), "suite.include",
                       "include cycle: " + cycle + canonical.stem().string());
    }
    stack_.push_back(canonical);
    std::ifstream stream(file, std::ios::binary);
    if (!fs::is_regular_file(file) || !stream) {
      throw SceneError(file.string(), "", "cannot open the suite file (does it exist?)");
    }
    std::ostringstream content;
    content << stream.rdbuf();
    files_.push_back(file.string());
    const std::string& name = files_.back();
    toml::table root;
    try {
      root = toml::parse(content.str(), name);
    } catch (const toml::parse_error& error) {
      const toml::source_position& at = error.source().begin;
      throw SceneError(name, "",
                       "TOML syntax error at line " + std::to_string(at.line) + ", column " +
                           std::to_string(at.column) + ": " + std::string(error.description()));
    }
    const TableReader reader(name, root, "", {"suite", "runs", "reference", "picture"});
    fs::path scene_folder = default_scene_folder_;
    std::vector<std::pair<std::string, int>> includes;
    if (const toml::table* table = reader.table("suite")) {
      const TableReader header(name, *table, "suite",
                               {"name", "description", "include", "scene_folder", "vtk", "verify",
                                "newton_log_substeps"});
      if (top) {
        suite.name = header.string("name").value_or(file.stem().string());
        if (suite.name.empty()) header.fail("name", "expected a non-empty suite name");
        suite.description = header.string("description").value_or("");
        suite.vtk = header.boolean("vtk", false);
        suite.verify = header.boolean("verify", false);
        suite.newton_log_substeps = header.bounded_integer("newton_log_substeps", 0, 0, 10);
      }
      if (const std::optional<std::string> folder = header.string("scene_folder")) {
        scene_folder =
            fs::path(*folder).is_absolute() ? fs::path(*folder) : file.parent_path() / *folder;
        if (!fs::is_directory(scene_folder)) {
          header.fail("scene_folder", "no folder " + scene_folder.string());
        }
      }
      includes = string_list(header, "include");
      for (const auto& [included, line] : includes) {
        const fs::path included_file = file.parent_path() / (included + ".toml");
        if (!fs::is_regular_file(included_file)) {
          const std::vector<std::string> names = suite_names_in(file.parent_path());
          const std::vector<std::string_view> views(names.begin(), names.end());
          const std::string_view closest = closest_name(included, views);
          header.fail("include",
                      "no suite " + in_quotes(included) + " next to this file" +
                          (closest.empty() ? std::string()
                                           : " (did you mean " + in_quotes(closest) + "?)") +
                          "; suites there: " + join(names));
        }
      }
    } else if (top) {
      suite.name = file.stem().string();
    }
    if (top) suite.file = file;

    const std::vector<const toml::table*> blocks = reader.tables("runs");
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      suite.blocks.push_back(read_block(name, *blocks[i], indexed("runs", i), scene_folder));
    }
    const std::vector<const toml::table*> references = reader.tables("reference");
    for (std::size_t i = 0; i < references.size(); ++i) {
      add_reference(suite,
                    read_reference(name, *references[i], indexed("reference", i), scene_folder));
    }
    const std::vector<const toml::table*> pictures = reader.tables("picture");
    for (std::size_t i = 0; i < pictures.size(); ++i) {
      suite.pictures.push_back(
          read_picture(name, *pictures[i], indexed("picture", i), scene_folder));
    }
    for (const auto& [included, line] : includes) {
      if (top) suite.includes.push_back(included);
      read(file.parent_path() / (included + ".toml"), suite, false);
    }
    if (top && suite.blocks.empty()) {
      reader.fail("runs", "the suite has no [[runs]] (and includes none)");
    }
    stack_.pop_back();
  }

  static std::vector<std::string> suite_names_in(const fs::path& folder) {
    std::vector<std::string> names;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(folder, error)) {
      if (entry.is_regular_file() && entry.path().extension() == ".toml") {
        names.push_back(entry.path().stem().string());
      }
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  RunBlock read_block(const std::string& file, const toml::table& table, const std::string& path,
                      const fs::path& scene_folder) {
    const TableReader reader(file, table, path, {"scenes", "formulations", "sweep"});
    RunBlock block;
    block.scene_folder = scene_folder;
    block.origin = {file, path, line_of(table)};
    if (!reader.has("scenes")) reader.fail_missing("scenes", "an array of scene paths");
    const auto scenes = string_list(reader, "scenes");
    if (scenes.empty()) reader.fail("scenes", "expected at least one scene");
    for (const auto& [pattern, line] : scenes) {
      for (const std::string& scene : scene_files(reader, "scenes", pattern, scene_folder)) {
        if (std::find(block.scenes.begin(), block.scenes.end(), scene) == block.scenes.end()) {
          block.scenes.push_back(scene);
        }
      }
    }
    const auto formulations = string_list(reader, "formulations");
    if (reader.has("formulations") && formulations.empty()) {
      reader.fail("formulations", "expected at least one formulation");
    }
    for (const auto& [given, line] : formulations) {
      const std::string name = read_formulation_name(reader, "formulations", given, true);
      std::vector<std::string> names;
      if (name == "all") {
        for (const FormulationEntry& entry : formulation_registry()) names.push_back(entry.name);
      } else {
        names.push_back(name);
      }
      for (const std::string& n : names) {
        if (std::find(block.formulations.begin(), block.formulations.end(), n) ==
            block.formulations.end()) {
          block.formulations.push_back(n);
        }
      }
    }
    if (block.formulations.empty()) block.formulations.push_back("scene");
    if (const toml::table* sweep = reader.table("sweep")) {
      const TableReader sweep_reader(file, *sweep, reader.key_path("sweep"), sweep_table_keys());
      block.sweeps = read_sweep_keys(sweep_reader, false);
    }
    return block;
  }

  SuiteReference read_reference(const std::string& file, const toml::table& table,
                                const std::string& path, const fs::path& scene_folder) {
    std::vector<std::string_view> allowed{
        "scene",  "analytic", "formulation", "displacement_monitors", "reaction_monitors",
        "primary"};
    for (const std::string_view key : sweep_table_keys()) allowed.push_back(key);
    const TableReader reader(file, table, path, allowed);
    SuiteReference reference;
    reference.scene_folder = scene_folder;
    reference.origin = {file, path, line_of(table)};
    reference.scene = reader.required_string("scene");
    const std::vector<std::string> scenes =
        scene_files(reader, "scene", reference.scene, scene_folder);
    if (scenes.size() != 1 || scenes.front() != reference.scene) {
      reader.fail("scene",
                  "expected one scene file, not a pattern, found " + in_quotes(reference.scene));
    }
    reference.settings = read_sweep_keys(reader, true);
    if (const std::optional<std::string> analytic = reader.string("analytic")) {
      if (*analytic != kAnalyticCrossing) {
        const std::vector<std::string_view> kinds{kAnalyticCrossing};
        const std::string_view closest = closest_name(*analytic, kinds);
        reader.fail("analytic",
                    "unknown analytic reference " + in_quotes(*analytic) +
                        (closest.empty() ? "" : " (did you mean " + in_quotes(closest) + "?)") +
                        "; known: " + std::string(kAnalyticCrossing));
      }
      if (reader.has("formulation") || !reference.settings.empty()) {
        reader.fail("analytic",
                    "an analytic reference takes no run settings (formulation, penalty, refine, "
                    "substeps, <formulation> tables): give one or the other");
      }
      reference.analytic = *analytic;
    } else {
      reference.formulation = read_formulation_name(
          reader, "formulation", reader.string("formulation").value_or("scene"), false);
      if (reference.formulation == "none") {
        reader.fail("formulation", "a reference run needs the scene's or a registered formulation");
      }
      if (!reader.has("formulation") && reference.settings.empty()) {
        reader.fail("scene",
                    "give analytic = \"crossing_cantilevers\" or the settings of a reference run "
                    "(formulation, penalty, refine, substeps, <formulation> tables)");
      }
    }
    static const std::vector<std::string_view> kErrors{"force", "displacement", "reaction",
                                                       "penetration"};
    reference.primary =
        reader.string("primary").value_or(reference.analytic.empty() ? "displacement" : "force");
    if (std::find(kErrors.begin(), kErrors.end(), reference.primary) == kErrors.end()) {
      const std::string_view closest = closest_name(reference.primary, kErrors);
      reader.fail("primary",
                  "unknown error " + in_quotes(reference.primary) +
                      (closest.empty() ? "" : " (did you mean " + in_quotes(closest) + "?)") +
                      "; expected one of " + join(kErrors));
    }
    if (!reference.analytic.empty() && reference.primary != "force") {
      reader.fail("primary", "the analytic reference " + reference.analytic +
                                 " gives the contact force only: primary = \"force\"");
    }
    for (const auto& [monitor, line] : string_list(reader, "displacement_monitors")) {
      reference.displacement_monitors.push_back(monitor);
    }
    for (const auto& [monitor, line] : string_list(reader, "reaction_monitors")) {
      reference.reaction_monitors.push_back(monitor);
    }
    return reference;
  }

  SuitePicture read_picture(const std::string& file, const toml::table& table,
                            const std::string& path, const fs::path& scene_folder) {
    const TableReader reader(file, table, path, {"scene", "formulation", "times"});
    SuitePicture picture;
    picture.scene_folder = scene_folder;
    picture.origin = {file, path, line_of(table)};
    picture.scene = reader.required_string("scene");
    const std::vector<std::string> scenes =
        scene_files(reader, "scene", picture.scene, scene_folder);
    if (scenes.size() != 1 || scenes.front() != picture.scene) {
      reader.fail("scene", "expected one scene file, not a pattern");
    }
    picture.formulation = read_formulation_name(
        reader, "formulation", reader.string("formulation").value_or("scene"), false);
    if (reader.has("times")) {
      const toml::array* times = reader.find("times")->as_array();
      if (times == nullptr || times->empty()) {
        reader.fail("times", "expected a non-empty array of times ≥ 0");
      }
      for (const toml::node& item : *times) {
        if (!item.is_integer() && !item.is_floating_point()) {
          reader.fail("times", "expected numbers, found " + type_name(item));
        }
        const double time = item.is_integer() ? static_cast<double>(item.as_integer()->get())
                                              : item.as_floating_point()->get();
        if (!std::isfinite(time) || time < 0.0 ||
            (!picture.times.empty() && !(time > picture.times.back()))) {
          reader.fail("times",
                      "expected finite, increasing times ≥ 0, found " + format_number(time));
        }
        picture.times.push_back(time);
      }
      if (picture.times.size() > 8) reader.fail("times", "expected at most 8 times per picture");
    }
    return picture;
  }

  static std::string describe(const SuiteReference& reference) {
    std::string text = reference.analytic + "|" + reference.formulation + "|";
    for (const SweepKey& key : reference.settings) {
      text += key.key + "=" + value_text(key.values.front()) + ";";
    }
    return text + "|" + join(reference.displacement_monitors) + "|" +
           join(reference.reaction_monitors) + "|" + reference.primary;
  }

  static void add_reference(Suite& suite, SuiteReference reference) {
    const fs::path scene = (reference.scene_folder / reference.scene).lexically_normal();
    for (const SuiteReference& existing : suite.references) {
      if ((existing.scene_folder / existing.scene).lexically_normal() != scene) continue;
      if (describe(existing) == describe(reference)) return;  // the same, from an include
      throw SceneError(reference.origin.file, reference.origin.key,
                       "a second, different reference for scene " + in_quotes(reference.scene) +
                           " (the first: " + existing.origin.file + ", " + existing.origin.key +
                           ")" + line_suffix_of(reference.origin));
    }
    suite.references.push_back(std::move(reference));
  }

  static std::string line_suffix_of(const OverrideOrigin& origin) {
    return origin.line > 0 ? " (line " + std::to_string(origin.line) + ")" : std::string();
  }

  fs::path default_scene_folder_;
  std::vector<fs::path> stack_;
  std::deque<std::string> files_;  ///< file names, alive as long as the readers need them
};

// ---------------------------------------------------------------------------
// Expansion

[[noreturn]] void fail_at(const OverrideOrigin& origin, const std::string& message) {
  throw SceneError(
      origin.file, origin.key,
      message + (origin.line > 0 ? " (line " + std::to_string(origin.line) + ")" : std::string()));
}

struct SceneSource {
  fs::path file;
  std::string display;  ///< for messages
  std::string text;
  std::shared_ptr<const Scene> scene;  ///< as written
};

class Expander {
 public:
  explicit Expander(const Suite& suite) : suite_(suite) {}

  std::vector<SuiteRun> expand() {
    for (const RunBlock& block : suite_.blocks) expand_block(block);
    for (const SuiteReference& reference : suite_.references) add_reference(reference);
    for (const SuitePicture& picture : suite_.pictures) add_picture(picture);
    for (SuiteRun& run : runs_) finish_arguments(run);
    return std::move(runs_);
  }

 private:
  const SceneSource& source(const fs::path& folder, const std::string& relative) {
    const fs::path file = (folder / relative).lexically_normal();
    const auto found = sources_.find(file.string());
    if (found != sources_.end()) return found->second;
    SceneSource source;
    source.file = file;
    source.display = file.string();
    source.text = read_file(file);
    source.scene = std::make_shared<const Scene>(parse_scene(source.text, source.display));
    return sources_.emplace(file.string(), std::move(source)).first->second;
  }

  /// The run of `scene` with `formulation` (canonical or "none") and the given values.
  SuiteRun make_run(const SceneSource& source, const std::string& relative,
                    const std::string& formulation,
                    const std::vector<std::pair<const SweepKey*, const SettingValue*>>& values,
                    const OverrideOrigin& formulation_origin) {
    SuiteRun run;
    run.scene = relative;
    run.scene_file = source.file;
    run.scene_text = source.text;
    run.formulation = formulation;
    const std::string own = source.scene->contact.formulation;
    if (formulation != own) {
      run.overrides.formulation = SceneOverrides::Formulation{formulation, formulation_origin};
      run.arguments.insert(run.arguments.end(), {"--formulation", formulation});
    }
    std::string name = relative;
    if (name.ends_with(".toml")) name.resize(name.size() - 5);
    std::replace(name.begin(), name.end(), '/', '.');
    name = name_part(name) + "__" + formulation;
    for (const auto& [key, value] : values) {
      const std::string text = value_text(*value);
      run.sweep.emplace_back(key->key, text);
      name += "__" + name_part(key->key) + "-" + name_part(text);
      OverrideOrigin origin = key->origin;
      if (value->line > 0) origin.line = value->line;
      if (key->key == "penalty") {
        const double penalty = std::get<double>(value->value);
        run.overrides.penalty = SceneOverrides::Penalty{penalty, origin};
        run.arguments.insert(run.arguments.end(),
                             {"--penalty", setting_argument(SettingValue{penalty, 0})});
      } else if (key->key == "refine" || key->key == "substeps") {
        const int factor = static_cast<int>(std::get<long long>(value->value));
        if (factor == 1) continue;
        (key->key == "refine" ? run.overrides.refine : run.overrides.substeps) =
            SceneOverrides::Factor{factor, origin};
        run.arguments.insert(
            run.arguments.end(),
            {key->key == "refine" ? "--refine" : "--substeps-factor", std::to_string(factor)});
      } else if (key->key == "convergence") {
        const std::string test = std::get<std::string>(value->value);
        run.overrides.convergence = SceneOverrides::Convergence{test, origin};
        run.arguments.insert(run.arguments.end(), {"--convergence", test});
      } else {
        run.overrides.settings.push_back({key->formulation, key->setting, *value, origin});
        run.arguments.insert(run.arguments.end(),
                             {"--set", key->key + "=" + setting_argument(*value)});
      }
    }
    if (name.size() > kMaxNameLength) {
      // Folder names have a length limit: keep the start and make the end unique.
      std::uint64_t hash = 14695981039346656037ull;
      for (const unsigned char c : name) hash = (hash ^ c) * 1099511628211ull;
      char suffix[24];
      std::snprintf(suffix, sizeof suffix, "__%016llx", static_cast<unsigned long long>(hash));
      name = name.substr(0, kMaxNameLength - 18) + suffix;
    }
    run.name = name;
    // Validate: the scene reader with this run's overrides.
    run.scene_model =
        std::make_shared<const Scene>(parse_scene(source.text, source.display, run.overrides));
    return run;
  }

  /// Adds `run` unless an identical one is there; returns its index.
  std::size_t add(SuiteRun run, const OverrideOrigin& origin) {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (runs_[i].name != run.name) continue;
      if (runs_[i].arguments != run.arguments || runs_[i].scene_file != run.scene_file) {
        fail_at(origin, "two different runs would share the folder name " + in_quotes(run.name) +
                            " (string values that differ only in characters other than "
                            "letters, digits, '.', '+', '-' and '_'?)");
      }
      return i;
    }
    run.order = runs_.size();
    runs_.push_back(std::move(run));
    return runs_.size() - 1;
  }

  void expand_block(const RunBlock& block) {
    // The effective formulations of every scene of the block, to check the sweeps apply.
    std::set<std::string> effective;
    for (const std::string& relative : block.scenes) {
      const SceneSource& s = source(block.scene_folder, relative);
      for (const std::string& f : block.formulations) {
        effective.insert(f == "scene" ? s.scene->contact.formulation : f);
      }
    }
    for (const SweepKey& key : block.sweeps) {
      if (key.key == "penalty" && effective.size() == effective.count("none")) {
        fail_at(key.origin,
                "no run of this block has a contact formulation (the scenes run without "
                "contact): a penalty sweep does not apply");
      }
      if (!key.formulation.empty() && effective.count(key.formulation) == 0) {
        std::vector<std::string> names(effective.begin(), effective.end());
        fail_at(key.origin, "no run of this block uses formulation " + in_quotes(key.formulation) +
                                " (its runs use: " + join(names) + "), so " + key.key +
                                " would change nothing; add it to formulations");
      }
    }
    for (const std::string& relative : block.scenes) {
      const SceneSource& s = source(block.scene_folder, relative);
      std::vector<std::string> formulations;
      for (const std::string& f : block.formulations) {
        const std::string name = f == "scene" ? s.scene->contact.formulation : f;
        if (std::find(formulations.begin(), formulations.end(), name) == formulations.end()) {
          formulations.push_back(name);
        }
      }
      for (const std::string& formulation : formulations) {
        std::vector<const SweepKey*> applicable;
        for (const SweepKey& key : block.sweeps) {
          if (key.key == "penalty" && formulation == "none") continue;
          if (!key.formulation.empty() && key.formulation != formulation) continue;
          applicable.push_back(&key);
        }
        OverrideOrigin origin = block.origin;
        origin.key += ".formulations";
        // The product of the applicable sweeps, the last key varying fastest.
        std::vector<std::size_t> index(applicable.size(), 0);
        for (bool done = false; !done;) {
          std::vector<std::pair<const SweepKey*, const SettingValue*>> values;
          for (std::size_t k = 0; k < applicable.size(); ++k) {
            values.emplace_back(applicable[k], &applicable[k]->values[index[k]]);
          }
          add(make_run(s, relative, formulation, values, origin), block.origin);
          done = true;
          for (std::size_t k = applicable.size(); k-- > 0;) {
            if (++index[k] < applicable[k]->values.size()) {
              done = false;
              break;
            }
            index[k] = 0;
          }
        }
      }
    }
  }

  std::vector<std::size_t> runs_of(const fs::path& scene_file) const {
    std::vector<std::size_t> found;
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (runs_[i].scene_file == scene_file) found.push_back(i);
    }
    return found;
  }

  void check_monitors(const SuiteReference& reference, const Scene& scene) const {
    for (const std::vector<std::string>* list :
         {&reference.displacement_monitors, &reference.reaction_monitors}) {
      for (const std::string& name : *list) {
        const bool known = std::any_of(scene.model.monitors.begin(), scene.model.monitors.end(),
                                       [&](const Monitor& m) { return m.name == name; });
        if (!known) {
          std::vector<std::string> names;
          for (const Monitor& m : scene.model.monitors) names.push_back(m.name);
          fail_at(reference.origin, "scene " + in_quotes(reference.scene) + " has no monitor " +
                                        in_quotes(name) + " (monitors: " + join(names) + ")");
        }
      }
    }
  }

  void add_reference(const SuiteReference& reference) {
    const SceneSource& s = source(reference.scene_folder, reference.scene);
    const std::vector<std::size_t> compared = runs_of(s.file);
    if (compared.empty()) {
      fail_at(reference.origin, "no run of the suite uses scene " + in_quotes(reference.scene));
    }
    check_monitors(reference, *s.scene);
    RunReference link;
    link.displacement_monitors = reference.displacement_monitors;
    link.reaction_monitors = reference.reaction_monitors;
    link.primary = reference.primary;
    if (!reference.analytic.empty()) {
      try {
        crossing_cantilevers(*s.scene);
      } catch (const std::invalid_argument& error) {
        fail_at(reference.origin, "the analytic reference " + in_quotes(reference.analytic) +
                                      " does not apply to scene " + in_quotes(reference.scene) +
                                      ": " + error.what());
      }
      link.kind = "analytic";
    } else {
      const std::string formulation =
          reference.formulation == "scene" ? s.scene->contact.formulation : reference.formulation;
      std::vector<std::pair<const SweepKey*, const SettingValue*>> values;
      for (const SweepKey& key : reference.settings) {
        if (!key.formulation.empty() && key.formulation != formulation) {
          fail_at(key.origin, "the reference run uses formulation " + in_quotes(formulation) +
                                  ", so " + key.key + " would change nothing");
        }
        values.emplace_back(&key, &key.values.front());
      }
      OverrideOrigin origin = reference.origin;
      origin.key += ".formulation";
      const std::size_t index =
          add(make_run(s, reference.scene, formulation, values, origin), reference.origin);
      runs_[index].reference = true;
      link.kind = "run";
      link.run = runs_[index].name;
    }
    for (const std::size_t i : runs_of(s.file)) runs_[i].compared_to = link;
  }

  void add_picture(const SuitePicture& picture) {
    const SceneSource& s = source(picture.scene_folder, picture.scene);
    const std::string formulation =
        picture.formulation == "scene" ? s.scene->contact.formulation : picture.formulation;
    std::optional<std::size_t> chosen;
    for (const std::size_t i : runs_of(s.file)) {
      if (runs_[i].formulation != formulation) continue;
      if (!chosen || (!runs_[*chosen].sweep.empty() && runs_[i].sweep.empty())) chosen = i;
    }
    if (!chosen) {
      fail_at(picture.origin, "no run of the suite uses scene " + in_quotes(picture.scene) +
                                  " with formulation " + in_quotes(formulation));
    }
    std::vector<double> times = picture.times;
    if (times.empty()) {
      times.push_back(0.0);
      for (const LoadStep& step : s.scene->model.steps) times.push_back(step.end_time);
    }
    std::vector<double>& all = runs_[*chosen].snapshot_times;
    all.insert(all.end(), times.begin(), times.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
  }

  void finish_arguments(SuiteRun& run) const {
    if (!suite_.vtk) run.arguments.push_back("--no-vtk");
    if (suite_.verify) run.arguments.push_back("--verify");
    if (!run.snapshot_times.empty()) {
      std::string times;
      for (const double time : run.snapshot_times) {
        if (!times.empty()) times += ',';
        times += shortest_number(time);
      }
      run.arguments.insert(run.arguments.end(), {"--snapshot-times", times});
    }
  }

  const Suite& suite_;
  std::map<std::string, SceneSource> sources_;
  std::vector<SuiteRun> runs_;
};

}  // namespace

fs::path find_suite(const std::string& name_or_path, const fs::path& data_dir) {
  const fs::path given(name_or_path);
  if (given.extension() == ".toml" || name_or_path.find('/') != std::string::npos) {
    if (!fs::is_regular_file(given)) {
      throw SceneError(name_or_path, "", "cannot open the suite file (does it exist?)");
    }
    return given;
  }
  const fs::path file = data_dir / "suites" / (name_or_path + ".toml");
  if (fs::is_regular_file(file)) return file;
  const std::vector<std::string> names = suite_names(data_dir);
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::string_view closest = closest_name(name_or_path, views);
  throw SceneError(
      name_or_path, "",
      "unknown suite" +
          (closest.empty() ? std::string() : " (did you mean " + in_quotes(closest) + "?)") +
          "; suites in " + (data_dir / "suites").string() + ": " +
          (names.empty() ? std::string("none") : join(names)) +
          "; or give the path of a .toml file");
}

std::vector<std::string> suite_names(const fs::path& data_dir) {
  return SuiteReader::suite_names_in(data_dir / "suites");
}

Suite read_suite(const fs::path& file, const fs::path& scene_folder) {
  Suite suite;
  SuiteReader reader(scene_folder);
  reader.read(file, suite, true);
  return suite;
}

std::vector<SuiteRun> expand_suite(const Suite& suite) { return Expander(suite).expand(); }

}  // namespace bc
