// SPDX-License-Identifier: Apache-2.0
// Benchmarks of the chapter-4 core (issue: one wheel step <= 150 ns median next to a bare 5x5
// matrix-vector product; full design <= 5 ms). Reproduce with:
//   build/release/bench/velbench_core_bench --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (one line)
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>

#include "velbench/loop/single_wheel_loop.hpp"
#include "velbench/control/bench_analysis.hpp"
#include "velbench/control/design.hpp"
#include "velbench/control/speed_controllers.hpp"

namespace {

using namespace velbench;

control::PlantModel Model() {
  return control::PlantModel::FromPlant(bench::ThreeMassPlant<double>::FromTable(bench::ThreeMassParams{}));
}

// The floor: one fixed-size 5x5 matrix times a 5-vector.
void BM_Floor_MatVec5x5(benchmark::State& state) {
  Eigen::Matrix<double, 5, 5> a = Model().A * 1e-6 + Eigen::Matrix<double, 5, 5>::Identity();
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Ones();
  for (auto _ : state) {
    x = a * x;
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Floor_MatVec5x5);

// One 100 us period of one wheel: LQI with observer + drive lag + plant + T_d and T_m delay lines.
void BM_OneWheelStep_Lqi(benchmark::State& state) {
  control::LqiSpeedController lqi(Model(), control::DesignLqi(Model(), control::LqiWeights{}), 1e-4);
  loop::SingleWheelLoop loop(bench::LoopParams{}, lqi);
  long k = 0;
  for (auto _ : state) {
    const double ref = 50.0 + 10.0 * static_cast<double>(k & 1023) / 1024.0;  // keep it moving
    const loop::LoopSample s = loop.Step(ref, 200.0);
    benchmark::DoNotOptimize(s.moment_ref_nm);
    ++k;
  }
}
BENCHMARK(BM_OneWheelStep_Lqi);

// LQR (CARE) + observer placement + F, for LQ and LQI.
void BM_FullDesign_LqAndLqi(benchmark::State& state) {
  const control::PlantModel m = Model();
  for (auto _ : state) {
    auto lq = control::DesignLq(m, control::LqWeights{});
    auto lqi = control::DesignLqi(m, control::LqiWeights{});
    benchmark::DoNotOptimize(lq.F);
    benchmark::DoNotOptimize(lqi.F);
  }
  state.SetLabel("LQ + LQI");
}
BENCHMARK(BM_FullDesign_LqAndLqi)->Unit(benchmark::kMillisecond);

// Everything `velbench analyze` computes (3 controllers, margins on 3e5 points x2, T_m limits).
void BM_AnalyzeBench(benchmark::State& state) {
  const control::PlantModel m = Model();
  const auto controllers = control::ResolveControllers(m, control::ControlConfig{});
  for (auto _ : state) {
    auto a = control::AnalyzeBench(m, controllers, control::LoopDelays{});
    benchmark::DoNotOptimize(a.controllers.data());
  }
}
BENCHMARK(BM_AnalyzeBench)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
