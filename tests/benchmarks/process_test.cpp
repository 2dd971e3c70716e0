// The harness's process helpers (benchmarks/harness/process.hpp): a process's own
// peak resident memory grows by what it touches, and a child's is its own.
#include "benchmarks/harness/process.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace bc {
namespace {

TEST(ProcessTest, OwnPeakResidentMemoryCountsTouchedPages) {
  const long before = own_peak_rss_kb();
  ASSERT_GT(before, 0);
  constexpr std::size_t kBytes = 96u << 20;  // 96 MiB, every page written
  const std::unique_ptr<char[]> block(new char[kBytes]);
  volatile char* pages = block.get();
  for (std::size_t k = 0; k < kBytes; k += 4096) pages[k] = 1;
  const long after = own_peak_rss_kb();
  // The high-water mark rose by at least the block (less what was already resident).
  EXPECT_GE(after, before + (80L << 10)) << before << " -> " << after;
}

}  // namespace
}  // namespace bc
