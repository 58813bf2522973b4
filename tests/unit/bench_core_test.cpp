// SPDX-License-Identifier: Apache-2.0
// The bench daemon's per-period core (issue 6): tracking, the CAN watchdog and no allocation in
// the loop. Lockstep: simulated time only.
#include "velbench/daemon/bench_core.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

#include "velbench/bench/simulated_bench.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/vehicle/vehicle_config.hpp"

// Counting operator new (tests/unit/counting_new.hpp): the paths under test must not allocate.
#include "counting_new.hpp"

namespace velbench::daemon {
namespace {

std::string Source(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

// The simulated bench (configured, active) and a BenchCore on it; Step() forwards.
struct Rig {
  loop::BenchSetup setup = loop::BenchSetup::FromConfig(loop::LoadBenchConfig(Source("config/bench/default.yaml")));
  bench::SimulatedTwoWheelBench hardware{setup.bench};
  BenchCore core{
      setup, vehicle::LoadVehicleConfig(Source("config/vehicles/a_class_research_ev.yaml")), Activated(hardware), {}};

  static bench::SimulatedTwoWheelBench& Activated(bench::SimulatedTwoWheelBench& hw) {
    hw.Configure();
    hw.Activate();
    return hw;
  }
};

CarInputs Fresh(double pedal_pct) {
  CarInputs in;
  in.accel_pedal_pct = pedal_pct;
  in.pedal_age_s = in.brake_age_s = 0.001;
  return in;
}

TEST(BenchCore, BenchFollowsThePedalDrivenCar) {
  Rig rig;
  BenchCore& core = rig.core;
  // The pedal: up to 30 % within 1 s, held 2 s, released within 1 s, then 1 s coasting.
  for (int k = 0; k < 50000; ++k) {
    const double t = k * 1e-4;
    core.Step(Fresh(30.0 * std::clamp(std::min(t, 4.0 - t), 0.0, 1.0)));
  }
  const loop::BenchSnapshot& s = core.snapshot();
  EXPECT_FALSE(s.tripped);
  EXPECT_GT(s.references.vehicle_speed_m_s, 2.0);
  EXPECT_GT(core.state().distance_m, 5.0);
  EXPECT_LT(core.SpeedRmse(0), 0.2);
  EXPECT_LT(core.SpeedRmse(1), 0.2);
  EXPECT_NEAR(s.measured.side[0].hub_speed_rad_s, s.references.omega_ref_rad_s[0], 0.2);
  EXPECT_GT(s.energy_j, 0.0);
}

TEST(BenchCore, TorqueRequestDrivesTheCarWhenSent) {
  Rig rig;
  BenchCore& core = rig.core;
  CarInputs in = Fresh(0.0);
  in.motor_torque_req_nm = 100.0;
  in.torque_req_age_s = 0.001;
  for (int k = 0; k < 10000; ++k) core.Step(in);
  EXPECT_TRUE(core.state().using_torque_request);
  EXPECT_NEAR(core.snapshot().references.drive_moment_ref_nm, 100.0 * 10.0 * 0.97, 1e-9);  // T i eta_g
  EXPECT_GT(core.snapshot().references.vehicle_speed_m_s, 1.0);
}

// Pedal frames stop: once their age passes the 50 ms timeout the safe state holds from the next
// period on — torque command zero, machine moments ramping to zero.
TEST(BenchCore, WatchdogTripsWithinOnePeriodOfTheTimeout) {
  Rig rig;
  BenchCore& core = rig.core;
  for (int k = 0; k < 20000; ++k) core.Step(Fresh(40.0));
  ASSERT_FALSE(core.snapshot().tripped);
  const double h = core.step_s();
  CarInputs in = Fresh(40.0);
  long long first_safe = -1;
  const long long silence_start = core.state().steps;
  for (int k = 0; k < 3000; ++k) {
    in.pedal_age_s = in.brake_age_s = static_cast<double>(k) * h;  // last frame at silence_start
    core.Step(in);
    if (first_safe < 0 && core.snapshot().tripped) first_safe = core.snapshot().step;
  }
  ASSERT_GE(first_safe, 0);
  const double detected_after_s = static_cast<double>(first_safe - silence_start) * h;
  EXPECT_GT(detected_after_s, 0.05 - 1e-9);
  EXPECT_LE(detected_after_s, 0.05 + h + 1e-9);
  EXPECT_TRUE(core.state().watchdog_tripped);
  EXPECT_EQ(core.state().torque_command_nm, 0.0);
  EXPECT_EQ(core.snapshot().trip_reason, bench::TripReason::kExternal);
  // 0.25 s after the trip at 25 kN·m/s the machine moments are at zero.
  EXPECT_EQ(core.snapshot().command.machine_moment_nm[0], 0.0);
  EXPECT_EQ(core.snapshot().command.machine_moment_nm[1], 0.0);
}

// Before the car's first pedal frame the watchdog is not armed: the bench holds standstill.
TEST(BenchCore, WatchdogArmsWithTheFirstPedalFrame) {
  Rig rig;
  BenchCore& core = rig.core;
  for (int k = 0; k < 5000; ++k) core.Step(CarInputs{});  // nothing received yet
  EXPECT_FALSE(core.snapshot().tripped);
  EXPECT_EQ(core.snapshot().references.vehicle_speed_m_s, 0.0);
  CarInputs late = Fresh(10.0);
  late.pedal_age_s = 0.2;  // received once, long ago
  core.Step(late);
  core.Step(late);
  EXPECT_TRUE(core.state().watchdog_tripped);
}

TEST(BenchCore, StepDoesNotAllocate) {
  Rig rig;
  BenchCore& core = rig.core;
  core.Step(Fresh(20.0));  // first step outside the count (nothing is lazy, but be fair)
  const long long before = velbench::testing::Allocations();
  for (int k = 0; k < 20000; ++k) core.Step(Fresh(k < 10000 ? 50.0 : 0.0));
  EXPECT_EQ(velbench::testing::Allocations() - before, 0);
}

}  // namespace
}  // namespace velbench::daemon
