#pragma once
// Model level 3 (ch. 5 §4, Fig. 5.25): the street model's physical pedal map replaced by the
// identified NARX model: the driver's pedal SD, the vehicle speed Vx and the driven-wheel speed w
// go in every 10 ms, the motor moment M_e comes out (free run: only SD, Vx, w are known).
//
// Usage:
//   NarxMotorModel narx(narx::LoadNarxModel("pedal.narx"));
//   BenchReferences refs = StreetReferences(vehicle, cycle, 1e-3, nullptr, nullptr, nullptr, &narx);

#include "velbench/narx/narx_evaluator.hpp"
#include "velbench/vehicle/street_model.hpp"

namespace velbench::replay {

class NarxMotorModel final : public vehicle::MotorMomentModel {
 public:
  explicit NarxMotorModel(narx::NarxModel model) : evaluator_(std::move(model)) { evaluator_.Reset(0.0); }
  double sample_period_s() const override { return evaluator_.model().sample_period_s; }
  double Step(double pedal, double speed_m_s, double wheel_speed_rad_s) override {
    return evaluator_.Step(speed_m_s, 100.0 * pedal, wheel_speed_rad_s);
  }

 private:
  narx::NarxEvaluator evaluator_;
};

}  // namespace velbench::replay
