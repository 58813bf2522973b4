// SPDX-License-Identifier: Apache-2.0
#pragma once
// A bounded lock-free queue for exactly one producer thread and one consumer thread: how the
// real-time loop hands data to the threads around it (CAN reception in, LCM publishing out)
// without locks, system calls or allocation. Capacity is a power of two, fixed at compile time;
// storage is inline (allocate the queue before the loop starts). Push fails when full (the
// caller counts the drop), Pop fails when empty. T must be trivially copyable.
//
// Usage:
//   SpscQueue<Sample, 4096> q;                 // shared by the two threads
//   producer:  if (!q.TryPush(s)) ++dropped;
//   consumer:  Sample s; while (q.TryPop(s)) Publish(s);

#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>

namespace velbench::core {

template <class T, std::size_t Capacity>
class SpscQueue {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "T must be trivially copyable");

 public:
  bool TryPush(const T& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == Capacity) return false;
    }
    slots_[head & (Capacity - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  bool TryPop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Approximate (the other thread may be moving): for statistics only.
  std::size_t size() const { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  // Producer and consumer indices on their own cache lines, each with the side's cached copy of
  // the other index (fewer cross-core loads).
  alignas(64) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;
  alignas(64) std::array<T, Capacity> slots_{};
};

}  // namespace velbench::core
