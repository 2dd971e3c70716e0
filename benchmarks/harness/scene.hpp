// A benchmark scene: the beam model, contact settings and output options read
// from a TOML file (benchmarks/scenes/**.toml; format in benchmarks/scenes/README.md).
// Bad input throws SceneError naming the file, the key and what was expected,
// before anything is solved or written. SceneOverrides change a scene before its
// model is built (suite sweeps, command-line options); a bad override is reported
// with the same message as the file itself would get, naming where the override
// came from (suite file and sweep key, or the command-line option).
#pragma once

#include <filesystem>
#include <optional>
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
  /// The message without the file and key prefix.
  const std::string& message() const { return message_; }

 private:
  std::string file_, key_, message_;
};

/// VTU encoding: appended raw binary compressed with zlib (default), or ASCII.
enum class VtkFormat { binary, ascii };

struct OutputSettings {
  bool vtk = true;
  VtkFormat vtk_format = VtkFormat::binary;
  int vtk_every = 1;              ///< write every k-th converged sub-step …
  double vtk_interval = 0.0;      ///< … at least this much (pseudo-)time after the last file
  int surface_points_theta = 24;  ///< tessellation of the section
  int surface_points_zeta = 4;    ///< per element
};

/// Size limits checked before solving, so that a typo (elements = 1000000000,
/// surface_points_theta = 24000) is rejected instead of exhausting memory, time or
/// disk. Raised per scene in its [limits] table (benchmarks/scenes/README.md).
struct SceneLimits {
  static constexpr long long kCeiling = 1000000000;  ///< no limit can be raised above it
  long long max_elements = 200000;                   ///< elements of all beams (after --refine)
  long long max_substeps = 100000;  ///< initial sub-steps of all steps (after factors)
  long long max_output_mb = 10000;  ///< estimated size of the VTK output [MB]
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
  SceneLimits limits;
  std::vector<ReferenceValue> references;
};

/// Estimated size of the VTK output of a scene in MB (0 when [output] vtk = false):
/// one file per vtk_every initial sub-steps, each holding the tessellated surface
/// of every element (about 160 bytes per surface point with its cell).
double estimated_vtk_output_mb(const Model& model, const OutputSettings& output);

/// Throws SceneError (key limits.max_output_mb) when the scene's VTK output, as it
/// stands now (after --no-vtk), exceeds scene.limits.max_output_mb.
void check_output_limit(const Scene& scene);

/// Where an override comes from, for messages: a suite file and the key of its
/// sweep ("runs[0].sweep.penalty", line 12), or "command line" and the option.
struct OverrideOrigin {
  std::string file;
  std::string key;
  int line = 0;  ///< 0: no line
};

/// Changes applied to a scene's TOML tree before the model is built, so that the
/// same reader validates them (same messages, attributed to `origin`):
///   formulation  [contact] formulation = name ("none", a registered name or alias)
///   penalty      the selected formulation's own [contact.<name>] penalty (its unit)
///   refine       every [[beam]] elements × factor; node references "BEAM.<k>" follow
///                the refinement (k × factor: the same point of the beam)
///   substeps     every [[step]] substeps × factor
///   settings     [contact.<formulation>] <key> = value (a key of that formulation)
struct SceneOverrides {
  struct Formulation {
    std::string name;
    OverrideOrigin origin;
  };
  struct Penalty {
    double value = 0.0;
    OverrideOrigin origin;
  };
  struct Factor {
    int factor = 1;
    OverrideOrigin origin;
  };
  struct Setting {
    std::string formulation;  ///< name or alias
    std::string key;
    SettingValue value;
    OverrideOrigin origin;
  };
  std::optional<Formulation> formulation;
  std::optional<Penalty> penalty;
  struct Convergence {
    std::string test;  ///< [solver] convergence: "strict" or "paper" (the reader checks it)
    OverrideOrigin origin;
  };
  std::optional<Factor> refine;
  std::optional<Factor> substeps;
  std::optional<Convergence> convergence;
  std::vector<Setting> settings;
};

/// Read and validate a scene file, with `overrides` applied.
Scene read_scene(const std::filesystem::path& file, const SceneOverrides& overrides = {});
/// Read and validate a scene given as TOML text (`file` is only used in messages).
Scene parse_scene(const std::string& toml_text, const std::string& file,
                  const SceneOverrides& overrides = {});

}  // namespace bc
