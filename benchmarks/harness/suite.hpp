// Suites as data: a suite file (benchmarks/suites/<name>.toml; format in
// docs/harness.md) lists scenes × formulations × parameter sweeps, with optional
// per-scene references and pictures. read_suite validates the file completely
// (unknown keys with "did you mean", unknown scenes and formulations, sweep keys
// that are not settings of their formulation) and expand_suite turns it into the
// list of runs, each scene read with its run's overrides by the scene reader, so
// that a bad value is rejected before anything runs. Bad input throws SceneError
// naming the suite file, the key ("runs[0].sweep.msms.local_tolerance") and the line.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "benchmarks/harness/scene.hpp"

namespace bc {

/// One swept key of a [[runs]] block (or one fixed setting of a reference run):
/// "penalty", "refine", "substeps" or "<formulation>.<key>".
struct SweepKey {
  std::string key;          ///< as shown in run names and tables (canonical formulation)
  std::string formulation;  ///< canonical formulation of a setting, empty for the others
  std::string setting;      ///< the setting's key within [contact.<formulation>]
  std::vector<SettingValue> values;
  OverrideOrigin origin;
};

/// [[runs]]: every scene × every formulation × the product of the sweeps.
struct RunBlock {
  std::vector<std::string> scenes;        ///< relative to scene_folder, wildcards expanded
  std::vector<std::string> formulations;  ///< "scene" (the scene's own) or canonical names
  std::vector<SweepKey> sweeps;
  std::filesystem::path scene_folder;
  OverrideOrigin origin;  ///< the block ("runs[0]")
};

/// [[reference]]: what the runs of one scene are compared against.
struct SuiteReference {
  std::string scene;  ///< relative to scene_folder
  std::filesystem::path scene_folder;
  std::string analytic;            ///< "crossing_cantilevers", or empty: a reference run
  std::string formulation;         ///< reference run: "scene" or a canonical name
  std::vector<SweepKey> settings;  ///< reference run: one value each
  std::vector<std::string> displacement_monitors, reaction_monitors;  ///< empty: all
  /// The headline error: "force", "displacement", "reaction" or "penetration".
  std::string primary;
  OverrideOrigin origin;
};

/// [[picture]]: surface snapshots of one run of a scene, rendered by the plot script.
struct SuitePicture {
  std::string scene;
  std::filesystem::path scene_folder;
  std::string formulation;    ///< which run: "scene" (default) or a canonical name
  std::vector<double> times;  ///< empty: 0 and the end of every step
  OverrideOrigin origin;
};

struct Suite {
  std::string name;
  std::string description;
  std::filesystem::path file;
  bool vtk = false;                   ///< let the runs write their ParaView files
  bool verify = false;                ///< pass --verify to every run (certified gaps)
  int newton_log_substeps = 0;        ///< README: Newton log of this many first sub-steps
  std::vector<std::string> includes;  ///< suites whose entries were added
  std::vector<RunBlock> blocks;       ///< own blocks, then those of the includes
  std::vector<SuiteReference> references;
  std::vector<SuitePicture> pictures;
};

/// The suite file for `name_or_path`: a path to a .toml file, or the name of a file
/// in `data_dir`/suites. Throws SceneError listing the suites there when not found.
std::filesystem::path find_suite(const std::string& name_or_path,
                                 const std::filesystem::path& data_dir);

/// The names of the suites in `data_dir`/suites, sorted.
std::vector<std::string> suite_names(const std::filesystem::path& data_dir);

/// Read and validate a suite file and the suites it includes (same folder). Scene
/// paths are relative to `scene_folder` unless [suite] scene_folder says otherwise.
Suite read_suite(const std::filesystem::path& file, const std::filesystem::path& scene_folder);

/// What a run is compared against (copied into its record).
struct RunReference {
  std::string kind;  ///< "", "analytic" (crossing cantilevers) or "run"
  std::string run;   ///< the reference run's name (kind "run")
  std::vector<std::string> displacement_monitors, reaction_monitors;
  std::string primary;  ///< the headline error (SuiteReference::primary)
};

/// One run of an expanded suite.
struct SuiteRun {
  std::string name;       ///< unique; the run folder's name: scene, formulation, swept values
  std::size_t order = 0;  ///< position in the expansion (tables keep this order)
  std::string scene;      ///< relative path as written in the suite
  std::filesystem::path scene_file;
  std::string scene_text;   ///< the scene file's content when expanded
  std::string formulation;  ///< effective, canonical ("none" without contact)
  std::vector<std::pair<std::string, std::string>> sweep;  ///< key → value text
  SceneOverrides overrides;
  std::vector<std::string> arguments;  ///< `beamcontact run` arguments after the scene file
  bool reference = false;              ///< a reference run of the suite
  RunReference compared_to;
  std::vector<double> snapshot_times;        ///< for a picture
  std::shared_ptr<const Scene> scene_model;  ///< the scene as this run reads it
};

/// Every run of the suite, each scene read with the run's overrides (validating
/// them: SceneError naming the suite file and key). Runs that come out identical
/// (same name, same arguments) appear once. Reference runs are included.
std::vector<SuiteRun> expand_suite(const Suite& suite);

/// Shortest text that reads back as the same double ("1e8", "0.25").
std::string shortest_number(double value);
/// A setting value as a command-line value: true/false, an integer, a number with a
/// '.' or an exponent, or a string.
std::string setting_argument(const SettingValue& value);

}  // namespace bc
