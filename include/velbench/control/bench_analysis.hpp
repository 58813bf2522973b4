// SPDX-License-Identifier: Apache-2.0
#pragma once
// Everything `velbench analyze` reports for one bench: plant poles, the gains of each controller,
// its delay-free closed-loop poles (Table 4.4), and its loop with the configured lag and dead
// times (margins, sensitivity peak, stability, largest stable T_m). The controllers are the
// registry's (controller_registry.hpp) with their own speed loop: LQI* runs LQI's, listed once.
//
// Usage:
//   BenchAnalysis a = AnalyzeBench(plant, controllers, delays);
//   for (const auto& c : a.controllers) if (!c.stable) ...
//   ControllerAnalysis one = AnalyzeController(plant, FindController(kind), controllers, delays);

#include <Eigen/Core>
#include <vector>

#include "velbench/control/bench_controllers.hpp"
#include "velbench/control/controller_registry.hpp"
#include "velbench/control/loop_analysis.hpp"

namespace velbench::control {

struct ControllerAnalysis {
  AxleControllerKind kind = AxleControllerKind::kPi;  ///< the registry entry analysed
  LoopController gains;                               ///< its speed loop (entry.speed_loop)
  Eigen::VectorXcd closed_loop_poles;                 ///< delay-free (Table 4.4)
  FrequencyReport ideal;                              ///< G_Delta = 1
  FrequencyReport with_delays;                        ///< configured alpha_t, T_d, T_m
  double spectral_abscissa = 0.0;                     ///< max Re of the closed-loop poles with delays (Pade)
  bool stable = false;
  double max_stable_Tm_s = 0.0;
};

struct BenchAnalysis {
  Eigen::VectorXcd plant_poles;
  LoopDelays delays;
  std::vector<ControllerAnalysis> controllers;  ///< registry order, entries with in_analyze_report: PI, LQ, LQI
  bool all_stable() const;
};

/// The speed loop of one registry entry with these gains. `plant`: the true plant it runs against.
ControllerAnalysis AnalyzeController(const PlantModel& plant, const ControllerEntry& entry,
                                     const BenchControllers& controllers, const LoopDelays& delays);

/// `plant`: the true plant the controllers run against.
BenchAnalysis AnalyzeBench(const PlantModel& plant, const BenchControllers& controllers, const LoopDelays& delays);

}  // namespace velbench::control
