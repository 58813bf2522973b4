// SPDX-License-Identifier: Apache-2.0
#pragma once
// A cooperative stop request for long runs: the CLI's SIGINT/SIGTERM handler sets it, the run
// loops poll it (a relaxed atomic load, cheap enough for every step) and end early with complete
// output and a summary marked as interrupted.
//
// Usage:
//   core::StopFlag stop;                      // lock-free, async-signal-safe to set
//   options.stop = &stop;                     // the run checks stop->requested()

#include <atomic>

namespace velbench::core {

class StopFlag {
 public:
  void Request() { flag_.store(true, std::memory_order_relaxed); }
  bool requested() const { return flag_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> flag_{false};
  static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag must be safe to set from a signal handler");
};

}  // namespace velbench::core
