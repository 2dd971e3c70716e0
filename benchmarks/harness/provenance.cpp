#include "benchmarks/harness/provenance.hpp"

#include <sys/utsname.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "beamcontact_build_commit.hpp"
#include "beamcontact_build_config.hpp"

namespace bc {

const BuildInfo& build_info() {
  static const BuildInfo info{BEAMCONTACT_VERSION, BEAMCONTACT_GIT_COMMIT, BEAMCONTACT_BUILD_TYPE,
                              BEAMCONTACT_COMPILER, BEAMCONTACT_SANITIZERS};
  return info;
}

MachineInfo machine_info() {
  MachineInfo info;
  info.cpu_model = "unknown CPU";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      info.cpu_model = line.substr(line.find(':') + 2);
      break;
    }
  }
  info.cores = static_cast<int>(std::thread::hardware_concurrency());
  utsname names{};
  if (uname(&names) == 0) {
    info.os = std::string(names.sysname) + " " + names.release + " " + names.machine;
  }
  return info;
}

std::string provenance_line() {
  const BuildInfo& build = build_info();
  const MachineInfo machine = machine_info();
  std::string line = machine.cpu_model + ", " + std::to_string(machine.cores) + " cores, " +
                     machine.os + "; " + build.build_type + " build, " + build.compiler;
  if (!build.sanitizers.empty()) line += ", sanitizers " + build.sanitizers;
  return line + ", commit " + build.git_commit.substr(0, 12) +
         (build.git_commit.ends_with("-dirty") ? " (with local changes)" : "");
}

nlohmann::json provenance_json() {
  const BuildInfo& build = build_info();
  const MachineInfo machine = machine_info();
  return {{"program",
           {{"name", "beamcontact"},
            {"version", build.version},
            {"git_commit", build.git_commit},
            {"build_type", build.build_type},
            {"compiler", build.compiler},
            {"sanitizers", build.sanitizers}}},
          {"machine",
           {{"cpu_model", machine.cpu_model}, {"cores", machine.cores}, {"os", machine.os}}}};
}

namespace {

std::filesystem::path program_folder() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : self.parent_path();
}

}  // namespace

std::filesystem::path data_directory() {
  if (const char* given = std::getenv("BEAMCONTACT_DATA_DIR"); given != nullptr && *given) {
    const std::filesystem::path folder(given);
    if (!std::filesystem::is_directory(folder / "scenes")) {
      throw DataDirectoryError("BEAMCONTACT_DATA_DIR = " + folder.string() +
                               " has no scenes/ folder");
    }
    return folder;
  }
  const std::filesystem::path beside = program_folder() / ".." / BEAMCONTACT_INSTALL_DATADIR;
  if (std::filesystem::is_directory(beside / "scenes")) {
    return std::filesystem::weakly_canonical(beside);
  }
  throw DataDirectoryError("cannot find the beamcontact data folder: " + beside.string() +
                           " has no scenes/ folder and BEAMCONTACT_DATA_DIR is not set");
}

std::string plot_interpreter() { return BEAMCONTACT_PYTHON; }

}  // namespace bc
