// SPDX-License-Identifier: Apache-2.0
#pragma once
// CLOCK_MONOTONIC, the one wall clock of everything that measures or paces real time: the CAN
// buses' receive times and senders (can/), the real-time loop's deadlines (rt/), the drives'
// link and its time stamps (drive/). Inline: one clock_gettime or clock_nanosleep each, no
// allocation, fit for the 10 kHz loop.
//
// Usage:
//   const double t0 = core::MonotonicSeconds();
//   core::SleepUntil(t0 + 0.5);                    // absolute; a signal does not cut it short
//   const std::int64_t deadline_ns = core::MonotonicNanos() + 100'000;
//   core::SleepUntilNanos(deadline_ns);            // the rt loop's period
//   frame.t_us = core::MonotonicMicros();          // the drives' process image time stamps

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <ctime>

namespace velbench::core {

inline constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

inline timespec MonotonicTimespec() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts;
}

/// CLOCK_MONOTONIC in seconds.
inline double MonotonicSeconds() {
  const timespec ts = MonotonicTimespec();
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

/// CLOCK_MONOTONIC in whole microseconds (truncated).
inline std::int64_t MonotonicMicros() {
  const timespec ts = MonotonicTimespec();
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

/// CLOCK_MONOTONIC in nanoseconds.
inline std::int64_t MonotonicNanos() {
  const timespec ts = MonotonicTimespec();
  return std::int64_t{ts.tv_sec} * kNanosPerSecond + ts.tv_nsec;
}

/// Sleeps until CLOCK_MONOTONIC reaches `until` (absolute); a time already past returns at once,
/// a signal interrupting the sleep sleeps again to the same instant.
inline void SleepUntil(const timespec& until) {
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
  }
}

/// SleepUntil in MonotonicNanos' count.
inline void SleepUntilNanos(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNanosPerSecond);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNanosPerSecond);
  SleepUntil(ts);
}

/// SleepUntil in MonotonicSeconds' count.
inline void SleepUntil(double until_s) {
  timespec ts{};
  const double whole = std::floor(until_s);
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>((until_s - whole) * 1e9);
  if (ts.tv_nsec >= kNanosPerSecond) ts.tv_nsec = kNanosPerSecond - 1;
  SleepUntil(ts);
}

}  // namespace velbench::core
