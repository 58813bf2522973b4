// SPDX-License-Identifier: Apache-2.0
// NARX torque model (ch. 5.3): cost of one evaluation step (spec §11 D5 budget 10 us for n <= 50;
// issue 7 target <= 1 us at n = 10) and the training time on one hour of 100 Hz data (target
// <= 60 s).
#include <benchmark/benchmark.h>

#include "velbench/core/random.hpp"
#include "velbench/narx/narx_data.hpp"
#include "velbench/narx/narx_evaluator.hpp"
#include "velbench/narx/narx_training.hpp"

namespace {

using namespace velbench::narx;

NarxModel RandomModel(int units) {
  velbench::core::Random rng(3);
  NarxModel m = NarxModel::Zero(units);
  for (int j = 0; j < kRegressors; ++j) {
    m.mean[j] = rng.Uniform(0.0, 20.0);
    m.scale[j] = rng.Uniform(1.0, 30.0);
    m.linear[j] = rng.Uniform(-0.2, 0.2);
  }
  for (int i = 0; i < units; ++i) {
    for (double& s : m.dilation[i]) s = rng.Uniform(-1.0, 1.0);
    m.translation[i] = rng.Uniform(-1.0, 1.0);
    m.output_weight[i] = rng.Uniform(-5.0, 5.0);
  }
  return m;
}

void BM_NarxStepFreeRun(benchmark::State& state) {
  NarxEvaluator ev(RandomModel(static_cast<int>(state.range(0))));
  ev.Reset(0.0);
  double v = 10.0;
  for (auto _ : state) {
    v += 1e-6;
    benchmark::DoNotOptimize(ev.Step(v, 40.0, v / 0.31));
  }
  state.SetLabel("units " + std::to_string(state.range(0)));
}
BENCHMARK(BM_NarxStepFreeRun)->Arg(10)->Arg(50);

void BM_NarxStepOneStep(benchmark::State& state) {
  NarxEvaluator ev(RandomModel(10));
  ev.Reset(0.0);
  for (auto _ : state) benchmark::DoNotOptimize(ev.Step(10.0, 40.0, 32.0, 25.0));
}
BENCHMARK(BM_NarxStepOneStep);

// The whole TrainNarx (ARX + one-step LM + free-run LM) on one hour of synthetic route data.
void BM_NarxTrainOneHour(benchmark::State& state) {
  NarxDataOptions o = NarxDataOptions::Training(1);
  o.duration_s = 3600.0;
  const NarxData train = GenerateNarxData(o);
  const NarxData validation = GenerateNarxData(NarxDataOptions::Validation(1));
  NarxTrainingSummary s;
  NarxModel m;
  for (auto _ : state) m = TrainNarx(train, NarxTrainingOptions{}, &s);
  state.counters["train_s"] = s.seconds;
  state.counters["one_step_s"] = s.one_step.seconds;
  state.counters["free_run_s"] = s.free_run.seconds;
  state.counters["fit_train_pct"] = s.free_run_fit_pct;
  state.counters["fit_validation_pct"] = EvaluateFreeRun(m, validation).fit_pct;
  state.counters["fit_linear_pct"] = s.linear_free_run_fit_pct;
}
BENCHMARK(BM_NarxTrainOneHour)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
