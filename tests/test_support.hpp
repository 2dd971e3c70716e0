// Small helpers shared by the test suites: reading files and locating scenes.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bc {

/// Whole content of a file (empty if it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Path of a scene file given relative to benchmarks/scenes/. The folder is one literal:
/// with the tests' precompiled header, GCC 12 -O3 reports a false -Warray-bounds in
/// std::string(BEAMCONTACT_SOURCE_DIR) + "/benchmarks/scenes/".
inline std::string scene_path(const std::string& relative) {
  return std::string(BEAMCONTACT_SOURCE_DIR "/benchmarks/scenes/") + relative;
}

/// `text` with every occurrence of `from` replaced by `to`.
inline std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

/// `text` with the integer after every `prefix` (such as "elements = ") replaced by `value`.
inline std::string with_integer_after(std::string text, const std::string& prefix, long value) {
  for (std::size_t at = text.find(prefix); at != std::string::npos;
       at = text.find(prefix, at + 1)) {
    const std::size_t begin = at + prefix.size();
    std::size_t end = begin;
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    if (end > begin) text.replace(begin, end - begin, std::to_string(value));
  }
  return text;
}

/// The fields of one CSV line.
inline std::vector<std::string> split(const std::string& line, char separator = ',') {
  std::vector<std::string> fields(1);
  for (const char c : line) {
    if (c == separator) {
      fields.emplace_back();
    } else {
      fields.back().push_back(c);
    }
  }
  return fields;
}

/// A non-empty run of decimal digits (and, if `allow_point`, points).
inline bool is_decimal(const std::string& text, bool allow_point = false) {
  if (text.empty()) return false;
  for (const char c : text) {
    if (!((c >= '0' && c <= '9') || (allow_point && c == '.'))) return false;
  }
  return true;
}

}  // namespace bc
