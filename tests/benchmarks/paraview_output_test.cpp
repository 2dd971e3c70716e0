// The ParaView output read back by two independent readers: a crossing-cantilever
// run (benchmarks/scenes/validation/crossing_cantilevers_circular.toml, one contact)
// writes its VTU files in the default encoding (appended raw binary, zlib), and
//   * tests/support/vtu_reader.hpp decodes them: the same arrays as the same run
//     written in ASCII (to its 10 significant digits), the contact point at the
//     end of the points with the force and gap of contacts.csv;
//   * meshio (tests/support/check_vtu_meshio.py, Debian's python3-meshio) opens every
//     file: the same point count, cells per type and array sums (meshio skips the
//     centerline poly-lines, which it does not support).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "benchmarks/harness/process.hpp"
#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"
#include "tests/support/vtu_reader.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

namespace fs = std::filesystem;

fs::path run_crossing(const std::string& name, VtkFormat format) {
  Scene scene = read_scene(scene_path("validation/crossing_cantilevers_circular.toml"));
  scene.output.vtk = true;
  scene.output.vtk_format = format;
  RunOptions options;
  // One folder per process: ctest runs the tests of this file in parallel processes.
  options.output_dir = fs::path(::testing::TempDir()) /
                       ("paraview_output_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(options.output_dir);
  options.progress = false;
  const RunOutcome outcome = run_scene(std::move(scene), options);
  EXPECT_TRUE(outcome.solve.converged);
  return options.output_dir;
}

std::vector<fs::path> vtu_files(const fs::path& run) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(run / "vtk")) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

double abs_sum(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += std::abs(v);
  return sum;
}

class ParaViewOutput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    binary_run_ = new fs::path(run_crossing("binary", VtkFormat::binary));
    ascii_run_ = new fs::path(run_crossing("ascii", VtkFormat::ascii));
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*binary_run_, ignored);
    fs::remove_all(*ascii_run_, ignored);
    delete binary_run_;
    delete ascii_run_;
  }
  static fs::path* binary_run_;
  static fs::path* ascii_run_;
};
fs::path* ParaViewOutput::binary_run_ = nullptr;
fs::path* ParaViewOutput::ascii_run_ = nullptr;

TEST_F(ParaViewOutput, BinaryFilesHoldTheAsciiFilesArraysAndAreSmaller) {
  const std::vector<fs::path> binary = vtu_files(*binary_run_);
  const std::vector<fs::path> ascii = vtu_files(*ascii_run_);
  ASSERT_EQ(binary.size(), ascii.size());
  ASSERT_GE(binary.size(), 3u);
  std::uintmax_t binary_bytes = 0, ascii_bytes = 0;
  for (std::size_t f = 0; f < binary.size(); ++f) {
    SCOPED_TRACE(binary[f].filename().string());
    EXPECT_EQ(binary[f].filename(), ascii[f].filename());
    binary_bytes += fs::file_size(binary[f]);
    ascii_bytes += fs::file_size(ascii[f]);
    const test::VtuContents b = test::read_vtu(binary[f]);
    const test::VtuContents a = test::read_vtu(ascii[f]);
    EXPECT_TRUE(b.compressed);
    EXPECT_FALSE(a.compressed);
    EXPECT_EQ(b.point_count, a.point_count);
    EXPECT_EQ(b.cell_count, a.cell_count);
    ASSERT_EQ(b.arrays.size(), 9u);  // Points, 3 point arrays, 2 cell arrays, 3 of <Cells>
    for (const auto& [name, values] : a.arrays) {
      SCOPED_TRACE(name);
      ASSERT_EQ(b.arrays.count(name), 1u);
      const std::vector<double>& decoded = b.arrays.at(name);
      ASSERT_EQ(decoded.size(), values.size());
      double scale = 0.0;
      for (double v : decoded) scale = std::max(scale, std::abs(v));
      for (std::size_t i = 0; i < values.size(); ++i) {
        ASSERT_NEAR(decoded[i], values[i], 1e-9 * std::max(scale, 1e-300)) << i;
      }
    }
  }
  EXPECT_LT(3 * binary_bytes, ascii_bytes) << binary_bytes << " vs " << ascii_bytes;
}

