// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated two-wheel VEL bench as BenchHardware: both driven sides (drive lag, three-mass
// plant, dead times T_d and T_m, encoder) coupled through the differential (bench/two_wheel_bench.hpp).
// Write advances the simulation by one period with the commands held; Read reports what the
// sensors see at the start of the next one. Its lifecycle only gates Read/Write (a simulation
// cannot fail to configure); a drive fault can be injected for tests (InjectDriveFault).
//
// The simulation's own truths that no sensor reports (plant states, differential friction) stay
// available through bench(), for studies and recording.
//
// Usage:
//   SimulatedTwoWheelBench hw(setup.bench);
//   hw.Configure();  hw.Activate();
//   BenchLoop loop(setup, hw, {});   // loop/bench_loop.hpp

#include <string>

#include "velbench/bench/bench_hardware.hpp"
#include "velbench/bench/two_wheel_bench.hpp"

namespace velbench::bench {

class SimulatedTwoWheelBench final : public BenchHardware {
 public:
  explicit SimulatedTwoWheelBench(const TwoWheelParams& params) : bench_(params) {}

  bool Configure() override;
  bool Activate() override;
  void Deactivate() override;
  HardwareState state() const override { return state_; }
  const std::string& error() const override { return error_; }

  void Read(BenchMeasurements& out) override {
    for (int s = 0; s < 2; ++s) {
      const SimulatedWheel& side = bench_.side(static_cast<Side>(s));
      const DrivenWheel& w = side.wheel();
      SideMeasurement& m = out.side[static_cast<std::size_t>(s)];
      m.encoder_speed_rad_s = side.measured_speed_rad_s();
      m.machine_speed_rad_s = w.omega_machine_rad_s();
      m.hub_speed_rad_s = w.omega_hub_rad_s();
      m.side_shaft_speed_rad_s = w.omega_side_shaft_rad_s();
      m.hub_moment_nm = side.hub_drive_moment_nm();
      m.machine_moment_nm = w.machine_moment_nm();
      m.drive_ready = state_ == HardwareState::kActive;
      m.drive_fault = fault_side_ == s;
    }
  }
  void Write(const BenchCommands& c) override {
    bench_.Step(c.axle.machine_moment_nm, c.axle.drive_moment_nm, c.brake_moment_nm);
  }

  /// From the next Read on, side `side` (0/1) reports a drive fault; -1 clears it.
  void InjectDriveFault(int side) { fault_side_ = side; }
  const TwoWheelBench& bench() const { return bench_; }

 private:
  TwoWheelBench bench_;
  HardwareState state_ = HardwareState::kUnconfigured;
  std::string error_;
  int fault_side_ = -1;
};

}  // namespace velbench::bench
