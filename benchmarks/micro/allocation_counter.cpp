// Replaces the global operator new/delete (and, on glibc without sanitizers, the malloc
// family) of the micro-benchmark binary to count heap allocations; see
// allocation_counter.hpp.
#include "benchmarks/micro/allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>

// Sanitizers replace malloc themselves: GCC says so with __SANITIZE_*__, clang 14 only
// through __has_feature.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define BC_UNDER_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(BC_UNDER_SANITIZER)
#define BC_COUNT_ALLOCATIONS 0
#else
#define BC_COUNT_ALLOCATIONS 1
#endif

#if BC_COUNT_ALLOCATIONS && defined(__GLIBC__)
#define BC_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);
}
#else
#define BC_COUNT_MALLOC 0
#endif

namespace bc {
namespace {

constinit std::atomic<std::uint64_t> g_allocations{0};

inline void count_one() { g_allocations.fetch_add(1, std::memory_order_relaxed); }

#if BC_COUNT_ALLOCATIONS
// The allocator under operator new, counted once.
void* raw_allocate(std::size_t size) {
  count_one();
#if BC_COUNT_MALLOC
  return __libc_malloc(size == 0 ? 1 : size);
#else
  return std::malloc(size == 0 ? 1 : size);
#endif
}

void* raw_allocate_aligned(std::size_t size, std::size_t alignment) {
  count_one();
  if (alignment < sizeof(void*)) alignment = sizeof(void*);
#if BC_COUNT_MALLOC
  return __libc_memalign(alignment, size == 0 ? 1 : size);
#else
  return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
#endif
}

void raw_free(void* pointer) {
#if BC_COUNT_MALLOC
  __libc_free(pointer);
#else
  std::free(pointer);
#endif
}

void* allocate_or_throw(std::size_t size) {
  for (;;) {
    if (void* pointer = raw_allocate(size)) return pointer;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void* allocate_aligned_or_throw(std::size_t size, std::size_t alignment) {
  for (;;) {
    if (void* pointer = raw_allocate_aligned(size, alignment)) return pointer;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}
#endif

}  // namespace

bool allocations_counted() { return BC_COUNT_ALLOCATIONS != 0; }

std::uint64_t heap_allocations() { return g_allocations.load(std::memory_order_relaxed); }

void AllocationProbe::report(benchmark::State& state) const {
  const double iterations = static_cast<double>(state.iterations());
  state.counters["allocs_per_eval"] =
      allocations_counted() && iterations > 0.0
          ? static_cast<double>(heap_allocations() - start_) / iterations
          : -1.0;
}

}  // namespace bc

#if BC_COUNT_ALLOCATIONS

void* operator new(std::size_t size) { return bc::allocate_or_throw(size); }
void* operator new[](std::size_t size) { return bc::allocate_or_throw(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return bc::raw_allocate(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return bc::raw_allocate(size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return bc::allocate_aligned_or_throw(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return bc::allocate_aligned_or_throw(size, static_cast<std::size_t>(alignment));
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return bc::raw_allocate_aligned(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return bc::raw_allocate_aligned(size, static_cast<std::size_t>(alignment));
}

void operator delete(void* pointer) noexcept { bc::raw_free(pointer); }
void operator delete[](void* pointer) noexcept { bc::raw_free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { bc::raw_free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { bc::raw_free(pointer); }
void operator delete(void* pointer, const std::nothrow_t&) noexcept { bc::raw_free(pointer); }
void operator delete[](void* pointer, const std::nothrow_t&) noexcept { bc::raw_free(pointer); }
void operator delete(void* pointer, std::align_val_t) noexcept { bc::raw_free(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { bc::raw_free(pointer); }
void operator delete(void* pointer, std::size_t, std::align_val_t) noexcept {
  bc::raw_free(pointer);
}
void operator delete[](void* pointer, std::size_t, std::align_val_t) noexcept {
  bc::raw_free(pointer);
}
void operator delete(void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  bc::raw_free(pointer);
}
void operator delete[](void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  bc::raw_free(pointer);
}

#endif

#if BC_COUNT_MALLOC

// The malloc family of the whole process (glibc lets the executable interpose it); each
// call forwards to glibc's own allocator.
extern "C" {
void* malloc(std::size_t size) noexcept {
  bc::count_one();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  bc::count_one();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  bc::count_one();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) noexcept { __libc_free(pointer); }
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  bc::count_one();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  bc::count_one();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  bc::count_one();
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr && size != 0) return ENOMEM;
  *out = pointer;
  return 0;
}
}

#endif
