// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the bench daemon computes every period (issue 6), without its I/O: the car's CAN signals
// in, the virtual vehicle (every `vehicle_step_s`) makes the references, the two-wheel bench with
// LQI* and its safety monitor follows them, the energy model books the bench's powertrain power;
// out: the state to publish and the drive-torque command to send back to the car. The daemon
// (apps/velbenchd) feeds it from CAN and publishes it over LCM; tests drive it directly.
//
// Inputs and the watchdog: each signal comes with its age (time since its last frame). The first
// pedal frame arms the watchdog (until then the car is not on the bus and the bench holds
// standstill). When the pedal (or, if the car sends one, the torque request) is older than
// `input_timeout_s`, the
// watchdog trips the safety monitor: from that period on the machine moments ramp to zero and
// the torque command is zero (spec: safe state within one period).
//
// No allocation, lock or system call in Step (everything is built in the constructor).
//
// Usage:
//   BenchCore core(setup, vehicle, {});
//   core.Step(inputs);                      // 10 kHz
//   const BenchCoreState& s = core.state();  // publish; s.torque_command_nm goes on CAN

#include <array>
#include <limits>

#include "velbench/bench/safety_monitor.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/scenario/scenario_runner.hpp"
#include "velbench/vehicle/energy_meter.hpp"
#include "velbench/vehicle/vehicle_params.hpp"
#include "velbench/vehicle/virtual_vehicle.hpp"

namespace velbench::daemon {

struct BenchCoreOptions {
  control::AxleControllerKind controller = control::AxleControllerKind::kLqiStar;
  double vehicle_step_s = 1e-3;   ///< virtual vehicle and reference update
  double input_timeout_s = 0.05;  ///< watchdog on the pedal / torque frames
};

/// Decoded CAN signals with their ages (s; +inf: never received).
struct CarInputs {
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  double accel_pedal_pct = 0.0, brake_pressure_bar = 0.0, motor_torque_req_nm = 0.0;
  double pedal_age_s = kNever, brake_age_s = kNever, torque_req_age_s = kNever;
};

struct BenchCoreState {
  long long step = 0;
  double t_s = 0.0;
  std::array<double, 2> omega_ref_rad_s{}, omega_hub_rad_s{}, omega_machine_rad_s{};
  std::array<double, 2> machine_moment_nm{}, hub_moment_nm{};
  double drive_moment_ref_nm = 0.0;  ///< the virtual vehicle's powertrain moment at the wheels
  double drive_moment_nm = 0.0;      ///< M*_drive of the moment loop
  double torque_command_nm = 0.0;    ///< what goes back to the car: M*_drive, 0 when tripped
  double brake_moment_nm = 0.0, vehicle_speed_m_s = 0.0, pedal = 0.0, distance_m = 0.0;
  double soc = 0.0, battery_voltage_v = 0.0, battery_current_a = 0.0, battery_power_w = 0.0;
  double energy_j = 0.0, mech_power_w = 0.0;
  bool using_torque_request = false;  ///< the car sends MotorTorqueReq (else the pedal map)
  bool watchdog_tripped = false;
  bool tripped = false;
  bench::TripReason trip_reason = bench::TripReason::kNone;
  // Tracking over the run (for the summary).
  double sum_sq_speed_error[2] = {0.0, 0.0}, sum_sq_moment_error = 0.0;
  long long tracked_steps = 0;
};

class BenchCore {
 public:
  BenchCore(const loop::BenchSetup& setup, const vehicle::VehicleParams& vehicle, const BenchCoreOptions& options);

  void Step(const CarInputs& in);
  /// The operator's stop (SIGINT/SIGTERM): the safe state from the next step on, as a trip; the
  /// machine moments ramp to zero, the torque command is zero. ramped_down() once they are.
  void RequestSafeStop() {
    if (stop_requested_) return;
    faulted_before_stop_ = s_.tripped;
    if (!s_.tripped) monitor_.Trip(bench::TripReason::kExternal, s_.step);
    stop_requested_ = true;
  }
  /// A trip (watchdog or safety monitor) that was not the operator's stop.
  bool faulted() const { return s_.tripped && (!stop_requested_ || faulted_before_stop_); }
  bool ramped_down() const {
    return s_.tripped && s_.machine_moment_nm[0] == 0.0 && s_.machine_moment_nm[1] == 0.0 && s_.drive_moment_nm == 0.0;
  }
  bool stop_requested() const { return stop_requested_; }

  const BenchCoreState& state() const { return s_; }
  const control::AxleController& controller() const { return ctl_; }
  double step_s() const { return h_; }
  /// RMS tracking errors since the start (wheel speed per side, drive moment).
  double SpeedRmse(int side) const;
  double MomentRmse() const;

 private:
  loop::BenchSetup setup_;
  vehicle::VehicleParams vehicle_;
  BenchCoreOptions o_;
  double h_, ratio_, j_behind_hubs_;
  long long vehicle_every_, vehicle_phase_ = 0;
  bench::TwoWheelBench bench_;
  control::AxleController ctl_;
  bench::SafetyMonitor monitor_;
  vehicle::VirtualVehicle car_;
  vehicle::EnergyMeter meter_;
  double omega_ref_prev_ = 0.0, domega_ref_ = 0.0;
  bool stop_requested_ = false, faulted_before_stop_ = false;
  BenchCoreState s_;
};

}  // namespace velbench::daemon
