// SPDX-License-Identifier: Apache-2.0
#include "velbench/run_verdict.hpp"

#include <cstdio>

namespace velbench::app {

void PrintVerdict(const RunVerdict& v) {
  for (const auto& reason : v.invalid_reasons) std::fprintf(stderr, "velbench: RESULTS INVALID: %s\n", reason.c_str());
  if (!v.valid()) {
    std::fprintf(stderr, "velbench: the figures above must not be used (exit %d; docs/exit-codes.md)\n", v.exit_code());
  }
  if (v.events.tripped) {
    std::fprintf(stderr,
                 "velbench: SAFETY TRIP: %s; the bench was in its safe state from the trip on, so the figures do not "
                 "describe the maneuver (exit %d)\n",
                 v.events.trip_reason.c_str(), v.exit_code());
  }
}

}  // namespace velbench::app
