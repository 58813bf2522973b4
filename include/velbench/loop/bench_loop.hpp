// SPDX-License-Identifier: Apache-2.0
#pragma once
// BenchLoop: one period of the VEL bench's closed loop, written once. The bench replay, the
// scenario runner and the daemon all call it; only where the references come from differs.
//
//   references in -> hardware Read -> axle controller (speed loops, LQI* moment loop, eq. 4.30)
//   -> safety monitor -> hardware Write -> energy meter -> one BenchSnapshot out
//
// The moment loop follows the powertrain moment at the hubs: M_drive,ref less what accelerates
// the powertrain and the hubs behind the torque flanges, J_behind = J_Pt2W + J_W,l + J_W,r, at the
// reference's acceleration (`omega_ref_slope_rad_s2`). It sees the measured hub moments plus the
// car's friction-brake moment, which is known on the bench (its pressure is measured): the brake
// acts on the side shafts, signed against their rotation (core::FrictionBrakeDirection of their
// mean speed), and goes to the hardware with the commands (a simulated bench applies it).
// A drive fault reported by the hardware trips the safety monitor in the same period.
//
// With a vehicle (options.vehicle), the energy chain of ch. 2.3 books the bench's powertrain
// power, M*_drive x side-shaft speed (the friction brakes took their share physically); without
// one there is neither energy booking nor inertia compensation (J_behind = 0), as in the scenarios.
//
// Step does not allocate, lock or make a system call (beyond what the hardware backend does):
// everything is built in the constructor.
//
// Usage:
//   bench::SimulatedTwoWheelBench hw(setup.bench);
//   hw.Configure();  hw.Activate();
//   BenchLoop loop(setup, hw, {.controller = control::AxleControllerKind::kLqiStar, .vehicle = &car});
//   for (k...) { const BenchSnapshot& s = loop.Step(refs);  ...s.command.drive_moment_nm... }
//   loop.Finish();   // books the energy meter's open intervals

#include <optional>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/safety_monitor.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/loop/bench_setup.hpp"
#include "velbench/loop/bench_snapshot.hpp"
#include "velbench/vehicle/energy_meter.hpp"
#include "velbench/vehicle/vehicle_params.hpp"

namespace velbench::loop {

struct BenchLoopOptions {
  control::AxleControllerKind controller = control::AxleControllerKind::kLqiStar;
  /// Non-null: energy booking with this vehicle's chain and the inertia compensation of its
  /// powertrain; only read in the constructor.
  const vehicle::VehicleParams* vehicle = nullptr;
};

class BenchLoop {
 public:
  /// `hardware` must outlive the loop and be kActive when Step runs.
  BenchLoop(const BenchSetup& setup, bench::BenchHardware& hardware, const BenchLoopOptions& options);

  /// Period k (k = the number of Steps before). `last_step` closes the energy meter's intervals.
  const BenchSnapshot& Step(const LoopReferences& references, bool last_step = false);
  /// Books the energy meter's open intervals (a run stopped early). No-op without a vehicle.
  void Finish();

  /// A trip from outside (watchdog, operator stop): the safe state from the next Step on.
  void Trip(bench::TripReason reason) { monitor_.Trip(reason, step_); }

  const BenchSnapshot& snapshot() const { return s_; }
  const control::AxleController& controller() const { return controller_; }
  const bench::SafetyMonitor& monitor() const { return monitor_; }
  /// The energy booking; only with a vehicle.
  const vehicle::EnergyMeter& meter() const { return *meter_; }
  bool has_meter() const { return meter_.has_value(); }
  double step_s() const { return h_; }
  long long steps() const { return step_; }

 private:
  void BookEnergy(bool last_step);

  bench::BenchHardware& hardware_;
  double h_, ratio_ = 0.0, j_behind_hubs_kgm2_ = 0.0;
  control::AxleController controller_;
  bench::SafetyMonitor monitor_;
  std::optional<vehicle::EnergyMeter> meter_;
  long long step_ = 0;
  BenchSnapshot s_;
};

}  // namespace velbench::loop
