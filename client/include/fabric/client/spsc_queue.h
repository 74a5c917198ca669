// Bounded lock-free single-producer single-consumer ring (the haptic thread produces, the
// recorder consumes). Push never waits: when the ring is full it returns false and the caller
// counts the loss. Storage is allocated once, in the constructor.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>

namespace fabric::client {

template <typename T>
class SpscQueue {
 public:
  // `capacity` is rounded up to a power of two.
  explicit SpscQueue(std::size_t capacity) {
    std::size_t c = 2;
    while (c < capacity) c *= 2;
    mask_ = c - 1;
    slots_ = std::make_unique<T[]>(c);
  }

  bool Push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) > mask_) return false;  // full
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  bool Pop(T& value) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;  // empty
    value = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const { return mask_ + 1; }

 private:
  std::unique_ptr<T[]> slots_;
  std::size_t mask_ = 0;
  // producer and consumer indices on their own cache lines, so they do not false-share
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace fabric::client
