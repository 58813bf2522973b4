// SPDX-License-Identifier: Apache-2.0
#pragma once
// Everything `velbench analyze` reports for one bench: plant poles, the gains of each controller,
// its delay-free closed-loop poles (Table 4.4), and its loop with the configured lag and dead
// times (margins, sensitivity peak, stability, largest stable T_m).
//
// Usage:
//   BenchAnalysis a = AnalyzeBench(plant, controllers, delays);
//   for (const auto& c : a.controllers) if (!c.stable) ...

#include <Eigen/Core>
#include <vector>

#include "velbench/control/bench_controllers.hpp"
#include "velbench/control/loop_analysis.hpp"

namespace velbench::control {

struct ControllerAnalysis {
  ControllerKind kind;
  LoopController gains;
  Eigen::VectorXcd closed_loop_poles;  ///< delay-free (Table 4.4)
  FrequencyReport ideal;               ///< G_Delta = 1
  FrequencyReport with_delays;         ///< configured alpha_t, T_d, T_m
  double spectral_abscissa = 0.0;      ///< max Re of the closed-loop poles with delays (Pade)
  bool stable = false;
  double max_stable_Tm_s = 0.0;
};

struct BenchAnalysis {
  Eigen::VectorXcd plant_poles;
  LoopDelays delays;
  std::vector<ControllerAnalysis> controllers;  ///< PI, LQ, LQI
  bool all_stable() const;
};

/// `plant`: the true plant the controllers run against.
BenchAnalysis AnalyzeBench(const PlantModel& plant, const BenchControllers& controllers, const LoopDelays& delays);

}  // namespace velbench::control
