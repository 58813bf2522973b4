// SPDX-License-Identifier: Apache-2.0
#pragma once
// The number of fixed steps of a run, checked: a duration that is not finite, negative, or so
// long that the count would overflow (or exceed kMaxSteps) is an error naming the run, not a
// wrapped "-9223372036854775808 steps".
//
// Usage:
//   const long long steps = core::StepCount(cycle.duration_s(), h, "street model on '" + cycle.name + "'");

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace velbench::core {

/// 1e15 steps: 3 years of a 10 kHz loop, 30,000 years at the street model's 1 ms.
inline constexpr double kMaxSteps = 1e15;

inline long long StepCount(double duration_s, double step_s, const std::string& what) {
  const double n = std::floor(duration_s / step_s + 1e-9);
  if (!std::isfinite(duration_s) || !(duration_s >= 0.0) || !(step_s > 0.0) || !(n <= kMaxSteps)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": a duration of %.6g s at a step of %.6g s gives %.6g steps (at most 1e15)",
                  duration_s, step_s, n);
    throw std::invalid_argument(what + buf);
  }
  return static_cast<long long>(n);
}

/// Throws std::invalid_argument when a run's per-step buffers (`bytes`) exceed half of this
/// machine's physical memory, naming the run: a clear error instead of std::bad_alloc.
inline void RequireFitsInMemory(double bytes, const std::string& what) {
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (physical > 0.0 && bytes > 0.5 * physical) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  ": its per-step buffers need %.3g GB, more than half of this machine's %.3g GB; shorten the run",
                  bytes / 1e9, physical / 1e9);
    throw std::invalid_argument(what + buf);
  }
}

}  // namespace velbench::core
