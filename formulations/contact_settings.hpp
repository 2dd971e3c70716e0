// Contact settings of a scene: the keys of [contact] shared by every formulation,
// and one table of raw values per formulation ([contact.msms], [contact.line_to_line],
// ...) that only the formulation itself interprets (formulations/registry.hpp). The
// values keep their source line so that a formulation's own reader can report a bad
// value with the file, the key and the line, before anything is solved.
//
// The formulations library does not parse TOML: the scene reader
// (benchmarks/harness/scene.cpp) fills FormulationTable from the file, and suite
// sweeps or command-line overrides replace entries of it; a formulation reads its
// settings through SettingsReader, which validates types and ranges, rejects
// unknown keys with a "did you mean" hint, and records every value it used (for
// summary.json and for recognizing an identical run).
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace bc {

/// One raw setting: its value as written and the line it came from (0: not from a file).
struct SettingValue {
  std::variant<bool, long long, double, std::string> value;
  int line = 0;
};

/// The raw keys of one [contact.<formulation>] table.
using FormulationTable = std::map<std::string, SettingValue, std::less<>>;

/// Settings of [contact] (docs/formulation.md §6) and the per-formulation tables.
struct ContactSettings {
  std::string formulation = "none";  ///< canonical name (aliases are resolved on reading)
  double penalty = 0.0;      ///< ε of [contact] [N/m]; formulations derive their own from it
  std::string penalty_rule;  ///< how the penalty was chosen (documentation)
  double margin = -1.0;      ///< broad-phase inflation [m]; < 0: automatic ((6.4))
  bool screen = true;        ///< capsule screen of candidate pairs before their local solve (6.4a)
  /// Reject (and so bisect) an attempt in which two elements passed through each other
  /// since the last converged state ((6.9)–(6.11)).
  bool tunnelling_guard = true;
  std::map<std::string, FormulationTable, std::less<>> tables;  ///< by canonical name
};

/// A formulation setting that is missing, mistyped, out of range or unknown.
/// `key` is the TOML path ("contact.line_to_line.gauss_points"); the message says
/// what was expected and what was found, with the line where known.
class ContactSettingsError : public std::invalid_argument {
 public:
  ContactSettingsError(std::string key, const std::string& message)
      : std::invalid_argument(key + ": " + message), key_(std::move(key)), message_(message) {}
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string key_;
  std::string message_;
};

/// The closest of `candidates` to `name` within edit distance 2, or empty.
std::string_view closest_name(std::string_view name,
                              const std::vector<std::string_view>& candidates);

/// Typed, validated access to one formulation table. Every getter records the
/// value used (the given one or the default) in `used()`.
class SettingsReader {
 public:
  /// @param table    the raw values (may be empty: all defaults)
  /// @param path     "contact.<formulation>", for messages
  /// @param allowed  every key the formulation understands; others are rejected
  SettingsReader(const FormulationTable& table, std::string path,
                 std::vector<std::string_view> allowed);

  double number(std::string_view key, double fallback) const;
  /// A number in [min, max] (bounds inclusive unless the open flags are set).
  double number_in(std::string_view key, double fallback, double min, double max,
                   bool open_min = false, bool open_max = false) const;
  /// A positive number if given, std::nullopt if absent.
  std::optional<double> optional_positive(std::string_view key) const;
  int integer_in(std::string_view key, int fallback, long long min, long long max) const;
  bool boolean(std::string_view key, bool fallback) const;
  /// One of `choices` (the first is not implied as the default).
  std::string choice(std::string_view key, std::string_view fallback,
                     const std::vector<std::string_view>& choices) const;

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;

  /// The values used, in reading order, as "key = value" texts.
  const std::vector<std::pair<std::string, std::string>>& used() const { return used_; }

 private:
  const SettingValue* find(std::string_view key) const;
  std::string key_path(std::string_view key) const;
  std::string at_line(std::string_view key) const;
  void record(std::string_view key, std::string value) const;

  const FormulationTable& table_;
  std::string path_;
  mutable std::vector<std::pair<std::string, std::string>> used_;
};

/// A short, round-trippable text of a number (%.10g).
std::string format_setting(double value);

}  // namespace bc
