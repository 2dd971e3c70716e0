// One input of the scene-reader fuzzer (tests/fuzz/scene_reader_fuzz.cpp) and of its
// regression replay (tests/fuzz/scene_reader_regression_test.cpp): the bytes are read
// as a scene file the way `beamcontact check` and `run` read one (TOML parse,
// validation, run options, limits) and, when the scene is valid and small, its contact
// formulation is built (broad-phase tree included). A SceneError is the clean
// rejection of bad input; anything else escaping (another exception, a crash, a
// sanitizer report) is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "benchmarks/harness/run_scene.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_factory.hpp"

namespace bc::fuzz {

enum class Outcome { accepted, rejected };

/// Scenes above this many elements are validated but their contact formulation is
/// not built (keeps one input fast; the limits themselves are checked in the reader).
inline constexpr std::size_t kMaxElementsToBuild = 2000;

inline Outcome read_scene_bytes(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Scene scene = parse_scene(text, "fuzz_input.toml");
    apply_run_options(scene, RunOptions{});
    if (scene.model.elements.size() <= kMaxElementsToBuild) {
      const std::unique_ptr<ContactFormulation> contact =
          make_contact_formulation(scene.model, scene.contact);
    }
    return Outcome::accepted;
  } catch (const SceneError&) {
    return Outcome::rejected;
  }
}

}  // namespace bc::fuzz
