// SPDX-License-Identifier: Apache-2.0
#include "velbench/telemetry/snapshot_messages.hpp"

#include <cmath>

namespace velbench::telemetry {

std::int64_t Microseconds(double t_s) { return std::llround(t_s * 1e6); }

BenchState ToBenchState(const loop::BenchSnapshot& s) {
  BenchState b;
  b.utime = Microseconds(s.t_s);
  b.step = s.step;
  b.omega_ref_rad_s = s.references.omega_ref_rad_s;
  for (std::size_t i = 0; i < 2; ++i) {
    b.omega_hub_rad_s[i] = s.measured.side[i].hub_speed_rad_s;
    b.omega_machine_rad_s[i] = s.measured.side[i].machine_speed_rad_s;
    b.hub_moment_nm[i] = s.measured.side[i].hub_moment_nm;
  }
  b.machine_moment_nm = s.command.machine_moment_nm;
  b.drive_moment_ref_nm = s.references.drive_moment_ref_nm;
  b.drive_moment_nm = s.command.drive_moment_nm;
  b.brake_moment_nm = s.brake_moment_nm;
  b.vehicle_speed_m_s = s.references.vehicle_speed_m_s;
  b.pedal = s.references.pedal;
  return b;
}

EnergyState ToEnergyState(const loop::BenchSnapshot& s) {
  EnergyState e;
  e.utime = Microseconds(s.t_s);
  e.soc = s.soc;
  e.battery_voltage_v = s.battery_voltage_v;
  e.battery_current_a = s.battery_current_a;
  e.battery_power_w = s.battery_power_w;
  e.energy_j = s.energy_j;
  e.mech_power_w = s.mech_power_w;
  e.distance_m = s.distance_m;
  return e;
}

}  // namespace velbench::telemetry
