// Reading TOML input files with messages that name the file, the key (as a TOML
// path such as "beam[1].elements") and the line: shared by the scene reader
// (scene.cpp) and the suite reader (suite_file.cpp). Internal to the harness (not
// installed): it exposes toml++, which the harness links privately.
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "beams/model.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_settings.hpp"

namespace bc::toml_input {

/// Largest magnitude of any number in an input file. With every coordinate, length,
/// modulus and penalty at most 1e50, a product of up to six of them (a squared
/// distance times a squared semi-axis times a penalty, the corners of an inflated
/// bounding box, E I = E a³ b) stays below the largest double (≈ 1.8e308): squared
/// distances, bounding boxes and section stiffnesses of accepted input are finite.
inline constexpr double kMaxMagnitude = 1e50;

inline std::string format_number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

/// "expected ..." text of a number above kMaxMagnitude.
inline std::string magnitude_message(double value) {
  return "expected a number of magnitude at most " + format_number(kMaxMagnitude) +
         " (larger values overflow the contact search and the element kernels), found " +
         format_number(value);
}

inline std::string in_quotes(std::string_view text) { return "'" + std::string(text) + "'"; }

template <typename Container>
inline std::string join(const Container& items) {
  std::string text;
  for (const auto& item : items) {
    if (!text.empty()) text += ", ";
    text += std::string(item);
  }
  return text;
}

template <typename Map>
inline std::vector<std::string> seen_keys(const Map& map) {
  std::vector<std::string> keys;
  for (const auto& entry : map) keys.push_back(entry.first);
  return keys;
}

inline std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array:
      return node.is_array_of_tables() ? "an array of tables" : "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

inline std::string line_suffix(const toml::source_region& where) {
  if (where.begin.line == 0) return "";
  return " (line " + std::to_string(where.begin.line) + ")";
}

/// Read access to one TOML table with its path ("step[0].motion[2]") for messages.
/// Construction rejects every key that is not in `allowed`.
class TableReader {
 public:
  TableReader(const std::string& file, const toml::table& table, std::string path,
              std::initializer_list<std::string_view> allowed)
      : TableReader(file, table, std::move(path), std::vector<std::string_view>(allowed)) {}

  TableReader(const std::string& file, const toml::table& table, std::string path,
              const std::vector<std::string_view>& allowed)
      : file_(file), table_(table), path_(std::move(path)) {
    for (auto&& [key, value] : table_) {
      const std::string_view name = key.str();
      if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
      std::string message = "unknown key " + in_quotes(name);
      const std::string_view closest = closest_name(name, allowed);
      if (!closest.empty()) message += " (did you mean " + in_quotes(closest) + "?)";
      message += "; allowed keys here: " + join(allowed);
      throw SceneError(file_, key_path(name), message + line_suffix(key.source()));
    }
  }

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  const toml::node* find(std::string_view key) const { return table_.get(key); }
  bool has(std::string_view key) const { return find(key) != nullptr; }

  [[noreturn]] void fail(std::string_view key, const std::string& message) const {
    const toml::node* node = find(key);
    const toml::source_region& where = node != nullptr ? node->source() : table_.source();
    throw SceneError(file_, key_path(key), message + line_suffix(where));
  }

  [[noreturn]] void fail_type(std::string_view key, std::string_view expected) const {
    fail(key, "expected " + std::string(expected) + ", found " + type_name(*find(key)));
  }

  [[noreturn]] void fail_missing(std::string_view key, std::string_view expected) const {
    fail(key, "missing required key " + in_quotes(key) + " (" + std::string(expected) + ")");
  }

  std::optional<double> number(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) return std::nullopt;
    return number_of(*node, key);
  }

  double required_number(std::string_view key) const {
    const std::optional<double> value = number(key);
    if (!value) fail_missing(key, "a number");
    return *value;
  }

  std::optional<long long> integer(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) return std::nullopt;
    if (!node->is_integer()) fail_type(key, "an integer");
    return node->as_integer()->get();
  }

  /// An integer in [min, max], `fallback` if absent (required if no fallback).
  int bounded_integer(std::string_view key, std::optional<int> fallback, long long min,
                      long long max) const {
    const std::optional<long long> value = integer(key);
    if (!value) {
      if (!fallback) fail_missing(key, "an integer");
      return *fallback;
    }
    if (*value < min || *value > max) {
      fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                    "], found " + std::to_string(*value));
    }
    return static_cast<int>(*value);
  }

  std::optional<std::string> string(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) return std::nullopt;
    if (!node->is_string()) fail_type(key, "a string");
    return node->as_string()->get();
  }

  std::string required_string(std::string_view key) const {
    const std::optional<std::string> value = string(key);
    if (!value) fail_missing(key, "a string");
    return *value;
  }

  bool boolean(std::string_view key, bool fallback) const {
    const toml::node* node = find(key);
    if (node == nullptr) return fallback;
    if (!node->is_boolean()) fail_type(key, "a boolean (true or false)");
    return node->as_boolean()->get();
  }

  std::optional<Vec3> vector(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) return std::nullopt;
    const toml::array* array = node->as_array();
    if (array == nullptr || array->size() != 3) {
      fail(key,
           "expected an array of 3 numbers [x, y, z], found " +
               (array == nullptr ? type_name(*node)
                                 : "an array of " + std::to_string(array->size()) + " elements"));
    }
    Vec3 result;
    for (int i = 0; i < 3; ++i)
      result[i] = number_of(*array->get(static_cast<std::size_t>(i)), key);
    return result;
  }

  Vec3 required_vector(std::string_view key) const {
    const std::optional<Vec3> value = vector(key);
    if (!value) fail_missing(key, "an array of 3 numbers");
    return *value;
  }

  /// The tables of an array of tables [[key]] (empty if absent).
  std::vector<const toml::table*> tables(std::string_view key) const {
    std::vector<const toml::table*> result;
    const toml::node* node = find(key);
    if (node == nullptr) return result;
    const toml::array* array = node->as_array();
    if (array == nullptr || !array->is_array_of_tables()) {
      const std::string written = path_.empty() ? std::string(key) : key_path(key);
      fail(key, "expected an array of tables [[" + written + "]], found " + type_name(*node));
    }
    for (const toml::node& element : *array) result.push_back(element.as_table());
    return result;
  }

  /// The table [key], nullptr if absent.
  const toml::table* table(std::string_view key) const {
    const toml::node* node = find(key);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) fail_type(key, "a table [" + key_path(key) + "]");
    return node->as_table();
  }

  void require(std::string_view key, bool condition, std::string_view expected,
               double found) const {
    if (!condition)
      fail(key, "expected " + std::string(expected) + ", found " + format_number(found));
  }

 private:
  double number_of(const toml::node& node, std::string_view key) const {
    double value = 0.0;
    if (node.is_integer()) {
      value = static_cast<double>(node.as_integer()->get());
    } else if (node.is_floating_point()) {
      value = node.as_floating_point()->get();
    } else {
      fail(key, "expected a number, found " + type_name(node));
    }
    if (!std::isfinite(value)) fail(key, "expected a finite number, found " + format_number(value));
    if (std::abs(value) > kMaxMagnitude) fail(key, magnitude_message(value));
    return value;
  }

  const std::string& file_;
  const toml::table& table_;
  std::string path_;
};

inline std::string indexed(std::string_view name, std::size_t index) {
  return std::string(name) + "[" + std::to_string(index) + "]";
}

}  // namespace bc::toml_input
