// SPDX-License-Identifier: Apache-2.0
#pragma once
// A sequence lock for one writer that must never wait (the real-time thread) and any number of
// readers that may retry (monitoring threads): the writer publishes a snapshot with two counter
// increments and a copy, no lock, no system call; a reader copies until it gets a snapshot no
// write overlapped. T must be trivially copyable; it is stored as relaxed atomic 64-bit words, so
// the overlapping copy is not a data race (Boehm, "Can seqlocks get along with programming
// language memory models?", 2012) and ThreadSanitizer stays quiet.
//
// Usage:
//   SeqLock<LoopStatistics> published;
//   RT thread:      published.Store(stats);        // wait-free
//   other thread:   LoopStatistics s = published.Load();

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <type_traits>

namespace velbench::rt {

template <class T>
class SeqLock {
  static_assert(std::is_trivially_copyable_v<T>, "SeqLock<T>: T must be trivially copyable");
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  SeqLock() { Store(T{}); }

  /// Single writer only.
  void Store(const T& value) {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: write in progress
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Any thread; retries while a write overlaps (the writer is never blocked by readers).
  T Load() const {
    std::array<std::uint64_t, kWords> words{};
    for (;;) {
      const std::uint64_t s0 = seq_.load(std::memory_order_acquire);
      if ((s0 & 1) == 0) {
        for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_relaxed);
        std::atomic_thread_fence(std::memory_order_acquire);
        if (seq_.load(std::memory_order_relaxed) == s0) break;
      }
      std::this_thread::yield();
    }
    T value{};
    std::memcpy(static_cast<void*>(&value), words.data(), sizeof(T));
    return value;
  }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace velbench::rt
