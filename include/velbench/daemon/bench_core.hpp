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
// The bench is the hardware the caller owns (bench::BenchHardware: the in-process simulation, the
// drives over UDP), configured and active: BenchCore neither configures nor activates it, so that
// one hardware serves many maneuvers, each with a fresh BenchCore (daemon/bench_server.hpp).
//
// Usage:
//   bench::SimulatedTwoWheelBench hw(setup.bench);  hw.Configure();  hw.Activate();
//   BenchCore core(setup, vehicle, hw, {});
//   core.Step(inputs);                                  // 10 kHz
//   Publish(core.snapshot());  core.state().torque_command_nm goes on CAN

#include <array>
#include <limits>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/safety_monitor.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/loop/bench_loop.hpp"
#include "velbench/loop/bench_setup.hpp"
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

/// What the daemon adds to the closed loop's snapshot (BenchCore::snapshot()) every period.
struct BenchCoreState {
  long long steps = 0;                ///< periods run
  double torque_command_nm = 0.0;     ///< what goes back to the car: M*_drive, 0 when tripped
  double distance_m = 0.0;            ///< the virtual vehicle's distance
  bool using_torque_request = false;  ///< the car sends MotorTorqueReq (else the pedal map)
  bool watchdog_tripped = false;
  // Tracking over the run (for the summary).
  double sum_sq_speed_error[2] = {0.0, 0.0}, sum_sq_moment_error = 0.0;
  long long tracked_steps = 0;
};

class BenchCore {
 public:
  /// `hardware` must outlive the core and be active (or inactive: torque-free) when Step runs.
  BenchCore(const loop::BenchSetup& setup, const vehicle::VehicleParams& vehicle, bench::BenchHardware& hardware,
            const BenchCoreOptions& options);

  void Step(const CarInputs& in);
  /// The operator's stop (SIGINT/SIGTERM): the safe state from the next step on, as a trip; the
  /// machine moments ramp to zero, the torque command is zero. ramped_down() once they are.
  void RequestSafeStop() {
    if (stop_requested_) return;
    faulted_before_stop_ = tripped();
    if (!tripped()) loop_.Trip(bench::TripReason::kExternal);
    stop_requested_ = true;
  }
  /// The operator's E-stop: the same ramp at once, but a fault (faulted() is true).
  void EmergencyStop() {
    if (estop_) return;
    tripped_before_estop_ = tripped();
    if (!tripped()) loop_.Trip(bench::TripReason::kExternal);
    estop_ = true;
  }
  bool emergency_stopped() const { return estop_; }
  /// The E-stop came after a trip of its own (the trip is the reason to report).
  bool tripped_before_estop() const { return tripped_before_estop_; }
  bool tripped() const { return loop_.monitor().tripped(); }
  /// A trip (watchdog or safety monitor) that was not the operator's stop.
  bool faulted() const { return estop_ || (tripped() && (!stop_requested_ || faulted_before_stop_)); }
  bool ramped_down() const {
    const bench::AxleCommands& c = loop_.snapshot().command;
    return tripped() && c.machine_moment_nm[0] == 0.0 && c.machine_moment_nm[1] == 0.0 && c.drive_moment_nm == 0.0;
  }
  bool stop_requested() const { return stop_requested_; }

  const BenchCoreState& state() const { return s_; }
  /// The closed loop's last period (references, measurements, commands, energy, trip).
  const loop::BenchSnapshot& snapshot() const { return loop_.snapshot(); }
  const control::AxleController& controller() const { return loop_.controller(); }
  double step_s() const { return h_; }
  /// RMS tracking errors since the start (wheel speed per side, drive moment).
  double SpeedRmse(int side) const;
  double MomentRmse() const;

 private:
  void StepVehicle(const CarInputs& in);
  void Track(const loop::BenchSnapshot& s);

  BenchCoreOptions o_;
  double h_, ratio_;
  long long vehicle_every_, vehicle_phase_ = 0;
  loop::BenchLoop<bench::BenchHardware> loop_;
  vehicle::VirtualVehicle car_;
  double omega_ref_prev_ = 0.0, domega_ref_ = 0.0, pedal_ = 0.0;
  bool stop_requested_ = false, faulted_before_stop_ = false, estop_ = false, tripped_before_estop_ = false;
  BenchCoreState s_;
};

}  // namespace velbench::daemon
