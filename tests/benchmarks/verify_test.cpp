// `beamcontact run --verify` on the crossing-cantilever validation scenes
// (docs/harness.md "Verification", docs/formulation.md (7.10)–(7.12)): every
// active MS-MS contact of every converged sub-step is certified, none disagrees
// beyond its tolerance, contacts.csv carries the verify columns; without --verify
// they are blank and summary.json has no "verification"; other formulations are
// skipped as "not MS-MS".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

namespace fs = std::filesystem;

struct VerifiedRun {
  nlohmann::json summary;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

VerifiedRun run(const std::string& scene_file, bool verify, const std::string& formulation = "") {
  const fs::path folder =
      fs::path(::testing::TempDir()) / ("verify_test_" + fs::path(scene_file).stem().string() +
                                        (verify ? "_verify" : "") + formulation);
  fs::remove_all(folder);
  RunOptions options;
  options.output_dir = folder;
  options.progress = false;
  options.vtk = false;
  options.verify = verify;
  if (!formulation.empty()) options.formulation = formulation;
  const RunOutcome outcome = run_scene(read_scene(scene_path(scene_file)), options);
  EXPECT_TRUE(outcome.solve.converged) << scene_file;
  VerifiedRun result;
  std::ifstream summary(folder / "summary.json");
  result.summary = nlohmann::json::parse(summary);
  std::ifstream contacts(folder / "contacts.csv");
  std::string line;
  std::getline(contacts, line);
  result.header = split(line);
  while (std::getline(contacts, line)) result.rows.push_back(split(line));
  return result;
}

TEST(VerifyTest, CrossingCantileversAreCertifiedWithinTolerance) {
  for (const char* scene : {"validation/crossing_cantilevers_circular.toml",
                            "validation/crossing_cantilevers_elliptic.toml"}) {
    const VerifiedRun verified = run(scene, true);
    ASSERT_TRUE(verified.summary.contains("verification")) << scene;
    const nlohmann::json& v = verified.summary.at("verification");
    EXPECT_GT(v.at("checked").get<long>(), 0) << scene;
    EXPECT_EQ(v.at("skipped").get<long>(), 0) << scene;
    EXPECT_EQ(v.at("above_tolerance").get<long>(), 0) << scene;
    ASSERT_EQ(static_cast<long>(verified.rows.size()), v.at("checked").get<long>()) << scene;
    const int gap = verified.column("gap");
    const int verified_gap = verified.column("verified_gap");
    const int disagreement = verified.column("verify_disagreement");
    const int tolerance = verified.column("verify_tolerance");
    const int method = verified.column("verify_method");
    double largest = 0.0;
    for (const std::vector<std::string>& row : verified.rows) {
      const double d = std::stod(row[disagreement]);
      EXPECT_NEAR(d, std::abs(std::stod(row[gap]) - std::stod(row[verified_gap])), 1e-15);
      EXPECT_LE(d, std::stod(row[tolerance])) << scene;
      EXPECT_NE(row[method], "skipped");
      largest = std::max(largest, d);
    }
    EXPECT_NEAR(v.at("largest_disagreement").get<double>(), largest,
                1e-12 * largest);  // CSV: 15 digits
    // The certificates are far tighter than the gaps they check (here ~1e-6 m).
    EXPECT_LT(largest, 1e-7) << scene;
    EXPECT_LT(v.at("largest_disagreement_over_tolerance").get<double>(), 1.0);
  }
}

TEST(VerifyTest, WithoutVerifyTheColumnsAreBlankAndNothingIsCertified) {
  const VerifiedRun plain = run("validation/crossing_cantilevers_circular.toml", false);
  EXPECT_FALSE(plain.summary.contains("verification"));
  ASSERT_FALSE(plain.rows.empty());
  const int method = plain.column("verify_method");
  for (const std::vector<std::string>& row : plain.rows) {
    ASSERT_EQ(row.size(), plain.header.size());
    EXPECT_EQ(row[method], "");
    EXPECT_EQ(row[plain.column("verified_gap")], "");
  }
}

TEST(VerifyTest, OtherFormulationsAreSkippedAsNotMsms) {
  const VerifiedRun other =
      run("validation/crossing_cantilevers_circular.toml", true, "point_to_point");
  const nlohmann::json& v = other.summary.at("verification");
  EXPECT_EQ(v.at("checked").get<long>(), 0);
  EXPECT_GT(v.at("skipped").get<long>(), 0);
  EXPECT_EQ(v.at("skipped_reasons").at("not MS-MS").get<long>(), v.at("skipped").get<long>());
}

}  // namespace
}  // namespace bc
