// SPDX-License-Identifier: Apache-2.0
#pragma once
// Subnormal numbers flushed to zero for the scope of a fixed-step loop (FTZ + DAZ on x86-64, FZ
// on AArch64; elsewhere nothing changes).
//
// Why: states that decay geometrically towards zero end up subnormal (below 2.2e-308), and on x86
// every operation that reads or makes one takes a microcode assist of ~100 cycles. A braked
// wheel at standstill does exactly that: on WLTC 3b the street model's standstill wheel speed
// settles at 4.9e-324, and the level-2 bench replay, whose 10 kHz loop reads it in every step,
// spent 0.45 s of its 1.6 s on subnormals (docs/PERFORMANCE.md). For the real-time loop the
// same assists are latency at every stop. Flushing changes nothing physical (a value below
// 2.2e-308 becomes 0); real-time audio and control code does the same.
//
// Usage:
//   {
//     core::ScopedFlushDenormals flush;   // until the end of the scope, on this thread
//     for (...) Step();
//   }                                     // the caller's floating-point mode is restored

#include <cstdint>

#if defined(__x86_64__) || defined(__SSE2__)
#define VELBENCH_FLUSH_MXCSR 1
#include <pmmintrin.h>  // _MM_DENORMALS_ZERO_ON (and, via xmmintrin.h, _MM_FLUSH_ZERO_ON)
#elif defined(__aarch64__)
#define VELBENCH_FLUSH_FPCR 1
#endif

namespace velbench::core {

class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals() {
#if defined(VELBENCH_FLUSH_MXCSR)
    saved_ = _mm_getcsr();
    _mm_setcsr(static_cast<unsigned>(saved_) | _MM_FLUSH_ZERO_ON | _MM_DENORMALS_ZERO_ON);
#elif defined(VELBENCH_FLUSH_FPCR)
    std::uint64_t fpcr;
    __asm__ __volatile__("mrs %0, fpcr" : "=r"(fpcr));
    saved_ = fpcr;
    fpcr |= kFlushToZeroAArch64;
    __asm__ __volatile__("msr fpcr, %0" : : "r"(fpcr));
#endif
  }
  ~ScopedFlushDenormals() {
#if defined(VELBENCH_FLUSH_MXCSR)
    _mm_setcsr(static_cast<unsigned>(saved_));
#elif defined(VELBENCH_FLUSH_FPCR)
    const std::uint64_t fpcr = saved_;
    __asm__ __volatile__("msr fpcr, %0" : : "r"(fpcr));
#endif
  }
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

  /// Whether this build can flush (false: the guard does nothing on this architecture).
#if defined(VELBENCH_FLUSH_MXCSR) || defined(VELBENCH_FLUSH_FPCR)
  static constexpr bool kSupported = true;
#else
  static constexpr bool kSupported = false;
#endif

 private:
  static constexpr std::uint64_t kFlushToZeroAArch64 = 1u << 24;  // FPCR.FZ
  std::uint64_t saved_ = 0;
};

}  // namespace velbench::core
