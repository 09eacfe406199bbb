// Counts every heap allocation in the process: every operator new (plain,
// array, aligned, nothrow) and the malloc family (malloc, calloc, realloc,
// posix_memalign, aligned_alloc, memalign, valloc) are replaced in
// count_allocations.cpp. Link the lindelta_count_allocations object library
// into the allocation tests only (never with a sanitizer).
#pragma once
#include <cstddef>

namespace lindelta::test {

// Allocations made since the process started (all threads).
std::size_t allocation_count() noexcept;
// Allocations made by the calling thread (e.g. the cycle, not a logger thread).
std::size_t thread_allocation_count() noexcept;

// Allocations made while the object was alive (all threads).
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(allocation_count()) {}
  std::size_t count() const noexcept { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

// Allocations made by this thread while the object was alive.
class ThreadAllocationScope {
 public:
  ThreadAllocationScope() noexcept : start_(thread_allocation_count()) {}
  std::size_t count() const noexcept { return thread_allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace lindelta::test
