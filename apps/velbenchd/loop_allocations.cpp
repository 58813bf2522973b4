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

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VELBENCH_COUNT_AT_MALLOC_HOOK 1
#endif
#endif
#ifdef VELBENCH_COUNT_AT_MALLOC_HOOK
// ThreadSanitizer (clang 14) defines operator new and delete itself, as strong symbols a
// replacement collides with: count at the sanitizer's malloc hook (every operator new and malloc).
#include <sanitizer/allocator_interface.h>
namespace {
void CountLoopAllocation(const volatile void*, std::size_t) {
  if (t_loop_thread) g_loop_allocations.fetch_add(1, std::memory_order_relaxed);
}
void IgnoreFree(const volatile void*) {}
const int g_malloc_hook_installed = __sanitizer_install_malloc_and_free_hooks(CountLoopAllocation, IgnoreFree);
}  // namespace
#else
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
#endif
