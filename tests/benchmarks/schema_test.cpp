// The JSON Schemas in docs/schemas/ describe what the program reads and writes:
// every shipped scene and the README's example scene satisfy scene.schema.json,
// a scene with an unknown key or a wrong type does not, and the summary.json of
// real runs (with and without contact) satisfies summary.schema.json; every shipped
// suite and docs/harness.md's example satisfy suite.schema.json, a suite with an
// unknown key or a wrong type does not. The check
// runs tests/support/validate_json.py with the python3 found at configure time
// (Debian's python3-jsonschema).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "benchmarks/harness/process.hpp"
#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/registry.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

namespace fs = std::filesystem;

const fs::path kSource(BEAMCONTACT_SOURCE_DIR);
const fs::path kSchemas = kSource / "docs" / "schemas";

// Exit code of validate_json.py on `files`; fails the test when the checker
// cannot run at all (no python3 with jsonschema found at configure time).
int validate(const fs::path& schema, const std::vector<fs::path>& files) {
  if (!BEAMCONTACT_TEST_PYTHON_HAS_JSONSCHEMA) {
    ADD_FAILURE() << "no python3 with jsonschema was found at configure time "
                     "(Debian: apt-get install python3-jsonschema, then reconfigure)";
    return -1;
  }
  std::vector<std::string> command{BEAMCONTACT_TEST_PYTHON,
                                   (kSource / "tests" / "support" / "validate_json.py").string(),
                                   schema.string()};
  for (const fs::path& file : files) command.push_back(file.string());
  return run_program(command);
}

fs::path scratch(const std::string& name) {
  const fs::path folder = fs::path(::testing::TempDir()) / ("schema_test_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::vector<fs::path> shipped_scenes() {
  std::vector<fs::path> scenes;
  for (const auto& entry : fs::recursive_directory_iterator(kSource / "benchmarks" / "scenes")) {
    if (entry.path().extension() == ".toml") scenes.push_back(entry.path());
  }
  return scenes;
}

TEST(SchemaTest, EveryShippedSceneSatisfiesTheSceneSchema) {
  const std::vector<fs::path> scenes = shipped_scenes();
  ASSERT_GE(scenes.size(), 10u);
  EXPECT_EQ(validate(kSchemas / "scene.schema.json", scenes), 0);
}

TEST(SchemaTest, TheReadmeExampleSatisfiesTheSceneSchema) {
  const std::string readme = read_text(kSource / "benchmarks" / "scenes" / "README.md");
  const std::size_t begin = readme.find("```toml\n");
  const std::size_t end = readme.find("```", begin + 8);
  ASSERT_NE(begin, std::string::npos);
  const fs::path file = scratch("readme") / "example.toml";
  std::ofstream(file) << readme.substr(begin + 8, end - begin - 8);
  EXPECT_EQ(validate(kSchemas / "scene.schema.json", {file}), 0);
}

TEST(SchemaTest, TheSceneSchemaRejectsUnknownKeysAndWrongTypes) {
  const std::string valid = read_text(scene_path("validation/cantilever_tip_load.toml"));
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = valid;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
  };
  const fs::path folder = scratch("invalid");
  std::ofstream(folder / "unknown_key.toml") << with("substeps = ", "sub_steps = ");
  std::ofstream(folder / "wrong_type.toml") << with("elements = ", "elements = \"many\" # ");
  EXPECT_EQ(validate(kSchemas / "scene.schema.json", {folder / "unknown_key.toml"}), 1);
  EXPECT_EQ(validate(kSchemas / "scene.schema.json", {folder / "wrong_type.toml"}), 1);
}

