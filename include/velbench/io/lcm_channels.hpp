#pragma once
// Default LCM channel names for velbench telemetry (types in lcmtypes/velbench/*.lcm).
//
//   velbench::bench_state_t   on kStateChannel  ("VELBENCH_STATE")
//   velbench::energy_state_t  on kEnergyChannel ("VELBENCH_ENERGY")
//   velbench::bench_status_t  on kStatusChannel ("VELBENCH_STATUS")

namespace velbench::io {

inline constexpr const char* kStateChannel = "VELBENCH_STATE";
inline constexpr const char* kEnergyChannel = "VELBENCH_ENERGY";
inline constexpr const char* kStatusChannel = "VELBENCH_STATUS";

}  // namespace velbench::io
