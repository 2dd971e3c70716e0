// libFuzzer target of the scene reader (built with -DBEAMCONTACT_FUZZ=ON and clang;
// run by scripts/fuzz_scene_reader.sh): every input goes through
// bc::fuzz::read_scene_bytes, which must either accept it or reject it with a
// SceneError. Any other exception, crash or sanitizer report is a finding; save the
// input under tests/fuzz/regressions/ so that the regression test replays it.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/scene_reader_entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bc::fuzz::read_scene_bytes(data, size);
  return 0;
}
