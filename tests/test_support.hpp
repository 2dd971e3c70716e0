// Small helpers shared by the test suites: reading files and locating scenes.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace bc {

/// Whole content of a file (empty if it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Path of a scene file given relative to benchmarks/scenes/.
inline std::string scene_path(const std::string& relative) {
  return std::string(BEAMCONTACT_SOURCE_DIR) + "/benchmarks/scenes/" + relative;
}

}  // namespace bc
