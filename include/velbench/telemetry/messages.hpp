// SPDX-License-Identifier: Apache-2.0
#pragma once
// The bench's telemetry messages: one trivially copyable struct per lcm type (lcmtypes/velbench/
// *.lcm documents the fields), minus `seq`, and their one conversion to the lcm types (ToLcm).
// The daemon posts them through rt::LcmPublisher's lock-free queue; the replay's LCM recorder
// writes the same structs to its log, so a log from a replay and one from the daemon carry the
// same fields. telemetry/snapshot_messages.hpp fills them from the closed loop's snapshot.
//
// Usage:
//   BenchState b = ToBenchState(snapshot);          // telemetry/snapshot_messages.hpp
//   velbench::bench_state_t m = ToLcm(b);  m.seq = seq++;

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>
#include <variant>

namespace velbench {
class bench_state_t;
class energy_state_t;
class bench_status_t;
class controller_status_t;
class can_inputs_t;
class loop_stats_t;
class run_summary_t;
class bench_command_ack_t;
}  // namespace velbench

namespace velbench::telemetry {

/// A string in a trivially copyable message: at most 63 characters, NUL-terminated.
struct FixedText {
  static constexpr std::size_t kCapacity = 64;
  char data[kCapacity] = {};
  /// Copies and truncates to 63 characters; no allocation.
  void Set(std::string_view text) noexcept;
  std::string_view view() const noexcept;
};

// One struct per lcm type (lcmtypes/velbench/*.lcm documents the fields), minus `seq`.
struct BenchState {
  std::int64_t utime = 0, step = 0;
  std::array<double, 2> omega_ref_rad_s{}, omega_hub_rad_s{}, omega_machine_rad_s{};
  std::array<double, 2> machine_moment_nm{}, hub_moment_nm{};
  double drive_moment_ref_nm = 0.0, drive_moment_nm = 0.0, brake_moment_nm = 0.0;
  double vehicle_speed_m_s = 0.0, pedal = 0.0;
};
struct EnergyState {
  std::int64_t utime = 0;
  double soc = 0.0, battery_voltage_v = 0.0, battery_current_a = 0.0, battery_power_w = 0.0;
  double energy_j = 0.0, mech_power_w = 0.0, distance_m = 0.0;
};
struct BenchStatus {
  std::int64_t utime = 0;
  std::int8_t state = 0;  ///< bench_status_t::IDLE .. FINISHED
  FixedText message;
  std::int64_t malformed_frames = 0, overruns = 0;
  std::int8_t lifecycle = 0;  ///< bench_status_t::UNCONFIGURED .. ESTOP
  FixedText trip_reason, maneuver;
  std::int32_t maneuver_index = 0;
  double maneuver_time_s = 0.0, maneuver_duration_s = 0.0, progress = 0.0;
  std::int64_t commands_accepted = 0, commands_rejected = 0, commands_malformed = 0;
  double heartbeat_period_s = 0.0;
  /// Not published: the publisher opens the log prepared by LcmPublisher::PrepareManeuverLog
  /// before this message (kOpen) or closes it after it (kClose): a maneuver's log spans exactly
  /// its messages, from its first status to its last.
  enum class ManeuverLog : std::int8_t { kKeep, kOpen, kClose } maneuver_log = ManeuverLog::kKeep;
  std::int64_t maneuver_log_token = 0;  ///< kOpen: the token given to PrepareManeuverLog
};
struct ControllerStatus {
  std::int64_t utime = 0;
  std::int8_t controller = 0;  ///< controller_status_t::PI .. LQI_STAR
  std::array<double, 2> integrator_state{}, observer_speed_rad_s{};
  double moment_integral_nms = 0.0;
  std::array<bool, 2> saturated{};
  bool tripped = false;
  FixedText trip_reason;
};
struct CanInputs {
  std::int64_t utime = 0;
  double accel_pedal_pct = 0.0, brake_pressure_bar = 0.0, motor_torque_req_nm = 0.0;
  double motor_torque_act_nm = 0.0, motor_speed_rpm = 0.0, vehicle_speed_kmh = 0.0;
  std::array<double, 6> age_s{};
  std::int64_t frames = 0, malformed = 0, out_of_range = 0;
  bool watchdog_tripped = false;
};
/// The loop-statistics fields shared by loop_stats_t and run_summary_t [µs].
struct LoopLatencies {
  double wakeup_p50_us = 0.0, wakeup_p99_us = 0.0, wakeup_p999_us = 0.0, wakeup_max_us = 0.0;
  double compute_p50_us = 0.0, compute_p99_us = 0.0, compute_p999_us = 0.0, compute_max_us = 0.0;
};
struct LoopStats {
  std::int64_t utime = 0, steps = 0, overruns = 0;
  LoopLatencies latency;
  std::int64_t lcm_dropped = 0;
};
struct RunSummary {
  std::int64_t utime = 0;
  double duration_s = 0.0;
  std::int64_t steps = 0, overruns = 0;
  FixedText exit_reason;
  double energy_j = 0.0;
  std::array<double, 2> speed_rmse_rad_s{};
  double drive_moment_rmse_nm = 0.0;
  LoopLatencies latency;
  std::int64_t lcm_dropped = 0;
};
struct CommandAck {
  std::int64_t utime = 0, request_id = -1;
  std::int8_t command = -1;
  bool accepted = false;
  FixedText reason;
  std::int8_t lifecycle = 0;
  std::int32_t maneuver_index = 0;
};

/// The queue element; the alternative's index is its channel (Channel below).
using OutMessage =
    std::variant<BenchState, EnergyState, BenchStatus, ControllerStatus, CanInputs, LoopStats, RunSummary, CommandAck>;
static_assert(std::is_trivially_copyable_v<OutMessage>, "OutMessage goes through an SPSC queue by copy");

enum class Channel { kState, kEnergy, kStatus, kController, kCanInputs, kLoopStats, kSummary, kCommandAck };
inline constexpr std::size_t kChannelCount = std::variant_size_v<OutMessage>;
/// The lcm types of the message structs (seq left 0: the publisher sets it). Also used by the
/// replay's LCM recorder, so a log from a replay and one from the daemon carry the same fields.
velbench::bench_state_t ToLcm(const BenchState& x);
velbench::energy_state_t ToLcm(const EnergyState& x);
velbench::bench_status_t ToLcm(const BenchStatus& x);
velbench::controller_status_t ToLcm(const ControllerStatus& x);
velbench::can_inputs_t ToLcm(const CanInputs& x);
velbench::loop_stats_t ToLcm(const LoopStats& x);
/// run_summary_t.version is velbench::kVersion (a constant: not carried through the loop's queue).
velbench::run_summary_t ToLcm(const RunSummary& x);
velbench::bench_command_ack_t ToLcm(const CommandAck& x);

/// The default name (io/lcm_channels.hpp) of a channel, without prefix.
const char* DefaultChannelName(Channel c);

}  // namespace velbench::telemetry
