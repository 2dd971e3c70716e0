// The repository stands alone: no tracked text file refers to a path outside it.
// Flagged: a relative reference "../…" that climbs above the repository root from
// the file's own folder or names nothing that exists in it, and absolute paths of a particular
// machine (home, work or temporary folders, and the folder this checkout happens to live in).
// System interfaces such as /proc/cpuinfo or /usr/bin/env are not references to files of a user's
// machine and are allowed.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/test_support.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::path(BEAMCONTACT_SOURCE_DIR).lexically_normal();

// Tracked files (git ls-files), or every file outside build and run folders when
// the tree is not a git checkout.
std::vector<fs::path> repository_files() {
  std::vector<fs::path> files;
  const std::string command = "git -C '" + kRoot.string() + "' ls-files -z 2>/dev/null";
  if (FILE* pipe = popen(command.c_str(), "r")) {
    std::string name;
    for (int c = std::fgetc(pipe); c != EOF; c = std::fgetc(pipe)) {
      if (c == '\0') {
        files.push_back(kRoot / name);
        name.clear();
      } else {
        name.push_back(static_cast<char>(c));
      }
    }
    pclose(pipe);
  }
  if (!files.empty()) return files;
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name == ".git" || name == "runs" || name.starts_with("build"))) {
      it.disable_recursion_pending();
    } else if (it->is_regular_file()) {
      files.push_back(it->path());
    }
  }
  return files;
}

bool is_path_character(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
         c == '/' || c == '+';
}

// Absolute folders that only exist on some machine. Built from pieces so that this
// file does not flag itself.
std::vector<std::string> machine_prefixes() {
  std::vector<std::string> prefixes;
  for (const char* folder : {"work", "home", "root", "tmp", "mnt", "media", "Users", "srv"}) {
    std::string prefix = "/";
    prefix += folder;
    prefix += '/';
    prefixes.push_back(prefix);
  }
  prefixes.push_back(kRoot.string() + "/");
  return prefixes;
}

// Problems of one file: "line N: <reason>".
std::vector<std::string> outside_references(const fs::path& file, const std::string& text) {
  std::vector<std::string> problems;
  const fs::path folder = file.parent_path();
  static const std::vector<std::string> prefixes = machine_prefixes();
  std::size_t line_number = 1;
  std::size_t line_start = 0;
  while (line_start <= text.size()) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    const std::string line = text.substr(line_start, line_end - line_start);
    for (std::size_t i = line.find("../"); i != std::string::npos; i = line.find("../", i + 3)) {
      if (i > 0 && is_path_character(line[i - 1])) continue;
      std::size_t end = i;
      while (end < line.size() && is_path_character(line[end])) ++end;
      std::string reference = line.substr(i, end - i);
      while (reference.ends_with('.')) reference.pop_back();  // end of a sentence
      const fs::path resolved = (folder / reference).lexically_normal();
      const fs::path relative = resolved.lexically_relative(kRoot);
      if (relative.empty() || *relative.begin() == "..") {
        problems.push_back("line " + std::to_string(line_number) + ": '" + reference +
                           "' points outside the repository");
      } else if (!fs::exists(resolved)) {
        problems.push_back("line " + std::to_string(line_number) + ": '" + reference +
                           "' does not exist in the repository");
      }
    }
    for (const std::string& prefix : prefixes) {
      for (std::size_t i = line.find(prefix); i != std::string::npos;
           i = line.find(prefix, i + 1)) {
        if (i > 0 && is_path_character(line[i - 1])) continue;
        problems.push_back("line " + std::to_string(line_number) + ": machine path '" +
                           line.substr(i, std::min<std::size_t>(60, line.size() - i)) + "'");
      }
    }
    line_start = line_end + 1;
    ++line_number;
  }
  return problems;
}

TEST(SelfContainedRepository, NoTrackedTextFileRefersToAPathOutsideIt) {
  const std::vector<fs::path> files = repository_files();
  ASSERT_GT(files.size(), 50u) << "found too few files under " << kRoot;
  int text_files = 0;
  for (const fs::path& file : files) {
    // This file's own test inputs are deliberate bad references.
    if (file.filename() == "self_contained_test.cpp") continue;
    const std::string text = bc::read_text(file);
    if (text.find('\0') != std::string::npos) continue;  // binary (figures)
    ++text_files;
    for (const std::string& problem : outside_references(file, text)) {
      ADD_FAILURE() << fs::relative(file, kRoot).string() << ": " << problem;
    }
  }
  EXPECT_GT(text_files, 50);
}

TEST(SelfContainedRepository, TheCheckFlagsEscapingAndMachinePaths) {
  const fs::path file = kRoot / "docs" / "example.md";
  EXPECT_TRUE(outside_references(file, "see [the README](../README.md) and ./schemas/").empty());
  EXPECT_EQ(outside_references(kRoot / "results" / "paper" / "README.md",
                               "values of ../shared/docs/scenes.md.")
                .size(),
            1u);
  EXPECT_EQ(outside_references(file, "notes in ../../shared/docs/scenes.md").size(), 1u);
  EXPECT_EQ(outside_references(file,
                               "data from `/"
                               "work/shared/x.md`")
                .size(),
            1u);
  EXPECT_FALSE(outside_references(file, "line 1\n" + kRoot.string() + "/build/bin").empty());
  EXPECT_TRUE(outside_references(file, "reads /proc/cpuinfo via /usr/bin/env").empty());
}

}  // namespace
