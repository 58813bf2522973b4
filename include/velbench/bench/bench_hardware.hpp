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
