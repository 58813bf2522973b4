// SPDX-License-Identifier: Apache-2.0
#pragma once
// A counting global operator new for the tests that assert "no allocation" (the real-time and
// 100 Hz paths): every allocation of the test binary is counted, in total and per thread;
// malloc/free underneath, as the default. Include it in exactly one source file per test
// executable (it defines the replacement functions).
//
// Usage:
//   const long long before = velbench::testing::Allocations();
//   ... code under test ...
//   EXPECT_EQ(velbench::testing::Allocations() - before, 0);

#include <atomic>
#include <cstdlib>
#include <new>

namespace velbench::testing {
inline std::atomic<long long> g_allocations{0};
inline thread_local long long t_allocations = 0;
inline long long Allocations() { return g_allocations.load(std::memory_order_relaxed); }
/// Allocations made by the calling thread.
inline long long ThreadAllocations() { return t_allocations; }
}  // namespace velbench::testing

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VELBENCH_COUNT_AT_MALLOC_HOOK 1
#endif
#endif
#ifdef VELBENCH_COUNT_AT_MALLOC_HOOK
// ThreadSanitizer (clang 14) defines operator new and delete itself, as strong symbols a
// replacement collides with at link time: count at the sanitizer's malloc hook instead, which
// sees every operator new (and every malloc, so it is the stricter count).
#include <sanitizer/allocator_interface.h>
namespace velbench::testing {
inline void CountAllocation(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++t_allocations;
}
inline void IgnoreFree(const volatile void*) {}
inline const int g_malloc_hook_installed = __sanitizer_install_malloc_and_free_hooks(CountAllocation, IgnoreFree);
}  // namespace velbench::testing
#else
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-declarations"
// GCC 12 inlines the deletes into callers and then reports free() of memory from "operator new"
// as a mismatch: it is this very operator new, which takes the memory from malloc.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  velbench::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++velbench::testing::t_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
#endif
