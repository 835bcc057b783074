#pragma once
// Counts heap allocations made by the calling thread while a scope is alive.
//
// The test binary that links legd::test_support interposes malloc, calloc, realloc,
// aligned_alloc, posix_memalign and memalign (operator new and Eigen's aligned_malloc
// both end there), so nothing that reaches the C heap escapes the count. Counting is
// per thread and only inside an AllocationCounter scope; elsewhere the hooks cost one
// thread-local load.
//
// Not real-time safe itself only in the sense that it is test code; it never allocates.

#include <cstddef>

namespace legd::testing {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  /// Allocations (malloc family, including realloc) made by this thread in this scope.
  [[nodiscard]] std::size_t allocations() const;
  /// free() calls with a non-null pointer made by this thread in this scope.
  [[nodiscard]] std::size_t deallocations() const;

 private:
  std::size_t start_allocations_;
  std::size_t start_deallocations_;
};

}  // namespace legd::testing
