// Lock-free single-producer / single-consumer ring of fixed capacity: the
// cycle pushes, a logger thread pops. Pushing never blocks or allocates; a
// full ring drops the item and counts it.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>

namespace lindelta::rt {

template <typename T>
class SpscRing {
 public:
  // capacity is rounded up to a power of two; allocated here, once.
  explicit SpscRing(std::size_t capacity) {
    std::size_t n = 1;
    while (n < capacity) n <<= 1;
    if (n < 2) n = 2;
    mask_ = n - 1;
    slots_ = std::make_unique<T[]>(n);
  }

  std::size_t capacity() const noexcept { return mask_ + 1; }

  // Producer side.
  bool try_push(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) > mask_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side.
  bool try_pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::size_t kLine = 64;
  std::size_t mask_ = 0;
  std::unique_ptr<T[]> slots_;
  alignas(kLine) std::atomic<std::size_t> head_{0};
  alignas(kLine) std::atomic<std::size_t> tail_{0};
  alignas(kLine) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace lindelta::rt
