#include "benchmarks/harness/output_files.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace bc {

namespace fs = std::filesystem;

void create_output_folder(const fs::path& folder) {
  std::error_code error;
  fs::create_directories(folder, error);
  if (error || !fs::is_directory(folder)) {
    throw OutputError("cannot create the output folder " + folder.string() + ": " +
                      (error ? error.message() : std::string("a file of that name exists")));
  }
}

void write_file_atomically(const fs::path& path, const std::string& content) {
  if (path.has_parent_path()) create_output_folder(path.parent_path());
  fs::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw OutputError("cannot open " + temporary.string() +
                        " for writing: " + std::strerror(errno));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw OutputError("failed writing " + temporary.string() + " (" + reason + ")");
    }
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw OutputError("cannot rename " + temporary.string() + " to " + path.string() + ": " +
                      error.message());
  }
}

}  // namespace bc
