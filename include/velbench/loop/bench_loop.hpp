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
// A drive fault reported by the hardware trips the safety monitor in the same period; so does a
// measurement that is NaN, infinite or beyond bench::MeasurementRange (TripReason::
// kImplausibleMeasurement), which goes on clamped (NaN as 0): no NaN reaches the controllers,
// the energy meter or the snapshot (bad_measurement() names the first).
//
// With a vehicle (options.vehicle), the energy chain of ch. 2.3 books the bench's powertrain
// power, M*_drive x side-shaft speed (the friction brakes took their share physically); without
// one there is neither energy booking nor inertia compensation (J_behind = 0), as in the scenarios.
//
// Step does not allocate, lock or make a system call (beyond what the hardware backend does):
// everything is built in the constructor. It is in this header so that a loop over a concrete
// backend (the simulated bench) compiles to direct, inlined calls: 10 kHz x two sides.
//
// Usage:
//   bench::SimulatedTwoWheelBench hw(setup.bench);
//   hw.Configure();  hw.Activate();
//   BenchLoop loop(setup, hw, {.controller = control::AxleControllerKind::kLqiStar, .vehicle = &car});
//   for (k...) { const BenchSnapshot& s = loop.Step(refs);  ...s.command.drive_moment_nm... }
//   loop.Finish();   // books the energy meter's open intervals

#include <array>
#include <optional>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/safety_monitor.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/core/friction_brake.hpp"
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

/// `Hardware`: the backend's concrete class when it is known at compile time (the calls are then
/// direct and inline: the simulated bench at 10 kHz), or bench::BenchHardware for one chosen at
/// run time. Deduced from the constructor: `BenchLoop loop(setup, hw, {})`.
template <class Hardware = bench::BenchHardware>
class BenchLoop {
 public:
  /// `hardware` must outlive the loop and be kActive when Step runs.
  BenchLoop(const BenchSetup& setup, Hardware& hardware, const BenchLoopOptions& o)
      : hardware_(hardware),
        h_(setup.step_s),
        controller_(o.controller, setup.gains, setup.limits, setup.moment, setup.step_s),
        monitor_(setup.safety, setup.step_s),
        range_(bench::MeasurementRange::For(setup.safety)) {
    if (o.vehicle != nullptr) {
      const vehicle::VehicleParams& v = *o.vehicle;
      ratio_ = v.driveline.total_ratio();
      j_behind_hubs_kgm2_ = v.driveline.powertrain_inertia_at_wheels_kgm2() + setup.bench.left.plant.J_W_kgm2 +
                            setup.bench.right.plant.J_W_kgm2;
      meter_.emplace(v, setup.step_s, vehicle::EnergyMeterOptions{.split_braking = false});
      s_.soc = meter_->battery().soc;
    }
  }

