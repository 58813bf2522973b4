// SPDX-License-Identifier: Apache-2.0
// Benchmarks of the two-wheel bench and LQI* (issue: one two-wheel LQI* step <= 400 ns median;
// a 10 s scenario at 10 kHz <= 50 ms wall). Reproduce with (one line):
//   build/release/bench/velbench_two_wheel_bench --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "velbench/bench/simulated_bench.hpp"
#include "velbench/loop/bench_config.hpp"
#include "velbench/loop/bench_loop.hpp"
#include "velbench/scenario/scenario_library.hpp"

namespace {

using namespace velbench;

loop::BenchSetup Setup() { return loop::BenchSetup::FromConfig(loop::LoadBenchConfig(loop::DefaultBenchConfigPath())); }

// One 100 us period of the axle through the one closed-loop step (loop::BenchLoop::Step): the
// hardware read of the simulated bench, two LQI speed loops with observers, the moment loop, the
// safety monitor, the hardware write (differential friction and both simulated sides: lag + plant
// + dead times). Same work as before the BenchHardware seam (issue 15), now through the interface.
void BM_TwoWheelStep_LqiStar(benchmark::State& state) {
  const loop::BenchSetup s = Setup();
  bench::SimulatedTwoWheelBench hardware(s.bench);
  hardware.Configure();
  hardware.Activate();
  loop::BenchLoop loop(s, hardware, {.controller = control::AxleControllerKind::kLqiStar});
  std::int64_t k = 0;
  loop::LoopReferences r;
  r.drive_moment_ref_nm = 400.0;
  for (auto _ : state) {
    const double ref = 50.0 + 5.0 * static_cast<double>(k & 1023) / 1024.0;
    r.omega_ref_rad_s = {ref, ref + 0.5};
    const loop::BenchSnapshot& x = loop.Step(r);
    benchmark::DoNotOptimize(x.command.drive_moment_nm);
    ++k;
  }
}
BENCHMARK(BM_TwoWheelStep_LqiStar);

// The whole 10 s torque-inversion scenario (100,000 steps, both wheels, LQI*), recording the
// 22-column time series at 1 kHz in memory, with its summary.
void BM_Scenario10s_LqiStar(benchmark::State& state) {
  const loop::BenchSetup s = Setup();
  const scenario::ScenarioSpec spec = scenario::TorqueInversion();
  scenario::RunOptions o;
  for (auto _ : state) {
    scenario::TimeSeries series;
    const auto r = scenario::RunScenario(s, spec, o, &series);
    benchmark::DoNotOptimize(r.peak_error_rad_s);
  }
}
BENCHMARK(BM_Scenario10s_LqiStar)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