TEST(SchemaTest, SummariesOfRealRunsSatisfyTheSummarySchema) {
  const fs::path folder = scratch("summaries");
  std::vector<fs::path> summaries;
  for (const char* scene_file :
       {"validation/cantilever_tip_load.toml", "validation/crossing_cantilevers_circular.toml"}) {
    for (const bool verify : {false, true}) {
      RunOptions options;
      options.output_dir =
          folder / (fs::path(scene_file).stem().string() + (verify ? "_verify" : ""));
      options.progress = false;
      options.vtk = false;
      options.verify = verify;
      const RunOutcome outcome = run_scene(read_scene(scene_path(scene_file)), options);
      ASSERT_TRUE(outcome.solve.converged) << scene_file;
      summaries.push_back(options.output_dir / "summary.json");
    }
  }
  // The verified run of the contact scene carries "verification".
  std::ifstream verified(folder / "crossing_cantilevers_circular_verify" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(verified);
  ASSERT_TRUE(summary.contains("verification"));
  EXPECT_GT(summary.at("verification").at("checked").get<long>(), 0);
  EXPECT_EQ(validate(kSchemas / "summary.schema.json", summaries), 0);
}

// The schema's [contact] part follows the registry: every accepted formulation name,
// and for each formulation a sub-table with exactly its setting keys.
TEST(SchemaTest, TheSceneSchemaContactTablesMatchTheRegistry) {
  const nlohmann::json schema = nlohmann::json::parse(read_text(kSchemas / "scene.schema.json"));
  const nlohmann::json& contact = schema["properties"]["contact"]["properties"];
  std::vector<std::string> names = contact["formulation"]["enum"];
  std::vector<std::string> accepted = accepted_formulation_names();
  std::sort(names.begin(), names.end());
  std::sort(accepted.begin(), accepted.end());
  EXPECT_EQ(names, accepted);
  for (const FormulationEntry& entry : formulation_registry()) {
    ASSERT_TRUE(contact.contains(entry.name)) << "no [contact." << entry.name << "] in the schema";
    std::vector<std::string> keys;
    for (const auto& [key, value] : contact[entry.name]["properties"].items()) keys.push_back(key);
    std::vector<std::string> expected(entry.setting_keys.begin(), entry.setting_keys.end());
    std::sort(keys.begin(), keys.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(keys, expected) << "[contact." << entry.name << "]";
  }
}

TEST(SchemaTest, EveryShippedSuiteAndTheDocumentedExampleSatisfyTheSuiteSchema) {
  std::vector<fs::path> suites;
  for (const auto& entry : fs::directory_iterator(kSource / "benchmarks" / "suites")) {
    if (entry.path().extension() == ".toml") suites.push_back(entry.path());
  }
  ASSERT_GE(suites.size(), 7u);
  const std::string harness = read_text(kSource / "docs" / "harness.md");
  const std::size_t begin = harness.find("```toml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = harness.find("```", begin + 8);
  const fs::path example = scratch("suites") / "example.toml";
  std::ofstream(example) << harness.substr(begin + 8, end - begin - 8);
  suites.push_back(example);
  EXPECT_EQ(validate(kSchemas / "suite.schema.json", suites), 0);
}

TEST(SchemaTest, TheSuiteSchemaRejectsUnknownKeysAndWrongTypes) {
  const fs::path folder = scratch("bad_suites");
  std::ofstream(folder / "unknown_key.toml")
      << "[[runs]]\nscenes = [\"paper/*.toml\"]\nformulation = \"msms\"\n";
  std::ofstream(folder / "wrong_type.toml")
      << "[[runs]]\nscenes = [\"paper/*.toml\"]\n[runs.sweep]\nrefine = [1.5]\n";
  std::ofstream(folder / "bad_picture.toml")
      << "[[runs]]\nscenes = [\"a.toml\"]\n[[picture]]\nscene = \"a.toml\"\ntimes = [-1]\n";
  for (const char* file : {"unknown_key.toml", "wrong_type.toml", "bad_picture.toml"}) {
    EXPECT_EQ(validate(kSchemas / "suite.schema.json", {folder / file}), 1) << file;
  }
}

TEST(SchemaTest, TheSummarySchemaRejectsAMissingProvenance) {
  const fs::path file = scratch("bad_summary") / "summary.json";
  std::ofstream(file) << R"({"schema_version": 1, "scene": "x"})";
  EXPECT_EQ(validate(kSchemas / "summary.schema.json", {file}), 1);
}

}  // namespace
}  // namespace bc
