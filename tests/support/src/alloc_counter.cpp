// Interposes the C heap entry points and counts calls per thread while an
// AllocationCounter is alive. glibc exports __libc_* aliases of its allocator, which the
// hooks forward to, so no dlsym (which itself allocates) is needed.
#include "legd/testing/alloc_counter.hpp"

#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}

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
