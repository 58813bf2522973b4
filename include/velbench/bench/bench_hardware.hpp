// SPDX-License-Identifier: Apache-2.0
#pragma once
// BenchHardware: the seam a VEL bench plugs into (the analogue of ros2_control's SystemInterface).
// The closed loop (loop/bench_loop.hpp) reads what the bench's sensors see once per period, runs
// the controllers and the safety monitor, and writes the commands back. Everything behind this
// interface is the bench: the simulated two-wheel bench (bench/simulated_bench.hpp: drive lag,
// three-mass plants, differential, dead times, encoder), a mock for unit tests
// (bench/mock_bench_hardware.hpp), and the drives of a real bench.
//
// Lifecycle (ros2_control's, reduced to what a bench needs):
//
//   kUnconfigured --Configure()--> kInactive --Activate()--> kActive --Deactivate()--> kInactive
//          any state --a fault--> kError (error() says why; Configure() again to recover)
//
// Configure() connects and checks (opens the drives' link, reads their parameters); Activate()
// enables the drives (torque may flow); Deactivate() disables them (torque-free). Read/Write are
// called once per period by the loop thread in kActive and in kInactive (a daemon keeps the cyclic
// exchange going between maneuvers, so that the drives' own watchdog stays fed; inactive drives
// stay torque-free whatever is written): Read then Write, strictly alternating, with no
// allocation, lock or system call of their own beyond what the backend documents (a real backend
// exchanges one datagram per period on its own socket). A period in which the loop waits for its
// inputs instead (a lockstep run whose sender is behind) calls KeepAlive(): the drives' watchdog
// is fed, nothing advances. A drive that faults while active says so in its SideMeasurement
// (drive_fault): the loop trips its safety monitor in that period.
//
// Usage:
//   SimulatedTwoWheelBench hw(setup.bench);
//   hw.Configure();  hw.Activate();
//   BenchMeasurements m;  hw.Read(m);         // period k: what the sensors see at t_k
//   hw.Write({{{u_left, u_right}, m_drive}, m_brake});   // commands held over [t_k, t_k+1)

#include <array>
#include <cmath>
#include <string>

#include "velbench/bench/safety_monitor.hpp"

namespace velbench::bench {

enum class HardwareState { kUnconfigured, kInactive, kActive, kError };
const char* ToString(HardwareState state);

/// What one side's sensors and drive report at the start of a period (index 0 left/FL, 1 right/FR).
struct SideMeasurement {
  double encoder_speed_rad_s = 0.0;     ///< the loading machine's encoder: the speed loop's y (T_m, quantised)
  double machine_speed_rad_s = 0.0;     ///< w_M, the machine's own speed (drive feedback)
  double hub_speed_rad_s = 0.0;         ///< w_W at the hub
  double side_shaft_speed_rad_s = 0.0;  ///< the car's side shaft (its wheel-speed signal): books the energy
  double hub_moment_nm = 0.0;           ///< torque flange at the hub, drive sign (a driving powertrain > 0)
  double machine_moment_nm = 0.0;       ///< M_M, the torque the drive delivers (after its lag)
  bool drive_ready = true;              ///< the drive is enabled and follows its reference
  bool drive_fault = false;             ///< the drive reports a fault: the loop trips in this period
};

struct BenchMeasurements {
  std::array<SideMeasurement, 2> side{};
};

/// The measurements a bench can believe: a speed or moment that is NaN, infinite or beyond this
/// range is a fault of the sensor or of its link (a broken encoder, a drive's bad value), not the
/// bench's state. The loop (loop/bench_loop.hpp) checks every period, trips the safe state with
/// TripReason::kImplausibleMeasurement and passes the value on clamped (NaN as 0), so that no NaN
/// reaches the controllers, the energy meter or a published state. The range is a hundred times
/// the safety limits (overspeed, machine moment): only a broken sensor or link reports such a
/// value. A diverging loop shows more than four times them in its hub moments before the safety
/// monitor's divergence trip (the mismatch scenario), and that trip stays the monitor's.
///
/// Usage:
///   const MeasurementRange range = MeasurementRange::For(setup.safety);
///   if (!range.Holds(m)) [[unlikely]] { const MeasurementRange::Bad bad = range.Clamp(m); ... trip ... }
struct MeasurementRange {
  static constexpr double kSafetyLimitFactor = 100.0;
  double max_abs_speed_rad_s = kSafetyLimitFactor * 230.0;
  double max_abs_moment_nm = kSafetyLimitFactor * 2500.0;

  static MeasurementRange For(const SafetyParams& safety) {
    return {kSafetyLimitFactor * safety.max_speed_rad_s, kSafetyLimitFactor * safety.machine_moment_limit_nm};
  }
  /// Every speed and moment finite and within the range. Inline, branch-free: every period.
  bool Holds(const BenchMeasurements& m) const {
    bool ok = true;
    for (const SideMeasurement& s : m.side) {
      ok &= std::abs(s.encoder_speed_rad_s) <= max_abs_speed_rad_s;
      ok &= std::abs(s.machine_speed_rad_s) <= max_abs_speed_rad_s;
      ok &= std::abs(s.hub_speed_rad_s) <= max_abs_speed_rad_s;
      ok &= std::abs(s.side_shaft_speed_rad_s) <= max_abs_speed_rad_s;
      ok &= std::abs(s.hub_moment_nm) <= max_abs_moment_nm;
      ok &= std::abs(s.machine_moment_nm) <= max_abs_moment_nm;
    }
    return ok;
  }
  /// Clamps every value outside the range into it (NaN becomes 0, +-inf the bound); returns the
  /// first one that was outside, in the order of SideMeasurement's fields, left side first.
  struct Bad {
    int side = -1;                ///< -1: none
    const char* field = nullptr;  ///< "hub_moment_nm", ... (SideMeasurement's member name)
    double value = 0.0;           ///< as measured
  };
  Bad Clamp(BenchMeasurements& m) const;
};

struct BenchCommands {
  AxleCommands axle;  ///< the loading machines' moment references and M*_drive for the car
  /// The car's friction brakes on the driven wheels, total, signed like the drive moment it
  /// subtracts from. A simulated bench applies it; on a real bench the car brakes by itself.
  double brake_moment_nm = 0.0;
};

class BenchHardware {
 public:
  virtual ~BenchHardware() = default;

  /// kUnconfigured/kError -> kInactive. False (and kError, error() set) when it cannot.
  virtual bool Configure() = 0;
  /// kInactive -> kActive: the drives are enabled.
  virtual bool Activate() = 0;
  /// kActive -> kInactive: the drives are disabled (torque-free).
  virtual void Deactivate() = 0;
  virtual HardwareState state() const = 0;
  /// Why the hardware is in kError (empty otherwise).
  virtual const std::string& error() const = 0;

  /// The sensors at t_k. Loop thread, kActive or kInactive.
  virtual void Read(BenchMeasurements& out) = 0;
  /// The commands held over [t_k, t_k+1). Loop thread, kActive or kInactive, after Read.
  virtual void Write(const BenchCommands& commands) = 0;
  /// A period without Read/Write (the loop waits for its inputs): feeds the drives' watchdog
  /// without advancing them. Loop thread. The default does nothing (no watchdog to feed).
  virtual void KeepAlive() {}
};

}  // namespace velbench::bench
