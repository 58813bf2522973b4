// SPDX-License-Identifier: Apache-2.0
#include "loop_allocations.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long long> g_loop_allocations{0};
thread_local bool t_loop_thread = false;
}  // namespace

namespace velbench::app {
void MarkLoopThread() { t_loop_thread = true; }
long long LoopAllocations() { return g_loop_allocations.load(std::memory_order_relaxed); }
}  // namespace velbench::app

// The replacement allocation functions (the sized/aligned deletes forward to these).
void* operator new(std::size_t n) {
  if (t_loop_thread) g_loop_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
