// Counts heap allocations per thread while an AllocationCounter is alive.
//
// Normal builds interpose the C heap entry points: glibc exports __libc_* aliases of its
// allocator, which the hooks forward to, so no dlsym (which itself allocates) is needed.
//
// Sanitizer builds (LEGD_SANITIZE) must not: ASan and TSan replace malloc *and* operator
// new with their own allocator, and an executable that defines malloc takes malloc away
// from them while operator new still goes to theirs, which this interposer then never
// sees (every "zero allocations" test would pass whatever the code did). There the
// sanitizer's own hooks count instead: __sanitizer_install_malloc_and_free_hooks, called
// for every allocation of its allocator, operator new included.
#include "legd/testing/alloc_counter.hpp"

#include <cerrno>
#include <cstddef>

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LEGD_ALLOC_COUNTER_HOOKS 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LEGD_ALLOC_COUNTER_HOOKS 1
#endif

#if defined(LEGD_ALLOC_COUNTER_HOOKS)
#include <sanitizer/allocator_interface.h>
#else
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}
#endif

namespace {

struct ThreadCounts {
  int depth = 0;
  std::size_t allocations = 0;
  std::size_t deallocations = 0;
};

// initial-exec: no lazy TLS allocation on first touch (which would recurse into malloc).
__attribute__((tls_model("initial-exec"))) thread_local ThreadCounts counts;

inline void count_allocation() {
  if (counts.depth > 0) ++counts.allocations;
}

}  // namespace

#if defined(LEGD_ALLOC_COUNTER_HOOKS)

namespace {
void on_malloc(const volatile void* /*ptr*/, std::size_t /*size*/) { count_allocation(); }
void on_free(const volatile void* ptr) {
  if (ptr != nullptr && counts.depth > 0) ++counts.deallocations;
}
// Installed before main (the counter is only used from tests' bodies).
[[maybe_unused]] const int installed = __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);
}  // namespace

#else

extern "C" {

__attribute__((visibility("default"))) void* malloc(std::size_t size) {
  count_allocation();
  return __libc_malloc(size);
}

__attribute__((visibility("default"))) void* calloc(std::size_t n, std::size_t size) {
  count_allocation();
  return __libc_calloc(n, size);
}

__attribute__((visibility("default"))) void* realloc(void* ptr, std::size_t size) {
  count_allocation();
  return __libc_realloc(ptr, size);
}

__attribute__((visibility("default"))) void* memalign(std::size_t alignment, std::size_t size) {
  count_allocation();
  return __libc_memalign(alignment, size);
}

__attribute__((visibility("default"))) void* aligned_alloc(std::size_t alignment,
                                                           std::size_t size) {
  count_allocation();
  return __libc_memalign(alignment, size);
}

__attribute__((visibility("default"))) int posix_memalign(void** out, std::size_t alignment,
                                                          std::size_t size) {
  count_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

__attribute__((visibility("default"))) void free(void* ptr) {
  if (ptr != nullptr && counts.depth > 0) ++counts.deallocations;
  __libc_free(ptr);
}

}  // extern "C"

#endif  // LEGD_ALLOC_COUNTER_HOOKS

namespace legd::testing {

AllocationCounter::AllocationCounter()
    : start_allocations_(counts.allocations), start_deallocations_(counts.deallocations) {
  ++counts.depth;
}

AllocationCounter::~AllocationCounter() { --counts.depth; }

std::size_t AllocationCounter::allocations() const {
  return counts.allocations - start_allocations_;
}

std::size_t AllocationCounter::deallocations() const {
  return counts.deallocations - start_deallocations_;
}

}  // namespace legd::testing
