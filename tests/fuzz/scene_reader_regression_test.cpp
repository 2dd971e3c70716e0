// Replays the scene-reader fuzzer's findings (tests/fuzz/regressions/, one input per
// file, each a crash or hang the fuzzer once found) and its seed corpus (every scene
// of benchmarks/scenes/) through bc::fuzz::read_scene_bytes in the normal build:
// every finding must now be rejected with a SceneError or accepted, never crash or
// throw anything else; every shipped scene must be accepted.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/fuzz/scene_reader_entry.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

namespace fs = std::filesystem;

const fs::path kSource(BEAMCONTACT_SOURCE_DIR);

std::vector<fs::path> files_under(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    if (!extension.empty() && entry.path().extension() != extension) continue;
    if (entry.path().filename() == "README.md") continue;
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

fuzz::Outcome replay(const fs::path& file) {
  const std::string bytes = read_text(file);
  return fuzz::read_scene_bytes(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

TEST(SceneReaderFuzzRegressions, EveryFindingIsRejectedCleanlyOrAccepted) {
  const std::vector<fs::path> findings = files_under(kSource / "tests/fuzz/regressions", "");
  ASSERT_FALSE(findings.empty()) << "tests/fuzz/regressions/ holds no inputs";
  int rejected = 0;
  for (const fs::path& file : findings) {
    SCOPED_TRACE(file.filename().string());
    fuzz::Outcome outcome = fuzz::Outcome::accepted;
    EXPECT_NO_THROW(outcome = replay(file));
    if (outcome == fuzz::Outcome::rejected) ++rejected;
  }
  // Every finding so far is bad input (an overflowing magnitude, a size above the limits).
  EXPECT_EQ(rejected, static_cast<int>(findings.size()));
}

TEST(SceneReaderFuzzRegressions, EverySeedSceneIsAccepted) {
  const std::vector<fs::path> seeds = files_under(kSource / "benchmarks/scenes", ".toml");
  ASSERT_GE(seeds.size(), 10u);
  for (const fs::path& file : seeds) {
    EXPECT_EQ(replay(file), fuzz::Outcome::accepted) << file;
  }
}

}  // namespace
}  // namespace bc
