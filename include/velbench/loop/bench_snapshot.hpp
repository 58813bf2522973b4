// SPDX-License-Identifier: Apache-2.0
#pragma once
// What one period of the bench's closed loop (loop/bench_loop.hpp) took in and gave out: the one
// snapshot struct of the bench. The replay records it, the scenarios measure it, the daemon
// publishes it; telemetry/snapshot_messages.hpp is its one mapping to the LCM types.
// Index 0 is the left (FL) side, 1 the right (FR).

#include <array>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/safety_monitor.hpp"

namespace velbench::loop {

/// The references of one period.
struct LoopReferences {
  std::array<double, 2> omega_ref_rad_s{};  ///< w_ref per driven wheel
  double omega_ref_slope_rad_s2 = 0.0;      ///< dw_ref/dt (both wheels' mean): inertia compensation
  double drive_moment_ref_nm = 0.0;         ///< M_drive,ref: the powertrain moment at the wheels, total
  double brake_moment_nm = 0.0;             ///< the car's friction brakes, magnitude (>= 0), both wheels
  double vehicle_speed_m_s = 0.0;           ///< the reference vehicle's V (energy booking, telemetry)
  double pedal = 0.0;                       ///< accelerator pedal 0..1 (telemetry)
};

struct BenchSnapshot {
  long long step = 0;  ///< k
  double t_s = 0.0;    ///< t_k = k h
  LoopReferences references;
  bench::BenchMeasurements measured;  ///< the hardware's Read at t_k
  double hub_moment_sum_nm = 0.0;     ///< M_sum: the measured hub moments, both sides
  double brake_moment_nm = 0.0;       ///< the friction brakes, signed (drive sign)
  double hub_moment_ref_nm = 0.0;     ///< the moment loop's reference: M_drive,ref - J_behind dw_ref/dt
  bench::AxleCommands command;        ///< applied (after the safety monitor)
  double mech_power_w = 0.0;          ///< M*_drive x side-shaft speed: the bench's powertrain power
  // The energy booking (zero without a vehicle): after this period.
  double soc = 0.0, battery_voltage_v = 0.0, battery_current_a = 0.0, battery_power_w = 0.0;
  double energy_j = 0.0;    ///< battery energy booked so far
  double distance_m = 0.0;  ///< distance booked so far (the meter's loss-chain intervals)
  bool tripped = false;
  bench::TripReason trip_reason = bench::TripReason::kNone;
};

}  // namespace velbench::loop
