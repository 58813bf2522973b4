// SPDX-License-Identifier: Apache-2.0
#pragma once
// Default LCM channel names for velbench telemetry (types in lcmtypes/velbench/*.lcm).
//
//   velbench::bench_state_t        on kStateChannel      ("VELBENCH_STATE")
//   velbench::energy_state_t       on kEnergyChannel     ("VELBENCH_ENERGY")
//   velbench::bench_status_t       on kStatusChannel     ("VELBENCH_STATUS")
//   velbench::controller_status_t  on kControllerChannel ("VELBENCH_CONTROLLER")
//   velbench::can_inputs_t         on kCanInputsChannel  ("VELBENCH_CAN_INPUTS")
//   velbench::loop_stats_t         on kLoopStatsChannel  ("VELBENCH_LOOP_STATS")
//   velbench::run_summary_t        on kSummaryChannel    ("VELBENCH_SUMMARY")
//   velbench::bench_command_ack_t  on kCommandAckChannel ("VELBENCH_COMMAND_ACK")
//   velbench::bench_command_t      on kCommandChannel    ("VELBENCH_COMMAND", operator -> daemon)
//
// Every type carries `seq`, a per-channel sequence number (0, 1, 2, ...), so a subscriber can
// count lost messages per channel. rt::LcmPublisher can prefix all names (several benches on one
// network).

namespace velbench::io {

inline constexpr const char* kStateChannel = "VELBENCH_STATE";
inline constexpr const char* kEnergyChannel = "VELBENCH_ENERGY";
inline constexpr const char* kStatusChannel = "VELBENCH_STATUS";
inline constexpr const char* kControllerChannel = "VELBENCH_CONTROLLER";
inline constexpr const char* kCanInputsChannel = "VELBENCH_CAN_INPUTS";
inline constexpr const char* kLoopStatsChannel = "VELBENCH_LOOP_STATS";
inline constexpr const char* kSummaryChannel = "VELBENCH_SUMMARY";
inline constexpr const char* kCommandAckChannel = "VELBENCH_COMMAND_ACK";
inline constexpr const char* kCommandChannel = "VELBENCH_COMMAND";

}  // namespace velbench::io
