// Counts heap allocations made by the current thread, so tests can prove a per-frame path
// does not allocate after warm-up. Linked into every test binary through reachlab_test_support.
#pragma once

#include <cstddef>

namespace reachlab::test {

// Allocations (operator new of any form) made by this thread while a scope is alive.
class AllocationScope {
 public:
  AllocationScope();
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  std::size_t count() const;

 private:
  std::size_t start_;
  bool was_counting_;
};

}  // namespace reachlab::test
