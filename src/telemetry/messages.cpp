// SPDX-License-Identifier: Apache-2.0
#include "velbench/telemetry/messages.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "velbench/bench_state_t.hpp"
#include "velbench/bench_status_t.hpp"
#include "velbench/can_inputs_t.hpp"
#include "velbench/controller_status_t.hpp"
#include "velbench/energy_state_t.hpp"
#include "velbench/io/lcm_channels.hpp"
#include "velbench/loop_stats_t.hpp"
#include "velbench/run_summary_t.hpp"
#include "velbench/bench_command_ack_t.hpp"
#include "velbench/version.hpp"

namespace velbench::telemetry {
namespace {

template <class Lcm>
void SetLatencies(Lcm& m, const LoopLatencies& l) {
  m.wakeup_p50_us = l.wakeup_p50_us;
  m.wakeup_p99_us = l.wakeup_p99_us;
  m.wakeup_p999_us = l.wakeup_p999_us;
  m.wakeup_max_us = l.wakeup_max_us;
  m.compute_p50_us = l.compute_p50_us;
  m.compute_p99_us = l.compute_p99_us;
  m.compute_p999_us = l.compute_p999_us;
  m.compute_max_us = l.compute_max_us;
}

}  // namespace

velbench::loop_stats_t ToLcm(const LoopStats& x) {
  velbench::loop_stats_t m{};
  m.utime = x.utime;
  m.steps = x.steps;
  m.overruns = x.overruns;
  SetLatencies(m, x.latency);
  m.lcm_dropped = x.lcm_dropped;
  return m;
}

velbench::run_summary_t ToLcm(const RunSummary& x) {
  velbench::run_summary_t m{};
  m.utime = x.utime;
  m.duration_s = x.duration_s;
  m.steps = x.steps;
  m.overruns = x.overruns;
  m.exit_reason = std::string(x.exit_reason.view());
  m.energy_j = x.energy_j;
  m.speed_rmse_rad_s[0] = x.speed_rmse_rad_s[0];
  m.speed_rmse_rad_s[1] = x.speed_rmse_rad_s[1];
  m.drive_moment_rmse_nm = x.drive_moment_rmse_nm;
  SetLatencies(m, x.latency);
  m.lcm_dropped = x.lcm_dropped;
  m.version = kVersion;  // constant: not carried through the loop's queue
  return m;
}

velbench::bench_state_t ToLcm(const BenchState& x) {
  velbench::bench_state_t m{};
  m.utime = x.utime;
  m.step = x.step;
  for (int i = 0; i < 2; ++i) {
    m.omega_ref_rad_s[i] = x.omega_ref_rad_s[i];
    m.omega_hub_rad_s[i] = x.omega_hub_rad_s[i];
    m.omega_machine_rad_s[i] = x.omega_machine_rad_s[i];
    m.machine_moment_nm[i] = x.machine_moment_nm[i];
    m.hub_moment_nm[i] = x.hub_moment_nm[i];
  }
  m.drive_moment_ref_nm = x.drive_moment_ref_nm;
  m.drive_moment_nm = x.drive_moment_nm;
  m.brake_moment_nm = x.brake_moment_nm;
  m.vehicle_speed_m_s = x.vehicle_speed_m_s;
  m.pedal = x.pedal;
  return m;
}

velbench::energy_state_t ToLcm(const EnergyState& x) {
  velbench::energy_state_t m{};
  m.utime = x.utime;
  m.soc = x.soc;
  m.battery_voltage_v = x.battery_voltage_v;
  m.battery_current_a = x.battery_current_a;
  m.battery_power_w = x.battery_power_w;
  m.energy_j = x.energy_j;
  m.mech_power_w = x.mech_power_w;
  m.distance_m = x.distance_m;
  return m;
}

velbench::bench_status_t ToLcm(const BenchStatus& x) {
  velbench::bench_status_t m{};
  m.utime = x.utime;
  m.state = x.state;
  m.message = std::string(x.message.view());
  m.malformed_frames = x.malformed_frames;
  m.overruns = x.overruns;
  m.lifecycle = x.lifecycle;
  m.trip_reason = std::string(x.trip_reason.view());
  m.maneuver = std::string(x.maneuver.view());
  m.maneuver_index = x.maneuver_index;
  m.maneuver_time_s = x.maneuver_time_s;
  m.maneuver_duration_s = x.maneuver_duration_s;
  m.progress = x.progress;
  m.commands_accepted = x.commands_accepted;
  m.commands_rejected = x.commands_rejected;
  m.commands_malformed = x.commands_malformed;
  m.heartbeat_period_s = x.heartbeat_period_s;
  return m;
}

velbench::bench_command_ack_t ToLcm(const CommandAck& x) {
  velbench::bench_command_ack_t m{};
  m.utime = x.utime;
  m.request_id = x.request_id;
  m.command = x.command;
  m.accepted = x.accepted;
  m.reason = std::string(x.reason.view());
  m.lifecycle = x.lifecycle;
  m.maneuver_index = x.maneuver_index;
  return m;
}

velbench::controller_status_t ToLcm(const ControllerStatus& x) {
  velbench::controller_status_t m{};
  m.utime = x.utime;
  m.controller = x.controller;
  for (int i = 0; i < 2; ++i) {
    m.integrator_state[i] = x.integrator_state[i];
    m.observer_speed_rad_s[i] = x.observer_speed_rad_s[i];
    m.saturated[i] = x.saturated[i];
  }
  m.moment_integral_nms = x.moment_integral_nms;
  m.tripped = x.tripped;
  m.trip_reason = std::string(x.trip_reason.view());
  return m;
}

velbench::can_inputs_t ToLcm(const CanInputs& x) {
  velbench::can_inputs_t m{};
  m.utime = x.utime;
  m.accel_pedal_pct = x.accel_pedal_pct;
  m.brake_pressure_bar = x.brake_pressure_bar;
  m.motor_torque_req_nm = x.motor_torque_req_nm;
  m.motor_torque_act_nm = x.motor_torque_act_nm;
  m.motor_speed_rpm = x.motor_speed_rpm;
  m.vehicle_speed_kmh = x.vehicle_speed_kmh;
  for (int i = 0; i < 6; ++i) m.age_s[i] = x.age_s[i];
  m.frames = x.frames;
  m.malformed = x.malformed;
  m.out_of_range = x.out_of_range;
  m.watchdog_tripped = x.watchdog_tripped;
  return m;
}

void FixedText::Set(std::string_view text) noexcept {
  const std::size_t n = std::min(text.size(), kCapacity - 1);
  std::memcpy(data, text.data(), n);
  std::memset(data + n, 0, kCapacity - n);
}

std::string_view FixedText::view() const noexcept { return std::string_view(data, strnlen(data, kCapacity)); }

const char* DefaultChannelName(Channel c) {
  switch (c) {
    case Channel::kState:
      return io::kStateChannel;
    case Channel::kEnergy:
      return io::kEnergyChannel;
    case Channel::kStatus:
      return io::kStatusChannel;
    case Channel::kController:
      return io::kControllerChannel;
    case Channel::kCanInputs:
      return io::kCanInputsChannel;
    case Channel::kLoopStats:
      return io::kLoopStatsChannel;
    case Channel::kSummary:
      return io::kSummaryChannel;
    case Channel::kCommandAck:
      return io::kCommandAckChannel;
  }
  return "?";
}

}  // namespace velbench::telemetry
