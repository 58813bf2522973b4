// SPDX-License-Identifier: Apache-2.0
#include "velbench/control/bench_controllers.hpp"

namespace velbench::control {

namespace {

// Runs one design step; its failure names the step.
template <class Design>
auto Step(const char* step, Design design) {
  try {
    return design();
  } catch (const std::exception& e) {
    throw DesignError(step, e.what());
  }
}

}  // namespace

BenchControllers ResolveControllers(const PlantModel& model, const ControlConfig& config) {
  BenchControllers c;
  c.model = model;
  c.pi = config.pi;
  if (config.source == GainSource::kDesign) {
    c.lq = Step("LQ design", [&] { return DesignLq(model, config.lq_weights, &c.lq_summary); });
    c.lqi = Step("LQI design", [&] { return DesignLqi(model, config.lqi_weights, &c.lqi_summary); });
  } else {
    c.lq = config.fixed_lq;
    c.lqi = config.fixed_lqi;
  }
  return c;
}

}  // namespace velbench::control
