// SPDX-License-Identifier: Apache-2.0
// The one closed-loop step (loop/bench_loop.hpp) behind BenchHardware: the lifecycle of the
// simulated bench and the mock, one Read and one Write per period, a drive fault tripping the
// monitor in its period, the brake moment against the side shafts, the snapshot's telemetry
// mapping, and no allocation in Step. Lockstep: simulated time only.
#include "velbench/loop/bench_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "velbench/bench/mock_bench_hardware.hpp"
#include "velbench/bench/simulated_bench.hpp"
#include "velbench/core/friction_brake.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/telemetry/snapshot_messages.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

// Counting operator new (tests/unit/counting_new.hpp): the paths under test must not allocate.
#include "counting_new.hpp"

namespace velbench::loop {
namespace {

std::string Source(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }
BenchSetup DefaultSetup() { return BenchSetup::FromConfig(LoadBenchConfig(Source("config/bench/default.yaml"))); }
vehicle::VehicleParams Car() { return vehicle::LoadVehicleConfig(Source("config/vehicles/a_class_research_ev.yaml")); }

LoopReferences Cruise(double omega_rad_s) {
  LoopReferences r;
  r.omega_ref_rad_s = {omega_rad_s, omega_rad_s};
  r.drive_moment_ref_nm = 200.0;
  r.vehicle_speed_m_s = omega_rad_s * 0.3;
  return r;
}

TEST(BenchHardware, SimulatedBenchLifecycle) {
  const BenchSetup setup = DefaultSetup();
  bench::SimulatedTwoWheelBench hw(setup.bench);
  EXPECT_EQ(hw.state(), bench::HardwareState::kUnconfigured);
  EXPECT_FALSE(hw.Activate());  // not configured yet
  ASSERT_TRUE(hw.Configure());
  EXPECT_EQ(hw.state(), bench::HardwareState::kInactive);
  ASSERT_TRUE(hw.Activate());
  EXPECT_EQ(hw.state(), bench::HardwareState::kActive);
  bench::BenchMeasurements m;
  hw.Read(m);
  EXPECT_TRUE(m.side[0].drive_ready);
  hw.Deactivate();
  EXPECT_EQ(hw.state(), bench::HardwareState::kInactive);
  hw.Read(m);
  EXPECT_FALSE(m.side[0].drive_ready);
  EXPECT_STREQ(bench::ToString(hw.state()), "inactive");
}

TEST(BenchHardware, MockConfigureFailureSaysWhy) {
  bench::MockBenchHardware hw;
  hw.configure_error = "drive FL: no answer on 10.0.0.2:5000";
  EXPECT_FALSE(hw.Configure());
  EXPECT_EQ(hw.state(), bench::HardwareState::kError);
  EXPECT_EQ(hw.error(), hw.configure_error);
  hw.configure_error.clear();
  EXPECT_TRUE(hw.Configure());
  EXPECT_TRUE(hw.error().empty());
}

// Behind the mock: one Read and one Write per period; the speed loops push a machine that is
// slower than its reference forward (a positive loading-machine moment accelerates it).
TEST(BenchLoop, ReadsAndWritesOncePerPeriod) {
  const BenchSetup setup = DefaultSetup();
  bench::MockBenchHardware hw;
  hw.Configure();
  hw.Activate();
  BenchLoop loop(setup, hw, {});
  for (int k = 0; k < 50; ++k) loop.Step(Cruise(20.0));
  EXPECT_EQ(hw.reads, 50);
  EXPECT_EQ(hw.writes, 50);
  const BenchSnapshot& s = loop.snapshot();
  EXPECT_EQ(s.step, 49);
  EXPECT_DOUBLE_EQ(s.t_s, 49 * setup.step_s);
  EXPECT_GT(s.command.machine_moment_nm[0], 0.0);
  EXPECT_GT(s.command.machine_moment_nm[1], 0.0);
  EXPECT_EQ(hw.last_commands.axle.machine_moment_nm, s.command.machine_moment_nm);
  EXPECT_FALSE(s.tripped);
  EXPECT_FALSE(loop.has_meter());
}

// A drive fault trips the safety monitor in the period it is reported: from there the commands
// ramp towards zero (never away from it).
TEST(BenchLoop, DriveFaultTripsInItsPeriod) {
  const BenchSetup setup = DefaultSetup();
  bench::SimulatedTwoWheelBench hw(setup.bench);
  hw.Configure();
  hw.Activate();
  BenchLoop loop(setup, hw, {});
  for (int k = 0; k < 5000; ++k) loop.Step(Cruise(10.0));
  ASSERT_FALSE(loop.snapshot().tripped);
  const double before = std::abs(loop.snapshot().command.machine_moment_nm[1]);
  hw.InjectDriveFault(1);
  const long long fault_step = loop.steps();
  loop.Step(Cruise(10.0));
  EXPECT_TRUE(loop.snapshot().tripped);
  EXPECT_EQ(loop.snapshot().trip_reason, bench::TripReason::kDriveFault);
  EXPECT_EQ(loop.monitor().trip_step(), fault_step);
  EXPECT_TRUE(loop.snapshot().measured.side[1].drive_fault);
  EXPECT_LE(std::abs(loop.snapshot().command.machine_moment_nm[1]), before);
  for (int k = 0; k < 2000; ++k) loop.Step(Cruise(10.0));
  EXPECT_EQ(loop.snapshot().command.machine_moment_nm[0], 0.0);
  EXPECT_EQ(loop.snapshot().command.machine_moment_nm[1], 0.0);
  EXPECT_STREQ(bench::ToString(bench::TripReason::kDriveFault), "drive fault");
}

// The car's brakes act against the side shafts' rotation; the moment loop sees them as known,
// and the hardware gets the same signed moment.
TEST(BenchLoop, BrakeMomentOpposesTheSideShafts) {
  const BenchSetup setup = DefaultSetup();
  bench::MockBenchHardware hw;
  hw.measurements.side[0].side_shaft_speed_rad_s = 0.1;
  hw.measurements.side[1].side_shaft_speed_rad_s = 0.3;
  hw.Configure();
  hw.Activate();
  BenchLoop loop(setup, hw, {});
  LoopReferences r = Cruise(0.2);
  r.brake_moment_nm = 400.0;
  const BenchSnapshot& s = loop.Step(r);
  EXPECT_DOUBLE_EQ(s.brake_moment_nm, 400.0 * core::FrictionBrakeDirection(0.2));
  EXPECT_EQ(hw.last_commands.brake_moment_nm, s.brake_moment_nm);
  r.brake_moment_nm = 0.0;
  EXPECT_EQ(loop.Step(r).brake_moment_nm, 0.0);
}

// With a vehicle the loop books the bench's powertrain power, compensates the inertia behind the
// hubs in the moment loop's reference, and the snapshot maps to the telemetry messages.
TEST(BenchLoop, BooksEnergyAndMapsToTelemetry) {
  const BenchSetup setup = DefaultSetup();
  const vehicle::VehicleParams car = Car();
  bench::SimulatedTwoWheelBench hw(setup.bench);
  hw.Configure();
  hw.Activate();
  BenchLoop loop(setup, hw, {.vehicle = &car});
  ASSERT_TRUE(loop.has_meter());
  LoopReferences r = Cruise(5.0);
  r.omega_ref_slope_rad_s2 = 2.0;
  for (int k = 0; k < 20000; ++k) loop.Step(r);
  loop.Finish();
  const BenchSnapshot& s = loop.snapshot();
  const double j_behind = car.driveline.powertrain_inertia_at_wheels_kgm2() + setup.bench.left.plant.J_W_kgm2 +
                          setup.bench.right.plant.J_W_kgm2;
  EXPECT_DOUBLE_EQ(s.hub_moment_ref_nm, 200.0 - j_behind * 2.0);
  EXPECT_GT(s.energy_j, 0.0);
  EXPECT_GT(s.distance_m, 0.0);
  EXPECT_LT(s.soc, car.initial_soc);
  const telemetry::BenchState b = telemetry::ToBenchState(s);
  EXPECT_EQ(b.step, s.step);
  EXPECT_EQ(b.utime, std::llround(s.t_s * 1e6));
  EXPECT_EQ(b.omega_hub_rad_s[1], s.measured.side[1].hub_speed_rad_s);
  EXPECT_EQ(b.drive_moment_nm, s.command.drive_moment_nm);
  const telemetry::EnergyState e = telemetry::ToEnergyState(s);
  EXPECT_EQ(e.energy_j, s.energy_j);
  EXPECT_EQ(e.mech_power_w, s.mech_power_w);
}

// The 10 kHz path: Step with the simulated bench, the energy meter, braking and a trip does not
// allocate.
TEST(BenchLoop, StepDoesNotAllocate) {
  const BenchSetup setup = DefaultSetup();
  const vehicle::VehicleParams car = Car();
  bench::SimulatedTwoWheelBench hw(setup.bench);
  hw.Configure();
  hw.Activate();
  BenchLoop loop(setup, hw, {.vehicle = &car});
  loop.Step(Cruise(5.0));
  const long long before = velbench::testing::Allocations();
  LoopReferences r = Cruise(5.0);
  for (int k = 0; k < 30000; ++k) {
    r.brake_moment_nm = k > 20000 ? 300.0 : 0.0;
    if (k == 25000) hw.InjectDriveFault(0);
    loop.Step(r, k + 1 == 30000);
  }
  EXPECT_EQ(velbench::testing::Allocations() - before, 0);
  EXPECT_TRUE(loop.snapshot().tripped);
}

}  // namespace
}  // namespace velbench::loop
