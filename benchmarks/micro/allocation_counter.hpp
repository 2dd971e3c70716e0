// Heap allocations counted in the micro-benchmark binary (allocation_counter.cpp):
// every call of a global operator new and, on glibc without sanitizers, every direct
// call of malloc, calloc, realloc, aligned_alloc, memalign or posix_memalign (Eigen's
// dynamic matrices allocate through malloc, not operator new). Each allocation is
// counted once. A benchmark reads the count before and after its timed loop and
// reports the difference per evaluation (allocations_per_evaluation()).
#pragma once

#include <cstdint>

#include <benchmark/benchmark.h>

namespace bc {

/// Whether the binary counts allocations (false in sanitizer builds, whose runtimes
/// own the allocator).
bool allocations_counted();

/// Heap allocations since the program started (0 when not counted).
std::uint64_t heap_allocations();

/// Counts the allocations of a benchmark's timed loop: construct right before it,
/// report() right after it.
class AllocationProbe {
 public:
  AllocationProbe() : start_(heap_allocations()) {}
  /// Sets the counter "allocs_per_eval" (allocations per iteration; −1 when not counted).
  void report(benchmark::State& state) const;

 private:
  std::uint64_t start_;
};

}  // namespace bc
