// SPDX-License-Identifier: Apache-2.0
#pragma once
// Everything a closed-loop run of the two-wheel bench needs, resolved once from a bench
// configuration (the controllers designed): the plant of both sides, the controller gains, the
// limits, the moment loop, the safety monitor and the step. The bench replay, the scenarios and
// the daemon start from it; Monte Carlo draws change only the plant.
//
// Usage:
//   BenchSetup setup = BenchSetup::FromConfig(LoadBenchConfig(DefaultBenchConfigPath()));
//   setup.ForBothSides([](bench::LoopParams& p) { p.T_m_s = 0.0; });

#include "velbench/bench/safety_monitor.hpp"
#include "velbench/bench/two_wheel_bench.hpp"
#include "velbench/control/axle_controller.hpp"
#include "velbench/control/bench_controllers.hpp"
#include "velbench/loop/bench_config.hpp"

namespace velbench::loop {

/// Everything a run needs, resolved once (gains designed) so that Monte Carlo draws only
/// change the plant.
struct BenchSetup {
  bench::TwoWheelParams bench;
  control::BenchControllers gains;
  control::AxleLimits limits;
  control::MomentControllerParams moment;
  bench::SafetyParams safety;
  double step_s = 1e-4;
  static BenchSetup FromConfig(const BenchConfig& cfg);
  /// Applies f to both sides' loop parameters (the controllers keep their design model).
  template <typename F>
  void ForBothSides(F&& f) {
    f(bench.left);
    f(bench.right);
  }
};

}  // namespace velbench::loop
