// SPDX-License-Identifier: Apache-2.0
// Benchmarks of the two-wheel bench and LQI* (issue: one two-wheel LQI* step <= 400 ns median;
// a 10 s scenario at 10 kHz <= 50 ms wall). Reproduce with (one line):
//   build/release/bench/velbench_two_wheel_bench --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "velbench/loop/bench_config.hpp"
#include "velbench/scenario/scenario_library.hpp"

namespace {

using namespace velbench;

loop::BenchSetup Setup() { return loop::BenchSetup::FromConfig(loop::LoadBenchConfig(loop::DefaultBenchConfigPath())); }

// One 100 us period of the axle: two LQI speed loops with observers, the moment loop, the safety
// monitor, the differential friction and both simulated sides (lag + plant + dead times).
void BM_TwoWheelStep_LqiStar(benchmark::State& state) {
  const loop::BenchSetup s = Setup();
  bench::TwoWheelBench bench(s.bench);
  control::AxleController ctl(control::AxleControllerKind::kLqiStar, s.gains, s.limits, s.moment, s.step_s);
  bench::SafetyMonitor monitor(s.safety, s.step_s);
  std::int64_t k = 0;
  for (auto _ : state) {
    const double ref = 50.0 + 5.0 * static_cast<double>(k & 1023) / 1024.0;
    control::AxleReferences r{{ref, ref + 0.5}, 400.0};
    const std::array<double, 2> y{bench.side(bench::kLeft).measured_speed_rad_s(),
                                  bench.side(bench::kRight).measured_speed_rad_s()};
    const bench::AxleCommands cmd =
        monitor.Apply(ctl.Update(r, y, bench.hub_moment_sum_nm()), {r.omega_ref_rad_s, y}, k);
    bench.Step(cmd.machine_moment_nm, cmd.drive_moment_nm);
    benchmark::DoNotOptimize(cmd.drive_moment_nm);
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
