// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/simulated_bench.hpp"

namespace velbench::bench {

const char* ToString(HardwareState state) {
  switch (state) {
    case HardwareState::kUnconfigured:
      return "unconfigured";
    case HardwareState::kInactive:
      return "inactive";
    case HardwareState::kActive:
      return "active";
    case HardwareState::kError:
      return "error";
  }
  return "?";
}

bool SimulatedTwoWheelBench::Configure() {
  if (state_ == HardwareState::kActive) return false;
  state_ = HardwareState::kInactive;
  error_.clear();
  return true;
}

bool SimulatedTwoWheelBench::Activate() {
  if (state_ != HardwareState::kInactive) return false;
  state_ = HardwareState::kActive;
  return true;
}

void SimulatedTwoWheelBench::Deactivate() {
  if (state_ == HardwareState::kActive) state_ = HardwareState::kInactive;
}

}  // namespace velbench::bench
