// SPDX-License-Identifier: Apache-2.0
#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/simulated_bench.hpp"

#include <algorithm>
#include <cmath>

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

MeasurementRange::Bad MeasurementRange::Clamp(BenchMeasurements& m) const {
  Bad first;
  for (int i = 0; i < 2; ++i) {
    SideMeasurement& s = m.side[static_cast<std::size_t>(i)];
    const struct {
      double* value;
      double limit;
      const char* name;
    } fields[] = {{&s.encoder_speed_rad_s, max_abs_speed_rad_s, "encoder_speed_rad_s"},
                  {&s.machine_speed_rad_s, max_abs_speed_rad_s, "machine_speed_rad_s"},
                  {&s.hub_speed_rad_s, max_abs_speed_rad_s, "hub_speed_rad_s"},
                  {&s.side_shaft_speed_rad_s, max_abs_speed_rad_s, "side_shaft_speed_rad_s"},
                  {&s.hub_moment_nm, max_abs_moment_nm, "hub_moment_nm"},
                  {&s.machine_moment_nm, max_abs_moment_nm, "machine_moment_nm"}};
    for (const auto& f : fields) {
      const double v = *f.value;
      if (std::abs(v) <= f.limit) continue;
      if (first.side < 0) first = {i, f.name, v};
      *f.value = std::isnan(v) ? 0.0 : std::clamp(v, -f.limit, f.limit);
    }
  }
  return first;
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
