// A benchmark scene: the beam model, contact settings and output options read
// from a TOML file (benchmarks/scenes/**.toml; format in benchmarks/scenes/README.md).
// Bad input throws SceneError naming the file, the key and what was expected,
// before anything is solved or written.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "beams/model.hpp"
#include "formulations/contact_settings.hpp"

namespace bc {

class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, const std::string& key, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_, key_;
};

struct OutputSettings {
  bool vtk = true;
  int vtk_every = 1;              ///< write every k-th converged sub-step
  int surface_points_theta = 24;  ///< tessellation of the section
  int surface_points_zeta = 4;    ///< per element
};

/// An expected value of a monitored quantity at the end of the run (validation
/// scenes): |computed − value| / scale ≤ tolerance, scale defaulting to |value|.
struct ReferenceValue {
  std::string monitor;   ///< name of a [[monitor]]
  std::string quantity;  ///< ux, uy, uz (total displacement) or rx, ry, rz (total rotation)
  int component = 0;     ///< 0..5 for the quantities above
  double value = 0.0;
  double scale = 1.0;
  double tolerance = 1e-3;
  std::string source;  ///< where the value comes from
};

struct Scene {
  std::string name;
  std::string description;
  std::filesystem::path source;
  Model model;
  ContactSettings contact;
  OutputSettings output;
  std::vector<ReferenceValue> references;
};

/// Read and validate a scene file.
Scene read_scene(const std::filesystem::path& file);
/// Read and validate a scene given as TOML text (`file` is only used in messages).
Scene parse_scene(const std::string& toml_text, const std::string& file);

}  // namespace bc
