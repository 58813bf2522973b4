// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/bench_analysis.hpp"

#include "velbench/control/pole_placement.hpp"

namespace velbench::control {

bool BenchAnalysis::all_stable() const {
  for (const auto& c : controllers)
    if (!c.stable) return false;
  return true;
}

BenchAnalysis AnalyzeBench(const PlantModel& plant, const BenchControllers& controllers, const LoopDelays& delays) {
  BenchAnalysis a;
  a.plant_poles = SortedEigenvalues(plant.A);
  a.delays = delays;
  for (ControllerKind kind : {ControllerKind::kPi, ControllerKind::kLq, ControllerKind::kLqi}) {
    ControllerAnalysis c;
    c.kind = kind;
    c.gains = controllers.Loop(kind);
    c.closed_loop_poles = DelayFreeClosedLoopPoles(plant, c.gains);
    c.ideal = AnalyzeFrequency(plant, c.gains, LoopDelays::Ideal());
    c.with_delays = AnalyzeFrequency(plant, c.gains, delays);
    c.spectral_abscissa = ClosedLoopSpectralAbscissa(plant, c.gains, delays);
    c.stable = c.spectral_abscissa < 0.0;
    c.max_stable_Tm_s = MaxStableMeasurementDelay(plant, c.gains, delays);
    a.controllers.push_back(c);
  }
  return a;
}

}  // namespace velbench::control