TEST_F(ParaViewOutput, TheLastFileEndsWithTheContactPointOfContactsCsv) {
  const std::vector<fs::path> files = vtu_files(*binary_run_);
  const test::VtuContents last = test::read_vtu(files.back());
  const std::vector<double>& kind = last.arrays.at("kind");
  ASSERT_EQ(kind.back(), 2.0) << "the last cell is a contact vertex";
  ASSERT_EQ(std::count(kind.begin(), kind.end(), 2.0), 1);

  const std::string csv = read_text(*binary_run_ / "contacts.csv");
  std::vector<std::string> lines;
  for (std::size_t at = 0, next; at < csv.size(); at = next + 1) {
    next = csv.find('\n', at);
    if (next == std::string::npos) next = csv.size();
    if (next > at) lines.push_back(csv.substr(at, next - at));
  }
  ASSERT_GE(lines.size(), 2u);
  const std::vector<std::string> header = split(lines.front());
  const std::vector<std::string> row = split(lines.back());
  const auto column = [&](const std::string& name) {
    const auto at = std::find(header.begin(), header.end(), name);
    EXPECT_NE(at, header.end()) << name;
    return std::stod(row.at(static_cast<std::size_t>(at - header.begin())));
  };
  const long p = last.point_count - 1;
  const std::vector<double>& gap = last.arrays.at("gap");
  const std::vector<double>& force = last.arrays.at("contact_force");
  const std::vector<double>& points = last.arrays.at("Points");
  EXPECT_NEAR(gap[p], column("gap"), 1e-12 * std::abs(column("gap")) + 1e-300);
  const double force_scale = std::hypot(column("fx"), column("fy"), column("fz"));
  EXPECT_GT(force_scale, 0.0);
  EXPECT_NEAR(force[3 * p + 0], column("fx"), 1e-12 * force_scale);
  EXPECT_NEAR(force[3 * p + 1], column("fy"), 1e-12 * force_scale);
  EXPECT_NEAR(force[3 * p + 2], column("fz"), 1e-12 * force_scale);
  EXPECT_NEAR(points[3 * p + 0], column("x"), 1e-12);
  EXPECT_NEAR(points[3 * p + 1], column("y"), 1e-12);
  EXPECT_NEAR(points[3 * p + 2], column("z"), 1e-12);
}

TEST_F(ParaViewOutput, MeshioReadsEveryFileWithTheSameContents) {
  if (!BEAMCONTACT_TEST_PYTHON_HAS_MESHIO) {
    FAIL() << "no python3 with meshio was found at configure time "
              "(Debian: apt-get install python3-meshio, then reconfigure)";
  }
  const std::vector<fs::path> files = vtu_files(*binary_run_);
  const fs::path report = *binary_run_ / "meshio.json";
  std::vector<std::string> command{
      BEAMCONTACT_TEST_PYTHON,
      (fs::path(BEAMCONTACT_SOURCE_DIR) / "tests" / "support" / "check_vtu_meshio.py").string(),
      report.string()};
  for (const fs::path& file : files) command.push_back(file.string());
  ASSERT_EQ(run_program(command), 0);
  std::ifstream in(report);
  const nlohmann::json described = nlohmann::json::parse(in);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const nlohmann::json& m = described.at(file.string());
    const test::VtuContents ours = test::read_vtu(file);
    EXPECT_EQ(m.at("points").get<long>(), ours.point_count);
    const double scale = abs_sum(ours.arrays.at("Points"));
    EXPECT_NEAR(m.at("points_abs_sum").get<double>(), scale, 1e-12 * scale);
    const std::vector<double>& types = ours.arrays.at("types");
    EXPECT_EQ(m.at("cells").value("quad", 0L), std::count(types.begin(), types.end(), 9.0));
    EXPECT_EQ(m.at("cells").value("vertex", 0L), std::count(types.begin(), types.end(), 1.0));
    for (const char* name : {"displacement", "contact_force", "gap"}) {
      const double expected = abs_sum(ours.arrays.at(name));
      EXPECT_NEAR(m.at("point_data").at(name).at("abs_sum").get<double>(), expected,
                  1e-12 * expected + 1e-300)
          << name;
    }
    // meshio 5 drops poly-lines (VTK type 4, the centerlines) with their cell data.
    const long poly_lines = std::count(types.begin(), types.end(), 4.0);
    EXPECT_EQ(poly_lines, 2);
    for (const char* name : {"beam", "kind"}) {
      const std::vector<double>& values = ours.arrays.at(name);
      double without_lines = 0.0;
      for (std::size_t c = 0; c < values.size(); ++c) {
        if (types[c] != 4.0) without_lines += std::abs(values[c]);
      }
      EXPECT_EQ(m.at("cell_data").at(name).at("count").get<long>(), ours.cell_count - poly_lines)
          << name;
      EXPECT_DOUBLE_EQ(m.at("cell_data").at(name).at("abs_sum").get<double>(), without_lines)
          << name;
    }
  }
}

}  // namespace
}  // namespace bc
