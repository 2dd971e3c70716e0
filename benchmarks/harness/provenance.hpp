// Where a result came from: the program (version, git commit, build type,
// compiler), the machine it ran on, and the data folder the program reads its
// shipped scenes, suites, plot script and schemas from. Written into every
// summary.json and suite table so that a figure can be traced to its build.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace bc {

struct BuildInfo {
  std::string version;     ///< project version, e.g. "0.2.0"
  std::string git_commit;  ///< full hash, "-dirty" appended for local changes; "unknown"
  std::string build_type;  ///< CMake build type (Release, Debug, ...)
  std::string compiler;    ///< "GNU 12.2.0"
  std::string sanitizers;  ///< empty, or e.g. "address;undefined"
};

struct MachineInfo {
  std::string cpu_model;  ///< from /proc/cpuinfo, "unknown CPU" elsewhere
  int cores = 0;          ///< hardware threads available to the process
  std::string os;         ///< "Linux 6.1.0 x86_64"
};

const BuildInfo& build_info();
MachineInfo machine_info();

/// "AMD EPYC ..., 2 cores, Linux ...; Release build, GNU 12.2.0, commit abc123def456".
std::string provenance_line();

/// {"program": {...}, "machine": {...}} for machine-readable outputs.
nlohmann::json provenance_json();

/// The shipped data folder cannot be found.
class DataDirectoryError : public std::runtime_error {
 public:
  explicit DataDirectoryError(const std::string& message) : std::runtime_error(message) {}
};

/// The folder holding the shipped data (scenes/, suites/, plots/, schemas/):
///   1. $BEAMCONTACT_DATA_DIR if set,
///   2. <folder of the running program>/../share/beamcontact (the installed layout,
///      mirrored in the build tree with links to the source folders).
/// Throws DataDirectoryError naming both places when neither has a scenes/ folder.
std::filesystem::path data_directory();

/// The python3 found at configure time that imports matplotlib and numpy (empty if none).
std::string plot_interpreter();

}  // namespace bc
