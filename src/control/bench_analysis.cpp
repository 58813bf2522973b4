// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/bench_analysis.hpp"

#include "velbench/control/pole_placement.hpp"

namespace velbench::control {

bool BenchAnalysis::all_stable() const {
  for (const auto& c : controllers)
    if (!c.stable) return false;
  return true;
}

ControllerAnalysis AnalyzeController(const PlantModel& plant, const ControllerEntry& entry,
                                     const BenchControllers& controllers, const LoopDelays& delays) {
  ControllerAnalysis c;
  c.kind = entry.kind;
  c.gains = entry.speed_loop(controllers);
  c.closed_loop_poles = DelayFreeClosedLoopPoles(plant, c.gains);
  c.ideal = AnalyzeFrequency(plant, c.gains, LoopDelays::Ideal());
  c.with_delays = AnalyzeFrequency(plant, c.gains, delays);
  c.spectral_abscissa = ClosedLoopSpectralAbscissa(plant, c.gains, delays);
  c.stable = c.spectral_abscissa < 0.0;
  c.max_stable_Tm_s = MaxStableMeasurementDelay(plant, c.gains, delays);
  return c;
}

BenchAnalysis AnalyzeBench(const PlantModel& plant, const BenchControllers& controllers, const LoopDelays& delays) {
  BenchAnalysis a;
  a.plant_poles = SortedEigenvalues(plant.A);
  a.delays = delays;
  for (const ControllerEntry& entry : ControllerRegistry()) {
    if (entry.in_analyze_report) a.controllers.push_back(AnalyzeController(plant, entry, controllers, delays));
  }
  return a;
}

}  // namespace velbench::control
