// SPDX-License-Identifier: Apache-2.0
// Benchmark of the street model (issue 4: WLTC 3b, 1800 s, at 1 ms step <= 100 ms wall; the same
// cycle at 10 ms and 100 ms for the step convergence). Reproduce with (one line):
//   build/release/bench/velbench_street_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>

#include "velbench/io/drive_cycle.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace {

using namespace velbench;

void BM_StreetWltc3b(benchmark::State& state, vehicle::StreetOptions::Mode mode) {
  const io::DriveCycle cycle = io::LoadDriveCycle("wltc_class3b");
  const vehicle::VehicleParams v = vehicle::LoadVehicle("a_class_research_ev");
  vehicle::StreetOptions o;
  o.mode = mode;
  o.step_s = static_cast<double>(state.range(0)) * 1e-3;
  o.record_interval_s = 0.0;
  const vehicle::StreetModel model(v, o);
  double wh_per_km = 0.0;
  for (auto _ : state) {
    const vehicle::StreetSummary s = model.Run(cycle);
    benchmark::DoNotOptimize(s.energy.battery_j);
    wh_per_km = s.consumption_wh_per_km;
  }
  char label[64];
  std::snprintf(label, sizeof label, "%.0f steps, %.2f Wh/km", 1800.0 / o.step_s, wh_per_km);
  state.SetLabel(label);
}
BENCHMARK_CAPTURE(BM_StreetWltc3b, backward, vehicle::StreetOptions::Mode::kBackward)
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StreetWltc3b, forward, vehicle::StreetOptions::Mode::kForward)
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
