// Writing result files: every file goes through "<name>.tmp" in its final folder
// and a rename, so an interrupted run leaves either the old file or the complete
// new one under the final name. Failures (unwritable folder, full disk) throw
// OutputError, which the command line reports with its own exit code.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace bc {

/// A result file or folder could not be written.
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& message) : std::runtime_error(message) {}
};

/// Create `folder` and its parents; OutputError with the reason if it cannot be.
void create_output_folder(const std::filesystem::path& folder);

/// Write `content` to `path` atomically (temporary file, then rename); creates the
/// parent folder. OutputError names the file and the reason on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace bc
