// SPDX-License-Identifier: Apache-2.0
// Benchmark of the bench replay (issue 5: WLTC 3b, level 2, 10 kHz, both wheels, CSV at 100 Hz:
// <= 10 s wall on this machine, >= 180x real time). Each iteration runs the whole job as the CLI
// does: the street model makes the references, the bench follows them, the CSV is written.
// Counters: the time of each phase and the bench loop's ns per step. Reproduce with (one line):
//   build/release/bench/velbench_replay_bench --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "velbench/loop/bench_config.hpp"
#include "velbench/io/csv_writer.hpp"
#include "velbench/vehicle/vehicle_config.hpp"
#include "velbench/replay/bench_references.hpp"
#include "velbench/replay/vel_replay.hpp"

namespace {

using namespace velbench;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

void BM_VelReplayWltc3bLevel2(benchmark::State& state) {
  const io::DriveCycle cycle = io::LoadDriveCycle("wltc_class3b");
  const vehicle::VehicleParams v = vehicle::LoadVehicle("a_class_research_ev");
  const auto setup = loop::BenchSetup::FromConfig(loop::LoadBenchConfig(loop::DefaultBenchConfigPath()));
  const std::string csv = (std::filesystem::temp_directory_path() / "velbench_replay_bench.csv").string();
  double street_s = 0, bench_s = 0, csv_s = 0, steps = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const replay::BenchReferences refs = replay::StreetReferences(v, cycle, 1e-3, nullptr);
    const auto t1 = Clock::now();
    const replay::VelReplayResult r = replay::RunVelReplay(setup, v, refs, {});
    const auto t2 = Clock::now();
    io::WriteTimeSeriesCsv(csv, r.series);
    const auto t3 = Clock::now();
    benchmark::DoNotOptimize(r.bench_energy_j);
    street_s += Seconds(t0, t1);
    bench_s += Seconds(t1, t2);
    csv_s += Seconds(t2, t3);
    steps = static_cast<double>(r.steps);
  }
  std::filesystem::remove(csv);
  const double n = static_cast<double>(state.iterations());
  state.counters["street_s"] = street_s / n;
  state.counters["bench_s"] = bench_s / n;
  state.counters["csv_s"] = csv_s / n;
  state.counters["bench_ns_per_step"] = 1e9 * bench_s / n / steps;
  state.counters["x_real_time"] = 1800.0 * n / (street_s + bench_s + csv_s);
}
BENCHMARK(BM_VelReplayWltc3bLevel2)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