  /// Period k (k = the number of Steps before). `last_step` closes the energy meter's intervals.
  const BenchSnapshot& Step(const LoopReferences& refs, bool last_step = false) {
    const long long k = step_;
    bench::BenchMeasurements& m = s_.measured;
    hardware_.Read(m);
    if (!range_.Holds(m)) [[unlikely]]
      TripOnImplausible(m, k);
    const std::array<double, 2> y{m.side[0].encoder_speed_rad_s, m.side[1].encoder_speed_rad_s};
    const double w_side = 0.5 * (m.side[0].side_shaft_speed_rad_s + m.side[1].side_shaft_speed_rad_s);
    // The brakes oppose the side shafts' rotation: from those shafts, not from the hubs, since
    // across the axle compliance the brake would be non-collocated and at standstill could pump
    // the axle mode (a 24 Hz limit cycle of +-470 N*m was seen on WLTC 3b with T_m = 0). Without
    // braking no tanh in the 10 kHz path.
    const double m_brake =
        refs.brake_moment_nm != 0.0 ? refs.brake_moment_nm * core::FrictionBrakeDirection(w_side) : 0.0;
    const double m_hub = m.side[0].hub_moment_nm + m.side[1].hub_moment_nm;
    const control::AxleReferences axle{refs.omega_ref_rad_s,
                                       refs.drive_moment_ref_nm - j_behind_hubs_kgm2_ * refs.omega_ref_slope_rad_s2};
    if (m.side[0].drive_fault || m.side[1].drive_fault) TripOnDriveFault(k);
    // The moment loop sees the powertrain's share of the hub moments plus the known brake moment.
    const bench::AxleCommands cmd =
        monitor_.Apply(controller_.Update(axle, y, m_hub + m_brake), {axle.omega_ref_rad_s, y}, k);
    hardware_.Write({cmd, m_brake});

    s_.step = k;
    s_.t_s = static_cast<double>(k) * h_;
    s_.references = refs;
    s_.hub_moment_sum_nm = m_hub;
    s_.brake_moment_nm = m_brake;
    s_.hub_moment_ref_nm = axle.drive_moment_ref_nm;
    // Field by field: a 16-byte copy of the just-returned commands would load across two 8-byte
    // stores (a store-forwarding stall, about 10 cycles, in the 10 kHz path).
    s_.command.machine_moment_nm[0] = cmd.machine_moment_nm[0];
    s_.command.machine_moment_nm[1] = cmd.machine_moment_nm[1];
    s_.command.drive_moment_nm = cmd.drive_moment_nm;
    s_.mech_power_w = cmd.drive_moment_nm * w_side;
    // The booking changes only when the meter closes an interval (every 10 ms at 10 kHz).
    if (meter_ && meter_->Step(s_.mech_power_w, refs.vehicle_speed_m_s, ratio_ * w_side, last_step)) BookEnergy();
    s_.tripped = monitor_.tripped();
    s_.trip_reason = monitor_.reason();
    step_ = k + 1;
    return s_;
  }

  /// Books the energy meter's open intervals (a run stopped early). No-op without a vehicle.
  void Finish() {
    if (!meter_) return;
    meter_->Finish();
    BookEnergy();
  }

  /// A trip from outside (watchdog, operator stop): the safe state from the next Step on.
  void Trip(bench::TripReason reason) { monitor_.Trip(reason, step_); }

  const BenchSnapshot& snapshot() const { return s_; }
  const control::AxleController& controller() const { return controller_; }
  const bench::SafetyMonitor& monitor() const { return monitor_; }
  /// The first implausible measurement of the run (side -1: none), as measured before clamping.
  const bench::MeasurementRange::Bad& bad_measurement() const { return bad_; }
  /// The energy booking; only with a vehicle.
  const vehicle::EnergyMeter& meter() const { return *meter_; }
  bool has_meter() const { return meter_.has_value(); }
  double step_s() const { return h_; }
  long long steps() const { return step_; }

 private:
  void TripOnDriveFault(long long k) {
    if (!monitor_.tripped()) monitor_.Trip(bench::TripReason::kDriveFault, k);
  }
  void TripOnImplausible(bench::BenchMeasurements& m, long long k) {
    const bench::MeasurementRange::Bad bad = range_.Clamp(m);
    if (bad_.side < 0) bad_ = bad;
    if (!monitor_.tripped()) monitor_.Trip(bench::TripReason::kImplausibleMeasurement, k);
  }
  void BookEnergy() {
    const vehicle::BatteryStep& b = meter_->battery();
    s_.soc = b.soc;
    s_.battery_voltage_v = b.voltage_v;
    s_.battery_current_a = b.current_a;
    s_.battery_power_w = b.power_w;
    s_.energy_j = meter_->energy().battery_j;
    s_.distance_m = meter_->stats().distance_m;
  }

  Hardware& hardware_;
  double h_, ratio_ = 0.0, j_behind_hubs_kgm2_ = 0.0;  ///< i_total; J_behind (0 without a vehicle)
  control::AxleController controller_;
  bench::SafetyMonitor monitor_;
  bench::MeasurementRange range_;
  bench::MeasurementRange::Bad bad_;
  std::optional<vehicle::EnergyMeter> meter_;
  long long step_ = 0;
  BenchSnapshot s_;
};

}  // namespace velbench::loop
