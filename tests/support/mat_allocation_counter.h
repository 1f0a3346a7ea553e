// Counts cv::Mat buffer allocations on every thread: OpenCV's buffers do not go through
// operator new, so the AllocationScope of allocation_counter.h cannot see them.
#pragma once

#include <atomic>
#include <opencv2/core.hpp>

namespace reachlab::test {

// Forwards to OpenCV's standard allocator and counts buffer allocations (any thread).
class CountingMatAllocator final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    if (!data) ++count;  // data given: a header on user memory, nothing allocated
    cv::UMatData* u = std_->allocate(dims, sizes, type, data, step, flags, usage);
    if (u) u->currAllocator = this;  // deallocate comes back here, then goes to std_
    return u;
  }
  bool allocate(cv::UMatData* data, cv::AccessFlag flags, cv::UMatUsageFlags usage) const override {
    return std_->allocate(data, flags, usage);
  }
  void deallocate(cv::UMatData* data) const override {
    if (data) data->currAllocator = std_;
    std_->deallocate(data);
  }
  mutable std::atomic<long> count{0};

 private:
  cv::MatAllocator* std_ = cv::Mat::getStdAllocator();
};

// Installs a process-wide counting allocator for the scope's lifetime. The allocator itself
// is never destroyed: a Mat OpenCV caches past the test may still name it.
class ScopedMatAllocationCounter {
 public:
  ScopedMatAllocationCounter() : previous_(cv::Mat::getDefaultAllocator()) {
    cv::Mat::setDefaultAllocator(&allocator());
  }
  ~ScopedMatAllocationCounter() { cv::Mat::setDefaultAllocator(previous_); }
  ScopedMatAllocationCounter(const ScopedMatAllocationCounter&) = delete;
  ScopedMatAllocationCounter& operator=(const ScopedMatAllocationCounter&) = delete;
  long count() const { return allocator().count.load(); }

 private:
  static CountingMatAllocator& allocator() {
    static CountingMatAllocator& a = *new CountingMatAllocator;
    return a;
  }
  cv::MatAllocator* previous_;
};

}  // namespace reachlab::test
