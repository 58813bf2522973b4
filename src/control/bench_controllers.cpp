#include "velbench/control/bench_controllers.hpp"

namespace velbench::control {

LoopController BenchControllers::Loop(ControllerKind kind) const {
  switch (kind) {
    case ControllerKind::kPi: return LoopController::Pi(pi);
    case ControllerKind::kLq: return LoopController::Lq(lq, model);
    case ControllerKind::kLqi: return LoopController::Lqi(lqi, model);
  }
  return LoopController::Pi(pi);
}

BenchControllers ResolveControllers(const PlantModel& model, const ControlConfig& config) {
  BenchControllers c;
  c.model = model;
  c.pi = config.pi;
  if (config.source == GainSource::kDesign) {
    c.lq = DesignLq(model, config.lq_weights, &c.lq_summary);
    c.lqi = DesignLqi(model, config.lqi_weights, &c.lqi_summary);
  } else {
    c.lq = config.fixed_lq;
    c.lqi = config.fixed_lqi;
  }
  return c;
}

}  // namespace velbench::control
