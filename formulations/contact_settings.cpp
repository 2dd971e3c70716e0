#include "formulations/contact_settings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bc {
namespace {

// Levenshtein distance, for "did you mean" hints on misspelt keys.
int edit_distance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string joined(const std::vector<std::string_view>& names) {
  std::string text;
  for (const std::string_view name : names) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

std::string type_name(const SettingValue& value) {
  switch (value.value.index()) {
    case 0: return "a boolean";
    case 1: return "an integer";
    case 2: return "a floating-point number";
    default: return "a string";
  }
}

}  // namespace

std::string format_setting(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

std::string_view closest_name(std::string_view name,
                              const std::vector<std::string_view>& candidates) {
  std::string_view closest;
  int closest_distance = 3;
  for (const std::string_view candidate : candidates) {
    const int distance = edit_distance(name, candidate);
    if (distance < closest_distance) {
      closest_distance = distance;
      closest = candidate;
    }
  }
  return closest;
}

SettingsReader::SettingsReader(const FormulationTable& table, std::string path,
                               std::vector<std::string_view> allowed)
    : table_(table), path_(std::move(path)) {
  for (const auto& [key, value] : table_) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string message = "unknown key '" + key + "'";
    const std::string_view closest = closest_name(key, allowed);
    if (!closest.empty()) message += " (did you mean '" + std::string(closest) + "'?)";
    message += "; allowed keys here: " + (allowed.empty() ? std::string("none") : joined(allowed));
    fail(key, message);
  }
}

const SettingValue* SettingsReader::find(std::string_view key) const {
  const auto found = table_.find(key);
  return found == table_.end() ? nullptr : &found->second;
}

std::string SettingsReader::key_path(std::string_view key) const {
  return path_ + "." + std::string(key);
}

std::string SettingsReader::at_line(std::string_view key) const {
  const SettingValue* value = find(key);
  return value != nullptr && value->line > 0 ? " (line " + std::to_string(value->line) + ")" : "";
}

void SettingsReader::fail(std::string_view key, const std::string& message) const {
  throw ContactSettingsError(key_path(key), message + at_line(key));
}

void SettingsReader::record(std::string_view key, std::string value) const {
  used_.emplace_back(std::string(key), std::move(value));
}

double SettingsReader::number(std::string_view key, double fallback) const {
  const SettingValue* value = find(key);
  double result = fallback;
  if (value != nullptr) {
    if (const auto* integer = std::get_if<long long>(&value->value)) {
      result = static_cast<double>(*integer);
    } else if (const auto* real = std::get_if<double>(&value->value)) {
      result = *real;
    } else {
      fail(key, "expected a number, found " + type_name(*value));
    }
    if (!std::isfinite(result))
      fail(key, "expected a finite number, found " + format_setting(result));
  }
  record(key, format_setting(result));
  return result;
}

double SettingsReader::number_in(std::string_view key, double fallback, double min, double max,
                                 bool open_min, bool open_max) const {
  const double result = number(key, fallback);
  const bool below = open_min ? !(result > min) : !(result >= min);
  const bool above = open_max ? !(result < max) : !(result <= max);
  if (below || above) {
    fail(key, std::string("expected a number in ") + (open_min ? "(" : "[") + format_setting(min) +
                  ", " + format_setting(max) + (open_max ? ")" : "]") + ", found " +
                  format_setting(result));
  }
  return result;
}

std::optional<double> SettingsReader::optional_positive(std::string_view key) const {
  if (find(key) == nullptr) return std::nullopt;
  const double result = number(key, 0.0);
  if (!(result > 0.0)) fail(key, "expected a number > 0, found " + format_setting(result));
  return result;
}

int SettingsReader::integer_in(std::string_view key, int fallback, long long min,
                               long long max) const {
  const SettingValue* value = find(key);
  long long result = fallback;
  if (value != nullptr) {
    const auto* integer = std::get_if<long long>(&value->value);
    if (integer == nullptr) fail(key, "expected an integer, found " + type_name(*value));
    result = *integer;
  }
  if (result < min || result > max) {
    fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], found " + std::to_string(result));
  }
  record(key, std::to_string(result));
  return static_cast<int>(result);
}

bool SettingsReader::boolean(std::string_view key, bool fallback) const {
  const SettingValue* value = find(key);
  bool result = fallback;
  if (value != nullptr) {
    const auto* flag = std::get_if<bool>(&value->value);
    if (flag == nullptr)
      fail(key, "expected a boolean (true or false), found " + type_name(*value));
    result = *flag;
  }
  record(key, result ? "true" : "false");
  return result;
}

std::string SettingsReader::choice(std::string_view key, std::string_view fallback,
                                   const std::vector<std::string_view>& choices) const {
  const SettingValue* value = find(key);
  std::string result(fallback);
  if (value != nullptr) {
    const auto* text = std::get_if<std::string>(&value->value);
    if (text == nullptr) fail(key, "expected a string, found " + type_name(*value));
    result = *text;
  }
  if (std::find(choices.begin(), choices.end(), result) == choices.end()) {
    std::string message = "expected one of " + joined(choices) + ", found '" + result + "'";
    const std::string_view closest = closest_name(result, choices);
    if (!closest.empty()) message += " (did you mean '" + std::string(closest) + "'?)";
    fail(key, message);
  }
  record(key, result);
  return result;
}

}  // namespace bc
