// SPDX-License-Identifier: Apache-2.0
// Plant identification cost (issue 7): FitPlant on 10 s of 10 kHz data (machine and hub speed,
// 0.01 rad/s noise) from a ±30 % start; target <= 10 s per fit. One fit per iteration, so the
// figure includes the covariance.
//
// Usage:
//   build/release/bench/velbench_fit_bench [--benchmark_min_time=1x]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "velbench/fit/plant_fit.hpp"
#include "velbench/fit/synthetic_logs.hpp"
#include "velbench/loop/bench_config.hpp"

namespace {

using velbench::bench::ThreeMassPlant;

void BM_FitPlant10s10kHz(benchmark::State& state) {
  const auto cfg = velbench::loop::LoadBenchConfig(velbench::loop::DefaultBenchConfigPath());
  const auto truth = ThreeMassPlant<double>::FromTable(cfg.loop.plant);
  const velbench::fit::PlantLog log = velbench::fit::SynthesizePlantLog(truth, {});
  velbench::fit::PlantFitOptions options;
  options.initial = {truth.J_T * 1.3, truth.J_W * 0.7,  truth.J_Pt2W * 1.3, truth.K_S * 0.7,
                     truth.D_S * 1.3, truth.K_Ax * 1.3, truth.D_Ax * 0.7};
  options.num_threads = static_cast<int>(state.range(0));
  int iterations = 0;
  double worst_error = 0.0;
  for (auto _ : state) {
    const velbench::fit::PlantFitSummary s = velbench::fit::FitPlant(log, options);
    iterations = s.solver.iterations;
    const double want[7] = {truth.J_T, truth.J_W, truth.J_Pt2W, truth.K_S, truth.D_S, truth.K_Ax, truth.D_Ax};
    for (int i = 0; i < 7; ++i) worst_error = std::max(worst_error, std::abs(s.parameters[i].value / want[i] - 1.0));
    benchmark::DoNotOptimize(s);
  }
  state.counters["ceres_iterations"] = iterations;
  state.counters["worst_rel_error"] = worst_error;
  state.counters["samples"] = static_cast<double>(log.size());
}
BENCHMARK(BM_FitPlant10s10kHz)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
