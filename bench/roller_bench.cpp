// SPDX-License-Identifier: Apache-2.0
// Benchmark of the roller-dyno run (issue 8: NEDC, 1180 s, at 1 ms step <= 200 ms wall), with and
// without the LuGre tire-roller friction; the street comparison and the road-load calibration
// (a street run) are off the clock (they are the street model's own benchmark). Reproduce with (one line):
//   build/release/bench/velbench_roller_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>

#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/roller/roller_dyno.hpp"

namespace {

using namespace velbench;

void BM_RollerNedc(benchmark::State& state, roller::RollerOptions::Friction friction) {
  const io::DriveCycle cycle = io::LoadDriveCycle("nedc");
  const vehicle::VehicleParams v = vehicle::LoadVehicle("a_class_research_ev");
  roller::RollerOptions o;
  o.friction = friction;
  o.step_s = 1e-3;
  o.record_interval_s = 0.0;
  o.compare_street = false;
  o.road_load = roller::StreetFitRoadLoad(v, cycle);  // the calibration, once (not timed)
  double wh_per_km = 0.0;
  long long steps = 0;
  for (auto _ : state) {
    const roller::RollerSummary s = roller::RunRollerDyno(v, cycle, o);
    benchmark::DoNotOptimize(s.battery_j);
    wh_per_km = s.consumption_wh_per_km;
    steps = s.steps;
  }
  char label[64];
  std::snprintf(label, sizeof label, "%lld steps, %.2f Wh/km", steps, wh_per_km);
  state.SetLabel(label);
}
BENCHMARK_CAPTURE(BM_RollerNedc, lugre, roller::RollerOptions::Friction::kLugre)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RollerNedc, none, roller::RollerOptions::Friction::kNone)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
